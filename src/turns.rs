//! Reduction of phases given in turns.

/// `2⁵² + 2⁵¹`: adding and subtracting it rounds an f64 of magnitude below
/// 2⁵¹ to the nearest integer (ties to even) in two exact-rounding steps.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// Fractional part `x − round(x)` of a phase in turns, in `[−½, ½]`.
///
/// Exact: the rounding is done by the magic-number addition for
/// `|x| < 2⁵¹` (fast, no libm call) and by `libm::round` beyond; NaN and
/// infinities give NaN.
#[inline]
pub(crate) fn frac(x: f64) -> f64 {
    if libm::fabs(x) < 2_251_799_813_685_248.0 {
        x - ((x + ROUND_MAGIC) - ROUND_MAGIC)
    } else {
        x - libm::round(x)
    }
}

/// [`frac`] for `|x| < 2⁵¹` only, without the branch (vectorizes); larger
/// or non-finite `x` gives a wrong value, so callers check the range.
#[inline(always)]
#[cfg_attr(not(feature = "std"), allow(dead_code))]
pub(crate) fn frac_small(x: f64) -> f64 {
    x - ((x + ROUND_MAGIC) - ROUND_MAGIC)
}

/// Largest `|x|` for which [`frac_small`] equals [`frac`].
#[cfg_attr(not(feature = "std"), allow(dead_code))]
pub(crate) const FRAC_SMALL_LIMIT: f64 = 2_251_799_813_685_248.0;

/// `(sin 2πx, cos 2πx)` in f64 to a few ulps for any finite `x` (turns):
/// exact reduction to `[−⅛, ⅛]` turn ([`frac`] and a quadrant), then odd and
/// even Taylor polynomials through `z¹⁵` and `z¹⁶` (truncation below
/// 5·10⁻¹⁷ on `|z| ≤ π/4`). Non-finite `x` gives NaN.
#[inline]
#[allow(dead_code)] // used by the NUFFT strengths (next change)
pub(crate) fn sincos_turns_f64(x: f64) -> (f64, f64) {
    let r = frac(x);
    let q = (r * 4.0 + ROUND_MAGIC) - ROUND_MAGIC;
    let z = core::f64::consts::TAU * (r - 0.25 * q);
    let z2 = z * z;
    // 1/n! for the odd (sin) and even (cos) terms.
    let s = z
        * (1.0
            + z2 * (-1.0 / 6.0
                + z2 * (1.0 / 120.0
                    + z2 * (-1.0 / 5_040.0
                        + z2 * (1.0 / 362_880.0
                            + z2 * (-1.0 / 39_916_800.0
                                + z2 * (1.0 / 6_227_020_800.0
                                    + z2 * (-1.0 / 1_307_674_368_000.0))))))));
    let c = 1.0
        + z2 * (-0.5
            + z2 * (1.0 / 24.0
                + z2 * (-1.0 / 720.0
                    + z2 * (1.0 / 40_320.0
                        + z2 * (-1.0 / 3_628_800.0
                            + z2 * (1.0 / 479_001_600.0
                                + z2 * (-1.0 / 87_178_291_200.0
                                    + z2 * (1.0 / 20_922_789_888_000.0))))))));
    match q as i64 {
        0 => (s, c),
        1 => (c, -s),
        -1 => (-c, s),
        2 | -2 => (-s, -c),
        _ => (f64::NAN, f64::NAN),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sincos_f64_matches_libm_to_a_few_ulps() {
        let mut worst: f64 = 0.0;
        let mut x = -3.0;
        while x < 3.0 {
            for y in [x, x + 1e5, x * 1e-7] {
                let (s, c) = sincos_turns_f64(y);
                let r = frac(y) * core::f64::consts::TAU;
                worst = worst
                    .max(libm::fabs(s - libm::sin(r)))
                    .max(libm::fabs(c - libm::cos(r)));
            }
            x += 0.000_731;
        }
        assert!(worst < 5e-16, "worst {worst}");
        assert!(sincos_turns_f64(0.25).1.abs() < 1e-16);
        assert!(sincos_turns_f64(f64::NAN).0.is_nan());
    }

    #[test]
    fn matches_round_on_hard_values() {
        for x in [
            0.0,
            0.5,
            -0.5,
            1.5,
            2.5,
            1e5 + 0.25,
            -1e5 - 0.75,
            1.234_567_890_123e9,
            3e15 + 0.5,
            1e300,
        ] {
            let want = x - libm::round(x);
            let got = frac(x);
            // Ties may round to even instead of away from zero: ±½ both valid.
            assert!(
                got == want || (libm::fabs(got) == 0.5 && libm::fabs(want) == 0.5),
                "{x}: {got} vs {want}"
            );
        }
        assert!(frac(f64::NAN).is_nan());
        assert!(frac(f64::INFINITY).is_nan());
    }
}
