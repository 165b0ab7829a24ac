//! Drawing the uncertain inputs: each marginal as a function of a standard normal score, the
//! scores correlated through the Cholesky factor of the copula's correlation matrix, and a
//! draw outside an input's allowed range redrawn whole.

use bekker_batch::Isa;
use bekker_shear::ShearInput;
use bekker_soil::Bounds;
use rand::{Rng, RngCore, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::{SplitMix64, Xoshiro256PlusPlus};

use bekker_report::inputs::SweepPath;
use bekker_report::{Distribution, Spread};

/// The standard normal distribution function Φ(z).
pub(crate) fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// One input's distribution, as a function of a standard normal score.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Marginal {
    Normal { mean: f64, sd: f64 },
    Lognormal { mu: f64, sigma: f64 },
    Uniform { low: f64, high: f64 },
    Triangular { low: f64, mode: f64, high: f64 },
}

impl Marginal {
    /// The marginal of `distribution` around `nominal`; `Err` says what is wrong with the two.
    pub(crate) fn new(distribution: Distribution, nominal: f64) -> Result<Marginal, String> {
        let sd_of = |spread: Spread| match spread {
            Spread::Sd(sd) => sd,
            Spread::Cv(cv) => cv * nominal.abs(),
        };
        let inside = |low: f64, high: f64| {
            if (low..=high).contains(&nominal) {
                Ok(())
            } else {
                Err(format!(
                    "the scenario's value {nominal} lies outside [{low}, {high}]: a distribution is around the scenario's value"
                ))
            }
        };
        let marginal = match distribution {
            Distribution::Normal(spread) => {
                let sd = sd_of(spread);
                if !(sd > 0.0 && sd.is_finite()) {
                    return Err(format!(
                        "cv of a scenario value {nominal} gives sd = {sd}: give sd instead"
                    ));
                }
                Marginal::Normal { mean: nominal, sd }
            }
            Distribution::Lognormal(spread) => {
                if nominal.is_nan() || nominal <= 0.0 {
                    return Err(format!(
                        "a lognormal input needs a scenario value > 0, not {nominal}"
                    ));
                }
                let (cv, given) = match spread {
                    Spread::Cv(cv) => (cv, format!("cv = {cv}")),
                    Spread::Sd(sd) => (sd / nominal, format!("sd = {sd}")),
                };
                // cv² would hide a negative spread, which no reader lets through but a
                // caller that builds its own table (a map's cells) can give.
                if !(cv > 0.0 && cv.is_finite()) {
                    return Err(format!("{given} is out of range: allowed (0, inf)"));
                }
                let sigma2 = (cv * cv).ln_1p();
                if !(sigma2 > 0.0 && sigma2.is_finite()) {
                    return Err(format!("{given} gives no spread"));
                }
                Marginal::Lognormal {
                    mu: nominal.ln() - sigma2 / 2.0,
                    sigma: sigma2.sqrt(),
                }
            }
            Distribution::Uniform { low, high } => {
                inside(low, high)?;
                Marginal::Uniform { low, high }
            }
            Distribution::Triangular { low, mode, high } => {
                inside(low, high)?;
                Marginal::Triangular { low, mode, high }
            }
        };
        Ok(marginal)
    }

    /// The value at normal score `z` (one value: std's exponential for a lognormal input;
    /// a chunk of draws takes the batch kernel's, within an ulp of it).
    #[inline]
    pub(crate) fn at(&self, z: f64) -> f64 {
        let value = self.before_exp(z);
        if matches!(self, Marginal::Lognormal { .. }) {
            value.exp()
        } else {
            value
        }
    }

    /// The value at normal score `z`, but for a lognormal input its logarithm μ + σ·z,
    /// whose exponential is the value.
    #[inline]
    fn before_exp(&self, z: f64) -> f64 {
        match *self {
            Marginal::Normal { mean, sd } => mean + sd * z,
            Marginal::Lognormal { mu, sigma } => mu + sigma * z,
            Marginal::Uniform { low, high } => low + (high - low) * normal_cdf(z),
            Marginal::Triangular { low, mode, high } => triangular(low, mode, high, normal_cdf(z)),
        }
    }

