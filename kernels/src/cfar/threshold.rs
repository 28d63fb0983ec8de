//! Threshold factors from the design false-alarm probability (set-up code,
//! `f64`).
//!
//! The training cells hold square-law (power) samples of homogeneous noise:
//! independent, exponentially distributed with an unknown common mean σ².
//! A CFAR detector forms a statistic `Z` of the training cells (scaled so it
//! is in units of σ² for every σ²) and declares a detection when the cell
//! under test exceeds `T·Z`. Since the CUT is exponential too,
//! `P_fa(T) = E[exp(−T·Z/σ²)]`, the moment-generating function of `Z/σ²` at
//! `−T`. The formulas below (derivations in `docs/MODEL.md`, CFAR section)
//! are those of that expectation:
//!
//! | statistic | `P_fa(T)` |
//! |---|---|
//! | mean of `N` cells (CA) | `(1 + T/N)^(−N)`, inverted in closed form: `T = N(P_fa^(−1/N) − 1)` (S2 eq 4.5) |
//! | smaller of two half means, `a` and `b` cells (SO) | `S(a, b, T) = Σ_{j<b} C(a−1+j, j) (b/a)^j (1 + T/a + b/a)^(−(a+j)) + (a ↔ b)`; for `a = b = n`: `2 Σ_{j<n} C(n−1+j, j) (2 + T/n)^(−(n+j))` |
//! | greater of two half means (GO) | `(1 + T/a)^(−a) + (1 + T/b)^(−b) − S(a, b, T)` |
//! | `k`-th smallest of `N` cells (OS) | `Π_{i<k} (N − i)/(N − i + T)` |
//!
//! SO, GO and OS have no closed-form inverse: [`threshold_factor`] solves
//! `P_fa(T) = P` by Newton's method on `ln P_fa` to full `f64` precision.
//! [`mean_noise_ratio`] gives `E[Z]/σ²`, which turns `Z` into an unbiased
//! noise-power estimate.
//!
//! Cells that each sum `L` looks (`Γ(L)` noise, e.g. a power map summed
//! over `L` channels) have the `_with_looks` forms:
//! [`threshold_factor_with_looks`], [`false_alarm_probability_with_looks`]
//! (CA: `I_{N/(N+T)}(NL, L)`, the regularized incomplete beta function;
//! GO, SO, OS: integrals of the gamma cdf and density) and
//! [`mean_noise_ratio_with_looks`]; one look is the table above.
//!
//! GO is evaluated as the difference `P_a + P_b − S` where that loses at
//! most three digits (relative rounding error below about 10⁻¹², e.g.
//! 5·10⁻¹² at `P_fa = 10⁻¹²` with 16 cells per half), and otherwise (small
//! or very unequal halves at tiny probabilities) as the positive series
//! `Σ_{j≥b} C(a−1+j, j) (b/a)^j (1 + T/a + b/a)^(−(a+j)) + (a ↔ b)`, which
//! has no cancellation.

use super::integrated;
use crate::error::KernelError;

/// The statistic a CFAR detector forms from a concrete set of training
/// cells, with the number of cells it uses: the unit [`threshold_factor`],
/// [`false_alarm_probability`] and [`mean_noise_ratio`] work on.
///
/// A half with zero cells makes GO and SO fall back to the mean of the other
/// half (as the detectors do where a truncated window loses a whole half).
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{TrainingStatistic, false_alarm_probability};
///
/// // GO and SO with one empty half are the mean of the other half.
/// let so = TrainingStatistic::SmallestOf { before: 0, after: 16 };
/// let ca = TrainingStatistic::Mean { cells: 16 };
/// assert_eq!(false_alarm_probability(so, 5.0), false_alarm_probability(ca, 5.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TrainingStatistic {
    /// Mean of `cells` training cells (cell averaging, CA).
    Mean {
        /// Number of training cells.
        cells: usize,
    },
    /// The greater of the means of two halves (GO, "CAGO").
    GreatestOf {
        /// Cells in the half before the cell under test.
        before: usize,
        /// Cells in the half after the cell under test.
        after: usize,
    },
    /// The smaller of the means of two halves (SO, "CASO").
    SmallestOf {
        /// Cells in the half before the cell under test.
        before: usize,
        /// Cells in the half after the cell under test.
        after: usize,
    },
    /// The `rank`-th smallest of `cells` training cells (OS; rank 1 is the
    /// minimum, rank `cells` the maximum).
    OrderStatistic {
        /// Number of training cells.
        cells: usize,
        /// 1-based rank, `1..=cells`.
        rank: usize,
    },
}

