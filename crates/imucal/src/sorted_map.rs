//! A map kept as a vector sorted by key, for the few small maps of the core (parameters by
//! name, frames per message name). `BTreeMap` does the same job, but its node code, built
//! once per key and value type, was about 10 KB of the WebAssembly module; this is about
//! 1.5 KB. Lookups are binary searches. Building one from many entries (`collect`,
//! `extend`) sorts them once, O(n log n) in any order; `insert` shifts the entries after
//! the new one, for adding a few. Deserialising inserts (the objects it reads are a
//! request's dozen `CAL_*` values; a sort there would be 0.4 KB more of the wasm module).
//!
//! It serialises as a map (a JSON object) in key order, as `BTreeMap` does, and
//! deserialises from one; a repeated key keeps its last value, as in `BTreeMap`.

use std::borrow::Borrow;
use std::fmt;
use std::marker::PhantomData;

use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde::ser::{Serialize, Serializer};

/// Entries sorted by key, each key once.
#[derive(Clone, PartialEq, Eq)]
pub struct SortedMap<K, V>(Vec<(K, V)>);

impl<K, V> Default for SortedMap<K, V> {
    fn default() -> Self {
        SortedMap(Vec::new())
    }
}

impl<K: Ord, V> SortedMap<K, V> {
    /// An empty map.
    pub fn new() -> Self {
        Self::default()
    }

    /// Where `key` is (`Ok`) or would go (`Err`).
    fn find<Q: Ord + ?Sized>(&self, key: &Q) -> Result<usize, usize>
    where
        K: Borrow<Q>,
    {
        self.0.binary_search_by(|(k, _)| k.borrow().cmp(key))
    }

    /// The value of `key`.
    pub fn get<Q: Ord + ?Sized>(&self, key: &Q) -> Option<&V>
    where
        K: Borrow<Q>,
    {
        self.find(key).ok().and_then(|i| self.0.get(i)).map(|(_, v)| v)
    }

    /// True when `key` is in the map.
    pub fn contains_key<Q: Ord + ?Sized>(&self, key: &Q) -> bool
    where
        K: Borrow<Q>,
    {
        self.find(key).is_ok()
    }

    /// Sets `key` to `value`; the value it had, if any.
    pub fn insert(&mut self, key: K, value: V) -> Option<V> {
        match self.find(&key) {
            Ok(i) => self.0.get_mut(i).map(|(_, v)| std::mem::replace(v, value)),
            Err(i) => {
                self.0.insert(i, (key, value));
                None
            }
        }
    }

    /// The value of `key`, set to `value` first when `key` is not in the map
    /// (`BTreeMap`'s `entry(key).or_insert(value)`).
    pub fn or_insert(&mut self, key: K, value: V) -> &mut V {
        let i = match self.find(&key) {
            Ok(i) => i,
            Err(i) => {
                self.0.insert(i, (key, value));
                i
            }
        };
        &mut self.0[i].1
    }

    /// Takes `key` out; its value, if it was there.
    pub fn remove<Q: Ord + ?Sized>(&mut self, key: &Q) -> Option<V>
    where
        K: Borrow<Q>,
    {
        self.find(key).ok().map(|i| self.0.remove(i).1)
    }
}

impl<K, V> SortedMap<K, V> {
    /// Number of entries.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The entries in key order.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = (&K, &V)> + ExactSizeIterator {
        self.0.iter().map(|(k, v)| (k, v))
    }

    /// The keys in order.
    pub fn keys(&self) -> impl DoubleEndedIterator<Item = &K> + ExactSizeIterator {
        self.0.iter().map(|(k, _)| k)
    }
}

/// Sorts `v` by `less` in O(n log n) without allocating (heapsort; not stable, so callers
/// that need an order among equal keys put it in `less`). The standard library's sorts
/// are 4.8 KB of the wasm module gzipped, this is a few hundred bytes.
pub(crate) fn heap_sort<T>(v: &mut [T], less: impl Fn(&T, &T) -> bool) {
    // Moves `v[node]` down until neither child is greater.
    let sift_down = |v: &mut [T], mut node: usize| loop {
        let mut child = 2 * node + 1;
        if child >= v.len() {
            break;
        }
        if child + 1 < v.len() && less(&v[child], &v[child + 1]) {
            child += 1;
        }
        if !less(&v[node], &v[child]) {
            break;
        }
        v.swap(node, child);
        node = child;
    };
    for node in (0..v.len() / 2).rev() {
        sift_down(v, node);
    }
    for end in (1..v.len()).rev() {
        v.swap(0, end);
        sift_down(&mut v[..end], 0);
    }
}

impl<K: Ord, V> SortedMap<K, V> {
    /// From entries already sorted by key, each key once.
    pub(crate) fn from_sorted(entries: Vec<(K, V)>) -> Self {
        debug_assert!(entries.windows(2).all(|w| w[0].0 < w[1].0));
        SortedMap(entries)
    }
}

impl<K: Ord, V> FromIterator<(K, V)> for SortedMap<K, V> {
    /// One sort, whatever the order; a repeated key keeps its last value.
    fn from_iter<I: IntoIterator<Item = (K, V)>>(iter: I) -> Self {
        let mut entries: Vec<(usize, K, V)> =
            iter.into_iter().enumerate().map(|(i, (k, v))| (i, k, v)).collect();
        // By key, the latest first within a key, so that dedup keeps it.
        heap_sort(&mut entries, |a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)).is_lt());
        entries.dedup_by(|later, kept| later.1 == kept.1);
        SortedMap(entries.into_iter().map(|(_, k, v)| (k, v)).collect())
    }
}

