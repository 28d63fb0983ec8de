//! Quadratic-phase tone accumulation: the hot path of beat-signal synthesis.
//!
//! Along one chirp's fast-time samples `k`, the dechirped beat signal of one
//! propagation path has a phase that is exactly a quadratic polynomial in `k`,
//! `ψ(k) = p0 + p1·k + p2·k²` turns. A 77 GHz carrier over 250 m is about
//! 1.3·10⁵ turns, far beyond what `f32` (or even the product `p1·k` in `f64`)
//! resolves, so the phase is held as **64-bit fixed point**: a `u64` in units
//! of 2⁻⁶⁴ turn, where wrapping arithmetic is arithmetic modulo one turn.
//!
//! # Recurrence
//! With the quantised coefficients, `φ_{k+1} = φ_k + d_k`,
//! `d_k = p1 + p2 (2k + 1)`, `d_{k+1} = d_k + 2 p2`, all wrapping `u64`:
//! exact modulo 2⁶⁴, i.e. `φ_k` equals [`QuadraticTone::phase_at`]`(k)` bit
//! for bit however long the record. The top 32 bits of `φ_k` give the
//! quadrant (2 bits, in integer arithmetic) and the residual
//! `r ∈ [−1/8, 1/8)` turn, converted to `f32`; then `sin/cos 2πr` as in
//! [`crate::trig`], and a complex multiply-accumulate
//! `out[k] += a·(cos + j sin)`.
//!
//! # Error budget
//! For one tone of amplitude `a` at sample index `k` (counted from the
//! tone's own origin, so `first_sample + i` for `out[i]`):
//!
//! | source | bound |
//! |---|---|
//! | fixed-point quantisation of `p0, p1, p2` (≤ 2⁻⁶⁵ turn each) | `2⁻⁶⁵ (1 + k + k²)` turn; **2.71·10⁻⁸ turn at k = 10⁶** (1.70·10⁻⁷ rad) |
//! | phase recurrence | exact (0) |
//! | truncation of `φ` to its top 32 bits | `2⁻³²` turn = 2.3·10⁻¹⁰ |
//! | rounding the residual (`|r| < 2²⁹` units) to `f32` | `2⁻²⁸` turn = 3.7·10⁻⁹ |
//! | `sin`/`cos` polynomial and its `f32` evaluation | 8·10⁻⁸ per component (asserted; 7.4·10⁻⁸ measured) |
//! | complex product `a·(c + js)` in `f32` | `√5·u·|a|`, `u = 2⁻²⁴ ≈ 6·10⁻⁸` |
//! | adding into `out[k]` | `u·(|Re| + |Im|)` of the new partial sum, per tone added |
//!
//! A phase error `δ` turn moves the unit phasor by at most `2π|δ|`, so the
//! error of `out[k]` is at most
//! `Σ_tones [ |a|·(2π(2⁻⁶⁵(1+k+k²) + 2⁻³² + 2⁻²⁸) + √2·8·10⁻⁸ + √5·u) + u·(|Re| + |Im|)(partial sum) ]`.
//! For a unit tone alone and `k ≤ 10⁶` this is below 5.3·10⁻⁷; for
//! `k ≤ 10⁴` the quantisation term is negligible (2.7·10⁻¹² turn) and the
//! bound is 3.6·10⁻⁷. The tests check exactly this expression, sample by
//! sample, against an `f64` evaluation of `ψ` with exact fractional reduction
//! of every term, on random tones, a 10⁶-sample record, phases at ±1/2 turn,
//! bin-centred rates and extreme amplitudes; the largest error seen is 0.43
//! of the bound (10⁶-sample record), and the quantisation term alone is
//! attained to within 1 % by a worst-case curvature.
//!
//! # Amplitudes and the `f32` range
//! Amplitudes are `f32`: magnitudes from about 1.2·10⁻³⁸ (smallest normal;
//! below, subnormal products lose relative precision) up to about 3.4·10³⁸
//! divided by the number of tones (beyond, the sum overflows to ∞) work with
//! the relative error above. NaN or infinite amplitudes propagate to the
//! output samples they touch.
//!
//! # Backends
//! Both backends give bit-identical results (see the [crate docs](crate)).
//! The scalar one streams each tone over `out` (two `u64` of state). The SIMD
//! one tiles 16 samples × up to 16 tones, keeps the tile in registers while
//! looping over the tones, and writes each output tile once per chunk of 16
//! tones; its per-tone lane state lives in a 4 KiB on-stack array. On the
//! Cortex-M4F, where `wide` has no vector registers, the scalar backend is
//! the one built (see `simd/mod.rs`), and it needs only a few words of stack.
//!
//! Throughput on the development machine (2-core AMD EPYC VM, ~3 GHz; 16
//! tones × 256 samples × 1024 rows, `cargo bench -p beatsim-kernels --bench
//! tone`, criterion medians): scalar 135 M path-samples/s, SIMD 446 M/s
//! (3.3×) for the default x86-64 target (SSE2); with `-C target-cpu=native`
//! (AVX2) scalar 137 M/s, SIMD 498 M/s (3.6×).