impl TrainingStatistic {
    /// Total number of training cells.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::TrainingStatistic;
    /// let go = TrainingStatistic::GreatestOf { before: 3, after: 5 };
    /// assert_eq!(go.cells(), 8);
    /// ```
    pub fn cells(self) -> usize {
        match self {
            Self::Mean { cells } | Self::OrderStatistic { cells, .. } => cells,
            Self::GreatestOf { before, after } | Self::SmallestOf { before, after } => {
                before.saturating_add(after)
            }
        }
    }

    /// GO/SO with an empty half are the mean of the other half.
    pub(crate) fn normalised(self) -> Self {
        match self {
            Self::GreatestOf { before, after } | Self::SmallestOf { before, after }
                if before == 0 || after == 0 =>
            {
                Self::Mean {
                    cells: before + after,
                }
            }
            s => s,
        }
    }

    fn check(self) -> Result<Self, KernelError> {
        if self.cells() == 0 {
            return Err(KernelError::NoTrainingCells);
        }
        if let Self::OrderStatistic { cells, rank } = self {
            if rank == 0 || rank > cells {
                return Err(KernelError::OutOfRange { parameter: "rank" });
            }
        }
        Ok(self.normalised())
    }
}

/// Checks a design false-alarm probability: finite and strictly inside
/// (0, 1).
pub(crate) fn check_probability(p: f64) -> Result<(), KernelError> {
    if !p.is_finite() {
        return Err(KernelError::NotFinite {
            parameter: "false_alarm_probability",
        });
    }
    if p <= 0.0 || p >= 1.0 {
        return Err(KernelError::OutOfRange {
            parameter: "false_alarm_probability",
        });
    }
    Ok(())
}

/// The factor `T` for which the detector's false-alarm probability on
/// homogeneous exponential noise equals `false_alarm_probability`
/// (threshold = `T·Z`, `Z` the statistic's raw value: a mean, the greater or
/// smaller half mean, or the order statistic).
///
/// CA is the closed form `N(P^(−1/N) − 1)` (S2 eq 4.5, via `expm1`); GO, SO
/// and OS are solved by Newton's method on `ln P_fa` (4–7 evaluations of
/// `P_fa` and its derivative, each `O(N)`), to within a few ulps of the
/// root. A root beyond `f64::MAX` is returned as `f64::MAX`.
///
/// # Errors
/// - [`KernelError::NotFinite`] if the probability is NaN or infinite.
/// - [`KernelError::OutOfRange`] (`false_alarm_probability`) if it is not in
///   (0, 1); (`rank`) if an order-statistic rank is 0 or above `cells`.
/// - [`KernelError::NoTrainingCells`] if the statistic uses no cells.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{TrainingStatistic, false_alarm_probability, threshold_factor};
///
/// // S2's window: 290 training cells; CA factor for P_fa = 1e-3.
/// let ca = TrainingStatistic::Mean { cells: 290 };
/// let t = threshold_factor(ca, 1e-3)?;
/// assert!((t - 290.0 * (1e-3_f64.powf(-1.0 / 290.0) - 1.0)).abs() < 1e-12);
///
/// let os = TrainingStatistic::OrderStatistic { cells: 32, rank: 24 };
/// let t = threshold_factor(os, 1e-4)?;
/// assert!((false_alarm_probability(os, t) / 1e-4 - 1.0).abs() < 1e-12);
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
pub fn threshold_factor(
    statistic: TrainingStatistic,
    false_alarm_probability: f64,
) -> Result<f64, KernelError> {
    check_probability(false_alarm_probability)?;
    let statistic = statistic.check()?;
    Ok(solve_factor(statistic, false_alarm_probability))
}