    /// The probability that a value lies in [low, high].
    pub(crate) fn mass(&self, low: f64, high: f64) -> f64 {
        let cdf = |x: f64| match *self {
            Marginal::Normal { mean, sd } => normal_cdf((x - mean) / sd),
            Marginal::Lognormal { mu, sigma } => {
                if x <= 0.0 {
                    0.0
                } else {
                    normal_cdf((x.ln() - mu) / sigma)
                }
            }
            Marginal::Uniform { low, high } => ((x - low) / (high - low)).clamp(0.0, 1.0),
            Marginal::Triangular { low, mode, high } => {
                if x <= low {
                    0.0
                } else if x >= high {
                    1.0
                } else if x <= mode {
                    (x - low).powi(2) / ((high - low) * (mode - low))
                } else {
                    1.0 - (high - x).powi(2) / ((high - low) * (high - mode))
                }
            }
        };
        cdf(high) - cdf(low)
    }
}

/// The inverse distribution function of the triangular distribution at u in [0, 1].
fn triangular(low: f64, mode: f64, high: f64, u: f64) -> f64 {
    let width = high - low;
    let split = (mode - low) / width;
    if u < split {
        low + (u * width * (mode - low)).sqrt()
    } else {
        high - ((1.0 - u) * width * (high - mode)).sqrt()
    }
}

/// The most draws of one sample before the run is refused (a distribution that leaves the
/// allowed range this often is refused when the analysis is set up, on its own; together
/// inputs could still do it).
pub(crate) const MAX_REDRAWS: u32 = 10_000;

/// Why a chunk's draws stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Refusal {
    /// A sample found no draw inside the allowed ranges in [`MAX_REDRAWS`] tries.
    Support,
    /// The chunk's redraws would exceed its share of the run's bound.
    Budget,
}

/// The uncertain inputs' joint distribution.
#[derive(Debug, Clone)]
pub(crate) struct Joint {
    pub(crate) marginals: Vec<Marginal>,
    pub(crate) paths: Vec<SweepPath>,
    /// The lower Cholesky factor of the scores' correlation matrix, row-major, when there
    /// are correlations.
    pub(crate) cholesky: Option<Vec<f64>>,
    /// Each input's allowed range, resolved once (every draw is checked against it).
    ranges: Vec<Range>,
    /// Whether each input is correlated with none: its score is its latent score alone, so
    /// that a row A_B^i of such an input takes B's value.
    alone: Vec<bool>,
    /// The factor's non-zero coefficients, row by row (input j's are `terms[starts[j]..
    /// starts[j + 1]]`, each a latent score's index and its coefficient, in the row's order):
    /// a score sums only those (the zeros add nothing but for the sign of a score that is
    /// exactly zero, which reaches a value only as the sign of a zero value).
    terms: Vec<(usize, f64)>,
    starts: Vec<usize>,
}

/// How a draw of one input is checked against its allowed range: the bounds of a soil input
/// or the shear curve's input (K1, K2), what `SweepPath::contains` checks for them without
/// its `match` a value, else the path itself.
#[derive(Debug, Clone)]
enum Range {
    Bounds(Bounds),
    Shear(ShearInput),
    Path(SweepPath),
}

impl Range {
    fn of(path: &SweepPath) -> Range {
        match (path.soil_bounds(), path) {
            (Some(bounds), _) => Range::Bounds(bounds),
            (None, SweepPath::Soil(field)) => match field.input() {
                Err(shear) => Range::Shear(shear),
                Ok(_) => Range::Path(path.clone()),
            },
            _ => Range::Path(path.clone()),
        }
    }

    #[inline]
    fn contains(&self, value: f64) -> bool {
        match self {
            Range::Bounds(bounds) => bounds.contains(value),
            Range::Shear(input) => input.contains(value),
            Range::Path(path) => path.contains(value),
        }
    }

