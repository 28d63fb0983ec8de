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

#[cfg(test)]
mod tests {
    use super::*;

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