/// [`threshold_factor`] for cells that each integrate `looks` looks: sums
/// of `looks` independent exponentials (`Γ(looks)` noise, e.g. a power map
/// summed over `looks` channels), the cell under test included. `looks = 1`
/// is [`threshold_factor`], bit for bit.
///
/// For more looks there is no closed form for any statistic (CA's `P_fa` is
/// the regularized incomplete beta function `I_{N/(N+T)}(N·L, L)`, the
/// others integrals of the gamma cdf and density; see
/// [`false_alarm_probability_with_looks`]): `T` is found by Newton's
/// method on `ln P_fa` safeguarded by bisection, from a bracket grown from
/// the one-look CA factor, until `ln P_fa(T)` is within 10⁻¹³ of `ln P`
/// (the factor reproduces `P` to 10⁻¹¹ relative for every statistic in
/// `kernels/tests/cfar_looks.rs`, `P` from 0.3 to 10⁻¹⁰, 2 to 16 looks;
/// GO, SO and OS evaluate `P_fa` itself to about 10⁻¹⁰, the accuracy of
/// their quadrature).
///
/// # Errors
/// As [`threshold_factor`], and [`KernelError::OutOfRange`] (`looks`) for
/// 0 looks.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{TrainingStatistic, false_alarm_probability_with_looks, threshold_factor, threshold_factor_with_looks};
///
/// let ca = TrainingStatistic::Mean { cells: 290 };
/// assert_eq!(threshold_factor_with_looks(ca, 1, 1e-6)?, threshold_factor(ca, 1e-6)?);
/// // Eight looks average the noise: a lower factor for the same P_fa.
/// let t8 = threshold_factor_with_looks(ca, 8, 1e-6)?;
/// assert!(t8 < 0.3 * threshold_factor(ca, 1e-6)?);
/// assert!((false_alarm_probability_with_looks(ca, 8, t8) / 1e-6 - 1.0).abs() < 1e-10);
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
pub fn threshold_factor_with_looks(
    statistic: TrainingStatistic,
    looks: usize,
    false_alarm_probability: f64,
) -> Result<f64, KernelError> {
    check_probability(false_alarm_probability)?;
    check_looks(looks)?;
    let statistic = statistic.check()?;
    Ok(solve_factor_with_looks(
        statistic,
        looks,
        false_alarm_probability,
    ))
}

/// Largest number of looks a detector integrates (the core's largest
/// virtual array, 16 × 16 channels): the threshold solve's quadrature
/// grows with the looks, and a count beyond this is refused rather than
/// solved for minutes.
pub const MAX_LOOKS: usize = 256;

/// Checks a number of looks: 1 to [`MAX_LOOKS`].
pub(crate) fn check_looks(looks: usize) -> Result<(), KernelError> {
    if looks == 0 || looks > MAX_LOOKS {
        return Err(KernelError::OutOfRange { parameter: "looks" });
    }
    Ok(())
}

/// [`threshold_factor_with_looks`] for a statistic, a number of looks and
/// a probability already checked.
pub(crate) fn solve_factor_with_looks(statistic: TrainingStatistic, looks: usize, p: f64) -> f64 {
    if looks == 1 {
        return solve_factor(statistic, p);
    }
    let statistic = statistic.normalised();
    let target = libm::log(p);
    let g = |t: f64| {
        let (ln_p, slope) = integrated::ln_pfa_and_slope(statistic, looks, t);
        (ln_p - target, slope)
    };
    safeguarded_newton(g, solve_factor(statistic, p))
}

/// The root of a decreasing `g` with `g(0) > 0`, given `(g, g')`: Newton
/// steps inside the bracket `(lo, hi)` that every evaluation narrows, a
/// bisection where a step would leave it (or doubling while no upper end
/// is known). Stops where `|g| ≤ 10⁻¹³`, the step is below 4 ulps, the
/// bracket is 4 ulps wide, or steps below 10⁻¹²·T stop shrinking (the
/// evaluation noise); a root beyond `f64::MAX` gives `f64::MAX`.
fn safeguarded_newton(g: impl Fn(f64) -> (f64, f64), start: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
    let mut t = start.clamp(f64::MIN_POSITIVE, f64::MAX);
    let mut last_step = f64::INFINITY;
    for _ in 0..200 {
        let (value, slope) = g(t);
        if value.abs() <= 1e-13 {
            return t; // ln P_fa within 10⁻¹³ of ln P
        }
        if value > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - value / slope;
        let next = if slope < 0.0 && newton > lo && newton < hi {
            newton
        } else if hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            2.0 * t
        };
        if !next.is_finite() || next >= f64::MAX {
            return f64::MAX;
        }
        let step = (next - t).abs();
        t = next;
        let narrow = hi.is_finite() && hi - lo <= 4.0 * f64::EPSILON * hi;
        if narrow || step <= 4.0 * f64::EPSILON * t || (step <= 1e-12 * t && step > 0.5 * last_step)
        {
            return t;
        }
        last_step = step;
    }
    t
}