use num_complex::Complex32;

use crate::error::KernelError;
use crate::simd;

/// `2⁶⁴` as `f64`.
const TWO_POW_64: f64 = 18_446_744_073_709_551_616.0;

/// One tone: `out[k] += amplitude · exp(j·2π·(p0 + p1·k + p2·k²))`, phases in
/// turns held as 64-bit fixed point (units of 2⁻⁶⁴ turn), so the phase
/// recurrence is exact modulo one turn.
///
/// The fields are the raw fixed-point coefficients: `phase = p0·2⁶⁴`,
/// `rate = p1·2⁶⁴`, `curvature = p2·2⁶⁴`, each modulo 2⁶⁴ (a negative
/// coefficient is its two's complement). Build them with
/// [`from_turns`](Self::from_turns) unless you already have exact integers.
///
/// # Examples
/// ```
/// use beatsim_kernels::QuadraticTone;
/// use num_complex::Complex32;
///
/// let t = QuadraticTone::from_turns(0.25, -0.125, 1.0e-6, Complex32::new(1.0, 0.0));
/// assert_eq!(t.phase, 1 << 62);
/// assert_eq!(t.rate, (1u64 << 61).wrapping_neg());
/// assert_eq!(t.phase_at(1), t.phase.wrapping_add(t.rate).wrapping_add(t.curvature));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticTone {
    /// `p0` in units of 2⁻⁶⁴ turn: the phase at sample 0.
    pub phase: u64,
    /// `p1` in units of 2⁻⁶⁴ turn per sample.
    pub rate: u64,
    /// `p2` in units of 2⁻⁶⁴ turn per sample².
    pub curvature: u64,
    /// Complex amplitude `a` (any unit; the output has the same unit).
    pub amplitude: Complex32,
}

/// `x mod 1` as fixed point: the nearest multiple of 2⁻⁶⁴ turn, wrapping.
/// Error ≤ 2⁻⁶⁵ turn. Non-finite `x` gives 0.
fn turns_to_fixed(x: f64) -> u64 {
    if !x.is_finite() {
        return 0;
    }
    // Exact: x and round(x) differ by at most 1/2 (Sterbenz for |x| ≥ 1/2).
    let frac = x - libm::round(x);
    // frac·2⁶⁴ is exact (power of two); its rounding is the only error.
    let v = libm::round(frac * TWO_POW_64);
    if v >= 0.0 {
        // v ≤ 2⁶³ fits a u64; the cast is exact.
        v as u64
    } else {
        ((-v) as u64).wrapping_neg()
    }
}

