//! The estimators: Wilson's interval of a proportion, quantiles of the samples, and the
//! first-order and total Sobol indices by Saltelli's design with Jansen's estimators, their
//! intervals from a bootstrap over blocks of samples.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The two-sided 95 % point of the standard normal distribution.
pub(crate) const Z95: f64 = 1.959_963_984_540_054;

/// Wilson's score interval (1927) of a proportion with `successes` of `n`, at 95 %.
pub(crate) fn wilson(successes: u64, n: u64) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = Z95 * Z95;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = Z95 / denominator * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // With no successes (or all) the end is exactly 0 (or 1), which rounding would miss by
    // ~1e-20.
    let low = if successes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let high = if successes as f64 == n {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    [low, high]
}

/// The p-quantiles of `values` (the inverse of their empirical distribution function: the
/// ⌈p·n⌉-th smallest), reordering them; `None` for no values.
pub(crate) fn quantiles<const K: usize>(values: &mut [f32], ps: [f64; K]) -> Option<[f64; K]> {
    if values.is_empty() {
        return None;
    }
    let n = values.len();
    let mut out = [0.0; K];
    for (o, p) in out.iter_mut().zip(ps) {
        let k = ((p * n as f64).ceil() as usize).clamp(1, n) - 1;
        let (_, v, _) = values.select_nth_unstable_by(k, f32::total_cmp);
        *o = f64::from(*v);
    }
    Some(out)
}

/// The sums Jansen's estimators need, of one block of samples: f of the matrices A and B of
/// Saltelli's design and of each A_B^i (A with its i-th input taken from B).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SobolSums {
    pub(crate) n: u64,
    pub(crate) a: f64,
    pub(crate) a2: f64,
    pub(crate) b: f64,
    pub(crate) b2: f64,
    /// Σ (f(B) − f(A_B^i))², which gives V − V_i.
    pub(crate) first: Vec<f64>,
    /// Σ (f(A) − f(A_B^i))², which gives the total effect V_Ti.
    pub(crate) total: Vec<f64>,
}

impl SobolSums {
    pub(crate) fn new(d: usize) -> SobolSums {
        SobolSums {
            n: 0,
            a: 0.0,
            a2: 0.0,
            b: 0.0,
            b2: 0.0,
            first: vec![0.0; d],
            total: vec![0.0; d],
        }
    }

    /// Adds one row of the design: f(A), f(B) and f(A_B^i) for every i.
    #[inline]
    pub(crate) fn add(&mut self, fa: f64, fb: f64, fab: &[f64]) {
        self.n += 1;
        self.a += fa;
        self.a2 += fa * fa;
        self.b += fb;
        self.b2 += fb * fb;
        for (i, &f) in fab.iter().enumerate() {
            self.first[i] += (fb - f) * (fb - f);
            self.total[i] += (fa - f) * (fa - f);
        }
    }

    pub(crate) fn merge(&mut self, other: &SobolSums) {
        self.n += other.n;
        self.a += other.a;
        self.a2 += other.a2;
        self.b += other.b;
        self.b2 += other.b2;
        for (s, o) in self.first.iter_mut().zip(&other.first) {
            *s += o;
        }
        for (s, o) in self.total.iter_mut().zip(&other.total) {
            *s += o;
        }
    }

    /// Jansen's first-order and total indices, each input's (S_i, S_Ti):
    /// S_i = 1 − Σ(f_B − f_ABi)²/(2nV), S_Ti = Σ(f_A − f_ABi)²/(2nV), with V the variance of
    /// f over A and B together. `None` when f does not vary (or there are under two rows).
    pub(crate) fn indices(&self) -> Option<Vec<(f64, f64)>> {
        if self.n < 2 {
            return None;
        }
        let m = 2.0 * self.n as f64;
        let mean = (self.a + self.b) / m;
        let variance = ((self.a2 + self.b2) / m - mean * mean) * m / (m - 1.0);
        if variance.is_nan() || variance <= 0.0 || !variance.is_finite() {
            return None;
        }
        let scale = self.n as f64 * 2.0 * variance;
        Some(
            self.first
                .iter()
                .zip(&self.total)
                .map(|(&f, &t)| (1.0 - f / scale, t / scale))
                .collect(),
        )
    }
}

/// How many bootstrap replicates the intervals are drawn from.
pub(crate) const BOOTSTRAP: usize = 1000;

