//! The gamma distribution in log space (set-up code, `f64`): the density
//! and the regularized incomplete gamma functions `P(a, x)` (cdf) and
//! `Q(a, x) = 1 − P(a, x)` (survival function) of `Γ(a, 1)`.
//!
//! Both share the prefactor `x^a e^{−x}/Γ(a)`, formed as
//! `−a·(r − 1 − ln r) + ½ ln a − ½ ln 2π − δ(a)` with `r = x/a` and
//! Stirling's remainder `δ(a) = ln Γ(a) − (a − ½) ln a + a − ½ ln 2π`, so
//! that the large, nearly cancelling terms `a ln x`, `x` and `ln Γ(a)` are
//! never subtracted (`r − 1 − ln r` is `d − log1p(d)` with `d = (x − a)/a`).
//! The smaller of `P` and `Q` is summed directly: the series
//! `P = pre · Σ_{n≥0} x^n/(a(a+1)…(a+n))` for `x < a + 1`, the continued
//! fraction of `Q` (modified Lentz) otherwise; the larger is `1 −` it
//! (it is at least about ½ there, so nothing cancels).

/// `½ ln 2π`.
const HALF_LN_TWO_PI: f64 = 0.918_938_533_204_672_8;

/// Stirling's remainder `δ(a) = ln Γ(a) − (a − ½) ln a + a − ½ ln 2π`,
/// `a > 0`: the asymptotic series (error below 10⁻¹⁶ relative for
/// `a ≥ 15`) or, below, `ln Γ` directly (whose terms are then small).
fn stirling_remainder(a: f64) -> f64 {
    if a >= 15.0 {
        let r = 1.0 / (a * a);
        (1.0 / 12.0 - r * (1.0 / 360.0 - r * (1.0 / 1260.0 - r / 1680.0))) / a
    } else {
        libm::lgamma(a) - (a - 0.5) * libm::log(a) + a - HALF_LN_TWO_PI
    }
}

/// `ln(x^a e^{−x}/Γ(a))` for `a > 0`, `x > 0`.
fn ln_prefactor(a: f64, x: f64) -> f64 {
    let d = (x - a) / a;
    // a ln x − x − ln Γ(a) = −a(d − ln(1 + d)) + ½ ln a − ½ ln 2π − δ(a)
    -a * (d - libm::log1p(d)) + 0.5 * libm::log(a) - HALF_LN_TWO_PI - stirling_remainder(a)
}

/// `ln f(x)` of the `Γ(a, 1)` density `x^{a−1} e^{−x}/Γ(a)`, `a > 0`;
/// `−∞` for `x ≤ 0` (and `a > 1`).
pub(crate) fn ln_density(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return if a == 1.0 { 0.0 } else { f64::NEG_INFINITY };
    }
    ln_prefactor(a, x) - libm::log(x)
}

/// `(ln P(a, x), ln Q(a, x))` for `a > 0`: `(−∞, 0)` for `x ≤ 0`.
pub(crate) fn ln_cdf_and_survival(a: f64, x: f64) -> (f64, f64) {
    if x <= 0.0 {
        return (f64::NEG_INFINITY, 0.0);
    }
    let pre = ln_prefactor(a, x);
    if x < a + 1.0 {
        let ln_p = pre + libm::log(lower_series(a, x));
        (ln_p, libm::log1p(-libm::exp(ln_p)))
    } else {
        let ln_q = pre + libm::log(upper_fraction(a, x));
        (libm::log1p(-libm::exp(ln_q)), ln_q)
    }
}

/// `Σ_{n≥0} x^n/(a(a+1)…(a+n))` (so that `P = prefactor·sum`), for
/// `x < a + 1`: the terms fall by `x/(a + n) < 1` from the start.
fn lower_series(a: f64, x: f64) -> f64 {
    let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
    for _ in 0..100_000 {
        ap += 1.0;
        term *= x / ap;
        sum += term;
        if term <= sum * f64::EPSILON {
            break;
        }
    }
    sum
}

/// The continued fraction `1/(x + 1 − a − 1·(1 − a)/(x + 3 − a − …))` of
/// `Q = prefactor·fraction`, for `x ≥ a + 1`, by the modified Lentz method.
fn upper_fraction(a: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..100_000 {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() <= f64::EPSILON {
            break;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Q(n, x) = e^{−x} Σ_{m<n} x^m/m!` for integer `n`, summed directly
    /// in `f64`: slow and obviously right where nothing under- or
    /// overflows.
    fn poisson_survival(n: u32, x: f64) -> f64 {
        let (mut term, mut sum) = (libm::exp(-x), 0.0);
        for m in 0..n {
            if m > 0 {
                term *= x / m as f64;
            }
            sum += term;
        }
        sum
    }

    #[test]
    fn incomplete_gamma_matches_the_poisson_sum() {
        for n in [1_u32, 2, 4, 8, 16, 40, 100, 300] {
            for x in [0.01, 0.3, 1.0, 3.0, 7.5, 20.0, 60.0, 150.0, 400.0] {
                let want_q = poisson_survival(n, x);
                let want_p = 1.0 - want_q;
                let (lp, lq) = ln_cdf_and_survival(f64::from(n), x);
                // each of the two is accurate where it is not tiny next to 1
                if want_q > 1e-280 && want_q < 0.99 {
                    let rel = (libm::exp(lq) / want_q - 1.0).abs();
                    assert!(rel < 1e-12, "Q({n}, {x}) {rel:e}");
                }
                if want_p > 1e-3 {
                    let rel = (libm::exp(lp) / want_p - 1.0).abs();
                    assert!(rel < 1e-12, "P({n}, {x}) {rel:e}");
                }
            }
        }
    }

    #[test]
    fn small_lower_tail_matches_its_leading_series() {
        // P(a, x) = x^a e^{−x}/Γ(a+1)·(1 + x/(a+1) + …) for x ≪ a
        let (a, x) = (2000.0_f64, 100.0_f64);
        let ln_lead = a * libm::log(x) - x - libm::lgamma(a + 1.0);
        let mut series = 1.0;
        let mut term = 1.0;
        for n in 1..60 {
            term *= x / (a + n as f64);
            series += term;
        }
        let want = ln_lead + libm::log(series);
        let (lp, _) = ln_cdf_and_survival(a, x);
        // lgamma(2001) ≈ 1.3·10⁴: the reference itself is good to ~10⁻¹².
        assert!((lp - want).abs() < 1e-10 * want.abs(), "{lp} vs {want}");
    }

    #[test]
    fn density_is_the_derivative_of_the_cdf() {
        for (a, x) in [(1.0, 0.7), (4.0, 2.5), (64.0, 70.0), (1000.0, 980.0)] {
            let h = 1e-5 * x;
            let p = |x| libm::exp(ln_cdf_and_survival(a, x).0);
            let numeric = (p(x + h) - p(x - h)) / (2.0 * h);
            let f = libm::exp(ln_density(a, x));
            assert!(
                (numeric / f - 1.0).abs() < 1e-6,
                "a = {a}: {numeric} vs {f}"
            );
        }
        assert_eq!(ln_density(1.0, 0.0), 0.0);
        assert_eq!(ln_density(3.0, 0.0), f64::NEG_INFINITY);
    }
}
