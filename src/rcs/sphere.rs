//! Monostatic RCS of a perfectly conducting sphere by the exact Mie series.
//!
//! With `x = ka` (`k = 2π/λ`, `a` the radius) the backscattered far field
//! of a PEC sphere sums the multipole series
//!
//! ```text
//! S(x) = Σ_{n≥1} (−1)ⁿ (2n+1) (a_n − b_n),
//! a_n = j_n(x) / h_n(x),    b_n = [x j_n(x)]' / [x h_n(x)]',
//! ```
//!
//! with `h_n = j_n + i y_n` the spherical Hankel function of the first
//! kind, and `σ = (λ²/4π)|S|² = πa²·|S|²/x²`. The normalisation follows
//! from the two limits: for `x → 0` only `n = 1` counts, `a_1 − b_1 → i x³`
//! and `σ → 9πa²x⁴` (Rayleigh); for `x → ∞` the series tends to the
//! geometric-optics value `πa²`.
//!
//! # Numerics
//! - `j_n` comes from Miller's downward recurrence, started well above the
//!   truncation order and normalised by whichever of `j_0 = sin x / x` and
//!   `j_1 = sin x / x² − cos x / x` is the larger, so that zeros of `sin x`
//!   do not spoil the normalisation.
//! - `y_n` comes from the (stable) upward recurrence.
//! - The series is truncated at `n_max = ⌈x + 8x^{1/3} + 6⌉`. Wiscombe's
//!   `x + 4x^{1/3} + 2`, designed for extinction efficiencies, leaves
//!   relative errors in the *backscatter* of 10⁻¹⁰ at `ka = 20` and
//!   several 10⁻⁸ at `ka` of a few hundred; the longer series is converged
//!   to round-off (≤ 10⁻¹² relative up to `ka = 2000`, checked by tests
//!   against 40-digit reference values).
//! - No heap and no large stack buffer: the Miller pass keeps a checkpoint
//!   of `(j_n, j_{n+1})` every `BLOCK = 64` orders, and the summation
//!   regenerates each block of `j_n` from its checkpoint (about 1.5 KiB of
//!   stack). The cost is linear in `ka`: about `4·n_max` recurrence steps
//!   and `2·n_max` complex divisions.
//! - Outside `[10⁻³, 2000]` in `ka` the closed-form limits are used; their
//!   errors are documented on [`backscatter_efficiency`].

use core::f64::consts::PI;

/// Below this `ka` the Rayleigh term `9(ka)⁴` replaces the series.
pub(crate) const RAYLEIGH_KA: f64 = 1e-3;
/// Above this `ka` the optical limit `σ = πa²` replaces the series.
pub(crate) const OPTICAL_KA: f64 = 2000.0;
/// Orders per checkpoint block of the Miller recurrence.
const BLOCK: usize = 64;
/// Enough blocks for `n_max(OPTICAL_KA) = 2107`, with margin.
const MAX_BLOCKS: usize = 40;
/// Rescaling exponent guarding the Miller recurrence against overflow.
const RESCALE_EXP: i32 = 600;

