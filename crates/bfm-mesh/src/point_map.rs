//! Vertex-to-vertex maps between two shapes, stored as `u32` indices like the faces.

use thiserror::Error;

/// The largest number of target vertices a [`PointMap`] can address: every `u32` index.
const MAX_TARGETS: usize = u32::MAX as usize + 1;

/// A vertex-to-vertex map from a source shape to a target shape: `target(v)` is the target
/// vertex matched to source vertex `v`.
///
/// The map knows the size of its target ([`PointMap::n_target`]) and every entry is below
/// it: the constructors check, so code reading a map never meets an index out of range.
/// Entries are stored as `u32` (the index type of [`crate::TriMesh`] faces) and read as
/// `usize`.
///
/// ```
/// use bfm_mesh::PointMap;
///
/// // A → B on three vertices of A, B having four.
/// let a_to_b = PointMap::new(vec![2, 0, 3], 4)?;
/// assert_eq!((a_to_b.len(), a_to_b.n_target(), a_to_b.target(2)), (3, 4, 3));
/// // B → C, then A → C.
/// let b_to_c = PointMap::from_indices([1, 1, 0, 0], 2)?;
/// let a_to_c = a_to_b.compose(&b_to_c)?;
/// assert_eq!(a_to_c.iter().collect::<Vec<_>>(), [0, 1, 0]);
/// // Vertex 4 does not exist on B.
/// assert!(PointMap::new(vec![0, 4], 4).is_err());
/// # Ok::<(), bfm_mesh::PointMapError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct PointMap {
    targets: Vec<u32>,
    n_target: usize,
}

/// Why a list of indices is not a [`PointMap`].
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PointMapError {
    /// An entry names a vertex the target does not have.
    #[error("source vertex {vertex} maps to target vertex {target}, but the target has {n_target} vertices")]
    TargetOutOfRange {
        /// The source vertex.
        vertex: usize,
        /// The target vertex it names.
        target: usize,
        /// Number of vertices of the target.
        n_target: usize,
    },
    /// The target has more vertices than `u32` indices can address.
    #[error("a point map cannot address a target of {n_target} vertices: u32 indices address at most 2^32")]
    TooManyTargets {
        /// Number of vertices of the target.
        n_target: usize,
    },
    /// [`PointMap::inverse`] of a map that is not a bijection.
    #[error("a map from {n_source} vertices into {n_target} is not one-to-one and onto (target vertex {target})")]
    NotBijective {
        /// A target vertex hit twice, or the first size beyond the smaller one.
        target: usize,
        /// Number of source vertices.
        n_source: usize,
        /// Number of target vertices.
        n_target: usize,
    },
    /// [`PointMap::compose`] of a map into a target of one size with a map from a source
    /// of another.
    #[error("cannot compose a map into {n_target} vertices with a map from {n_source} vertices")]
    SizeMismatch {
        /// Number of target vertices of the first map.
        n_target: usize,
        /// Number of source vertices of the second map.
        n_source: usize,
    },
}

impl PointMap {
    /// The map sending source vertex `v` to `targets[v]`, into a target of `n_target`
    /// vertices. Errors: an entry is `n_target` or more, or `n_target` exceeds `2^32`.
    pub fn new(targets: Vec<u32>, n_target: usize) -> Result<Self, PointMapError> {
        check_n_target(n_target)?;
        if let Some(vertex) = targets.iter().position(|&t| t as usize >= n_target) {
            return Err(PointMapError::TargetOutOfRange {
                vertex,
                target: targets[vertex] as usize,
                n_target,
            });
        }
        Ok(Self { targets, n_target })
    }

    /// The map sending the `v`-th source vertex to the `v`-th index of `targets`, into a
    /// target of `n_target` vertices; errors as [`PointMap::new`].
    pub fn from_indices(
        targets: impl IntoIterator<Item = usize>,
        n_target: usize,
    ) -> Result<Self, PointMapError> {
        check_n_target(n_target)?;
        let targets = targets
            .into_iter()
            .enumerate()
            .map(|(vertex, target)| match u32::try_from(target) {
                Ok(t) if target < n_target => Ok(t),
                _ => Err(PointMapError::TargetOutOfRange {
                    vertex,
                    target,
                    n_target,
                }),
            })
            .collect::<Result<Vec<u32>, _>>()?;
        Ok(Self { targets, n_target })
    }

