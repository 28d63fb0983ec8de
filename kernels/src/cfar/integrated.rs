//! False-alarm probability, its slope and the statistic's mean when every
//! cell integrates `L ≥ 2` looks (set-up code, `f64`): each cell is then the
//! sum of `L` independent exponentials, `Γ(L, 1)` in units of the
//! per-look noise power, and so is the cell under test.
//!
//! - CA: the training sum is `Γ(NL, 1)` and `P(CUT > T·S/N)` is the
//!   regularized incomplete beta function `I_x(NL, L)`, `x = N/(N + T)`,
//!   which for integer `L` is the finite sum
//!   `x^{NL} Σ_{m<L} C(NL−1+m, m) (1 − x)^m`; its derivative is one beta
//!   density, `d P/dT = −(NL+L−1)·x^{NL} C(NL+L−2, L−1) (1 − x)^{L−1}/(N + T)`.
//! - GO, SO, OS: `P_fa(T) = ∫ f_Z(z) Q(L, T z) dz` and
//!   `dP_fa/dT = −∫ f_Z(z) z f_L(T z) dz`, with the density `f_Z` of the
//!   statistic built from the gamma cdf, survival function and density
//!   ([`gamma`](super::gamma)): for halves of `a` and `b` cells
//!   (`X ~ Γ(aL)`, `Y ~ Γ(bL)`, `Z = min` or `max` of `X/a`, `Y/b`)
//!   `f_SO(z) = a f_{aL}(az) Q(bL, bz) + b f_{bL}(bz) Q(aL, az)` and
//!   `f_GO` the same with `P` for `Q`; for the `k`-th of `N` cells
//!   `f_OS(z) = N C(N−1, k−1) P(L, z)^{k−1} Q(L, z)^{N−k} f_L(z)`. Every
//!   term is positive: GO has no cancellation here.
//!
//! The integrals are taken over `s = ln z` by the trapezoidal rule, which
//! for these entire, rapidly decaying integrands converges geometrically
//! in the step: the mode `s*` of the `P_fa` integrand is found by golden
//! section on `[ln L − 40, ln L + 8]`, its width `σ` from the curvature of
//! the log integrand there, and the rule steps by `σ/4` outward from `s*`
//! until both integrands are below `e^{−46}` of their largest value.
//! Everything is summed in log space.

use super::gamma::{ln_cdf_and_survival, ln_density};
use super::threshold::TrainingStatistic;
use crate::window::golden_section_max;

/// Log integrands below their maximum by more than this are dropped
/// (`e^{−46} ≈ 10⁻²⁰`).
const LN_NEGLIGIBLE: f64 = 46.0;

/// The density of the statistic `Z` on cells of `Γ(L, 1)`.
#[derive(Debug, Clone, Copy)]
enum Density {
    /// `S/N` with `S ~ Γ(NL)`.
    Mean { cells: f64, looks: f64 },
    /// The smaller (`greatest = false`) or greater of `X/a`, `Y/b`.
    Halves {
        a: f64,
        b: f64,
        looks: f64,
        greatest: bool,
    },
    /// The `rank`-th smallest of `cells` cells; `ln_coefficient` is
    /// `ln(N·C(N−1, k−1))`.
    Order {
        cells: f64,
        rank: f64,
        looks: f64,
        ln_coefficient: f64,
    },
}

impl Density {
    fn new(statistic: TrainingStatistic, looks: usize) -> Self {
        let looks = looks as f64;
        match statistic {
            TrainingStatistic::Mean { cells } => Self::Mean {
                cells: cells as f64,
                looks,
            },
            TrainingStatistic::SmallestOf { before, after }
            | TrainingStatistic::GreatestOf { before, after } => Self::Halves {
                a: before as f64,
                b: after as f64,
                looks,
                greatest: matches!(statistic, TrainingStatistic::GreatestOf { .. }),
            },
            TrainingStatistic::OrderStatistic { cells, rank } => {
                let ln_binom: f64 = (1..rank)
                    .map(|i| libm::log((cells - rank + i) as f64 / i as f64))
                    .sum();
                Self::Order {
                    cells: cells as f64,
                    rank: rank as f64,
                    looks,
                    ln_coefficient: libm::log(cells as f64) + ln_binom,
                }
            }
        }
    }

