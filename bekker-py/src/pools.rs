//! The thread pools the package's calls run on: one a thread count, made by the first call
//! that asks for that count and kept for the next, so that a study's many calls start no
//! threads of their own; or rayon's global pool, where a call asks for none.
//!
//! A process forked from one that ran calls (`multiprocessing`'s default start method on
//! Linux) has none of its parent's threads, so none of the pools the parent made, and no
//! global pool either if the parent had started it: a call on one of those would wait for
//! ever. Each pool is known by the process it was made in; a forked child makes its own,
//! and takes one of every core where its parent took the global pool.

use std::sync::{Arc, Mutex};

use crate::error::{Failure, Result};

/// The most worker threads a call starts, as `bdtm risk --threads` allows.
const MAX_THREADS: usize = 256;

/// The most pools kept at once: a loop over thread counts (a scaling study) would
/// otherwise keep every count's threads for the life of the process (1 to 256 is 32,896).
const KEPT: usize = 4;

/// The pools made in process `pid`, the one used last at the end, and the process whose
/// calls started the global pool, if any has.
struct Pools {
    pid: u32,
    made: Vec<(usize, Arc<rayon::ThreadPool>)>,
    global_in: Option<u32>,
}

static POOLS: Mutex<Pools> = Mutex::new(Pools {
    pid: 0,
    made: Vec::new(),
    global_in: None,
});

/// The thread pool of `threads` workers (0: every core, as `bdtm risk --threads 0`), or
/// None for rayon's global pool (`threads` None, in a process whose global pool, if started,
/// is its own).
pub(crate) fn pool(threads: Option<usize>) -> Result<Option<Arc<rayon::ThreadPool>>> {
    if let Some(threads) = threads
        && threads > MAX_THREADS
    {
        return Err(Failure::input(
            format!(
                "threads = {threads} is out of range: allowed [0, {MAX_THREADS}] (0 takes every core, None the global pool)"
            ),
            "threads",
        ));
    }
    let mut pools = POOLS
        .lock()
        .map_err(|_| Failure::input("the thread pools' lock is poisoned", "threads"))?;
    let pid = std::process::id();
    if pools.pid != pid {
        // Pools made before a fork: their threads are the parent's. They are let go without
        // being dropped, as dropping one signals threads (and locks) that are not here.
        std::mem::forget(std::mem::take(&mut pools.made));
        pools.pid = pid;
    }
    let threads = match threads {
        Some(threads) => threads,
        None if pools.global_in.is_none_or(|p| p == pid) => {
            pools.global_in = Some(pid);
            return Ok(None);
        }
        // The global pool was started before a fork: one of every core, as it has.
        None => 0,
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let count = if threads == 0 {
        cores.min(MAX_THREADS)
    } else {
        threads
    };
    if let Some(i) = pools.made.iter().position(|(c, _)| *c == count) {
        let entry = pools.made.remove(i);
        let pool = Arc::clone(&entry.1);
        pools.made.push(entry);
        return Ok(Some(pool));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(count)
        .build()
        .map(Arc::new)
        .map_err(|e| Failure::input(format!("cannot start {count} threads: {e}"), "threads"))?;
    pools.made.push((count, Arc::clone(&pool)));
    if pools.made.len() > KEPT {
        // The least recently used: its threads end once no call holds it any longer.
        pools.made.remove(0);
    }
    Ok(Some(pool))
}
