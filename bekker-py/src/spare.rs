//! The rows' block of a large `evaluate` call, kept once its caller has let go of it, for
//! the next call with as many rows and elements.
//!
//! A study calls `evaluate` in a loop on arrays of one shape and drops each result before
//! the next. Without a spare, each call's block is memory the process has just been given:
//! NumPy maps a large array afresh and unmaps it when it is freed, so every call pays the
//! kernel for clearing every page of its rows before the rows are written (23 % of a
//! one-thread call on 10^6 soils, by `perf`). On this project's virtual machines, whose
//! balloon reports freed memory to the host (virtio's free page reporting), clearing the
//! same 95 huge pages took from 8 to 72 ms of system time from one call to the next, and
//! more on two threads than on one. In docs/bench/python_evaluate.py's rounds there, one
//! thread went from 3.2x to 3.9x NumPy with the spare, and two threads from 1.36x to 1.53x
//! one (to 1.7-1.9x with the tasks shared one by one, `bekker_study`'s `run_shared`).
//!
//! The block is reused only while nothing but the spare holds it: every row `evaluate`
//! hands out, and every view of one, holds the block (NumPy's `base`), so a result the
//! caller still holds is never written into by a later call. A raw pointer to its memory
//! (`row.ctypes.data`) or a weak reference to the block holds nothing, as neither would
//! keep a freed block either. Every element of a reused block is written again, as in a
//! fresh one (`bekker_study::evaluate_columns_into` writes each element of each row, NaN
//! where refused).

use numpy::ndarray::Dimension;
use numpy::{Element, PyArray, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::sync::{Mutex, PoisonError};

/// The block kept for the next call, if any.
static SPARE: Mutex<Option<Py<PyArray2<f64>>>> = Mutex::new(None);

/// The fewest values a block is kept at (1 MiB): a smaller one comes from the allocator's
/// own free lists, already mapped, and must not take the place of a large spare.
pub(crate) const KEEP_FROM: usize = 1 << 17;

/// The most values a block is kept at (1 GiB): what the process holds beyond the caller's
/// arrays is at most one block of that size.
pub(crate) const KEEP_UP_TO: usize = 1 << 27;

/// A block of `rows` rows of `n` values for a call's rows to be written into: the spare
/// where it has that shape and nothing else holds it, else a new block of zeros (which
/// becomes the spare where its size is kept); NumPy's MemoryError where there is no memory
/// for it.
pub(crate) fn block(py: Python<'_>, rows: usize, n: usize) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let values = rows.saturating_mul(n);
    if !(KEEP_FROM..=KEEP_UP_TO).contains(&values) {
        return zeros(py, &[rows, n]);
    }
    // The spare is taken out before any Python object is made or freed, so that no
    // deallocation that runs Python code can find the lock held.
    let kept = SPARE.lock().unwrap_or_else(PoisonError::into_inner).take();
    let reusable = kept.as_ref().is_some_and(|b| reusable(py, b, [rows, n]));
    let block = match kept {
        Some(kept) if reusable => kept.into_bound(py),
        other => {
            // A spare of another shape, or one a caller still holds, is let go here: freed
            // in the first case, left to its holder in the second.
            drop(other);
            zeros(py, &[rows, n])?
        }
    };
    let previous = SPARE
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .replace(block.clone().unbind());
    // The GIL is held from the take to here, so no other call has kept a block meanwhile;
    // were one kept, it would be let go here, outside the lock.
    drop(previous);
    Ok(block)
}

/// A new array of zeros of `shape`, made by NumPy's own `zeros`, which raises a MemoryError
/// naming the size where the memory cannot be had (the numpy crate's constructors panic
/// there instead).
pub(crate) fn zeros<'py, T: Element, D: Dimension>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArray<T, D>>> {
    let zeros = py.import("numpy")?.getattr("zeros")?;
    let array = zeros.call1((PyTuple::new(py, shape)?, numpy::dtype::<T>(py)))?;
    Ok(array.cast_into::<PyArray<T, D>>()?)
}

/// Whether `block` can take a call's rows of `dims`: nothing else holds it, and it is still
/// what it was made, f64, C-contiguous, of `dims` and writable as one slice, as `evaluate`
/// writes it (a caller may have reached it through a row's `base` and set its `writeable`
/// or `aligned` flag, its shape, strides or dtype before letting go of it).
fn reusable(py: Python<'_>, block: &Py<PyArray2<f64>>, dims: [usize; 2]) -> bool {
    let bound = block.bind(py);
    only_holder(py, block)
        && bound.as_any().cast::<PyArray2<f64>>().is_ok()
        && bound.dims() == dims
        && bound.is_c_contiguous()
        && (bound.try_readwrite()).is_ok_and(|mut w| w.as_slice_mut().is_ok())
}

/// Whether `block` is held by nothing but this reference. Its reference count is exact
/// here: the GIL is held (the package is built for CPython with a GIL, abi3), so no other
/// thread takes or lets go of a reference meanwhile, and NumPy's views, buffers and ufuncs
/// each hold a counted reference to the array they read.
fn only_holder(py: Python<'_>, block: &Py<PyArray2<f64>>) -> bool {
    // pyo3 deprecates reading the count, which immortal objects (PEP 683) and free-threaded
    // builds make unreliable in general; neither applies to an array here (the module asks
    // for the GIL), and pyo3's replacement is an unsafe call to the same C function, which
    // this crate forbids.
    #[expect(deprecated, reason = "the GIL makes the count exact (see above)")]
    let count = block.get_refcnt(py);
    count == 1
}
