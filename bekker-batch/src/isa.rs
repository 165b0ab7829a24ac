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