/// The 2.5 % and 97.5 % points of each index over bootstrap replicates that resample the
/// blocks with replacement (blocks of independent rows, so the replicates are those of a
/// bootstrap over rows grouped in blocks); per input `([first_lo, first_hi], [total_lo,
/// total_hi])`. Deterministic in `seed`.
pub(crate) fn bootstrap(blocks: &[SobolSums], d: usize, seed: u64) -> Vec<([f64; 2], [f64; 2])> {
    use rayon::prelude::*;
    /// Replicates whose block picks are drawn at once, then summed in parallel: the picks
    /// come from one generator in the order of a sequential loop, so the intervals do not
    /// depend on the number of threads.
    const CHUNK: usize = 50;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(u64::MAX);
    let mut first: Vec<Vec<f32>> = vec![Vec::with_capacity(BOOTSTRAP); d];
    let mut total: Vec<Vec<f32>> = vec![Vec::with_capacity(BOOTSTRAP); d];
    let count = blocks.len();
    if count > 0 {
        let mut picks = vec![0_usize; CHUNK * count];
        let mut done = 0;
        while done < BOOTSTRAP {
            let replicates = CHUNK.min(BOOTSTRAP - done);
            let picks = &mut picks[..replicates * count];
            for pick in picks.iter_mut() {
                *pick = rng.random_range(0..count);
            }
            let indices: Vec<Option<Vec<(f64, f64)>>> = picks
                .par_chunks(count)
                .map(|replicate| {
                    let mut sums = SobolSums::new(d);
                    for &b in replicate {
                        sums.merge(&blocks[b]);
                    }
                    sums.indices()
                })
                .collect();
            for indices in indices.into_iter().flatten() {
                for (i, (f, t)) in indices.into_iter().enumerate() {
                    first[i].push(f as f32);
                    total[i].push(t as f32);
                }
            }
            done += replicates;
        }
    }
    let interval =
        |values: &mut Vec<f32>| quantiles(values, [0.025, 0.975]).unwrap_or([f64::NAN, f64::NAN]);
    first
        .iter_mut()
        .zip(total.iter_mut())
        .map(|(f, t)| (interval(f), interval(t)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_a_hand_computation() {
        // 81 of 263 by hand: p = 0.307985, z²/n = 0.014606; centre =
        // (0.307985 + 0.007303)/1.014606 = 0.310749; half = (1.959964/1.014606) ·
        // √(0.00081039 + 0.000013884) = 1.931748 · 0.028710 = 0.055461; so
        // [0.255288, 0.366210].
        let [lo, hi] = wilson(81, 263);
        assert!((lo - 0.255288).abs() < 5e-6, "{lo}");
        assert!((hi - 0.366210).abs() < 5e-6, "{hi}");
        // All successes: the upper end is 1 and the lower n/(n + z²).
        let [lo, hi] = wilson(100, 100);
        assert_eq!(hi, 1.0);
        assert!((lo - 100.0 / (100.0 + Z95 * Z95)).abs() < 1e-12);
        // None: the lower end is exactly 0 (it came out 5.4e-20) and the upper z²/(n + z²).
        let [lo, hi] = wilson(0, 5000);
        assert_eq!(lo, 0.0);
        assert!((hi - Z95 * Z95 / (5000.0 + Z95 * Z95)).abs() < 1e-15);
    }

    #[test]
    fn quantiles_are_order_statistics() {
        let mut values: Vec<f32> = (1..=100).rev().map(|v| v as f32).collect();
        // The ⌈p·100⌉-th smallest of 1..100 is ⌈100p⌉.
        assert_eq!(
            quantiles(&mut values, [0.05, 0.5, 0.95, 1.0]),
            Some([5.0, 50.0, 95.0, 100.0])
        );
        assert_eq!(quantiles(&mut [], [0.5]), None);
    }

    #[test]
    fn jansen_recovers_the_indices_of_a_linear_function() {
        // f = x1 + 2·x2 with x1, x2 independent: on a design where A and B hold every pair
        // of ±1, V = 1 + 4 = 5, S1 = ST1 = 1/5, S2 = ST2 = 4/5 exactly when every
        // combination appears once.
        let mut sums = SobolSums::new(2);
        let f = |x1: f64, x2: f64| x1 + 2.0 * x2;
        let points = [-1.0, 1.0];
        for &a1 in &points {
            for &a2 in &points {
                for &b1 in &points {
                    for &b2 in &points {
                        sums.add(f(a1, a2), f(b1, b2), &[f(b1, a2), f(a1, b2)]);
                    }
                }
            }
        }
        let indices = sums.indices().unwrap();
        // The variance uses the unbiased divisor 2n − 1 = 31, so the shares are off by 31/32.
        let k = 31.0 / 32.0;
        assert!((indices[0].1 - 0.2 * k).abs() < 1e-12, "{indices:?}");
        assert!((indices[1].1 - 0.8 * k).abs() < 1e-12, "{indices:?}");
        assert!(
            (indices[0].0 - (1.0 - 0.8 * k)).abs() < 1e-12,
            "{indices:?}"
        );
    }
}
