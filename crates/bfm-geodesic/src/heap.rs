//! An indexed 4-ary min-heap of vertices keyed by distance, with decrease-key: every vertex
//! is in the heap at most once, so the heap holds only the live front (no stale entries).

/// Position marker of a vertex that is not in the heap.
const ABSENT: u32 = u32::MAX;

/// Children per node: a 4-ary heap is shallower than a binary one and its children share a
/// cache line.
const ARITY: usize = 4;

/// Min-heap of `(distance, vertex)` over vertices `0..n`.
#[derive(Debug, Clone)]
pub(crate) struct IndexedHeap {
    /// The heap array: keys with their vertices.
    nodes: Vec<(f64, u32)>,
    /// Index of each vertex in `nodes`, or [`ABSENT`].
    pos: Vec<u32>,
}

impl IndexedHeap {
    /// An empty heap over `n` vertices.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            nodes: Vec::with_capacity(n.min(1 << 16)),
            pos: vec![ABSENT; n],
        }
    }

    /// Removes every vertex (costs the number of vertices still in the heap).
    pub(crate) fn clear(&mut self) {
        for &(_, v) in &self.nodes {
            self.pos[v as usize] = ABSENT;
        }
        self.nodes.clear();
    }

    /// Inserts `v` with key `key`, or lowers its key to `key` if it is already in the heap
    /// with a larger one (a larger `key` leaves the heap unchanged).
    #[inline]
    pub(crate) fn push_or_decrease(&mut self, v: u32, key: f64) {
        let i = match self.pos[v as usize] {
            ABSENT => {
                self.nodes.push((key, v));
                self.nodes.len() - 1
            }
            p if key < self.nodes[p as usize].0 => {
                self.nodes[p as usize].0 = key;
                p as usize
            }
            _ => return,
        };
        self.sift_up(i);
    }

    /// Removes and returns the vertex with the smallest key.
    ///
    /// Bottom-up: the hole left at the root descends along the smallest children to a leaf
    /// (a branch-free choice among the children), then the last node fills it and rises.
    /// Whether the last node would stop early is unpredictable, and it rarely does: it came
    /// from the bottom.
    #[inline]
    pub(crate) fn pop(&mut self) -> Option<(u32, f64)> {
        let &(key, v) = self.nodes.first()?;
        self.pos[v as usize] = ABSENT;
        let last = self.nodes.pop().expect("the heap is not empty");
        let len = self.nodes.len();
        if len == 0 {
            return Some((v, key));
        }
        let mut hole = 0;
        loop {
            let first = ARITY * hole + 1;
            if first >= len {
                break;
            }
            let child = self.smallest_child(first, len);
            self.nodes[hole] = self.nodes[child];
            self.pos[self.nodes[hole].1 as usize] = hole as u32;
            hole = child;
        }
        self.nodes[hole] = last;
        self.sift_up(hole);
        Some((v, key))
    }

    /// The child with the smallest key among those starting at `first` (the children of one
    /// node). A full node picks among its four children in integer arithmetic: which child
    /// is smallest is as good as random, and the compiler turns plain selects into branches.
    #[inline]
    fn smallest_child(&self, first: usize, len: usize) -> usize {
        let key = |i: usize| self.nodes[i].0;
        // `y` if its key is smaller than `x`'s, else `x` (for `y > x`)
        let pick = |x: usize, y: usize| x + usize::from(key(y) < key(x)) * (y - x);
        if first + ARITY <= len {
            pick(pick(first, first + 1), pick(first + 2, first + 3))
        } else {
            (first + 1..len).fold(first, |best, c| if key(c) < key(best) { c } else { best })
        }
    }

    /// Moves the node at `i` up to its place, writing positions on the way.
    #[inline]
    fn sift_up(&mut self, mut i: usize) {
        let node = self.nodes[i];
        while i > 0 {
            let parent = (i - 1) / ARITY;
            if self.nodes[parent].0 <= node.0 {
                break;
            }
            self.nodes[i] = self.nodes[parent];
            self.pos[self.nodes[i].1 as usize] = i as u32;
            i = parent;
        }
        self.nodes[i] = node;
        self.pos[node.1 as usize] = i as u32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_order_with_decrease_key() {
        let keys = [5.0, 3.0, 8.0, 1.0, 9.0, 7.0, 2.0, 6.0, 4.0, 0.5];
        let mut h = IndexedHeap::new(keys.len());
        for (v, &k) in keys.iter().enumerate() {
            h.push_or_decrease(v as u32, k + 10.0);
        }
        for (v, &k) in keys.iter().enumerate() {
            h.push_or_decrease(v as u32, k); // decrease
            h.push_or_decrease(v as u32, k + 100.0); // ignored: larger
        }
        let mut out = vec![];
        while let Some((v, k)) = h.pop() {
            assert_eq!(k, keys[v as usize]);
            out.push(k);
        }
        assert_eq!(out.len(), keys.len());
        assert!(out.windows(2).all(|w| w[0] <= w[1]), "{out:?}");
        // re-insertion after a pop, and clearing
        h.push_or_decrease(3, 1.0);
        h.push_or_decrease(4, 0.0);
        h.clear();
        assert!(h.pop().is_none());
        h.push_or_decrease(3, 2.0);
        assert_eq!(h.pop(), Some((3, 2.0)));
    }
}