    /// The identity map of a shape of `n` vertices.
    ///
    /// # Panics
    ///
    /// If `n` exceeds `2^32` (no mesh has that many vertices: [`crate::TriMesh`] indexes
    /// them with `u32`).
    pub fn identity(n: usize) -> Self {
        assert!(
            n <= MAX_TARGETS,
            "an identity map of {n} vertices needs indices beyond u32"
        );
        Self {
            targets: (0..=u32::MAX).take(n).collect(),
            n_target: n,
        }
    }

    /// Number of source vertices (entries).
    pub fn len(&self) -> usize {
        self.targets.len()
    }

    /// Whether the map has no entry.
    pub fn is_empty(&self) -> bool {
        self.targets.is_empty()
    }

    /// Number of target vertices: every entry is below it.
    pub fn n_target(&self) -> usize {
        self.n_target
    }

    /// The target vertex of source vertex `v`.
    ///
    /// # Panics
    ///
    /// If `v` is not below [`PointMap::len`].
    pub fn target(&self, v: usize) -> usize {
        self.targets[v] as usize
    }

    /// The target vertices, in the order of the source vertices.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = usize> + DoubleEndedIterator + '_ {
        self.targets.iter().map(|&t| t as usize)
    }

    /// The target vertices as stored, in the order of the source vertices.
    pub fn as_slice(&self) -> &[u32] {
        &self.targets
    }

    /// The target vertices as stored, giving up the map.
    pub fn into_vec(self) -> Vec<u32> {
        self.targets
    }

    /// `then ∘ self`: source vertex `v` goes to `then.target(self.target(v))`, into the
    /// target of `then`. Errors: `then` does not have one entry per target vertex of
    /// `self`.
    pub fn compose(&self, then: &PointMap) -> Result<PointMap, PointMapError> {
        if then.len() != self.n_target {
            return Err(PointMapError::SizeMismatch {
                n_target: self.n_target,
                n_source: then.len(),
            });
        }
        Ok(Self {
            targets: self
                .targets
                .iter()
                .map(|&t| then.targets[t as usize])
                .collect(),
            n_target: then.n_target,
        })
    }

    /// The inverse of a bijection: the map sending `target(v)` back to `v`. Errors: the map
    /// is not one-to-one and onto (a target vertex is hit twice or not at all, or the
    /// sizes differ).
    pub fn inverse(&self) -> Result<PointMap, PointMapError> {
        let not_bijective = |target: usize| PointMapError::NotBijective {
            target,
            n_source: self.len(),
            n_target: self.n_target,
        };
        if self.len() != self.n_target {
            return Err(not_bijective(self.n_target.min(self.len())));
        }
        let mut inverse = vec![u32::MAX; self.n_target];
        for (v, &t) in self.targets.iter().enumerate() {
            let slot = &mut inverse[t as usize];
            if *slot != u32::MAX {
                return Err(not_bijective(t as usize));
            }
            // `v` is below `len() = n_target ≤ 2^32`, so it fits.
            *slot = u32::try_from(v).map_err(|_| not_bijective(t as usize))?;
        }
        Ok(Self {
            targets: inverse,
            n_target: self.len(),
        })
    }

    /// Number of entries that share their target with another entry: `len − |image|` (0
    /// for an injective map).
    pub fn many_to_one(&self) -> usize {
        let mut image = self.targets.clone();
        image.sort_unstable();
        image.dedup();
        self.len() - image.len()
    }

    /// The fraction of the target vertices that the map hits: `|image| / n_target` (1 for
    /// a surjective map; 0 when the target has no vertex).
    ///
    /// A map that folds one region of the source onto another's image (a partial
    /// left/right or front/back flip) leaves part of the target uncovered.
    pub fn coverage(&self) -> f64 {
        if self.n_target == 0 {
            return 0.0;
        }
        let mut hit = vec![false; self.n_target];
        for &t in &self.targets {
            hit[t as usize] = true;
        }
        hit.iter().filter(|&&h| h).count() as f64 / self.n_target as f64
    }
}