/// [`threshold_factor`] for a statistic and probability already checked.
///
/// `g(T) = ln P_fa(T) − ln P` is the cumulant-generating function of `−Z/σ²`
/// minus a constant, hence convex and decreasing: a Newton step from any
/// point lands at or left of the root, and from the left Newton climbs
/// monotonically and quadratically to it. The first guess is the CA factor
/// for the same number of cells; iteration stops when the step is below
/// 4 ulps of `T` (typically 4–7 evaluations of `g` and `g'`).
pub(crate) fn solve_factor(statistic: TrainingStatistic, p: f64) -> f64 {
    newton(statistic, p).0
}

/// [`solve_factor`] with the number of Newton steps taken.
fn newton(statistic: TrainingStatistic, p: f64) -> (f64, usize) {
    let statistic = statistic.normalised();
    let n = statistic.cells() as f64;
    let ca = n * libm::expm1(-libm::log(p) / n);
    if !ca.is_finite() {
        return (f64::MAX, 0);
    }
    if let TrainingStatistic::Mean { .. } = statistic {
        return (ca, 0);
    }
    let target = libm::log(p);
    let mut t = ca;
    let mut last_step = f64::INFINITY;
    for steps in 1..=100 {
        let (ln_p, slope) = ln_pfa_and_slope(statistic, t);
        let next = (t - (ln_p - target) / slope).max(0.0);
        if !next.is_finite() {
            return (f64::MAX, steps);
        }
        let step = (next - t).abs();
        t = next;
        // Converged to the last bits, or down to the rounding noise of
        // ln P_fa (≈ 10⁻¹³ relative for sums of hundreds of terms), where
        // the steps stop shrinking quadratically.
        if step <= 4.0 * f64::EPSILON * t || (step <= 1e-10 * t && step > 0.5 * last_step) {
            return (t, steps);
        }
        last_step = step;
    }
    (t, 100)
}

/// False-alarm probability of threshold `T·Z` on homogeneous exponential
/// noise (the table in the [module docs](self)). `factor ≤ 0` gives 1.
///
/// Returns NaN for a statistic without cells or with an invalid rank.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{TrainingStatistic, false_alarm_probability};
///
/// // One training cell on each side: the smaller of two unit exponentials
/// // is exponential with rate 2, so P_fa = E[exp(−T·min)] = 2/(2 + T).
/// let so = TrainingStatistic::SmallestOf { before: 1, after: 1 };
/// assert!((false_alarm_probability(so, 3.0) - 2.0 / 5.0).abs() < 1e-15);
/// ```
pub fn false_alarm_probability(statistic: TrainingStatistic, factor: f64) -> f64 {
    match statistic.check() {
        Ok(s) => libm::exp(ln_pfa_and_slope(s, factor.max(0.0)).0),
        Err(_) => f64::NAN,
    }
}

/// [`false_alarm_probability`] for cells of `looks` looks each
/// ([`threshold_factor_with_looks`]); `looks = 1` is
/// [`false_alarm_probability`], bit for bit. With `L` looks the cells are
/// `Γ(L)` in units of the per-look noise power and
/// `P_fa(T) = E[Q(L, T·Z)]`, `Q` the regularized upper incomplete gamma
/// function (the survival function of the CUT):
///
/// | statistic | `P_fa(T)` for `L` looks |
/// |---|---|
/// | CA, `N` cells | `I_{N/(N+T)}(NL, L) = (1 + T/N)^(−NL) Σ_{m<L} C(NL−1+m, m) (T/(N+T))^m` |
/// | SO, GO, OS | `∫ f_Z(z) Q(L, T·z) dz`, `f_Z` from the gamma cdf, survival function and density (`docs/MODEL.md` §14) |
///
/// CA is exact (rounding only); GO, SO and OS are integrated numerically
/// to about 10⁻¹⁰ relative.
///
/// Returns NaN for a statistic without cells, an invalid rank or 0 looks.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{TrainingStatistic, false_alarm_probability_with_looks};
///
/// // One training cell, two looks: P(C > T·S) for C, S ~ Γ(2) is
/// // I_{1/(1+T)}(2, 2) = (1 + T)^(−2)·(1 + 2T/(1 + T)).
/// let ca = TrainingStatistic::Mean { cells: 1 };
/// let t = 3.0_f64;
/// let want = (1.0 / (1.0 + t)).powi(2) * (1.0 + 2.0 * t / (1.0 + t));
/// assert!((false_alarm_probability_with_looks(ca, 2, t) / want - 1.0).abs() < 1e-14);
/// ```
pub fn false_alarm_probability_with_looks(
    statistic: TrainingStatistic,
    looks: usize,
    factor: f64,
) -> f64 {
    if looks == 1 {
        return false_alarm_probability(statistic, factor);
    }
    match (statistic.check(), check_looks(looks)) {
        (Ok(s), Ok(())) => libm::exp(integrated::ln_pfa_and_slope(s, looks, factor.max(0.0)).0),
        _ => f64::NAN,
    }
}