impl QuadraticTone {
    /// From phases in turns (`f64`, set-up only): each coefficient reduced
    /// modulo 1 and rounded to the nearest multiple of 2⁻⁶⁴ turn (error
    /// ≤ 2⁻⁶⁵ turn per coefficient; the reduction itself is exact).
    ///
    /// Non-finite coefficients are taken as 0; use
    /// [`try_from_turns`](Self::try_from_turns) to reject them instead.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::QuadraticTone;
    /// use num_complex::Complex32;
    ///
    /// // 1.3e5 turns plus a quarter: only the fraction matters.
    /// let t = QuadraticTone::from_turns(130_000.25, 0.0, 0.0, Complex32::new(1.0, 0.0));
    /// assert_eq!(t.phase, 1 << 62);
    /// ```
    pub fn from_turns(
        phase_turns: f64,
        rate_turns_per_sample: f64,
        curvature_turns_per_sample2: f64,
        amplitude: Complex32,
    ) -> Self {
        Self {
            phase: turns_to_fixed(phase_turns),
            rate: turns_to_fixed(rate_turns_per_sample),
            curvature: turns_to_fixed(curvature_turns_per_sample2),
            amplitude,
        }
    }

    /// As [`from_turns`](Self::from_turns), but rejects NaN or infinite
    /// coefficients and amplitude components.
    ///
    /// # Errors
    /// [`KernelError::NotFinite`] naming the first offending parameter.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::{KernelError, QuadraticTone};
    /// use num_complex::Complex32;
    ///
    /// let one = Complex32::new(1.0, 0.0);
    /// assert!(QuadraticTone::try_from_turns(0.1, 0.2, 0.0, one).is_ok());
    /// assert_eq!(
    ///     QuadraticTone::try_from_turns(0.1, f64::NAN, 0.0, one),
    ///     Err(KernelError::NotFinite { parameter: "rate_turns_per_sample" })
    /// );
    /// ```
    pub fn try_from_turns(
        phase_turns: f64,
        rate_turns_per_sample: f64,
        curvature_turns_per_sample2: f64,
        amplitude: Complex32,
    ) -> Result<Self, KernelError> {
        let checks = [
            ("phase_turns", phase_turns.is_finite()),
            ("rate_turns_per_sample", rate_turns_per_sample.is_finite()),
            (
                "curvature_turns_per_sample2",
                curvature_turns_per_sample2.is_finite(),
            ),
            (
                "amplitude",
                amplitude.re.is_finite() && amplitude.im.is_finite(),
            ),
        ];
        for (parameter, ok) in checks {
            if !ok {
                return Err(KernelError::NotFinite { parameter });
            }
        }
        Ok(Self::from_turns(
            phase_turns,
            rate_turns_per_sample,
            curvature_turns_per_sample2,
            amplitude,
        ))
    }

    /// Fixed-point phase `ψ(k) = p0 + p1·k + p2·k²` at sample `k`, exact
    /// modulo one turn (2⁶⁴ units), in units of 2⁻⁶⁴ turn.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::QuadraticTone;
    /// use num_complex::Complex32;
    ///
    /// let t = QuadraticTone::from_turns(0.0, 0.0, 0.125, Complex32::new(1.0, 0.0));
    /// assert_eq!(t.phase_at(2), 1 << 63); // 4 · 1/8 = 1/2 turn
    /// assert_eq!(t.phase_at(4), 0); // 16 · 1/8 = 2 turns ≡ 0
    /// ```
    #[inline]
    pub fn phase_at(&self, k: u64) -> u64 {
        self.phase
            .wrapping_add(self.rate.wrapping_mul(k))
            .wrapping_add(self.curvature.wrapping_mul(k.wrapping_mul(k)))
    }
}

