//! Disjoint sets with parity, for connectivity and orientation problems.
//!
//! Every element carries a parity relative to its set's root. Uniting with `odd = false`
//! asks for equal parities (plain connectivity); `odd = true` asks for different ones
//! (e.g. "exactly one of these two faces must be flipped").
//!
//! ```
//! use bfm_mesh::{Union, UnionFind};
//!
//! let mut sets = UnionFind::new(4);
//! assert_eq!(sets.union(0, 1, false), Union::Merged);
//! assert_eq!(sets.union(1, 0, false), Union::Consistent);
//! assert_eq!(sets.find(0).0, sets.find(1).0);
//! assert_ne!(sets.find(0).0, sets.find(2).0);
//! ```

/// Outcome of [`UnionFind::union`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Union {
    /// Two different sets were merged.
    Merged,
    /// The elements were already in one set, with the requested relative parity.
    Consistent,
    /// The elements were already in one set, with the opposite relative parity.
    Conflict,
}

/// Union-find over `0..n` with union by rank, path compression and parities.
#[derive(Debug, Clone)]
pub struct UnionFind {
    parent: Vec<u32>,
    rank: Vec<u8>,
    /// Parity of each element relative to its parent.
    parity: Vec<bool>,
}

impl UnionFind {
    /// `n` singleton sets, all of parity `false`.
    pub fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
            rank: vec![0; n],
            parity: vec![false; n],
        }
    }

    /// The root of `x`'s set and the parity of `x` relative to it.
    pub fn find(&mut self, x: u32) -> (u32, bool) {
        let mut root = x;
        let mut total = false;
        while self.parent[root as usize] != root {
            total ^= self.parity[root as usize];
            root = self.parent[root as usize];
        }
        // Second pass: point every node of the path at the root, fixing its parity.
        let mut cur = x;
        let mut to_root = total;
        while self.parent[cur as usize] != cur {
            let next = self.parent[cur as usize];
            let next_to_root = to_root ^ self.parity[cur as usize];
            self.parent[cur as usize] = root;
            self.parity[cur as usize] = to_root;
            cur = next;
            to_root = next_to_root;
        }
        (root, total)
    }

    /// Unites the sets of `a` and `b`, requiring `parity(a) != parity(b)` iff `odd`.
    pub fn union(&mut self, a: u32, b: u32, odd: bool) -> Union {
        let (ra, pa) = self.find(a);
        let (rb, pb) = self.find(b);
        if ra == rb {
            return if (pa ^ pb) == odd {
                Union::Consistent
            } else {
                Union::Conflict
            };
        }
        let (child, root) = if self.rank[ra as usize] < self.rank[rb as usize] {
            (ra, rb)
        } else {
            (rb, ra)
        };
        if self.rank[child as usize] == self.rank[root as usize] {
            self.rank[root as usize] += 1;
        }
        self.parent[child as usize] = root;
        // parity(a) ^ parity(b) = pa ^ pb ^ parity(child root) must equal `odd`.
        self.parity[child as usize] = pa ^ pb ^ odd;
        Union::Merged
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn connectivity_and_parity() {
        let mut uf = UnionFind::new(5);
        assert_eq!(uf.union(0, 1, true), Union::Merged);
        assert_eq!(uf.union(1, 2, true), Union::Merged);
        assert_eq!(uf.union(3, 4, false), Union::Merged);
        // 0 and 2 have equal parity (two flips), so "odd" conflicts.
        assert_eq!(uf.union(0, 2, false), Union::Consistent);
        assert_eq!(uf.union(2, 0, true), Union::Conflict);
        assert_eq!(uf.find(0).0, uf.find(2).0);
        assert_ne!(uf.find(0).0, uf.find(3).0);
        assert_ne!(uf.find(0).1, uf.find(1).1);
        assert_eq!(uf.union(4, 0, true), Union::Merged);
        assert_ne!(uf.find(3).1, uf.find(2).1);
    }
}