/// Normalised monostatic RCS `σ/(πa²)` of a PEC sphere as a function of
/// `x = ka` (the backscattering efficiency).
///
/// - `x < 10⁻³`: Rayleigh term `9x⁴`. The next term of the low-frequency
///   expansion is `−(5/27)x²` relative (found from the series), so the
///   relative error is below 2·10⁻⁷.
/// - `10⁻³ ≤ x ≤ 2000`: the Mie series (module docs).
/// - `x > 2000`: optical limit `1`. The series oscillates around `1`
///   (creeping waves interfering with the specular return) with a ripple
///   that decays quickly with `x`: its largest deviation from `1` is
///   1.3·10⁻¹ over `10 ≤ x ≤ 20`, 1.4·10⁻³ over `90 ≤ x ≤ 100`,
///   2.4·10⁻⁶ over `490 ≤ x ≤ 500`, 2.7·10⁻⁷ over `990 ≤ x ≤ 1000` and
///   6.3·10⁻⁸ over `1990 ≤ x ≤ 2000`. The fallback's relative error is
///   therefore below 10⁻⁷ (and shrinking) for every `x > 2000`.
///
/// Returns NaN for a NaN or negative `x`, and `0` for `x = 0`.
///
/// # Examples
/// ```
/// use beatsim::rcs::sphere_backscatter_efficiency;
/// // The first resonance peak near ka = 1.
/// let e = sphere_backscatter_efficiency(1.0);
/// assert!((e - 3.6376).abs() < 1e-4);
/// ```
pub fn backscatter_efficiency(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        f64::NAN
    } else if x < RAYLEIGH_KA {
        let x2 = x * x;
        9.0 * x2 * x2
    } else if x > OPTICAL_KA {
        1.0
    } else {
        let n_max = truncation_order(x);
        let (re, im) = mie_sum(x, n_max, miller_start(n_max));
        (re * re + im * im) / (x * x)
    }
}

/// Monostatic RCS of a PEC sphere in m²: `πa²` times the efficiency.
pub(crate) fn sphere_rcs_m2(radius_m: f64, wavelength_m: f64) -> f64 {
    let x = 2.0 * PI * radius_m / wavelength_m;
    PI * radius_m * radius_m * backscatter_efficiency(x)
}

/// Truncation order `⌈x + 8x^{1/3} + 6⌉` (see the module docs).
pub(crate) fn truncation_order(x: f64) -> usize {
    // x ≤ OPTICAL_KA here, so the cast cannot saturate.
    libm::ceil(x + 8.0 * libm::cbrt(x) + 6.0) as usize
}

/// Order at which the Miller recurrence starts for a series of `n_max`
/// terms: `n_max + 16 + ⌈√(100 n_max)⌉`. Beyond `x` the wanted solution
/// `j_n` decays on the Airy scale `x^{1/3}`; this margin is several times
/// what is needed for the start error to fall below f64 precision at
/// `n_max` (checked by a test that doubles it).
pub(crate) fn miller_start(n_max: usize) -> usize {
    n_max + 16 + libm::ceil(libm::sqrt(100.0 * n_max as f64)) as usize
}

/// `p / (p + i q)` for real `p`, `q` (not both zero), without overflow.
fn ratio(p: f64, q: f64) -> (f64, f64) {
    if libm::fabs(q) <= libm::fabs(p) {
        let r = q / p;
        let d = 1.0 + r * r;
        (1.0 / d, -r / d)
    } else {
        let r = p / q;
        let d = r * r + 1.0;
        (r * r / d, -r / d)
    }
}

/// A checkpoint of the Miller recurrence: unnormalised `J_top`, `J_{top+1}`
/// and how many rescalings had happened when it was taken.
#[derive(Clone, Copy)]
struct Checkpoint {
    j_top: f64,
    j_above: f64,
    rescales: i32,
}

