//! The study engine that sweeps and risk analyses share: a run cut into parts evaluated in
//! parallel (in windows whose results are taken in order, or all at once and merged as they
//! finish), scratch lent to one thread at a time so that nothing is built again per part,
//! and the odometer over a design's axes. What a part does — lay out lanes of soils, evaluate
//! them with the batch kernel (`model::stages::load_lanes`), tally what the report accepts
//! (`model::stages::Acceptance`) — is each study's own; how parts are run and put together is
//! written here once.

pub(crate) mod memo;

use std::sync::Mutex;

use rayon::prelude::*;

/// The values of `p` a lane of soils reads, in the lanes' order: c, φ, kc, kφ, n, K1 and K2
/// (a risk analysis's samples and an evaluation's columns lay them out so).
pub(crate) fn lane_values(p: &bekker_soil::SoilParams) -> [f64; 7] {
    [
        p.cohesion,
        p.friction_angle_deg,
        p.kc,
        p.kphi,
        p.n,
        p.k1,
        p.k2,
    ]
}

/// The window a run on `pool` (the current rayon pool where None) takes in parallel: four
/// parts a thread, so that a part that runs long leaves the others work to steal, while a
/// window's results stay few.
pub(crate) fn window(pool: Option<&rayon::ThreadPool>) -> u64 {
    let threads = pool.map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    (threads as u64 * 4).max(1)
}

/// Runs parts `0..parts` on `pool` (the current rayon pool where None), `window` at a time
/// in parallel, each with scratch lent by `scratch` (built by `new` where the pool has none),
/// and passes their results to `take` in the parts' order, on the calling thread, so that
/// at most a window of results is ever held. Stops at the first error `take` returns.
pub(crate) fn in_order<S, P, E>(
    (parts, window, pool): (u64, u64, Option<&rayon::ThreadPool>),
    (scratch, new): (&Pool<S>, &(dyn Fn() -> S + Sync)),
    run: impl Fn(&mut S, u64) -> P + Sync,
    mut take: impl FnMut(P) -> Result<(), E>,
) -> Result<(), E>
where
    S: Default + Send,
    P: Send,
{
    let window = window.max(1);
    let parallel = |parts: std::ops::Range<u64>| -> Vec<P> {
        parts
            .into_par_iter()
            .map_init(|| scratch.take(new), |loan, part| run(&mut loan.item, part))
            .collect()
    };
    let mut first = 0;
    while first < parts {
        let last = (first + window).min(parts);
        let results = match pool {
            Some(pool) => pool.install(|| parallel(first..last)),
            None => parallel(first..last),
        };
        for result in results {
            take(result)?;
        }
        first = last;
    }
    Ok(())
}

/// Runs parts `0..parts` on the current rayon pool all at once and merges their results as
/// they finish, from `empty`: for results whose merge does not depend on the order (a
/// sweep's tallies, whose best compares ranks).
pub(crate) fn merged<P: Send>(
    parts: u64,
    run: impl Fn(u64) -> P + Sync + Send,
    empty: impl Fn() -> P + Sync + Send,
    merge: impl Fn(P, P) -> P + Sync + Send,
) -> P {
    (0..parts).into_par_iter().map(run).reduce(empty, merge)
}

/// The value of each axis at configuration `combo` of the design whose axes have `counts`
/// values and are iterated in `order` (the last fastest): its odometer, read at once.
pub(crate) fn odometer(counts: &[u32], order: &[usize], mut combo: u64) -> Vec<u32> {
    let mut index = vec![0; counts.len()];
    for &a in order.iter().rev() {
        let count = u64::from(counts[a]);
        index[a] = (combo % count) as u32;
        combo /= count;
    }
    index
}

/// Values kept between the parallel loops of a run, each lent to one thread at a time.
pub(crate) struct Pool<T>(Mutex<Vec<T>>);

impl<T> Default for Pool<T> {
    fn default() -> Pool<T> {
        Pool(Mutex::new(Vec::new()))
    }
}

impl<T: Default> Pool<T> {
    /// A value from the pool, else a new one; it goes back when the loan drops.
    fn take(&self, new: &dyn Fn() -> T) -> Loan<'_, T> {
        let kept = self.0.lock().ok().and_then(|mut kept| kept.pop());
        Loan {
            item: kept.unwrap_or_else(new),
            pool: self,
        }
    }
}

/// A value lent by a [`Pool`], returned to it on drop.
struct Loan<'p, T: Default> {
    item: T,
    pool: &'p Pool<T>,
}

impl<T: Default> Drop for Loan<'_, T> {
    fn drop(&mut self) {
        // The values are interchangeable: one not returned (a lock poisoned by a panic
        // elsewhere) is only built again.
        if let Ok(mut kept) = self.pool.0.lock() {
            kept.push(std::mem::take(&mut self.item));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parts come to `take` in their order whatever the window, each part runs once, and
    /// scratch is built at most once per thread of the pool and then lent again (a part
    /// counts how often its scratch served: their sum is the number of parts).
    #[test]
    fn parts_come_in_order_and_scratch_is_lent_again() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        for window in [1, 3, 8, 100] {
            let scratch: Pool<u64> = Pool::default();
            let built = std::sync::atomic::AtomicU64::new(0);
            let new = || {
                built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                0
            };
            let mut seen = Vec::new();
            let result: Result<(), ()> = pool.install(|| {
                in_order(
                    (20, window, None),
                    (&scratch, &new),
                    |served, part| {
                        *served += 1;
                        part * part
                    },
                    |p| {
                        seen.push(p);
                        Ok(())
                    },
                )
            });
            assert_eq!(result, Ok(()));
            assert_eq!(
                seen,
                (0..20).map(|p| p * p).collect::<Vec<u64>>(),
                "window {window}"
            );
            let kept = scratch.0.lock().unwrap();
            assert!(kept.len() <= 2, "{} scratch kept", kept.len());
            assert_eq!(kept.iter().sum::<u64>(), 20, "window {window}");
            assert_eq!(built.into_inner(), kept.len() as u64);
        }
    }

    /// `take`'s first error stops the run: no part after its window runs.
    #[test]
    fn the_first_error_stops_the_run() {
        let ran = std::sync::atomic::AtomicU64::new(0);
        let scratch: Pool<()> = Pool::default();
        let result = in_order(
            (100, 4, None),
            (&scratch, &|| ()),
            |_, part| {
                ran.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                part
            },
            |p| if p == 5 { Err(p) } else { Ok(()) },
        );
        assert_eq!(result, Err(5));
        assert_eq!(ran.into_inner(), 8, "two windows of four");
    }

    /// The odometer reads the last axis of the order fastest: in a 2 × 3 design iterated
    /// (0, 1), configuration 4 is (1, 1); iterated (1, 0), it is (0, 2).
    #[test]
    fn the_odometer_reads_the_last_axis_fastest() {
        assert_eq!(odometer(&[2, 3], &[0, 1], 4), [1, 1]);
        assert_eq!(odometer(&[2, 3], &[1, 0], 4), [0, 2]);
        assert_eq!(odometer(&[2, 3], &[0, 1], 0), [0, 0]);
    }

    /// Merged parts give what a sequential fold gives (a commutative merge).
    #[test]
    fn merged_parts_sum_like_a_fold() {
        let total = merged(1000, |p| p * 3, || 0, |a, b| a + b);
        assert_eq!(total, (0..1000).map(|p| p * 3).sum::<u64>());
    }
}
