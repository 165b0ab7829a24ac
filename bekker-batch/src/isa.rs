//! Which instructions a kernel runs on, chosen at run time.
//!
//! Every kernel of this crate is written once, as plain loops over lanes of four `f64`, and
//! compiled twice: as it is (the portable build: SSE2 on x86-64, whatever the target has
//! elsewhere) and inside a function compiled for AVX2 + FMA, which LLVM vectorises to 256-bit
//! registers and fused multiply-adds. [`dispatch`] picks the second only where the CPU has
//! both features, so a binary built for any x86-64 runs everywhere.

/// An instruction set a kernel can run on.
///
/// ```
/// use bekker_batch::Isa;
/// // The portable build runs everywhere; the best one is the portable one or a faster one.
/// assert!(Isa::Portable.available());
/// assert!(Isa::best().available());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Isa {
    /// The target's baseline (SSE2 on x86-64): lanes of two `f64` at most, no fused
    /// multiply-add.
    Portable,
    /// AVX2 with FMA (x86-64-v3): lanes of four `f64`, fused multiply-adds.
    Avx2Fma,
}

impl Isa {
    /// The fastest instruction set this CPU has.
    pub fn best() -> Isa {
        if Isa::Avx2Fma.available() {
            Isa::Avx2Fma
        } else {
            Isa::Portable
        }
    }

    /// Whether this CPU can run kernels built for `self` (detected at run time).
    pub fn available(self) -> bool {
        match self {
            Isa::Portable => true,
            Isa::Avx2Fma => avx2_fma_detected(),
        }
    }

    /// Every instruction set this CPU can run, the portable one first: what a test compares.
    pub fn all_available() -> Vec<Isa> {
        [Isa::Portable, Isa::Avx2Fma]
            .into_iter()
            .filter(|isa| isa.available())
            .collect()
    }
}

#[cfg(target_arch = "x86_64")]
fn avx2_fma_detected() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(not(target_arch = "x86_64"))]
fn avx2_fma_detected() -> bool {
    false
}

/// A computation over lanes, written once for both builds: `FMA` tells whether fused
/// multiply-adds are native (they are a slow library call on a CPU without them).
///
/// Every function a kernel calls must be `#[inline(always)]`, so that it is compiled into the
/// AVX2 + FMA function that calls it rather than once for the baseline.
pub(crate) trait Kernel {
    /// What the kernel returns.
    type Output;

    /// Runs the kernel.
    fn run<const FMA: bool>(self) -> Self::Output;
}

