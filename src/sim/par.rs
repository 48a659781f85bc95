//! Data parallelism whose results do not depend on the number of threads.
//!
//! Work over agents or vector components is cut into chunks of a fixed size, [`AGENTS`] or
//! [`COMPONENTS`], never a function of the thread count. Each chunk computes exactly what the
//! sequential loop computes for its elements, and reductions combine the chunks' results in
//! chunk order. Only maxima, minima and logical ors are reduced across chunks: they are exact,
//! so the result is the sequential one bit for bit. A sum, whose value depends on the order
//! of its terms, is written term by term in parallel and added up in one sequential pass.
//!
//! A slice of a single chunk runs on the calling thread, without rayon: small networks (the
//! seed's 220 robots) pay nothing for the parallel code.
//!
//! The chunk sizes are set by the cache: a chunk of agents touches, per stage, its states,
//! stages and delayed values, about 60 to 100 doubles per agent for two layers in the plane,
//! so 512 agents use 240 to 400 KB, within the 1 MB or more of a core's L2; a chunk of
//! components of the seven stages of a step, 4096 x 9 doubles, about 290 KB.

use rayon::prelude::*;
use std::ops::Range;

/// Agents per chunk.
pub const AGENTS: usize = 512;

/// Vector components per chunk.
pub const COMPONENTS: usize = 4096;

/// Runs `f` on a thread of rayon's pool (the calling thread, if it is one of them), so that
/// the parallel loops inside it hand work to the pool's other threads without putting the
/// caller to sleep and waking it at each loop: a simulation makes tens of thousands.
pub fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| f())
}

/// Calls `f(start, part)` on consecutive parts of `v` of `size` elements (the last may be
/// shorter), `start` being the index of the part's first element; in parallel when there is
/// more than one part.
pub fn for_chunks<T: Send>(v: &mut [T], size: usize, f: impl Fn(usize, &mut [T]) + Sync) {
    if v.len() <= size {
        f(0, v);
    } else {
        v.par_chunks_mut(size)
            .enumerate()
            .for_each(|(c, part)| f(c * size, part));
    }
}

/// `f(range)` for consecutive ranges of `size` indices covering `0..len`, the results in
/// range order; in parallel when there is more than one range.
pub fn map_ranges<R: Send>(
    len: usize,
    size: usize,
    f: impl Fn(Range<usize>) -> R + Sync,
) -> Vec<R> {
    let range = |c: usize| c * size..((c + 1) * size).min(len);
    let count = len.div_ceil(size).max(1);
    if count == 1 {
        vec![f(0..len)]
    } else {
        (0..count).into_par_iter().map(|c| f(range(c))).collect()
    }
}

/// [`for_chunks`] that also returns one result per part, in order.
pub fn map_chunks<T: Send, R: Send>(
    v: &mut [T],
    size: usize,
    f: impl Fn(usize, &mut [T]) -> R + Sync,
) -> Vec<R> {
    if v.len() <= size {
        vec![f(0, v)]
    } else {
        v.par_chunks_mut(size)
            .enumerate()
            .map(|(c, part)| f(c * size, part))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_cover_the_slice_in_order_for_any_pool() {
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            let (starts, ranges) = pool.install(|| {
                let mut v = vec![0usize; 10];
                let starts = map_chunks(&mut v, 4, |start, part| {
                    for (k, x) in part.iter_mut().enumerate() {
                        *x = start + k;
                    }
                    (start, part.len())
                });
                assert_eq!(v, (0..10).collect::<Vec<_>>());
                (starts, map_ranges(10, 4, |r| r))
            });
            assert_eq!(starts, vec![(0, 4), (4, 4), (8, 2)]);
            assert_eq!(ranges, vec![0..4, 4..8, 8..10]);
        }
        assert_eq!(map_ranges(0, 4, |r| r), vec![0..0]);
        let mut one = vec![1.0; 3];
        for_chunks(&mut one, 4, |start, part| {
            assert_eq!((start, part.len()), (0, 3));
            part.fill(2.0);
        });
        assert_eq!(one, vec![2.0; 3]);
    }
}