    /// Clears `inside[s]` where `values` (one a sample) lies outside the range: one `match`
    /// for the column, not one a value.
    fn mark<'v>(&self, values: impl Iterator<Item = &'v f64>, inside: &mut [bool]) {
        let pairs = inside.iter_mut().zip(values);
        match self {
            Range::Bounds(bounds) => pairs.for_each(|(t, &v)| *t &= bounds.contains(v)),
            Range::Shear(input) => pairs.for_each(|(t, &v)| *t &= input.contains(v)),
            Range::Path(path) => pairs.for_each(|(t, &v)| *t &= path.contains(v)),
        }
    }
}

impl Joint {
    /// The joint of `marginals` of the inputs `paths` (one each), correlated through the
    /// lower Cholesky factor `cholesky` where given.
    pub(crate) fn new(
        marginals: Vec<Marginal>,
        paths: Vec<SweepPath>,
        cholesky: Option<Vec<f64>>,
    ) -> Joint {
        let d = marginals.len();
        // Input i is alone where row i and column i of the factor are zero but the diagonal
        // (which is then exactly 1: the square root of 1 less nothing).
        let alone = (0..d)
            .map(|i| {
                cholesky.as_ref().is_none_or(|l| {
                    (0..d).all(|k| k == i || (l[i * d + k] == 0.0 && l[k * d + i] == 0.0))
                })
            })
            .collect();
        let (mut terms, mut starts) = (Vec::new(), vec![0]);
        if let Some(l) = &cholesky {
            for j in 0..d {
                let row = (0..=j).map(|k| (k, l[j * d + k]));
                terms.extend(row.filter(|&(_, c)| c != 0.0));
                starts.push(terms.len());
            }
        }
        Joint {
            ranges: paths.iter().map(Range::of).collect(),
            marginals,
            paths,
            cholesky,
            alone,
            terms,
            starts,
        }
    }

    pub(crate) fn dimension(&self) -> usize {
        self.marginals.len()
    }

    /// Independent standard normal scores into `latent`.
    #[inline]
    pub(crate) fn latent<R: Rng>(&self, rng: &mut R, latent: &mut [f64]) {
        for e in latent.iter_mut() {
            *e = rng.sample(StandardNormal);
        }
    }

    /// The inputs' values of latent scores, into `values`; false when one lies outside its
    /// allowed range.
    #[inline]
    pub(crate) fn values(&self, latent: &[f64], values: &mut [f64]) -> bool {
        let mut valid = true;
        for (j, value) in values.iter_mut().enumerate() {
            let v = self.value(latent, j);
            *value = v;
            valid &= self.ranges[j].contains(v);
        }
        valid
    }

    /// Input `j`'s value of latent scores: its marginal at the correlated score
    /// Σ_k L\[j\]\[k\]·latent\[k\] (the latent score itself for independent inputs).
    #[inline]
    fn value(&self, latent: &[f64], j: usize) -> f64 {
        self.marginals[j].at(self.score(latent, j))
    }

    /// Input `j`'s correlated score Σ_k L\[j\]\[k\]·latent\[k\], over the non-zero L\[j\]\[k\].
    #[inline]
    fn score(&self, latent: &[f64], j: usize) -> f64 {
        match &self.cholesky {
            None => latent[j],
            Some(_) => {
                let terms = &self.terms[self.starts[j]..self.starts[j + 1]];
                terms.iter().map(|&(k, c)| c * latent[k]).sum()
            }
        }
    }