/// `(ln P_fa(T), d ln P_fa/dT)` for a checked, normalised statistic and
/// `T ≥ 0`.
fn ln_pfa_and_slope(statistic: TrainingStatistic, t: f64) -> (f64, f64) {
    match statistic {
        TrainingStatistic::Mean { cells } => ln_mean(cells, t),
        TrainingStatistic::SmallestOf { before, after } => {
            let so = LogSum::smallest_of(before, after, t);
            (so.ln_value(), so.slope())
        }
        TrainingStatistic::GreatestOf { before, after } => {
            // P_GO = P_a + P_b − P_SO, and the same for the derivatives.
            let (la, sa) = ln_mean(before, t);
            let (lb, sb) = ln_mean(after, t);
            let so = LogSum::smallest_of(before, after, t);
            let (pa, pb) = (libm::exp(la), libm::exp(lb));
            let p = pa + pb - so.value();
            if p > 1e-3 * (pa + pb) {
                // the difference loses at most three digits
                let dp = pa * sa + pb * sb - so.value() * so.slope();
                (libm::log(p), dp / p)
            } else {
                let go = LogSum::greatest_of(before, after, t);
                (go.ln_value(), go.slope())
            }
        }
        TrainingStatistic::OrderStatistic { cells, rank } => {
            let (mut ln_p, mut slope) = (0.0, 0.0);
            for i in 0..rank {
                let m = (cells - i) as f64;
                ln_p -= libm::log1p(t / m);
                slope -= 1.0 / (m + t);
            }
            (ln_p, slope)
        }
    }
}

/// `(ln (1 + T/n)^(−n), −n/(n + T))`.
fn ln_mean(cells: usize, t: f64) -> (f64, f64) {
    let n = cells as f64;
    (-n * libm::log1p(t / n), -n / (n + t))
}

/// A sum of positive terms held as `exp(max)·sum`, with the matching sum
/// of `term·d ln(term)/dT` in `dsum` (same scale).
#[derive(Debug, Clone, Copy)]
struct LogSum {
    max: f64,
    sum: f64,
    dsum: f64,
}

impl LogSum {
    fn merge(self, other: Self) -> Self {
        let mut out = self;
        if other.max > out.max {
            return other.merge(self);
        }
        let w = libm::exp(other.max - out.max);
        out.sum += other.sum * w;
        out.dsum += other.dsum * w;
        out
    }

    fn ln_value(&self) -> f64 {
        self.max + libm::log(self.sum)
    }

    fn value(&self) -> f64 {
        libm::exp(self.ln_value())
    }

    /// `d ln(Σ)/dT`.
    fn slope(&self) -> f64 {
        self.dsum / self.sum
    }

    /// One of the two sums of the SO expression,
    /// `Σ_{j<b} C(a−1+j, j) (b/a)^j (1 + T/a + b/a)^(−(a+j))`, whose terms
    /// obey `τ_0 = (a/(a+b+T))^a`, `τ_j = τ_{j−1}·((a−1+j)/j)·b/(a+b+T)` and
    /// `d ln τ_j/dT = −(a+j)/(a+b+T)`. Summed relative to `τ_0` (one `exp`
    /// and `log` per call, a division and three products per term), rescaled
    /// by 10⁻²⁰⁰ whenever the partial sum passes 10²⁰⁰; every term is at most
    /// 1, since each is part of a probability.
    fn smallest_of_part(a: usize, b: usize, t: f64) -> Self {
        const BIG: f64 = 1e200;
        const LN_BIG: f64 = 460.517_018_598_809_1; // ln 10²⁰⁰
        let (af, bf) = (a as f64, b as f64);
        let total = af + bf + t;
        let q = bf / total;
        let (mut tau, mut sum, mut weighted) = (1.0_f64, 1.0_f64, af);
        let mut shift = af * (libm::log(af) - libm::log(total));
        for j in 1..b {
            tau *= (a - 1 + j) as f64 / j as f64 * q;
            sum += tau;
            weighted += (a + j) as f64 * tau;
            if sum > BIG {
                tau /= BIG;
                sum /= BIG;
                weighted /= BIG;
                shift += LN_BIG;
            }
        }
        Self {
            max: shift,
            sum,
            dsum: -weighted / total,
        }
    }