/// The series sum `S(x)` as `(re, im)`, for `RAYLEIGH_KA ≤ x ≤ OPTICAL_KA`,
/// with the Miller recurrence started at order `n_start` (raised if needed
/// to cover the top checkpoint).
pub(crate) fn mie_sum(x: f64, n_max: usize, n_start: usize) -> (f64, f64) {
    let blocks = n_max / BLOCK + 1;
    if blocks > MAX_BLOCKS {
        // Unreachable for x ≤ OPTICAL_KA; answer the optical limit rather
        // than index out of bounds.
        return (x, 0.0);
    }
    let top_last = blocks * BLOCK;
    let n_start = n_start.max(top_last + 1);

    // Pass 1: Miller's downward recurrence J_{n-1} = (2n+1)/x J_n − J_{n+1}
    // from J_{n_start+1} = 0, J_{n_start} = 1, with checkpoints at the block
    // tops and rescaling by 2^-600 whenever |J| exceeds 2^600.
    let empty = Checkpoint {
        j_top: 0.0,
        j_above: 0.0,
        rescales: 0,
    };
    let mut checkpoints = [empty; MAX_BLOCKS];
    let big = libm::scalbn(1.0, RESCALE_EXP);
    let (mut above, mut cur) = (0.0_f64, 1.0_f64); // J_{n+1}, J_n
    let mut rescales = 0_i32;
    let mut n = n_start;
    loop {
        if n % BLOCK == 0 && n >= BLOCK && n <= top_last {
            if let Some(c) = checkpoints.get_mut(n / BLOCK - 1) {
                *c = Checkpoint {
                    j_top: cur,
                    j_above: above,
                    rescales,
                };
            }
        }
        if n == 0 {
            break;
        }
        let below = (2 * n + 1) as f64 / x * cur - above;
        above = cur;
        cur = below;
        n -= 1;
        if libm::fabs(cur) > big {
            cur = libm::scalbn(cur, -RESCALE_EXP);
            above = libm::scalbn(above, -RESCALE_EXP);
            rescales += 1;
        }
    }
    // Now cur = J_0, above = J_1 (both after all rescalings).
    let (s, c) = libm::sincos(x);
    let j0 = s / x;
    let j1 = s / (x * x) - c / x;
    let norm = if libm::fabs(j0) >= libm::fabs(j1) {
        j0 / cur
    } else {
        j1 / above
    };

    // Pass 2: ascending sum with y_n by upward recurrence and j_n
    // regenerated block by block from the normalised checkpoints.
    let mut buf = [0.0_f64; BLOCK];
    let mut y_prev = -c / x; // y_0
    let mut y = -c / (x * x) - s / x; // y_1
    let mut j_prev = j0;
    let (mut sum_re, mut sum_im) = (0.0, 0.0);
    for n in 1..=n_max {
        if n == 1 || n % BLOCK == 0 {
            let k = n / BLOCK;
            let Some(cp) = checkpoints.get(k) else {
                return (x, 0.0);
            };
            let scale = |v: f64| libm::scalbn(v, -RESCALE_EXP * (rescales - cp.rescales)) * norm;
            // j_{m+1}, j_m, starting at m = top = (k+1)·BLOCK.
            let (mut j_up, mut j_m) = (scale(cp.j_above), scale(cp.j_top));
            let top = (k + 1) * BLOCK;
            for m in (k * BLOCK + 1..=top).rev() {
                let below = (2 * m + 1) as f64 / x * j_m - j_up;
                j_up = j_m;
                j_m = below;
                if let Some(slot) = buf.get_mut(m - 1 - k * BLOCK) {
                    *slot = below;
                }
            }
        }
        let j = buf.get(n % BLOCK).copied().unwrap_or(0.0);
        let nf = n as f64;
        let (a_re, a_im) = ratio(j, y);
        let (b_re, b_im) = ratio(x * j_prev - nf * j, x * y_prev - nf * y);
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        let w = sign * (2.0 * nf + 1.0);
        sum_re += w * (a_re - b_re);
        sum_im += w * (a_im - b_im);
        let y_next = (2.0 * nf + 1.0) / x * y - y_prev;
        y_prev = y;
        y = y_next;
        j_prev = j;
    }
    (sum_re, sum_im)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;

    fn rel(a: f64, b: f64) -> f64 {
        libm::fabs(a - b) / libm::fabs(b)
    }

    /// Independent slow evaluation: Hankel functions from the closed form
    /// `h_n(x) = (−i)^{n+1} (e^{ix}/x) Σ_k i^k (n+k)! / (k! (n−k)! (2x)^k)`,
    /// derivatives from `[x f_n]' = (n+1) f_n − x f_{n+1}` (the other
    /// recurrence identity than the implementation's), and many more terms.
    fn slow_efficiency(x: f64) -> f64 {
        let i = Complex64::new(0.0, 1.0);
        let hankel = |n: usize| {
            let mut term = Complex64::new(1.0, 0.0);
            let mut sum = term;
            for k in 1..=n {
                let ratio = ((n + k) * (n - k + 1)) as f64 / (k as f64 * 2.0 * x);
                term = term * i * ratio;
                sum += term;
            }
            (-i).powu(n as u32 + 1) * Complex64::new(0.0, x).exp() / x * sum
        };
        let n_terms = libm::ceil(x + 15.0 * libm::cbrt(x) + 15.0) as usize;
        let mut s = Complex64::new(0.0, 0.0);
        let mut h = hankel(1);
        for n in 1..=n_terms {
            let h_next = hankel(n + 1);
            let j = h.re;
            let j_next = h_next.re;
            let nf = n as f64;
            let a = Complex64::new(j, 0.0) / h;
            let b =
                Complex64::new((nf + 1.0) * j - x * j_next, 0.0) / ((nf + 1.0) * h - h_next * x);
            let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
            s += (a - b) * (sign * (2.0 * nf + 1.0));
            h = h_next;
        }
        s.norm_sqr() / (x * x)
    }

    #[test]
    fn rayleigh_limit() {
        // σ/(πa²) → 9(ka)⁴ with a relative correction O((ka)²): at ka = 0.01
        // that is ~1e-4·O(1), so 1e-3 is a safe bound that still fails for
        // any normalisation or sign error (those are factors of order 1).
        let x = 0.01;
        assert!(rel(backscatter_efficiency(x), 9.0 * x * x * x * x) < 1e-3);
    }

    #[test]
    fn rayleigh_switch_is_continuous() {
        // At the switch the series and the Rayleigh term differ by the
        // documented (5/27)x² ≈ 1.9e-7.
        let x = RAYLEIGH_KA;
        let n = truncation_order(x);
        let (re, im) = mie_sum(x, n, miller_start(n));
        let series = (re * re + im * im) / (x * x);
        assert!(rel(series, 9.0 * x * x * x * x) < 2e-7);
        assert!(rel(backscatter_efficiency(0.999 * x), series * 0.999f64.powi(4)) < 3e-7);
    }

    #[test]
    fn first_resonance_peak_near_ka_1() {
        // The first (and highest) maximum of σ/(πa²): ≈ 3.65 near ka ≈ 1.
        let e1 = backscatter_efficiency(1.0);
        assert!((3.6..=3.7).contains(&e1), "{e1}");
        let (mut x_peak, mut e_peak) = (0.0, 0.0);
        for k in 0..=5000 {
            let x = 0.8 + 1e-4 * k as f64;
            let e = backscatter_efficiency(x);
            if e > e_peak {
                (x_peak, e_peak) = (x, e);
            }
        }
        assert!((1.0..1.06).contains(&x_peak), "{x_peak}");
        assert!((3.6..=3.7).contains(&e_peak), "{e_peak}");
    }

    #[test]
    fn matches_independent_series() {
        // Same physics, different Bessel evaluation, derivative identity and
        // truncation. The closed form loses relative accuracy in j_n for
        // n > x (it is the small real part of a large complex number), which
        // costs ~1e-11 at the smallest x here; 1e-9 leaves margin. Its
        // polynomial sum is also ill-conditioned for n ≈ x ≫ 1 (terms far
        // larger than the result), which limits this check to x ≤ 15; larger
        // x are checked against the high-precision reference below. π and 2π
        // are zeros of j_0, where the implementation normalises with j_1.
        for &x in &[0.05, 0.3, 1.0, 2.5, PI, 2.0 * PI, 7.0, 15.0] {
            let fast = backscatter_efficiency(x);
            let slow = slow_efficiency(x);
            assert!(rel(fast, slow) < 1e-9, "x = {x}: {fast} vs {slow}");
        }
    }

    #[test]
    // The reference digits are kept as computed (20 significant digits).
    #[allow(clippy::excessive_precision)]
    fn matches_high_precision_reference() {
        // 20-digit values of the same series computed with 40-digit
        // arithmetic (mpmath Bessel functions of half-integer order, series
        // run to x + 14x^{1/3} + 20). f64 round-off grows with the number
        // and size (~2n) of the alternating terms: ~1e-15 at ka ≤ 20,
        // observed ≤ 2e-13 up to ka = 2000.
        const REFERENCE: [(f64, f64, f64); 14] = [
            (0.001, 8.9999983333337504847e-12, 1e-13),
            (0.01, 8.9998333374958510673e-8, 1e-13),
            (0.1, 8.9833659715227067272e-4, 1e-13),
            (0.5, 0.52957627869631155069, 1e-13),
            (1.0, 3.6375665428517032212, 1e-13),
            (2.0, 1.0081430832473470629, 1e-13),
            (5.0, 1.1688370491183542302, 1e-13),
            (10.0, 0.9292302159512896068, 1e-13),
            (20.0, 0.96635739770036327302, 1e-13),
            // 10π, a zero of j_0 (normalisation by j_1).
            (31.41592653589793, 1.0198233257195652834, 1e-13),
            (100.0, 0.99902541524328478239, 1e-13),
            (500.0, 0.99999990215256420928, 1e-12),
            (1000.0, 1.0000002659209592448, 1e-12),
            (2000.0, 1.000000062534174759, 1e-12),
        ];
        for &(x, reference, tol) in &REFERENCE {
            let e = backscatter_efficiency(x);
            assert!(rel(e, reference) < tol, "x = {x}: {e} vs {reference}");
        }
    }

    #[test]
    fn miller_start_and_truncation_are_converged() {
        // Doubling the Miller start or adding 20x^{1/3} + 20 terms must not
        // change the sum beyond round-off (observed ≤ 2e-13 at ka = 2000).
        for &x in &[0.002, 0.7, 3.0 * PI, 37.5, 150.0, 999.0, OPTICAL_KA] {
            let n = truncation_order(x);
            let e = |n_max: usize, start: usize| {
                let (re, im) = mie_sum(x, n_max, start);
                (re * re + im * im) / (x * x)
            };
            let base = e(n, miller_start(n));
            assert!(
                rel(e(n, 2 * miller_start(n)), base) < 1e-12,
                "start, x = {x}"
            );
            let more = n + libm::ceil(20.0 * libm::cbrt(x) + 20.0) as usize;
            assert!(
                rel(e(more, miller_start(more)), base) < 1e-12,
                "terms, x = {x}"
            );
        }
    }

    #[test]
    fn optical_limit() {
        // ka = 500: within ±10 % of πa² (creeping-wave ripple), and in fact
        // within the ripple amplitude, 2.4e-6 over 490 ≤ ka ≤ 500.
        let e = backscatter_efficiency(500.0);
        assert!((0.9..=1.1).contains(&e));
        assert!(libm::fabs(e - 1.0) < 5e-6, "{e}");
        // The fallback above 2000 is within the documented 1e-7 of the
        // series just below it.
        for k in 0..=1000 {
            let x = 1990.0 + 0.01 * k as f64;
            let e = backscatter_efficiency(x);
            assert!(libm::fabs(e - 1.0) < 1e-7, "x = {x}: {e}");
        }
        assert_eq!(backscatter_efficiency(2000.5), 1.0);
    }

    #[test]
    fn rcs_scales_with_geometric_cross_section() {
        // Radius 1 m at λ = 1 mm: ka = 6283 → optical, σ = π m².
        assert_eq!(sphere_rcs_m2(1.0, 1e-3), PI);
        // ka = 1 exactly: a = λ/(2π).
        let a = 0.01;
        let sigma = sphere_rcs_m2(a, 2.0 * PI * a);
        assert!(rel(sigma, PI * a * a * backscatter_efficiency(1.0)) < 1e-14);
    }

    #[test]
    fn bad_arguments_do_not_panic() {
        assert!(backscatter_efficiency(f64::NAN).is_nan());
        assert!(backscatter_efficiency(-1.0).is_nan());
        assert_eq!(backscatter_efficiency(0.0), 0.0);
        assert_eq!(backscatter_efficiency(f64::INFINITY), 1.0);
    }
}