    /// The draws of samples `first..first + samples` (their indices in the run) inside every
    /// allowed range into `drawn`: the latent scores and values of A, then with `sobol` those
    /// of B, d a sample. Sample i draws from its own stream ([`Streams`]): its first draws
    /// (A's, then B's), their values and range checks one pass a column over the whole chunk
    /// (a lognormal input's exponentials one batch), then, where one lies outside an allowed
    /// range, its stream
    /// replayed past those first draws and drawn again. So a sample's draws do not depend on
    /// how the run is cut into blocks, chunks or threads. The draws refused, or why the
    /// chunk stopped: a sample found none inside in [`MAX_REDRAWS`] tries, or the chunk's
    /// redraws would exceed `share` per sample (a run's bound on its work; chunks start at
    /// multiples of 128 samples whatever the threads, so whether a run stops does not depend
    /// on them).
    pub(crate) fn draw_chunk(
        &self,
        streams: &Streams,
        (first, samples): (u64, usize),
        (sobol, share): (bool, Option<f64>),
        drawn: &mut Chunk,
    ) -> Result<u64, Refusal> {
        let d = self.dimension();
        let sets = if sobol { 2 } else { 1 };
        let Chunk {
            latent,
            values,
            exps,
            inside,
            refused,
        } = drawn;
        refused.clear();
        refused.resize(d, 0);
        for column in latent.iter_mut().chain(values.iter_mut()) {
            column.resize(samples * d, 0.0);
        }
        for s in 0..samples {
            let mut rng = streams.of(first + s as u64);
            for latent in &mut latent[..sets] {
                self.latent(&mut rng, &mut latent[s * d..(s + 1) * d]);
            }
        }
        inside.clear();
        inside.resize(samples, true);
        for (latent, values) in latent.iter().zip(values.iter_mut()).take(sets) {
            self.values_of_chunk(latent, values, exps);
            for (j, range) in self.ranges.iter().enumerate() {
                range.mark(values.iter().skip(j).step_by(d), inside);
            }
        }
        // The redraws this chunk may make: its share of the run's bound, and a sample's own.
        let allowed = share.map_or(u64::MAX, |share| (share * samples as f64).ceil() as u64);
        let mut redrawn = 0;
        for s in (0..samples).filter(|&s| !inside[s]) {
            let at = s * d..(s + 1) * d;
            let inside = |values: &[f64]| {
                let values = &values[at.clone()];
                values
                    .iter()
                    .zip(&self.ranges)
                    .all(|(v, range)| range.contains(*v))
            };
            // The sample's stream past its first draws, which were one try each (this path
            // is rare: a distribution that leaves its range often is refused at set-up).
            let mut rng = streams.of(first + s as u64);
            let mut skipped = vec![0.0; d];
            for _ in 0..sets {
                self.latent(&mut rng, &mut skipped);
            }
            for (latent, values) in latent.iter_mut().zip(values.iter_mut()).take(sets) {
                if !inside(values) {
                    self.count_refused(&values[at.clone()], refused);
                    // The draw refused above and the k refused before an accepted one count,
                    // the accepted one not: k + 1 <= tries keeps the chunk within its share.
                    let left = allowed.saturating_sub(redrawn);
                    let tries = u32::try_from(left)
                        .map_or(MAX_REDRAWS - 1, |left| left.min(MAX_REDRAWS - 1));
                    let (latent, values) = (&mut latent[at.clone()], &mut values[at.clone()]);
                    match self.draw(&mut rng, (latent, values), tries, refused) {
                        Some(refused) => redrawn += 1 + refused,
                        None if tries < MAX_REDRAWS - 1 => return Err(Refusal::Budget),
                        None => return Err(Refusal::Support),
                    }
                }
            }
        }
        Ok(redrawn)
    }

    /// The values of a chunk's latent scores (d a sample) into `values`: the correlated
    /// scores, then each input's marginal over its column (one `match` a column), a
    /// lognormal input's exponentials one batch of the kernel's exp (`exps` its scratch).
    fn values_of_chunk(&self, latent: &[f64], values: &mut [f64], exps: &mut Vec<f64>) {
        let d = self.dimension();
        if self.cholesky.is_some() {
            let samples = latent.chunks_exact(d).zip(values.chunks_exact_mut(d));
            for (latent, values) in samples {
                for (j, value) in values.iter_mut().enumerate() {
                    *value = self.score(latent, j);
                }
            }
        } else {
            values.copy_from_slice(latent);
        }
        for (j, marginal) in self.marginals.iter().enumerate() {
            let column = values.iter_mut().skip(j).step_by(d);
            match *marginal {
                Marginal::Normal { mean, sd } => column.for_each(|v| *v = mean + sd * *v),
                Marginal::Lognormal { mu, sigma } => {
                    exps.clear();
                    exps.extend(column.map(|v| mu + sigma * *v));
                    bekker_batch::exp(Isa::best(), exps);
                    let column = values.iter_mut().skip(j).step_by(d);
                    column.zip(exps.iter()).for_each(|(v, e)| *v = *e);
                }
                _ => column.for_each(|v| *v = marginal.before_exp(*v)),
            }
        }
    }

