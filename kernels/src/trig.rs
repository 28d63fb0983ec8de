//! Sine and cosine of an angle given in **turns** (1 turn = 2π rad).
//!
//! # Algorithm
//! 1. `x' = x − round(x)` and then `r = x' − q/4` with `q = round(4x')`; both
//!    steps are exact in `f32` (Sterbenz), so `r ∈ [−1/8, 1/8]` carries no
//!    reduction error for any finite `x`.
//! 2. `sin 2πr ≈ r·P(r²)` (degree 7) and `cos 2πr ≈ 1 + r²·Q(r²)` (degree 8),
//!    near-minimax coefficients fitted by `kernels/tools/fit_sincos.py`,
//!    evaluated in `f32` without FMA: inner terms by Estrin's scheme (short
//!    dependency chains), leading terms outside for accuracy.
//! 3. Rotation by `q` quarter turns: swap for odd `q`, sign flips by bits.
//!
//! # Accuracy
//! Maximum absolute error against `f64` `sin`/`cos` of the same `f32`
//! argument: **7.4·10⁻⁸** (sin) and **7.1·10⁻⁸** (cos), measured by the test
//! `sincos_error_dense` over 8.4·10⁶ arguments (2²² evenly spaced in
//! `[−1/2, 1/2]`, 2²¹ random, every `f32` within 4096 ulp of each octant
//! boundary, every `f32` in `±[15/128, 1/8]` where the polynomial error
//! peaks, and tiny values); the tests assert **≤ 8·10⁻⁸**, well inside the
//! `2·10⁻⁷` target. Because the reduction is exact, the same bound holds for
//! every finite `x` (as a function of the `f32` value `x`: for large `|x|`
//! the input itself is coarse, e.g. every `|x| ≥ 2²³` is an integer and gives
//! exactly `(0, 1)`).
//!
//! # Special values
//! - NaN or ±∞ in → NaN out (both components).
//! - `sincos_turns(−0.0) = (−0.0, 1.0)`; sine is odd and cosine even,
//!   bit for bit.

use crate::error::{KernelError, check_len};
use crate::simd;

/// `(sin 2πx, cos 2πx)` for an angle `x` in turns.
///
/// Max abs error 7.4·10⁻⁸ (see the [module docs](self)); NaN or ±∞ → NaN.
///
/// # Examples
/// ```
/// use beatsim_kernels::sincos_turns;
///
/// let (s, c) = sincos_turns(0.125); // 45°
/// assert!((s - core::f32::consts::FRAC_1_SQRT_2).abs() < 1e-7);
/// assert!((c - core::f32::consts::FRAC_1_SQRT_2).abs() < 1e-7);
/// assert_eq!(sincos_turns(3.0), (0.0, 1.0));
/// assert!(sincos_turns(f32::NAN).0.is_nan());
/// ```
#[inline]
pub fn sincos_turns(x: f32) -> (f32, f32) {
    simd::scalar::sincos_turns(x)
}

/// `(sin, cos)` of the 32-bit fixed-point turn `h·2⁻³²` (wrapping): the
/// quadrant comes from the integer, so the argument carries no rounding
/// beyond its 2⁻³³-turn quantisation (use it for phases reduced in f64,
/// whose f32 rounding would cost up to 2⁻²⁵ turn). Same error bound as
/// [`sincos_turns`].
///
/// # Examples
/// ```
/// use beatsim_kernels::{sincos_turns_fixed, turns_to_fixed32};
/// let (s, c) = sincos_turns_fixed(turns_to_fixed32(0.25));
/// assert!((s - 1.0).abs() < 1e-7 && c.abs() < 1e-7);
/// ```
#[inline]
pub fn sincos_turns_fixed(h: u32) -> (f32, f32) {
    simd::scalar::sincos_turns_u32(h)
}

/// A phase in turns as a 32-bit fixed-point turn (modulo one turn, rounded
/// to the nearest 2⁻³²); non-finite input gives 0.
#[inline]
pub fn turns_to_fixed32(turns: f64) -> u32 {
    if !turns.is_finite() {
        return 0;
    }
    // Round to nearest by the 2⁵² + 2⁵¹ addition (exact for |x| < 2⁵¹).
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let whole = if libm::fabs(turns) < 2_251_799_813_685_248.0 {
        (turns + MAGIC) - MAGIC
    } else {
        libm::round(turns)
    };
    let scaled = (turns - whole) * 4_294_967_296.0;
    ((scaled + MAGIC) - MAGIC) as i64 as u32
}

/// Slice form of [`sincos_turns`]: `sin[i], cos[i] = sincos_turns(x[i])`,
/// through the active SIMD backend (bit-identical to the scalar function).
///
/// # Errors
/// [`KernelError::LengthMismatch`] if `sin` or `cos` is not as long as `x`
/// (nothing is written then).
///
/// # Examples
/// ```
/// use beatsim_kernels::sincos_turns_slice;
///
/// let x = [0.0, 0.25, -0.25, 0.5];
/// let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
/// sincos_turns_slice(&x, &mut s, &mut c)?;
/// let want_s = [0.0, 1.0, -1.0, 0.0];
/// let want_c = [1.0, 0.0, 0.0, -1.0];
/// for i in 0..4 {
///     assert!((s[i] - want_s[i]).abs() < 1e-7 && (c[i] - want_c[i]).abs() < 1e-7);
/// }
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
pub fn sincos_turns_slice(x: &[f32], sin: &mut [f32], cos: &mut [f32]) -> Result<(), KernelError> {
    check_len(x.len(), sin.len())?;
    check_len(x.len(), cos.len())?;
    simd::active::sincos_turns_slice(x, sin, cos);
    Ok(())
}
