//! The one place native builds use threads: sums by fixed chunks and maps item by item over
//! a log's points or records. The wasm module runs the same chunks one after another, and
//! the chunks, and the order their results are combined in, do not depend on the number of
//! threads, so the page and `calib` get the same bits.

/// Items (points, or records) per chunk of a sum: a 1e6-sample pass is 31 chunks.
pub(crate) const CHUNK: usize = 1 << 15;

/// Threads to spread work over: the cores natively, one in the wasm module.
fn threads() -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    {
        // Asked once: on Linux each answer reads the cgroup's files.
        static THREADS: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
        *THREADS.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    }
    #[cfg(target_arch = "wasm32")]
    {
        1
    }
}

/// `f` of every run of `len` items, in order, the runs spread over the threads.
fn chunked<I: Sync, T: Send>(items: &[I], len: usize, f: impl Fn(&[I]) -> T + Sync) -> Vec<T> {
    let chunks: Vec<&[I]> = items.chunks(len.max(1)).collect();
    let threads = threads();
    if threads > 1 && chunks.len() > 1 {
        let per_thread = chunks.len().div_ceil(threads);
        let f = &f;
        return std::thread::scope(|scope| {
            let workers: Vec<_> = chunks
                .chunks(per_thread)
                .map(|group| scope.spawn(move || group.iter().map(|c| f(c)).collect::<Vec<T>>()))
                .collect();
            workers
                .into_iter()
                .flat_map(|w| match w.join() {
                    Ok(parts) => parts,
                    Err(panic) => std::panic::resume_unwind(panic),
                })
                .collect()
        });
    }
    chunks.into_iter().map(f).collect()
}

/// `f` of every chunk of [`CHUNK`] items, in order.
pub(crate) fn by_chunks<I: Sync, T: Send>(items: &[I], f: impl Fn(&[I]) -> T + Sync) -> Vec<T> {
    chunked(items, CHUNK, f)
}

/// `f` of every chunk of [`CHUNK`] records of `width` values (a [`Samples`] table's
/// `values`), in order; each chunk holds whole records.
///
/// [`Samples`]: crate::Samples
pub(crate) fn by_records<T: Send>(values: &[f64], width: usize, f: impl Fn(&[f64]) -> T + Sync) -> Vec<T> {
    chunked(values, CHUNK * width.max(1), f)
}

/// `f` of every item, in order: each thread fills one contiguous run of the output. Each
/// value depends on its item alone, so the result does not depend on the threads.
pub(crate) fn map<I: Sync, T: Clone + Default + Send>(items: &[I], f: impl Fn(&I) -> T + Sync) -> Vec<T> {
    map_runs(items, 1, |one| f(&one[0]))
}

/// `f` of every item, in order, the items split evenly over the threads: for items that
/// are each a long piece of work (a student's data simulated and fitted).
pub(crate) fn map_each<I: Sync, T: Send>(items: &[I], f: impl Fn(&I) -> T + Sync) -> Vec<T> {
    let run = items.len().div_ceil(threads());
    chunked(items, run, |run| run.iter().map(&f).collect::<Vec<T>>()).into_iter().flatten().collect()
}

/// `f` of every record of `width` values (a [`Samples`] table's `values`), in order.
///
/// [`Samples`]: crate::Samples
pub(crate) fn map_records<T: Clone + Default + Send>(
    values: &[f64],
    width: usize,
    f: impl Fn(&[f64]) -> T + Sync,
) -> Vec<T> {
    map_runs(values, width.max(1), f)
}

/// `f` of every run of `width` items, in order (a partial run at the end is none).
pub(crate) fn map_runs<I: Sync, T: Clone + Default + Send>(
    items: &[I],
    width: usize,
    f: impl Fn(&[I]) -> T + Sync,
) -> Vec<T> {
    let n = items.len() / width;
    let threads = threads();
    if threads > 1 && n > CHUNK {
        // Zero-filled numbers come from the allocator as untouched pages, so their page
        // faults happen in the threads that write them.
        let mut out = vec![T::default(); n];
        let per_thread = n.div_ceil(threads);
        let f = &f;
        std::thread::scope(|scope| {
            for (out, run) in out.chunks_mut(per_thread).zip(items.chunks(per_thread * width)) {
                scope.spawn(move || out.iter_mut().zip(run.chunks_exact(width)).for_each(|(o, r)| *o = f(r)));
            }
        });
        return out;
    }
    // One thread (the wasm module): collected as made, without filling the output first.
    items.chunks_exact(width).map(f).collect()
}

/// `f` applied to every item in place, each thread over its own run: a 1e6-sample log's
/// points are 24 MB, changed where they are with no new buffer to fault in.
pub(crate) fn update<I: Send + Sync>(items: &mut [I], f: impl Fn(&I) -> I + Sync) {
    let threads = threads();
    if threads > 1 && items.len() > CHUNK {
        let per_thread = items.len().div_ceil(threads);
        let f = &f;
        std::thread::scope(|scope| {
            for run in items.chunks_mut(per_thread) {
                scope.spawn(move || run.iter_mut().for_each(|i| *i = f(i)));
            }
        });
    } else {
        items.iter_mut().for_each(|i| *i = f(i));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn chunks_are_in_order_whatever_the_threads() {
        let items: Vec<usize> = (0..3 * CHUNK + 5).collect();
        let firsts = by_chunks(&items, |chunk| (chunk[0], chunk.len()));
        let want: Vec<(usize, usize)> = items.chunks(CHUNK).map(|c| (c[0], c.len())).collect();
        assert_eq!(firsts, want);
        // Records stay whole: a chunk is CHUNK records of 3 values.
        let values: Vec<f64> = (0..3 * (2 * CHUNK + 7)).map(|v| v as f64).collect();
        let sizes = by_records(&values, 3, |chunk| chunk.len());
        assert_eq!(sizes, [3 * CHUNK, 3 * CHUNK, 21]);
    }

    #[test]
    fn maps_and_updates_keep_every_item_in_place() {
        let items: Vec<f64> = (0..4 * CHUNK + 5).map(|k| k as f64).collect();
        let got = map(&items, |v| v.sqrt());
        assert_eq!(got, items.iter().map(|v| v.sqrt()).collect::<Vec<_>>());
        assert!(map(&items[..0], |v| *v).is_empty());
        let records = map_records(&items[..3 * (CHUNK + 2)], 3, |r| r[0] + r[2]);
        assert_eq!(records.len(), CHUNK + 2);
        assert!(records.iter().enumerate().all(|(k, s)| *s == (6 * k + 2) as f64));
        // A partial record at the end is not one.
        assert_eq!(map_records(&items[..7], 3, |r| r[1]), [1.0, 4.0]);
        let mut updated = items.clone();
        update(&mut updated, |v| 2.0 * v);
        assert!(updated.iter().zip(&items).all(|(u, v)| *u == 2.0 * v));
    }
}
