//! Stable sorting with one shared instantiation of the standard library's sort.
//!
//! Every `sort_by_key` call on a different element type or key closure makes the compiler emit
//! another copy of std's driftsort (≈ 1.3–3 KB of wasm each); the browser bundle had twenty of
//! them (`cargo xtask dist`, issue 8's size budget). Here the standard sort runs only on
//! `(u64 key, index)` pairs, so the whole program has one copy of it, and each call site adds a
//! few dozen bytes for gathering keys and permuting. The pairs are all distinct, so the unstable
//! sort of the pairs is a stable sort of the items.

/// Sorts `items` by `key`, keeping the order of items with equal keys (like
/// [`slice::sort_by_key`]). O(n log n); one allocation of n pairs.
pub fn sort_by_key_stable<T>(items: &mut [T], key: impl Fn(&T) -> u64) {
    let mut order: Vec<(u64, usize)> = items
        .iter()
        .enumerate()
        .map(|(index, item)| (key(item), index))
        .collect();
    order.sort_unstable();
    let mut source: Vec<usize> = order.into_iter().map(|(_, index)| index).collect();
    apply_gather(items, &mut source);
}

/// Sorts `items` by a comparison, keeping the order of equal items (like [`slice::sort_by`]).
/// Insertion sort: for the handful of items it is meant for (the IK's ≤ 8 solutions) it is
/// smaller code than any other sort and just as fast.
pub fn sort_small_by<T>(items: &mut [T], mut compare: impl FnMut(&T, &T) -> core::cmp::Ordering) {
    for end in 1..items.len() {
        let mut at = end;
        while at > 0 && compare(&items[at - 1], &items[at]) == core::cmp::Ordering::Greater {
            items.swap(at - 1, at);
            at -= 1;
        }
    }
}

/// A key for `f64` whose unsigned order is [`f64::total_cmp`]'s order.
pub fn total_order_key(value: f64) -> u64 {
    let bits = value.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// A key ordering first by `major`, then by `minor` (a file's row and column, say). Each part is
/// kept to 32 bits: beyond 4 294 967 295 the values tie (no text we read is that long).
pub fn pair_key(major: usize, minor: usize) -> u64 {
    let part = |value: usize| u64::from(u32::try_from(value).unwrap_or(u32::MAX));
    (part(major) << 32) | part(minor)
}

/// Rearranges `items` so that the new `items[j]` is the old `items[source[j]]`; `source` must be
/// a permutation of `0..items.len()` (it is used up as the visited marks). Follows each cycle
/// with swaps, so no element is cloned.
fn apply_gather<T>(items: &mut [T], source: &mut [usize]) {
    for start in 0..source.len() {
        let mut at = start;
        while source[at] != start && source[at] != at {
            let next = source[at];
            items.swap(at, next);
            source[at] = at;
            at = next;
        }
        source[at] = at;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A small deterministic generator (the same bodies run in the browser, without proptest).
    fn lcg(seed: &mut u64) -> u64 {
        *seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        *seed >> 33
    }

    #[test]
    fn matches_the_standard_stable_sort_on_random_lists_with_ties() {
        let mut seed = 7;
        for length in [0usize, 1, 2, 3, 5, 8, 17, 64, 629, 1000] {
            for range in [1u64, 3, 50, 1 << 40] {
                let items: Vec<(u64, usize)> = (0..length)
                    .map(|index| (lcg(&mut seed) % range, index))
                    .collect();
                let mut ours = items.clone();
                sort_by_key_stable(&mut ours, |item| item.0);
                let mut std_sorted = items.clone();
                std_sorted.sort_by_key(|item| item.0);
                assert_eq!(ours, std_sorted, "length {length}, key range {range}");
            }
        }
    }

    #[test]
    fn moves_items_that_are_not_clone() {
        let mut names: Vec<String> = ["d", "b", "a", "c", "b2"]
            .iter()
            .map(|s| (*s).to_owned())
            .collect();
        sort_by_key_stable(&mut names, |name| u64::from(name.as_bytes()[0]));
        assert_eq!(names, ["a", "b", "b2", "c", "d"]);
    }

    #[test]
    fn small_sort_is_stable_and_ordered() {
        let mut seed = 11;
        for length in 0..12 {
            let items: Vec<(u64, usize)> = (0..length)
                .map(|index| (lcg(&mut seed) % 4, index))
                .collect();
            let mut ours = items.clone();
            sort_small_by(&mut ours, |x, y| x.0.cmp(&y.0));
            let mut std_sorted = items;
            std_sorted.sort_by_key(|x| x.0);
            assert_eq!(ours, std_sorted);
        }
    }

    #[test]
    fn float_key_follows_total_cmp_at_the_edges() {
        let values = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -f64::MIN_POSITIVE,
            -0.0,
            0.0,
            f64::MIN_POSITIVE,
            1.0,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        for x in values {
            for y in values {
                assert_eq!(
                    total_order_key(x).cmp(&total_order_key(y)),
                    x.total_cmp(&y),
                    "{x} vs {y}"
                );
            }
        }
        assert!(total_order_key(-f64::NAN) < total_order_key(f64::NEG_INFINITY));
    }

    #[test]
    fn pair_key_orders_by_major_then_minor() {
        assert!(pair_key(1, u32::MAX as usize) < pair_key(2, 0));
        assert!(pair_key(2, 3) < pair_key(2, 4));
        assert_eq!(pair_key(0, 0), 0);
        assert_eq!(pair_key(usize::MAX, 1), pair_key(u32::MAX as usize, 1));
    }
}