    /// One of the two sums of the positive series of GO,
    /// `E[e^{−T·X/a}·1{X/a ≥ Y/b}] = Σ_{j≥b} C(a−1+j, j) (b/a)^j (1 + T/a + b/a)^(−(a+j))`
    /// (from `P(Y ≤ y) = e^{−y} Σ_{j≥b} y^j/j!`): the terms of
    /// [`smallest_of_part`](Self::smallest_of_part) from `j = b` on. The
    /// first term's log needs `ln C(a−1+b, b)` (`b` logarithms); the tail
    /// stops when its geometric bound falls below 10⁻¹⁸ of the sum.
    fn greatest_of_part(a: usize, b: usize, t: f64) -> Self {
        const BIG: f64 = 1e200;
        const LN_BIG: f64 = 460.517_018_598_809_1; // ln 10²⁰⁰
        let (af, bf) = (a as f64, b as f64);
        let total = af + bf + t;
        let q = bf / total;
        let ln_binom: f64 = (1..=b)
            .map(|i| libm::log((a - 1 + i) as f64 / i as f64))
            .sum();
        let mut shift =
            ln_binom + bf * libm::log(bf) + af * libm::log(af) - (af + bf) * libm::log(total);
        let (mut tau, mut sum, mut weighted) = (1.0_f64, 1.0_f64, af + bf);
        let mut j = b;
        while j < usize::MAX / 2 {
            j += 1;
            let ratio = (a - 1 + j) as f64 / j as f64 * q;
            tau *= ratio;
            sum += tau;
            weighted += (a + j) as f64 * tau;
            if ratio < 1.0 && tau * ratio / (1.0 - ratio) < 1e-18 * sum {
                break;
            }
            if sum > BIG {
                tau /= BIG;
                sum /= BIG;
                weighted /= BIG;
                shift += LN_BIG;
            }
        }
        Self {
            max: shift,
            sum,
            dsum: -weighted / total,
        }
    }

    /// `P_GO(T)` as a positive series, for halves of `a ≥ 1` and `b ≥ 1`
    /// cells.
    fn greatest_of(a: usize, b: usize, t: f64) -> Self {
        Self::greatest_of_part(a, b, t).merge(Self::greatest_of_part(b, a, t))
    }

    /// `P_SO(T)` for halves of `a ≥ 1` and `b ≥ 1` cells.
    fn smallest_of(a: usize, b: usize, t: f64) -> Self {
        Self::smallest_of_part(a, b, t).merge(Self::smallest_of_part(b, a, t))
    }
}

/// `E[Z]/σ²` of the statistic on homogeneous exponential noise of mean σ²:
/// dividing `Z` by it gives an unbiased noise-power estimate.
///
/// - mean: 1;
/// - OS: `Σ_{i<k} 1/(N − i)` (the mean of the `k`-th exponential order
///   statistic);
/// - SO: `−P_SO'(0) = Σ_{j<b} C(a−1+j, j) r^j ((a+j)/a) (1+r)^(−(a+j+1)) + (a ↔ b)`,
///   `r = b/a`;
/// - GO: `2 − E[Z_SO]/σ²` (since `max + min = X/a + Y/b`).
///
/// Returns NaN for a statistic without cells or with an invalid rank.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{TrainingStatistic, mean_noise_ratio};
///
/// // One cell per half: E[min] = 1/2, E[max] = 3/2 of two unit exponentials.
/// let so = TrainingStatistic::SmallestOf { before: 1, after: 1 };
/// let go = TrainingStatistic::GreatestOf { before: 1, after: 1 };
/// assert!((mean_noise_ratio(so) - 0.5).abs() < 1e-15);
/// assert!((mean_noise_ratio(go) - 1.5).abs() < 1e-15);
/// ```
pub fn mean_noise_ratio(statistic: TrainingStatistic) -> f64 {
    match statistic.check() {
        Ok(s) => mean_ratio(s),
        Err(_) => f64::NAN,
    }
}

