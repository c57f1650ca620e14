//! The propagating front shared by label-setting solvers (fast marching, Dijkstra): an
//! indexed heap of the vertices in the front and the set of accepted vertices.

use bfm_mesh::IntrinsicMesh;

use crate::error::GeodesicError;
use crate::heap::IndexedHeap;
use crate::source::{for_each_seed, Source};

/// Reusable state of a front propagation (the workspace of [`crate::FastMarching`] and
/// [`crate::Dijkstra`]): the heap and the accepted flags.
#[derive(Debug, Clone)]
pub struct FrontWorkspace {
    /// The front: each vertex at most once, keyed by its current distance.
    heap: IndexedHeap,
    accepted: Vec<bool>,
    /// Index of the source each vertex's current distance comes from.
    origin: Vec<u32>,
}

impl FrontWorkspace {
    /// An empty front over `n` vertices.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            heap: IndexedHeap::new(n),
            accepted: vec![false; n],
            origin: vec![0; n],
        }
    }

    /// Resets the front and `dist`, then seeds them from `sources`.
    pub(crate) fn start(
        &mut self,
        mesh: &IntrinsicMesh,
        sources: &[Source],
        dist: &mut [f64],
    ) -> Result<(), GeodesicError> {
        self.heap.clear();
        self.accepted.fill(false);
        dist.fill(f64::INFINITY);
        let (heap, origin) = (&mut self.heap, &mut self.origin);
        let mut k = 0;
        for_each_seed(mesh, sources, |seed| {
            for (v, d) in seed.vertices() {
                if d < dist[v as usize] {
                    dist[v as usize] = d;
                    origin[v as usize] = k;
                    heap.push_or_decrease(v, d);
                }
            }
            k += 1;
        })
    }

    /// Offers distance `d`, coming from source `origin`, to vertex `v`; keeps it if it
    /// improves `dist[v]`.
    #[inline]
    pub(crate) fn relax(&mut self, dist: &mut [f64], v: u32, d: f64, origin: u32) {
        if d < dist[v as usize] {
            self.improve(dist, v, d, origin);
        }
    }

    /// Lowers the distance of the front vertex `v` to `d` (below `dist[v]`), coming from
    /// source `origin`.
    #[inline]
    pub(crate) fn improve(&mut self, dist: &mut [f64], v: u32, d: f64, origin: u32) {
        dist[v as usize] = d;
        self.origin[v as usize] = origin;
        self.heap.push_or_decrease(v, d);
    }

    /// The source the current distance of `v` comes from.
    #[inline]
    pub(crate) fn origin(&self, v: u32) -> u32 {
        self.origin[v as usize]
    }

    /// Lowers the distance of the accepted vertex `v` to `d` and puts it back in the front,
    /// so that the improvement propagates (label correction).
    #[inline]
    pub(crate) fn reopen(&mut self, dist: &mut [f64], v: u32, d: f64, origin: u32) {
        self.accepted[v as usize] = false;
        self.improve(dist, v, d, origin);
    }

    /// Whether `v` has been accepted (its distance is final).
    #[inline]
    pub(crate) fn is_accepted(&self, v: u32) -> bool {
        self.accepted[v as usize]
    }

    /// Accepts and returns the closest vertex of the front with its distance.
    #[inline]
    pub(crate) fn pop(&mut self) -> Option<(u32, f64)> {
        let (v, d) = self.heap.pop()?;
        self.accepted[v as usize] = true;
        Some((v, d))
    }
}
