"""The thread pools calls run on (``bekker-py/src/pools.rs``): a process forked from one that
ran calls on them (``multiprocessing``'s default start method on Linux) makes its own, where
the parent's would wait for threads it does not have; and a loop over thread counts keeps a
bounded number of pools, not one a count."""

import multiprocessing
import os
import time
from typing import List, Optional, Tuple

import numpy as np
import pytest

import bekker
from conftest import EXAMPLES, tables_of

# Two tasks' worth of elements and more, so that every call below runs on a pool.
N = 20_000


def sinkage(threads: Optional[int]) -> List[float]:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    kphi = np.linspace(0.5, 9.0, N)
    out = bekker.evaluate(vehicle, {**soil, "kphi": kphi}, operating, units="imperial",
                          threads=threads)
    return [float(v) for v in out["sinkage"][::997]]


def p_go(threads: Optional[int]) -> List[float]:
    scenario = bekker.Scenario.from_file(EXAMPLES / "uncertain-clay.toml")
    risk = bekker.risk(scenario, samples=4000, seed=3, threads=threads)
    return [v["p_go"] for v in risk["vehicles"]]


def child(threads: Optional[int]) -> Tuple[List[float], List[float]]:
    return sinkage(threads), p_go(threads)


def test_a_forked_child_runs_calls_on_pools_of_its_own() -> None:
    # The parent starts the global pool and pools of two and of every core.
    expected = {threads: child(threads) for threads in (None, 2, 0)}
    context = multiprocessing.get_context("fork")
    with context.Pool(2) as workers:
        # A child on the parent's pools would wait for ever: the timeout makes it a failure.
        results = workers.map_async(child, [None, 2, 0, None]).get(timeout=120)
    for threads, result in zip([None, 2, 0, None], results):
        assert result == expected[threads], threads


def threads_of_process() -> int:
    return len(os.listdir("/proc/self/task"))


def test_a_loop_over_thread_counts_keeps_a_few_pools() -> None:
    if not os.path.isdir("/proc/self/task"):
        pytest.skip("counts the process's threads in /proc (Linux)")
    for threads in range(1, 41):
        sinkage(threads)
    # Without the bound, every count's pool would stay: 1 + 2 + ... + 40 = 820 threads. The
    # four kept are the last four counts' (37 + 38 + 39 + 40 = 154); the others' threads
    # end soon after their pool is let go.
    deadline = time.monotonic() + 20
    while threads_of_process() > 154 + 60 and time.monotonic() < deadline:
        time.sleep(0.1)
    assert threads_of_process() <= 154 + 60