/// [`mean_noise_ratio`] for cells of `looks` looks each: `E[Z]` over the
/// mean of a cell (`L·σ²` for `L` looks of power σ²), so that `Z` divided
/// by it estimates a cell's mean noise power without bias. `looks = 1` is
/// [`mean_noise_ratio`], bit for bit; CA gives 1 for any number of looks,
/// GO, SO and OS `∫ z f_Z(z) dz/L` by quadrature (≈ 10⁻¹⁰ relative).
///
/// Returns NaN for a statistic without cells, an invalid rank or 0 looks.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{TrainingStatistic, mean_noise_ratio, mean_noise_ratio_with_looks};
///
/// // More looks concentrate both half means near the cell mean.
/// let so = TrainingStatistic::SmallestOf { before: 4, after: 4 };
/// let (one, eight) = (mean_noise_ratio(so), mean_noise_ratio_with_looks(so, 8));
/// assert!(one < eight && eight < 1.0);
/// ```
pub fn mean_noise_ratio_with_looks(statistic: TrainingStatistic, looks: usize) -> f64 {
    match (statistic.check(), check_looks(looks)) {
        (Ok(s), Ok(())) => mean_ratio_with_looks(s, looks),
        _ => f64::NAN,
    }
}

/// [`mean_noise_ratio_with_looks`] for a statistic and looks already
/// checked.
pub(crate) fn mean_ratio_with_looks(statistic: TrainingStatistic, looks: usize) -> f64 {
    if looks == 1 {
        return mean_ratio(statistic);
    }
    integrated::mean_ratio(statistic.normalised(), looks)
}

/// [`mean_noise_ratio`] for a statistic already checked.
pub(crate) fn mean_ratio(statistic: TrainingStatistic) -> f64 {
    match statistic.normalised() {
        TrainingStatistic::Mean { .. } => 1.0,
        TrainingStatistic::OrderStatistic { cells, rank } => {
            (0..rank).map(|i| 1.0 / (cells - i) as f64).sum()
        }
        TrainingStatistic::SmallestOf { before, after } => smallest_of_mean(before, after),
        TrainingStatistic::GreatestOf { before, after } => 2.0 - smallest_of_mean(before, after),
    }
}