    /// `ln f_Z(z)`, `z > 0`.
    fn ln_at(&self, z: f64) -> f64 {
        match *self {
            Self::Mean { cells, looks } => libm::log(cells) + ln_density(cells * looks, cells * z),
            Self::Halves {
                a,
                b,
                looks,
                greatest,
            } => {
                let (pa, qa) = ln_cdf_and_survival(a * looks, a * z);
                let (pb, qb) = ln_cdf_and_survival(b * looks, b * z);
                let (other_a, other_b) = if greatest { (pb, pa) } else { (qb, qa) };
                let first = libm::log(a) + ln_density(a * looks, a * z) + other_a;
                let second = libm::log(b) + ln_density(b * looks, b * z) + other_b;
                ln_add(first, second)
            }
            Self::Order {
                cells,
                rank,
                looks,
                ln_coefficient,
            } => {
                let (p, q) = ln_cdf_and_survival(looks, z);
                let below = if rank > 1.0 { (rank - 1.0) * p } else { 0.0 };
                let above = if cells > rank {
                    (cells - rank) * q
                } else {
                    0.0
                };
                ln_coefficient + below + above + ln_density(looks, z)
            }
        }
    }

    fn looks(&self) -> f64 {
        match *self {
            Self::Mean { looks, .. } | Self::Halves { looks, .. } | Self::Order { looks, .. } => {
                looks
            }
        }
    }
}

/// `ln(e^x + e^y)`.
fn ln_add(x: f64, y: f64) -> f64 {
    let (hi, lo) = if x >= y { (x, y) } else { (y, x) };
    if lo == f64::NEG_INFINITY {
        return hi;
    }
    hi + libm::log1p(libm::exp(lo - hi))
}

/// `(ln P_fa(T), d ln P_fa/dT)` of a checked, normalised statistic on
/// cells of `looks ≥ 2` looks, `T ≥ 0`.
pub(crate) fn ln_pfa_and_slope(statistic: TrainingStatistic, looks: usize, t: f64) -> (f64, f64) {
    if let TrainingStatistic::Mean { cells } = statistic {
        return ln_mean(cells, looks, t);
    }
    quadrature_ln_pfa_and_slope(&Density::new(statistic, looks), t)
}

/// The exact CA expression (module docs) with its logarithmic slope.
fn ln_mean(cells: usize, looks: usize, t: f64) -> (f64, f64) {
    const BIG: f64 = 1e200;
    const LN_BIG: f64 = 460.517_018_598_809_1; // ln 10²⁰⁰
    let n = cells as f64;
    let nl = n * looks as f64;
    let u = t / (n + t); // 1 − x
    let (mut tau, mut sum, mut shift) = (1.0_f64, 1.0_f64, -nl * libm::log1p(t / n));
    for m in 1..looks {
        tau *= (nl - 1.0 + m as f64) / m as f64 * u;
        sum += tau;
        if sum > BIG {
            tau /= BIG;
            sum /= BIG;
            shift += LN_BIG;
        }
    }
    let slope = -(nl + looks as f64 - 1.0) * (tau / sum) / (n + t);
    (shift + libm::log(sum), slope)
}

/// The GO/SO/OS integrals (module docs).
fn quadrature_ln_pfa_and_slope(density: &Density, t: f64) -> (f64, f64) {
    if t <= 0.0 {
        // P = 1; the slope −E[Z]·f_L(0) is 0 for L ≥ 2
        return (0.0, 0.0);
    }
    let looks = density.looks();
    let [ln_p, ln_minus_dp] = integrate(density, |s, z| {
        let (_, ln_q) = ln_cdf_and_survival(looks, t * z);
        [ln_q, s + ln_density(looks, t * z)]
    });
    (ln_p, -libm::exp(ln_minus_dp - ln_p))
}

/// `E[Z]/L`, the statistic's mean over a cell's, for a checked, normalised
/// statistic on cells of `looks ≥ 2` looks: `∫ z f_Z / ∫ f_Z` by the same
/// rule (the ratio cancels the rule's error in the normalisation).
pub(crate) fn mean_ratio(statistic: TrainingStatistic, looks: usize) -> f64 {
    if let TrainingStatistic::Mean { .. } = statistic {
        return 1.0;
    }
    let density = Density::new(statistic, looks);
    let [ln_one, ln_mean] = integrate(&density, |s, _| [0.0, s]);
    libm::exp(ln_mean - ln_one) / looks as f64
}