    /// [`Joint::values`] of the latent scores `latent`, which differ from those of the values
    /// `base` in score `i` only: the values that score `i` does not reach (the independent
    /// inputs and the ones ahead of it in the Cholesky factor) are copied from `base` (what
    /// computing them would give, to the ulp by which a chunk's vector exponential may differ
    /// from std's), and only the others are computed and checked.
    pub(crate) fn values_moved(
        &self,
        base: &[f64],
        latent: &[f64],
        i: usize,
        values: &mut [f64],
    ) -> bool {
        values.copy_from_slice(base);
        let mut valid = true;
        for (j, value) in values.iter_mut().enumerate().skip(i) {
            if self.reaches(i, j) {
                *value = self.value(latent, j);
                valid &= self.ranges[j].contains(*value);
            }
        }
        valid
    }

    /// Whether moving latent score `i` moves input `j`'s value: `j` is `i`, or one after
    /// it in the Cholesky factor with a coefficient on score `i`.
    #[inline]
    pub(crate) fn reaches(&self, i: usize, j: usize) -> bool {
        let d = self.marginals.len();
        j == i || (j > i && self.cholesky.as_ref().is_some_and(|l| l[j * d + i] != 0.0))
    }

    /// Saltelli's row A_B^i of A (latent scores `la`, values `xa`) and B (`lb`, `xb`): A's
    /// latent scores with the i-th taken from B's, into `lab` (scratch: written only where
    /// input i is correlated with another), and their values into `xab`; false when a value
    /// the move reaches leaves its allowed range.
    pub(crate) fn row(
        &self,
        [la, xa]: [&[f64]; 2],
        [lb, xb]: [&[f64]; 2],
        i: usize,
        [lab, xab]: [&mut [f64]; 2],
    ) -> bool {
        if self.alone[i] {
            // An input correlated with none: only the i-th value changes, to B's (the value of
            // B's score, as B's draw computed it), which is valid; the latent scores are not
            // read.
            xab.copy_from_slice(xa);
            xab[i] = xb[i];
            true
        } else {
            lab.copy_from_slice(la);
            lab[i] = lb[i];
            self.values_moved(xa, lab, i, xab)
        }
    }

    /// A draw inside every allowed range in at most `tries` draws, its latent scores in
    /// `latent` and values in `values`; the number of draws refused before it, or `None`.
    /// Each refused draw is counted in `refused` against the inputs it had outside.
    fn draw<R: Rng>(
        &self,
        rng: &mut R,
        (latent, values): (&mut [f64], &mut [f64]),
        tries: u32,
        refused: &mut [u64],
    ) -> Option<u64> {
        for redrawn in 0..tries {
            self.latent(rng, latent);
            if self.values(latent, values) {
                return Some(u64::from(redrawn));
            }
            self.count_refused(values, refused);
        }
        None
    }

    /// Counts a refused draw (`values`, one sample's) against each input it has outside
    /// its allowed range.
    fn count_refused(&self, values: &[f64], refused: &mut [u64]) {
        for ((value, range), count) in values.iter().zip(&self.ranges).zip(refused) {
            *count += u64::from(!range.contains(*value));
        }
    }
}

