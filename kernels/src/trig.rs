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