/// Runs `kernel` on `isa` where the CPU has it, else on the portable build.
pub(crate) fn dispatch<K: Kernel>(isa: Isa, kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Avx2Fma && avx2_fma_detected() {
        // SAFETY: `avx2_fma` is compiled for AVX2 and FMA, and the CPU has both: checked at
        // run time on the line above. Nothing else about it is unsafe.
        #[allow(unsafe_code)]
        return unsafe { avx2_fma(kernel) };
    }
    let _ = isa;
    kernel.run::<false>()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn avx2_fma<K: Kernel>(kernel: K) -> K::Output {
    kernel.run::<true>()
}

/// a·b + c, fused (one rounding) where `FMA`, else two roundings.
#[inline(always)]
pub(crate) fn mul_add<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// Writes `(values[i] − offset) · scale` (`values` Some) or `offset · scale` (None) into
/// every `out[i]`: a row's lanes into the caller's memory, in its units. Where `stream` and
/// the CPU has AVX2, with stores that bypass the cache, for an output far larger than the
/// cache (a NumPy array of 10^6 rows' values), whose lines would otherwise each be read from
/// memory before being written over; the same bits either way, each value the one
/// subtraction and the one multiplication, or, where `offset` is +0 and `scale` 1, the
/// value itself (a copy, bit for bit: a signalling NaN stays one). Where `values` is shorter
/// than `out`, every element of `out` is NaN instead.
///
/// ```
/// let mut out = [0.0; 5];
/// bekker_batch::store_lanes(Some(&[1.0, 2.0, 3.0, 4.0, 5.0]), (1.0, 2.0), &mut out, true);
/// assert_eq!(out, [0.0, 2.0, 4.0, 6.0, 8.0]);
/// bekker_batch::store_lanes(None, (1.5, 2.0), &mut out, false);
/// assert_eq!(out, [3.0; 5]);
/// ```
pub fn store_lanes(
    values: Option<&[f64]>,
    (offset, scale): (f64, f64),
    out: &mut [f64],
    stream: bool,
) {
    if values.is_some_and(|v| v.len() < out.len()) {
        out.fill(f64::NAN);
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if stream && std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: `store_streaming` is compiled for AVX2, which the CPU has (checked on the
        // line above), and needs `values`, where given, at least as long as `out` (checked
        // above).
        #[allow(unsafe_code)]
        unsafe {
            store_streaming(values, (offset, scale), out);
        }
        return;
    }
    let _ = stream;
    match values {
        Some(values) if copies(offset, scale) => out.copy_from_slice(&values[..out.len()]),
        _ => {
            for (i, out) in out.iter_mut().enumerate() {
                *out = lane_value(values, (offset, scale), i);
            }
        }
    }
}

/// Lane `i`'s value of [`store_lanes`].
#[inline(always)]
fn lane_value(values: Option<&[f64]>, (offset, scale): (f64, f64), i: usize) -> f64 {
    match values {
        Some(values) if copies(offset, scale) => values[i],
        Some(values) => (values[i] - offset) * scale,
        None => offset * scale,
    }
}

/// Whether [`store_lanes`] copies its values as they are: an offset of +0 and a scale of 1.
#[inline(always)]
fn copies(offset: f64, scale: f64) -> bool {
    offset.to_bits() == 0 && scale == 1.0
}

/// [`store_lanes`]'s streaming build: plain stores up to the first 32-byte boundary of `out` and
/// after its last, non-temporal 256-bit stores between, and a fence so that they are seen
/// before anything this thread stores after (the end of a task, which another thread
/// waits on).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(unsafe_code)]
unsafe fn store_streaming(values: Option<&[f64]>, (offset, scale): (f64, f64), out: &mut [f64]) {
    use std::arch::x86_64::{
        _mm_sfence, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_stream_pd, _mm256_sub_pd,
    };
    let at = |i: usize| lane_value(values, (offset, scale), i);
    let len = out.len();
    // The elements before `out`'s first 32-byte boundary (f64 is 8-aligned, so a whole
    // number of them), and the 4-element blocks after it.
    let head = (out.as_ptr().align_offset(32)).min(len);
    let blocks = (len - head) / 4;
    for (i, out) in out[..head].iter_mut().enumerate() {
        *out = at(i);
    }
    let (o, s) = (_mm256_set1_pd(offset), _mm256_set1_pd(scale));
    let copy = copies(offset, scale);
    for b in 0..blocks {
        let i = head + 4 * b;
        let value = match values {
            // SAFETY: i + 3 < len ≤ values.len() (checked by `store_lanes`).
            Some(values) => {
                let v = unsafe { _mm256_loadu_pd(values.as_ptr().add(i)) };
                if copy {
                    v
                } else {
                    _mm256_mul_pd(_mm256_sub_pd(v, o), s)
                }
            }
            None => _mm256_mul_pd(o, s),
        };
        // SAFETY: out[i..i + 4] is in bounds (i + 3 < len) and 32-byte aligned (i ≥ head,
        // i − head a multiple of 4).
        unsafe { _mm256_stream_pd(out.as_mut_ptr().add(i), value) };
    }
    let tail = head + 4 * blocks;
    for (i, out) in out.iter_mut().enumerate().skip(tail) {
        *out = at(i);
    }
    _mm_sfence();
}
