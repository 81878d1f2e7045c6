//! Stable sorting by a number, shared by every sort in the crate.
//!
//! [`by_key`] orders a slice ascending by an `f64` key in [`f64::total_cmp`]'s order (so
//! `-0.0` before `0.0`, NaN at the ends, never a panic), keeping the original order of equal
//! keys. A descending sort uses the negated key: negation reverses `total_cmp`'s order
//! exactly. Integer keys below 2⁵³ (indices, harmonic orders) are exact as `f64`.
//!
//! Why not `slice::sort_by` at each site: the standard sort is generic over the element and
//! the comparison, so every call site compiles its own copy of quicksort, driftsort and the
//! small-sort networks (about 3 KB of WebAssembly each, for the page that ships them all).
//! Here the generic part is only "compute the keys" and "apply the permutation"; the sort
//! itself is one function over indices, compiled once.

/// Sorts `items` stably, ascending by `key` (in [`f64::total_cmp`]'s order).
pub fn by_key<T>(items: &mut [T], key: impl Fn(&T) -> f64) {
    let keys: Vec<f64> = items.iter().map(key).collect();
    permute(items, &ascending(&keys));
}

/// Sorts `items` stably by `first`, and items of equal `first` by `second`
/// (lexicographic order of the two keys, each in [`f64::total_cmp`]'s order).
pub fn by_two_keys<T>(items: &mut [T], first: impl Fn(&T) -> f64, second: impl Fn(&T) -> f64) {
    // Two stable passes, least significant key first.
    by_key(items, second);
    by_key(items, first);
}

/// The indices of `keys` in ascending key order; equal keys keep their index order, which is
/// what makes [`by_key`] stable.
pub fn ascending(keys: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..keys.len()).collect();
    order.sort_unstable_by(|&a, &b| keys[a].total_cmp(&keys[b]).then(a.cmp(&b)));
    order
}

/// Rearranges `items` so that position `i` holds what was at `order[i]` (`order` a permutation
/// of the indices), by following each cycle of the permutation with swaps.
fn permute<T>(items: &mut [T], order: &[usize]) {
    let mut placed = vec![false; items.len()];
    for start in 0..items.len() {
        if placed[start] {
            continue;
        }
        // Invariant: positions start..j of the cycle are final; `start`'s old item sits at j.
        let mut j = start;
        loop {
            placed[j] = true;
            let k = order[j];
            if k == start {
                break;
            }
            items.swap(j, k);
            j = k;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the standard library's stable sort gives, the reference.
    fn reference<T: Clone>(items: &[T], key: impl Fn(&T) -> f64) -> Vec<T> {
        let mut v = items.to_vec();
        v.sort_by(|a, b| key(a).total_cmp(&key(b)));
        v
    }

    #[test]
    fn sorts_stably_with_ties_and_specials() {
        // (key, original position): equal keys must keep their positions' order.
        let keys = [
            3.0,
            -1.0,
            3.0,
            0.0,
            -0.0,
            f64::INFINITY,
            1e-310,
            -1e300,
            3.0,
            f64::NAN,
            0.0,
            f64::NEG_INFINITY,
            -1.0,
        ];
        let items: Vec<(f64, usize)> = keys.iter().copied().zip(0..).collect();
        let mut sorted = items.clone();
        by_key(&mut sorted, |e| e.0);
        let expected = reference(&items, |e| e.0);
        let bits = |v: &[(f64, usize)]| v.iter().map(|e| (e.0.to_bits(), e.1)).collect::<Vec<_>>();
        assert_eq!(bits(&sorted), bits(&expected));
        // Spot checks that do not rest on the reference: ties in position order, -0 before 0.
        let positions: Vec<usize> = sorted.iter().map(|e| e.1).collect();
        assert_eq!(positions, vec![11, 7, 1, 12, 4, 3, 10, 6, 0, 2, 8, 5, 9]);
    }

    #[test]
    fn negated_key_sorts_descending_and_stays_stable() {
        let items: Vec<(f64, char)> = vec![
            (1.0, 'a'),
            (5.0, 'b'),
            (1.0, 'c'),
            (-0.0, 'd'),
            (0.0, 'e'),
            (5.0, 'f'),
        ];
        let mut sorted = items.clone();
        by_key(&mut sorted, |e| -e.0);
        let mut expected = items.clone();
        expected.sort_by(|a, b| b.0.total_cmp(&a.0));
        let names: String = sorted.iter().map(|e| e.1).collect();
        assert_eq!(names, expected.iter().map(|e| e.1).collect::<String>());
        assert_eq!(names, "bfaced");
    }

    #[test]
    fn two_keys_sort_lexicographically() {
        let items: Vec<(u32, f64, usize)> = vec![
            (2, 1.0, 0),
            (1, 9.0, 1),
            (2, 0.5, 2),
            (1, 9.0, 3),
            (0, 3.0, 4),
        ];
        let mut sorted = items.clone();
        by_two_keys(&mut sorted, |e| f64::from(e.0), |e| e.1);
        let positions: Vec<usize> = sorted.iter().map(|e| e.2).collect();
        assert_eq!(positions, vec![4, 1, 3, 2, 0]);
    }

    #[test]
    fn empty_and_single() {
        let mut none: Vec<f64> = Vec::new();
        by_key(&mut none, |x| *x);
        assert!(none.is_empty());
        let mut one = vec![String::from("x")];
        by_key(&mut one, |_| f64::NAN);
        assert_eq!(one, vec!["x"]);
    }

    /// Random slices with many ties, against the standard stable sort, with items that are not
    /// `Copy` (so that the permutation must move them, not duplicate them).
    #[test]
    fn matches_the_standard_stable_sort() {
        let mut rng = crate::test_rng::Xorshift::new(0x9E37_79B9_7F4A_7C15);
        let mut next = move || rng.next_u64();
        for len in 0..200usize {
            let items: Vec<(f64, String)> = (0..len)
                .map(|i| {
                    let r = next();
                    let key = match r % 5 {
                        0 => (r >> 8) as f64 % 4.0,
                        1 => -((r >> 8) as f64),
                        2 => f64::from_bits(r >> 1),
                        3 => -f64::from_bits(r >> 1),
                        _ => ((r >> 8) % 3) as f64 * 1e-300,
                    };
                    (key, format!("item {i}"))
                })
                .collect();
            let mut sorted = items.clone();
            by_key(&mut sorted, |e| e.0);
            let expected = reference(&items, |e| e.0);
            assert_eq!(
                sorted.iter().map(|e| &e.1).collect::<Vec<_>>(),
                expected.iter().map(|e| &e.1).collect::<Vec<_>>(),
                "length {len}"
            );
        }
    }
}