fn check_n_target(n_target: usize) -> Result<(), PointMapError> {
    if n_target > MAX_TARGETS {
        return Err(PointMapError::TooManyTargets { n_target });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checked_constructors_name_the_bad_entry() {
        let map = PointMap::new(vec![3, 0, 2], 4).unwrap();
        assert_eq!(map.as_slice(), [3, 0, 2]);
        assert_eq!(map.iter().collect::<Vec<_>>(), [3, 0, 2]);
        assert_eq!(PointMap::from_indices([3, 0, 2], 4).unwrap(), map);
        let error = PointMap::new(vec![0, 1, 4], 4).unwrap_err();
        assert_eq!(
            error,
            PointMapError::TargetOutOfRange {
                vertex: 2,
                target: 4,
                n_target: 4
            }
        );
        assert_eq!(
            error.to_string(),
            "source vertex 2 maps to target vertex 4, but the target has 4 vertices"
        );
        assert!(PointMap::from_indices([0, 7], 4).is_err());
        // Beyond u32 on 64-bit targets: refused, not truncated.
        if let Some(big) = 1usize.checked_shl(32) {
            assert_eq!(
                PointMap::from_indices([0, big], 4).unwrap_err(),
                PointMapError::TargetOutOfRange {
                    vertex: 1,
                    target: big,
                    n_target: 4
                }
            );
            assert_eq!(
                PointMap::new(vec![], big + 1).unwrap_err(),
                PointMapError::TooManyTargets { n_target: big + 1 }
            );
            assert!(PointMap::new(vec![u32::MAX], big).is_ok());
        }
        let empty = PointMap::new(vec![], 0).unwrap();
        assert!(empty.is_empty());
        assert_eq!((empty.coverage(), empty.many_to_one()), (0.0, 0));
    }

    #[test]
    fn identity_compose_image_and_coverage() {
        let id = PointMap::identity(5);
        assert_eq!(id.iter().collect::<Vec<_>>(), [0, 1, 2, 3, 4]);
        let map = PointMap::new(vec![1, 1, 4, 0, 1], 5).unwrap();
        assert_eq!(id.compose(&map).unwrap(), map);
        assert_eq!(map.compose(&id).unwrap(), map);
        assert_eq!((map.many_to_one(), map.coverage()), (2, 3.0 / 5.0));
        let coverage = |targets: Vec<u32>, n| PointMap::new(targets, n).unwrap().coverage();
        assert_eq!(coverage(vec![0, 1, 2, 3], 4), 1.0);
        assert_eq!(coverage(vec![0, 0, 2, 2], 4), 0.5);
        assert_eq!(coverage(vec![3, 3, 3], 6), 1.0 / 6.0);
        assert_eq!(coverage(vec![], 5), 0.0);
        let short = PointMap::identity(4);
        assert_eq!(
            map.compose(&short).unwrap_err().to_string(),
            "cannot compose a map into 5 vertices with a map from 4 vertices"
        );
        let to_two = PointMap::new(vec![0, 1, 1, 0, 0], 2).unwrap();
        let composed = map.compose(&to_two).unwrap();
        assert_eq!(
            (composed.as_slice(), composed.n_target()),
            (&[1, 1, 0, 0, 1][..], 2)
        );
        assert_eq!(composed.into_vec(), [1, 1, 0, 0, 1]);
    }

    #[test]
    fn a_bijection_composes_with_its_inverse_to_the_identity() {
        let perm = PointMap::new(vec![2, 0, 3, 1], 4).unwrap();
        let inverse = perm.inverse().unwrap();
        assert_eq!(inverse.as_slice(), [1, 3, 0, 2]);
        assert_eq!(perm.compose(&inverse).unwrap(), PointMap::identity(4));
        assert_eq!(inverse.compose(&perm).unwrap(), PointMap::identity(4));
        // Not one-to-one, not onto, or of other sizes: no inverse.
        let twice = PointMap::new(vec![2, 0, 2, 1], 4).unwrap();
        assert_eq!(
            twice.inverse().unwrap_err().to_string(),
            "a map from 4 vertices into 4 is not one-to-one and onto (target vertex 2)"
        );
        assert!(PointMap::new(vec![0, 1], 3).unwrap().inverse().is_err());
        assert!(PointMap::new(vec![0, 1, 1], 2).unwrap().inverse().is_err());
        assert_eq!(
            PointMap::identity(0).inverse().unwrap(),
            PointMap::identity(0)
        );
    }
}
