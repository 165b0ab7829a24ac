"""The rows' block a large ``bekker.evaluate`` call keeps once its caller lets go of it
(``bekker-py/src/spare.rs``): a later call with as many rows and elements writes into it,
never into a block a caller still holds, and writes every element again, as into a fresh
block."""

import gc
import threading
import weakref
from typing import Any, Dict, List

import numpy as np
import numpy.typing as npt

import bekker
from conftest import EXAMPLES, tables_of

# 80,000 elements of the tracked vehicle's 25 rows: 2 million values, above the 2^17 a
# block is kept from; two rows of them (160,000 values) are above it too.
N = 80_000


def rows(kphi: npt.NDArray[np.float64], **options: Any) -> Dict[str, Any]:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    return bekker.evaluate(vehicle, {**soil, "kphi": kphi}, operating, units="imperial",
                           **options)


def block_of(result: Dict[str, Any]) -> "weakref.ref[npt.NDArray[np.float64]]":
    """A weak reference to the block a result's rows are views of."""
    base = result["sinkage"].base
    assert isinstance(base, np.ndarray) and base.flags.owndata
    assert all(result[key].base is base for key in result if key != "valid")
    return weakref.ref(base)


def same(a: Dict[str, Any], b: Dict[str, Any]) -> bool:
    """Every array of ``a`` and ``b`` equal, NaN where the other has NaN."""
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k], equal_nan=a[k].dtype.kind == "f")
                                        for k in a)


def copied(result: Dict[str, Any]) -> Dict[str, Any]:
    return {key: value.copy() for key, value in result.items()}


def release() -> None:
    """Lets go of what the test dropped (a result has no cycles; this is for certainty)."""
    gc.collect()


def test_a_result_still_held_is_never_written_into() -> None:
    first = rows(np.linspace(0.5, 9.0, N))
    kept = copied(first)
    second = rows(np.linspace(9.0, 0.5, N))
    assert same(first, kept)
    assert not np.array_equal(first["sinkage"], second["sinkage"])
    # A view alone holds the block too: a few elements of one row of the block kept last
    # (the second's: the first was held when the second was made), the rest let go.
    view = second["sinkage"][5:9]
    view_was = view.copy()
    block = block_of(second)
    del first, second
    release()
    third = rows(np.linspace(2.0, 3.0, N))
    assert third["sinkage"].base is not block()
    assert np.array_equal(view, view_was)


def test_a_dropped_block_is_written_again_in_full() -> None:
    first = rows(np.linspace(0.5, 9.0, N))
    block = block_of(first)
    del first
    release()
    assert block() is not None
    # Refused elements (kφ < 0) where the first call's were all taken: NaN there, and every
    # other value the same as a call into a fresh block (the first is held while the second
    # runs, so the second cannot be given the same block).
    kphi = np.linspace(9.0, 0.5, N)
    kphi[::7] = -1.0
    again = rows(kphi, errors="nan")
    assert again["sinkage"].base is block()
    fresh = rows(kphi, errors="nan")
    assert fresh["sinkage"].base is not block()
    assert same(again, fresh)
    assert not again["valid"][::7].any() and np.isnan(again["sinkage"][::7]).all()
    assert again["valid"].sum() == N - len(kphi[::7])


def test_small_calls_leave_the_spare_and_another_shape_frees_it() -> None:
    first = rows(np.linspace(0.5, 9.0, N))
    block = block_of(first)
    del first
    release()
    rows(np.linspace(0.5, 9.0, 10))
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    bekker.evaluate(vehicle, soil, operating, units="imperial")
    assert block() is not None
    assert rows(np.linspace(0.5, 9.0, N))["sinkage"].base is block()
    release()
    # A subset of the rows, and another number of elements, each take a block of their own
    # and free the kept one, so that the process holds one block beyond its results at most.
    subset = rows(np.linspace(0.5, 9.0, N), rows=["sinkage", "drawbar_pull"])
    assert subset["sinkage"].base.shape == (2, N)
    release()
    assert block() is None
    block = block_of(subset)
    del subset
    release()
    rows(np.linspace(0.5, 9.0, N + 1))
    release()
    assert block() is None


def test_a_block_changed_through_a_base_is_not_taken_again() -> None:
    """A caller who reached the block through a row's ``base`` and made it read-only or
    unaligned, or gave it another shape, before letting go: the next call makes a block of
    its own."""
    kphi = np.linspace(0.5, 9.0, N)
    expected = copied(rows(kphi))
    for change in ("writeable", "aligned", "shape"):
        result = rows(kphi)
        base = result["sinkage"].base
        if change == "writeable":
            base.flags.writeable = False
        elif change == "aligned":
            base.setflags(align=False)
        else:
            base.shape = (base.shape[1], base.shape[0])
        block = weakref.ref(base)
        del result, base
        release()
        again = rows(kphi)
        assert again["sinkage"].base is not block()
        assert same(again, expected)


def test_calls_from_several_threads_each_get_their_own_rows() -> None:
    """Four Python threads call at once (each call releases the GIL while it computes), on
    inputs of their own: each result is that of the same inputs computed alone."""
    inputs = [np.linspace(0.5 + t, 9.0 - t, N) for t in range(4)]
    expected = [copied(rows(kphi)) for kphi in inputs]
    failures: List[str] = []

    def work(t: int) -> None:
        # An exception in a thread would end it unseen: it is a failure of its own here.
        try:
            for _ in range(5):
                if not same(rows(inputs[t], threads=2), expected[t]):
                    failures.append(f"thread {t}: other rows")
        except BaseException as error:
            failures.append(f"thread {t}: {error!r}")

    threads = [threading.Thread(target=work, args=(t,)) for t in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert failures == []