impl<K: Ord, V> Extend<(K, V)> for SortedMap<K, V> {
    /// The new entries override old ones with the same key.
    fn extend<I: IntoIterator<Item = (K, V)>>(&mut self, iter: I) {
        let old = std::mem::take(&mut self.0);
        *self = old.into_iter().chain(iter).collect();
    }
}

impl<K, V> IntoIterator for SortedMap<K, V> {
    type Item = (K, V);
    type IntoIter = std::vec::IntoIter<(K, V)>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter()
    }
}

impl<'a, K, V> IntoIterator for &'a SortedMap<K, V> {
    type Item = (&'a K, &'a V);
    type IntoIter = std::iter::Map<std::slice::Iter<'a, (K, V)>, fn(&'a (K, V)) -> (&'a K, &'a V)>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter().map(|(k, v)| (k, v))
    }
}

impl<K: fmt::Debug, V: fmt::Debug> fmt::Debug for SortedMap<K, V> {
    /// As `BTreeMap` prints: `{k: v, ...}`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_map().entries(self.iter()).finish()
    }
}

impl<K: Serialize, V: Serialize> Serialize for SortedMap<K, V> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(self.iter())
    }
}

impl<'de, K: Ord + Deserialize<'de>, V: Deserialize<'de>> Deserialize<'de> for SortedMap<K, V> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct MapVisitor<K, V>(PhantomData<(K, V)>);

        impl<'de, K: Ord + Deserialize<'de>, V: Deserialize<'de>> Visitor<'de> for MapVisitor<K, V> {
            type Value = SortedMap<K, V>;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map")
            }

            fn visit_map<A: MapAccess<'de>>(self, mut access: A) -> Result<Self::Value, A::Error> {
                let mut map = SortedMap::new();
                while let Some((k, v)) = access.next_entry()? {
                    map.insert(k, v);
                }
                Ok(map)
            }
        }

        deserializer.deserialize_map(MapVisitor(PhantomData))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[test]
    fn behaves_as_a_btree_map() {
        let pairs = [("b", 2), ("a", 1), ("c", 3), ("a", 4), ("d", 0)];
        let ours: SortedMap<&str, i32> = pairs.into_iter().collect();
        let theirs: BTreeMap<&str, i32> = pairs.into_iter().collect();
        assert!(ours.iter().eq(theirs.iter()));
        assert_eq!(format!("{ours:?}"), format!("{theirs:?}"));
        assert_eq!(serde_json::to_string(&ours).ok(), serde_json::to_string(&theirs).ok());

        let mut m = ours.clone();
        assert_eq!(m.get("a"), Some(&4));
        assert_eq!(m.get("e"), None);
        assert_eq!(m.insert("c", 5), Some(3));
        assert_eq!(m.insert("e", 6), None);
        *m.or_insert("f", 0) += 1;
        *m.or_insert("f", 0) += 1;
        assert_eq!(m.get("f"), Some(&2));
        assert_eq!(m.remove("a"), Some(4));
        assert!(!m.contains_key("a"));
        assert_eq!(m.keys().copied().collect::<Vec<_>>(), ["b", "c", "d", "e", "f"]);
        assert_eq!(m.len(), 5);
    }

    #[test]
    fn heap_sort_sorts_as_the_standard_library_does() {
        let mut state = 9u64;
        for n in [0, 1, 2, 3, 10, 100, 1000, 4097] {
            let v: Vec<(u32, usize)> = (0..n)
                .map(|i| {
                    state =
                        state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                    ((state >> 59) as u32, i)
                })
                .collect();
            let (mut ours, mut theirs) = (v.clone(), v);
            heap_sort(&mut ours, |a, b| a < b);
            theirs.sort();
            assert_eq!(ours, theirs, "n = {n}");
        }
    }

    #[test]
    fn a_large_map_in_reverse_order_is_built_in_n_log_n() {
        // Inserting each at the front would move 2·10¹¹ entries; one sort takes milliseconds.
        let n = 1_000_000u32;
        let m: SortedMap<u32, u32> = (0..n).rev().map(|k| (k, k)).chain([(7, 70)]).collect();
        assert_eq!(m.len(), n as usize);
        assert!(m.keys().copied().eq(0..n));
        assert_eq!(m.get(&7), Some(&70));
        let mut e = m.clone();
        e.extend([(7, 71), (n, n)]);
        assert_eq!((e.get(&7), e.get(&n), e.len()), (Some(&71), Some(&n), n as usize + 1));
    }

    #[test]
    fn deserialises_from_an_object_keeping_the_last_of_a_repeated_key() {
        let m: SortedMap<String, f64> =
            serde_json::from_str(r#"{"Z": 1.0, "A": -0.006, "Z": 2.0}"#).unwrap_or_default();
        assert_eq!(m.iter().collect::<Vec<_>>(), [(&"A".to_string(), &-0.006), (&"Z".to_string(), &2.0)]);
        assert!(serde_json::from_str::<SortedMap<String, f64>>("[1]").is_err());
    }
}