/// `E[min(X/a, Y/b)]` for `X ~ Γ(a, 1)`, `Y ~ Γ(b, 1)`: `−P_SO'(0)`, from
/// the same term recurrence as `P_SO` (whose value at `T = 0` is 1).
fn smallest_of_mean(a: usize, b: usize) -> f64 {
    let so = LogSum::smallest_of(a, b, 0.0);
    -so.value() * so.slope()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_halves_reduce_to_the_symmetric_form() {
        // 2 Σ_{j<n} C(n−1+j, j) (2 + T/n)^−(n+j), n = 4, T = 3
        let (n, t) = (4_u32, 3.0_f64);
        let binom = [1.0, 4.0, 10.0, 20.0]; // C(3+j, j)
        let want: f64 = 2.0
            * (0..n)
                .map(|j| binom[j as usize] * (2.0 + t / 4.0).powi(-((n + j) as i32)))
                .sum::<f64>();
        let so = TrainingStatistic::SmallestOf {
            before: 4,
            after: 4,
        };
        let got = false_alarm_probability(so, t);
        assert!((got / want - 1.0).abs() < 1e-14, "{got} vs {want}");
    }

    /// Bisection on `ln P_fa` to the last bit: slow and obviously right.
    fn bisect(statistic: TrainingStatistic, p: f64) -> f64 {
        let target = libm::log(p);
        let ln_p = |t| ln_pfa_and_slope(statistic.normalised(), t).0;
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        while ln_p(hi) > target {
            lo = hi;
            hi *= 2.0;
        }
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return hi;
            }
            if ln_p(mid) > target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }

    #[test]
    fn newton_matches_bisection_for_every_statistic() {
        let stats = [
            TrainingStatistic::Mean { cells: 7 },
            TrainingStatistic::SmallestOf {
                before: 3,
                after: 9,
            },
            TrainingStatistic::SmallestOf {
                before: 1,
                after: 1,
            },
            TrainingStatistic::GreatestOf {
                before: 16,
                after: 16,
            },
            TrainingStatistic::GreatestOf {
                before: 608,
                after: 608,
            },
            TrainingStatistic::OrderStatistic {
                cells: 290,
                rank: 218,
            },
            TrainingStatistic::OrderStatistic { cells: 5, rank: 1 },
            TrainingStatistic::OrderStatistic { cells: 5, rank: 5 },
        ];
        for s in stats {
            for p in [0.5, 1e-3, 1e-6, 1e-12] {
                let t = threshold_factor(s, p).unwrap();
                let b = bisect(s, p);
                // GO's P_a + P_b − P_SO cancels: ≈ 3·10⁻¹³ relative noise
                // in ln P_fa at 1e-12 with 16 cells per half.
                let tol = match s {
                    TrainingStatistic::GreatestOf { .. } => 1e-11,
                    _ => 1e-13,
                };
                assert!((t / b - 1.0).abs() < tol, "{s:?} {p}: {t} vs {b}");
                let back = false_alarm_probability(s, t);
                assert!((back / p - 1.0).abs() < 1e-10, "{s:?} {p}: {back}");
            }
        }
    }

    /// Newton needs a handful of steps for every statistic, including
    /// unequal halves, whose `ln P_fa` is noisy at the 10⁻¹³ level (a
    /// stopping rule at 4 ulps alone ran those to the iteration cap).
    #[test]
    fn newton_takes_few_steps() {
        let mut worst = 0;
        for (a, b) in [
            (1, 1),
            (3, 9),
            (16, 16),
            (100, 145),
            (3, 140),
            (60, 130),
            (600, 608),
        ] {
            for p in [0.3, 1e-3, 1e-6, 1e-10] {
                let stats = [
                    TrainingStatistic::SmallestOf {
                        before: a,
                        after: b,
                    },
                    TrainingStatistic::GreatestOf {
                        before: a,
                        after: b,
                    },
                    TrainingStatistic::OrderStatistic {
                        cells: a + b,
                        rank: (3 * (a + b)).div_ceil(4),
                    },
                ];
                for s in stats {
                    let (t, steps) = newton(s, p);
                    let back = libm::exp(ln_pfa_and_slope(s, t).0);
                    assert!((back / p - 1.0).abs() < 1e-9, "{s:?} {p}: {back}");
                    worst = worst.max(steps);
                    assert!(steps <= 12, "{s:?} at {p}: {steps} Newton steps");
                }
            }
        }
        assert!(worst >= 3, "the test must exercise the iteration");
    }

    #[test]
    fn rejections() {
        let ca = TrainingStatistic::Mean { cells: 4 };
        for p in [0.0, 1.0, -0.1, 2.0] {
            assert_eq!(
                threshold_factor(ca, p),
                Err(KernelError::OutOfRange {
                    parameter: "false_alarm_probability"
                })
            );
        }
        assert_eq!(
            threshold_factor(ca, f64::NAN),
            Err(KernelError::NotFinite {
                parameter: "false_alarm_probability"
            })
        );
        assert_eq!(
            threshold_factor(TrainingStatistic::Mean { cells: 0 }, 0.1),
            Err(KernelError::NoTrainingCells)
        );
        for rank in [0, 5] {
            let os = TrainingStatistic::OrderStatistic { cells: 4, rank };
            assert_eq!(
                threshold_factor(os, 0.1),
                Err(KernelError::OutOfRange { parameter: "rank" })
            );
            assert!(false_alarm_probability(os, 1.0).is_nan());
            assert!(mean_noise_ratio(os).is_nan());
        }
    }

    #[test]
    fn tiny_probabilities_saturate_instead_of_overflowing() {
        let os_min = TrainingStatistic::OrderStatistic { cells: 1, rank: 1 };
        // P = 1/(1 + T): T = 1/P − 1 overflows f64 for P = 1e-320.
        assert_eq!(threshold_factor(os_min, 1e-320), Ok(f64::MAX));
        let ca = TrainingStatistic::Mean { cells: 1 };
        assert_eq!(threshold_factor(ca, 1e-320), Ok(f64::MAX));
    }
}

#[cfg(test)]
mod look_limits {
    use super::*;

    #[test]
    fn looks_beyond_the_largest_virtual_array_are_refused() {
        assert!(check_looks(0).is_err());
        assert!(check_looks(1).is_ok());
        assert!(check_looks(MAX_LOOKS).is_ok());
        // The fuzzer's reproducer (fuzz/crashes/cfar/timeout_huge_looks)
        // asked for a count that took minutes to solve.
        assert!(check_looks(MAX_LOOKS + 1).is_err());
        assert!(check_looks(usize::MAX).is_err());
    }
}