/// `[ln ∫ f_Z(z) e^{g₀(z)} dz, ln ∫ f_Z(z) e^{g₁(z)} dz]` with
/// `weights(s, z) = [g₀, g₁]`, `z = e^s`, by the trapezoidal rule in `s`
/// (module docs).
fn integrate(density: &Density, weights: impl Fn(f64, f64) -> [f64; 2]) -> [f64; 2] {
    let ln_integrand = |s: f64| {
        let z = libm::exp(s);
        let base = density.ln_at(z) + s;
        let [g0, g1] = weights(s, z);
        [base + g0, base + g1]
    };
    let centre = libm::log(density.looks());
    // 40 steps shrink the 48-wide interval to 2·10⁻⁷
    let mode = golden_section_max(&|s| ln_integrand(s)[0], centre - 40.0, centre + 8.0, 40).0;
    let width = curvature_width(|s| ln_integrand(s)[0], mode);
    let step = width / 4.0;
    let at_mode = ln_integrand(mode);
    let mut sums = [LogSum::new(at_mode[0]), LogSum::new(at_mode[1])];
    for direction in [-1.0, 1.0] {
        let mut peak = at_mode;
        for i in 1..100_000 {
            let v = ln_integrand(mode + direction * step * i as f64);
            for c in 0..2 {
                sums[c].add(v[c]);
                peak[c] = peak[c].max(v[c]);
            }
            let negligible = (0..2).all(|c| v[c].is_nan() || v[c] <= peak[c] - LN_NEGLIGIBLE);
            if negligible && i >= 8 {
                break;
            }
        }
    }
    sums.map(|s| s.ln_value() + libm::log(step))
}

/// A sum of `e^{x_i}` held as `e^{base}·sum`.
#[derive(Debug, Clone, Copy)]
struct LogSum {
    base: f64,
    sum: f64,
}

impl LogSum {
    fn new(first: f64) -> Self {
        Self {
            base: first,
            sum: 1.0,
        }
    }

    fn add(&mut self, x: f64) {
        if x > self.base + 300.0 {
            self.sum *= libm::exp(self.base - x);
            self.base = x;
        }
        self.sum += libm::exp(x - self.base);
    }

    fn ln_value(&self) -> f64 {
        self.base + libm::log(self.sum)
    }
}

/// `1/√(−f'')` at the maximum `x` of `f` (central second difference with
/// step 10⁻⁴), at most 1 (and 1 where the difference is not negative).
fn curvature_width(f: impl Fn(f64) -> f64, x: f64) -> f64 {
    const H: f64 = 1e-4;
    let second = (f(x + H) - 2.0 * f(x) + f(x - H)) / (H * H);
    if second < -1.0 {
        1.0 / libm::sqrt(-second)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quadrature on CA's own density against CA's exact sum: the
    /// integrator and the gamma functions together.
    #[test]
    fn quadrature_reproduces_the_exact_mean_statistic() {
        for (cells, looks) in [(8, 2), (72, 4), (290, 8), (16, 16)] {
            let density = Density::new(TrainingStatistic::Mean { cells }, looks);
            for t in [0.05, 0.4, 1.0, 2.5, 6.0] {
                let (lp, slope) = quadrature_ln_pfa_and_slope(&density, t);
                let (want_lp, want_slope) = ln_mean(cells, looks, t);
                assert!(
                    (lp - want_lp).abs() < 1e-11 * want_lp.abs().max(1.0),
                    "N = {cells}, L = {looks}, T = {t}: {lp} vs {want_lp}"
                );
                assert!(
                    (slope / want_slope - 1.0).abs() < 1e-10,
                    "N = {cells}, L = {looks}, T = {t}: {slope} vs {want_slope}"
                );
            }
        }
    }

    /// `I_x(NL, L)` against an independent evaluation: the negative-binomial
    /// form `P(Bin(NL+L−1, x) ≥ NL)` summed from binomial terms.
    #[test]
    fn exact_mean_is_the_binomial_tail() {
        for (cells, looks, t) in [(4_usize, 2_usize, 1.5_f64), (10, 4, 0.7), (20, 8, 0.3)] {
            let n = (cells * looks + looks - 1) as i32;
            let x = cells as f64 / (cells as f64 + t);
            let choose = |n: i32, k: i32| -> f64 {
                (0..k).map(|i| (n - i) as f64 / (i + 1) as f64).product()
            };
            let want: f64 = ((cells * looks) as i32..=n)
                .map(|k| choose(n, k) * x.powi(k) * (1.0 - x).powi(n - k))
                .sum();
            let got = libm::exp(ln_mean(cells, looks, t).0);
            assert!((got / want - 1.0).abs() < 1e-13, "{got} vs {want}");
        }
    }
}
