//! Grouping items by a small integer key in linear time (a counting sort).

/// Items grouped by key: the items of key `k` are `items[start[k]..start[k + 1]]`, in the
/// order the iterator produced them.
pub(crate) struct Buckets<T> {
    pub(crate) start: Vec<usize>,
    pub(crate) items: Vec<T>,
}

impl<T: Copy + Default> Buckets<T> {
    /// Groups the `(key, item)` pairs of `pairs` (iterated twice) by key, keys `< n_keys`.
    pub(crate) fn new<I>(n_keys: usize, pairs: impl Fn() -> I) -> Self
    where
        I: Iterator<Item = (usize, T)>,
    {
        let mut start = vec![0usize; n_keys + 1];
        for (k, _) in pairs() {
            start[k + 1] += 1;
        }
        for k in 0..n_keys {
            start[k + 1] += start[k];
        }
        let mut fill = start[..n_keys].to_vec();
        let mut items = vec![T::default(); start[n_keys]];
        for (k, item) in pairs() {
            items[fill[k]] = item;
            fill[k] += 1;
        }
        Self { start, items }
    }

    /// The items of key `k`, mutably.
    pub(crate) fn bucket_mut(&mut self, k: usize) -> &mut [T] {
        &mut self.items[self.start[k]..self.start[k + 1]]
    }
}

/// Stable sort by key; insertion sort for the short buckets typical of mesh connectivity
/// (a vertex's neighbours), the standard library's merge sort for long ones.
pub(crate) fn stable_sort_by_key<T: Copy, K: Ord>(v: &mut [T], key: impl Fn(&T) -> K) {
    if v.len() > 32 {
        v.sort_by_key(key);
        return;
    }
    for i in 1..v.len() {
        let x = v[i];
        let kx = key(&x);
        let mut j = i;
        while j > 0 && key(&v[j - 1]) > kx {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_in_order_and_sorts_stably() {
        let pairs = [(2, 'a'), (0, 'b'), (2, 'c'), (1, 'd'), (2, 'e')];
        let mut b = Buckets::new(4, || pairs.iter().copied());
        assert_eq!(b.start, [0, 1, 2, 5, 5]);
        assert_eq!(b.items, ['b', 'd', 'a', 'c', 'e']);
        let mut v = [(3, 'x'), (1, 'y'), (3, 'z'), (0, 'w')];
        stable_sort_by_key(&mut v, |&(k, _)| k);
        assert_eq!(v, [(0, 'w'), (1, 'y'), (3, 'x'), (3, 'z')]);
        let mut long: Vec<(u32, usize)> = (0..100).map(|i| ((i * 37 % 10) as u32, i)).collect();
        stable_sort_by_key(&mut long, |&(k, _)| k);
        assert!(long
            .windows(2)
            .all(|w| w[0].0 < w[1].0 || (w[0].0 == w[1].0 && w[0].1 < w[1].1)));
        assert!(b.bucket_mut(3).is_empty());
    }
}