/// `out[k] += Σ_tones amplitude·e^{j2πψ(k)}`, `k = 0..out.len()`.
///
/// See the [module docs](self) for the error budget. An empty `tones` or
/// `out` leaves `out` untouched.
///
/// # Examples
/// ```
/// use beatsim_kernels::{QuadraticTone, accumulate_tones};
/// use num_complex::Complex32;
///
/// // A tone at a quarter of the sample rate, starting at phase 0.
/// let tone = QuadraticTone::from_turns(0.0, 0.25, 0.0, Complex32::new(2.0, 0.0));
/// let mut out = [Complex32::new(1.0, 0.0); 4];
/// accumulate_tones(&[tone], &mut out);
/// let want = [(3.0, 0.0), (1.0, 2.0), (-1.0, 0.0), (1.0, -2.0)];
/// for (z, (re, im)) in out.iter().zip(want) {
///     assert!((z.re - re).abs() < 1e-6 && (z.im - im).abs() < 1e-6);
/// }
/// ```
pub fn accumulate_tones(tones: &[QuadraticTone], out: &mut [Complex32]) {
    accumulate_tones_from(tones, 0, out);
}

/// `out[i] += Σ_tones amplitude·e^{j2πψ(first_sample + i)}`: the same as
/// [`accumulate_tones`] on a longer record starting at sample 0, from sample
/// `first_sample` on. A long record produced in pieces is **bit-identical** to
/// one call over the whole record.
///
/// # Examples
/// ```
/// use beatsim_kernels::{QuadraticTone, accumulate_tones, accumulate_tones_from};
/// use num_complex::Complex32;
///
/// let tone = QuadraticTone::from_turns(0.1, 0.013, 2.0e-5, Complex32::new(0.5, -0.25));
/// let zero = Complex32::new(0.0, 0.0);
/// let mut whole = [zero; 100];
/// accumulate_tones(&[tone], &mut whole);
/// let mut pieces = [zero; 100];
/// let (a, b) = pieces.split_at_mut(37);
/// accumulate_tones_from(&[tone], 0, a);
/// accumulate_tones_from(&[tone], 37, b);
/// assert_eq!(whole, pieces);
/// ```
pub fn accumulate_tones_from(tones: &[QuadraticTone], first_sample: u64, out: &mut [Complex32]) {
    simd::active::accumulate_tones_from(tones, first_sample, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_point_of_exact_binary_fractions() {
        assert_eq!(turns_to_fixed(0.0), 0);
        assert_eq!(turns_to_fixed(0.5), 1 << 63);
        assert_eq!(turns_to_fixed(-0.5), 1 << 63);
        assert_eq!(turns_to_fixed(0.75), 3 << 62);
        assert_eq!(turns_to_fixed(-0.25), 3 << 62);
        assert_eq!(turns_to_fixed(12345.0 + 0.125), 1 << 61);
        assert_eq!(turns_to_fixed(2.0_f64.powi(-64)), 1);
        assert_eq!(turns_to_fixed(-(2.0_f64.powi(-64))), u64::MAX);
        // 1.5 units rounds (half away from zero) to 2; 0.25 units to 0.
        assert_eq!(turns_to_fixed(3.0 * 2.0_f64.powi(-65)), 2);
        assert_eq!(turns_to_fixed(2.0_f64.powi(-66)), 0);
        assert_eq!(turns_to_fixed(1.0e300), 0);
        assert_eq!(turns_to_fixed(f64::NAN), 0);
        assert_eq!(turns_to_fixed(f64::NEG_INFINITY), 0);
    }

    #[test]
    fn try_from_turns_names_each_bad_parameter() {
        let one = Complex32::new(1.0, 0.0);
        let bad = |p: &'static str| Err(KernelError::NotFinite { parameter: p });
        assert_eq!(
            QuadraticTone::try_from_turns(f64::INFINITY, 0.0, 0.0, one),
            bad("phase_turns")
        );
        assert_eq!(
            QuadraticTone::try_from_turns(0.0, 0.0, f64::NAN, one),
            bad("curvature_turns_per_sample2")
        );
        assert_eq!(
            QuadraticTone::try_from_turns(0.0, 0.0, 0.0, Complex32::new(0.0, f32::NAN)),
            bad("amplitude")
        );
        assert_eq!(
            QuadraticTone::try_from_turns(0.3, 0.2, 0.1, one),
            Ok(QuadraticTone::from_turns(0.3, 0.2, 0.1, one))
        );
    }
}
