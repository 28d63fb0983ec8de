//! Complex Gaussian noise from uniform random bits: the vectorized
//! transform behind the thermal-noise generator.
//!
//! Two random 32-bit words make one circular complex Gaussian sample by the
//! polar Box–Muller transform written in turns:
//! `z = σ·√(−ln u)·e^{j2π·h/2³²}`, with `u = (⌊w₁/2⁹⌋ + ½)/2²³ ∈ (0, 1)`
//! from the first word and the phase `h = w₂` taken as a 32-bit turn (its
//! quadrant straight from the integer, as in the tone kernel). Then
//! `|z|²/σ²` is exponential with mean 1 (so `E|z|² = σ²`, `E[Re²] = σ²/2`)
//! and the phase is uniform; the 23-bit `u` (formed exactly in f32)
//! truncates the tail at `|z|² = σ²·ln 2²⁴ = 16.6·σ²`, a missing
//! probability of 2⁻²⁴ ≈ 6·10⁻⁸.
//!
//! `ln` uses the exponent bits and the odd series of `atanh` on the mantissa
//! reduced to `[√½, √2)` (truncation < 10⁻⁹), `√` and the division are IEEE;
//! no FMA, so the SIMD backend is bit-identical to the scalar one.
//!
//! The caller supplies the words from a generator of its choice (the core
//! uses ChaCha8 from `rand_chacha`), so the kernel itself is deterministic
//! and allocation-free.

use num_complex::Complex32;

use crate::error::KernelError;
use crate::simd::active;

/// `out[i] += σ·√(−ln u_i)·e^{j2πh_i}` from `bits[2i]` (radius) and
/// `bits[2i + 1]` (phase); see the [module docs](self).
///
/// # Errors
/// [`KernelError::LengthMismatch`] unless `bits.len() == 2·out.len()`;
/// [`KernelError::NotFinite`] for a non-finite `sigma`.
///
/// # Examples
/// ```
/// use beatsim_kernels::noise::add_complex_gaussian;
/// use num_complex::Complex32;
/// let bits = [0x8000_0000_u32, 0x4000_0000]; // u ≈ ½, phase a quarter turn
/// let mut out = [Complex32::new(0.0, 0.0)];
/// add_complex_gaussian(&bits, 1.0, &mut out).unwrap();
/// let r = (2.0_f32.ln()).sqrt(); // √(−ln ½)
/// assert!(out[0].re.abs() < 1e-6 && (out[0].im - r).abs() < 1e-5);
/// ```
pub fn add_complex_gaussian(
    bits: &[u32],
    sigma: f32,
    out: &mut [Complex32],
) -> Result<(), KernelError> {
    if !sigma.is_finite() {
        return Err(KernelError::NotFinite { parameter: "sigma" });
    }
    if bits.len() != 2 * out.len() {
        return Err(KernelError::LengthMismatch {
            expected: 2 * out.len(),
            actual: bits.len(),
        });
    }
    active::noise::add_complex_gaussian(bits, sigma, out);
    Ok(())
}