/// The random streams of a run's samples: sample i draws from Xoshiro256++ seeded (by
/// SplitMix64, `seed_from_u64`) with the run's key plus i, the key being the seed mixed by
/// SplitMix64, so that its draws depend on the seed and its index alone. Seeding costs four
/// SplitMix64 steps, against ChaCha8's 256-byte block a stream (the draws of a sample are
/// some 15 numbers). Streams do not overlap: sample i's seeding states are key + i + m·γ for
/// m = 1..4 (γ SplitMix64's increment), which no other sample of a run reaches for fewer
/// than 2^60 samples, and Xoshiro256++'s period is 2^256 − 1.
#[derive(Debug, Clone)]
pub(crate) struct Streams {
    key: u64,
}

impl Streams {
    /// The streams of `seed`.
    pub(crate) fn new(seed: u64) -> Streams {
        Streams {
            key: SplitMix64::seed_from_u64(seed).next_u64(),
        }
    }

    /// Sample `index`'s stream, at its start.
    fn of(&self, index: u64) -> Xoshiro256PlusPlus {
        Xoshiro256PlusPlus::seed_from_u64(self.key.wrapping_add(index))
    }
}

/// A chunk's draws: the latent scores and the values of A and B (d a sample), and the
/// scratch of the lognormal inputs' exponentials.
#[derive(Debug, Clone, Default)]
pub(crate) struct Chunk {
    pub(crate) latent: [Vec<f64>; 2],
    pub(crate) values: [Vec<f64>; 2],
    exps: Vec<f64>,
    /// Whether each sample's first draws are inside every allowed range.
    inside: Vec<bool>,
    /// Per input, the draws of the last [`Joint::draw_chunk`] refused with that input
    /// outside its allowed range (a draw outside in two inputs counts for both).
    pub(crate) refused: Vec<u64>,
}

/// The draws a run redrew: in all, and per input those refused with it outside its range.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct Redraws {
    /// The draws refused and drawn again.
    pub(crate) total: u64,
    /// Per input (in the joint's order), the refused draws that had it outside its range.
    pub(crate) by_input: Vec<u64>,
}

impl Redraws {
    /// Adds a chunk's redraws (`total`, and its [`Chunk::refused`]).
    pub(crate) fn add(&mut self, total: u64, by_input: &[u64]) {
        self.total += total;
        if self.by_input.len() < by_input.len() {
            self.by_input.resize(by_input.len(), 0);
        }
        for (sum, count) in self.by_input.iter_mut().zip(by_input) {
            *sum += count;
        }
    }
}

/// The lower Cholesky factor of a correlation matrix (row-major, d × d), or the index of the
/// first row at which the matrix is not positive definite.
pub(crate) fn cholesky(matrix: &[f64], d: usize) -> Result<Vec<f64>, usize> {
    let m = nalgebra::DMatrix::from_row_slice(d, d, matrix);
    match m.clone().cholesky() {
        Some(c) => {
            let l = c.l();
            Ok((0..d)
                .flat_map(|i| (0..d).map(move |j| (i, j)))
                .map(|(i, j)| l[(i, j)])
                .collect())
        }
        None => {
            // The first leading block that is not positive definite names the row.
            let row = (1..=d)
                .find(|&k| m.view((0, 0), (k, k)).clone_owned().cholesky().is_none())
                .unwrap_or(d);
            Err(row - 1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lognormal spread must be positive: its cv enters squared, which would hide the sign
    /// (a map's cell may give sd = -1 for a kc the scenario spreads by a cv).
    #[test]
    fn a_negative_or_infinite_lognormal_spread_is_refused() {
        for (spread, said) in [
            (
                Spread::Sd(-1.0),
                "sd = -1 is out of range: allowed (0, inf)",
            ),
            (
                Spread::Cv(-0.3),
                "cv = -0.3 is out of range: allowed (0, inf)",
            ),
            (
                Spread::Sd(f64::INFINITY),
                "sd = inf is out of range: allowed (0, inf)",
            ),
            (Spread::Cv(0.0), "cv = 0 is out of range: allowed (0, inf)"),
        ] {
            let error = Marginal::new(Distribution::Lognormal(spread), 20.0);
            assert_eq!(error, Err(said.to_owned()), "{spread:?}");
        }
        // An sd of 2 about 20 is a cv of 0.1: ln(1 + 0.01) = sigma².
        let Ok(Marginal::Lognormal { sigma, .. }) =
            Marginal::new(Distribution::Lognormal(Spread::Sd(2.0)), 20.0)
        else {
            panic!("a valid spread");
        };
        assert!((sigma * sigma - 0.01f64.ln_1p()).abs() < 1e-15);
    }

    /// A kc and a kφ about the golden case's (20 and 3), each with its spread, for joints
    /// that correlate them.
    const KC: Marginal = Marginal::Lognormal {
        mu: 3.0,
        sigma: 0.25,
    };
    const KPHI: Marginal = Marginal::Lognormal {
        mu: 1.1,
        sigma: 0.3,
    };

    /// Recomputing only the values that a moved latent score reaches gives what computing
    /// every value does, for each score of a correlated joint (kc–kφ correlated, the others
    /// independent), and so does Saltelli's row, which takes B's value for an input
    /// correlated with none (without the latent scores, which it does not read).
    #[test]
    fn a_moved_score_changes_the_values_it_reaches_only() {
        use bekker_report::inputs::SweepPath;
        let paths: Vec<SweepPath> = ["soil.cohesion", "soil.kc", "soil.kphi", "soil.n"]
            .iter()
            .map(|p| SweepPath::parse(p).unwrap())
            .collect();
        let mut rho = vec![0.0; 16];
        for i in 0..4 {
            rho[i * 4 + i] = 1.0;
        }
        rho[4 + 2] = -0.7;
        rho[2 * 4 + 1] = -0.7;
        let joint = Joint::new(
            vec![
                Marginal::Normal {
                    mean: 0.2,
                    sd: 0.05,
                },
                KC,
                KPHI,
                Marginal::Normal {
                    mean: 0.9,
                    sd: 0.05,
                },
            ],
            paths,
            Some(cholesky(&rho, 4).unwrap()),
        );
        let a = [0.3, -1.2, 0.8, 0.1];
        let b = [-0.4, 0.5, -0.9, 1.3];
        let (mut xa, mut xb) = ([0.0; 4], [0.0; 4]);
        assert!(joint.values(&a, &mut xa) && joint.values(&b, &mut xb));
        assert_eq!(joint.alone, [true, false, false, true]);
        for i in 0..4 {
            let mut ab = a;
            ab[i] = b[i];
            let (mut all, mut moved) = ([0.0; 4], [0.0; 4]);
            assert_eq!(
                joint.values(&ab, &mut all),
                joint.values_moved(&xa, &ab, i, &mut moved)
            );
            assert_eq!(all, moved, "score {i}");
            let (mut lab, mut xab) = ([0.0; 4], [0.0; 4]);
            let valid = joint.row([&a, &xa], [&b, &xb], i, [&mut lab, &mut xab]);
            assert!(valid);
            assert_eq!(xab, all, "row {i}");
            // The latent scores are written where the row computes values from them.
            if !joint.alone[i] {
                assert_eq!(lab, ab, "row {i}");
            }
        }
    }

    /// A sample's draws depend on the seed and its index alone: 300 samples drawn as one
    /// chunk, as chunks of 7 and as chunks of 128 (the lanes'), give the same latent scores,
    /// values and redraw counts, and another first index gives other draws. The marginal of
    /// K2 (normal around 1.2, sd 0.3, allowed from 1) puts about a quarter of the draws
    /// outside its range, so the redraw path runs too.
    #[test]
    fn a_samples_draws_do_not_depend_on_the_chunks() {
        let paths: Vec<SweepPath> = ["soil.kc", "soil.kphi", "soil.k2"]
            .iter()
            .map(|p| SweepPath::parse(p).unwrap())
            .collect();
        let mut rho = vec![0.0; 9];
        for i in 0..3 {
            rho[i * 3 + i] = 1.0;
        }
        rho[1] = -0.7;
        rho[3] = -0.7;
        let joint = Joint::new(
            vec![KC, KPHI, Marginal::Normal { mean: 1.2, sd: 0.3 }],
            paths,
            Some(cholesky(&rho, 3).unwrap()),
        );
        let streams = Streams::new(42);
        let draw = |start: u64, chunk: usize, sobol: bool| {
            let (mut all, mut redrawn) = (Chunk::default(), 0);
            let mut part = Chunk::default();
            for first in (0..300).step_by(chunk) {
                let samples = chunk.min(300 - first);
                redrawn += joint
                    .draw_chunk(
                        &streams,
                        (start + first as u64, samples),
                        (sobol, None),
                        &mut part,
                    )
                    .unwrap();
                for (a, p) in all.latent.iter_mut().zip(&part.latent) {
                    a.extend_from_slice(p);
                }
                for (a, p) in all.values.iter_mut().zip(&part.values) {
                    a.extend_from_slice(p);
                }
            }
            (all.latent, all.values, redrawn)
        };
        for sobol in [false, true] {
            let whole = draw(1000, 300, sobol);
            assert!(whole.2 > 30, "{} redraws", whole.2);
            assert!(whole.1[0].chunks(3).all(|v| v[2] >= 1.0));
            assert_eq!(draw(1000, 7, sobol), whole);
            assert_eq!(draw(1000, 128, sobol), whole);
            assert_ne!(draw(1001, 300, sobol).0, whole.0);
        }
    }

    #[test]
    fn the_normal_distribution_function_has_its_known_values() {
        // Φ(0) = 1/2 by symmetry; Φ(1.959963984540054) = 0.975, the two-sided 95 % point
        // (Abramowitz and Stegun, table 26.1).
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-15);
        assert!((normal_cdf(1.959963984540054) - 0.975).abs() < 1e-12);
        assert!((normal_cdf(-1.959963984540054) - 0.025).abs() < 1e-12);
    }

    #[test]
    fn the_triangular_inverse_lands_on_its_ends_and_its_mode() {
        // u = 0 and u = 1 are the ends; u = (mode − low)/(high − low) is the mode.
        assert_eq!(triangular(1.0, 2.0, 5.0, 0.0), 1.0);
        assert_eq!(triangular(1.0, 2.0, 5.0, 1.0), 5.0);
        assert!((triangular(1.0, 2.0, 5.0, 0.25) - 2.0).abs() < 1e-12);
        // And inverts the distribution function that `mass` integrates.
        let m = Marginal::Triangular {
            low: 1.0,
            mode: 2.0,
            high: 5.0,
        };
        for u in [0.1, 0.3, 0.7, 0.9] {
            let x = triangular(1.0, 2.0, 5.0, u);
            assert!((m.mass(1.0, x) - u).abs() < 1e-12);
        }
    }

    #[test]
    fn a_lognormal_keeps_the_nominal_value_as_its_mean() {
        // E[exp(μ + σZ)] = exp(μ + σ²/2) = nominal by the construction of μ.
        let Ok(Marginal::Lognormal { mu, sigma }) =
            Marginal::new(Distribution::Lognormal(Spread::Cv(0.3)), 20.0)
        else {
            panic!("a valid lognormal");
        };
        assert!(((mu + sigma * sigma / 2.0).exp() - 20.0).abs() < 1e-12);
        assert!((sigma * sigma - (1.09f64).ln()).abs() < 1e-15);
    }

    #[test]
    fn a_matrix_that_is_not_positive_definite_names_its_row() {
        // ρ12 = ρ13 = 0.9 and ρ23 = −0.9 cannot hold together: the 3 × 3 determinant is
        // 1 − 3·0.81 − 2·0.729 < 0, while the leading 2 × 2 block is fine.
        let m = [1.0, 0.9, 0.9, 0.9, 1.0, -0.9, 0.9, -0.9, 1.0];
        assert_eq!(cholesky(&m, 3), Err(2));
        let l = cholesky(&[1.0, 0.5, 0.5, 1.0], 2).unwrap();
        assert!((l[2] - 0.5).abs() < 1e-15 && (l[3] - 0.75f64.sqrt()).abs() < 1e-15);
    }
}
