//! Complex Gaussian noise from uniform random bits: the vectorized
//! transform behind the thermal-noise generator.
//!
//! Two random 32-bit words make one circular complex Gaussian sample by the
//! polar Box–Muller transform, `z = σ·√(−ln u)·e^{jφ}`:
//! - **radius**: `u = (⌊w₁/2⁸⌋ | 1)/2²⁴ ∈ (0, 1)` from the top 24 bits of
//!   the first word (an odd 24-bit integer, exact in f32; the scale 2⁻²⁴
//!   goes into the exponent of the logarithm);
//! - **phase**: bits 7…29 of the second word give `x ∈ [−½, ½)` and
//!   `φ₀ = π/4·(1 + 2x) ∈ [0, π/2)`; bit 31 flips the sign of `cos φ`,
//!   bit 30 that of `sin φ`. A uniform `φ₀` reflected into a uniformly
//!   chosen quadrant is uniform on the circle, and no quadrant logic or
//!   swap is needed: with `θ = πx/2 ∈ [−π/4, π/4)`,
//!   `cos φ₀ = (cos θ − sin θ)/√2` and `sin φ₀ = (cos θ + sin θ)/√2`, two
//!   short polynomials with the `1/√2` folded into their coefficients.
//!
//! Then `|z|²/σ²` is exponential with mean 1 (so `E|z|² = σ²`,
//! `E[Re²] = σ²/2`) and the phase is uniform (to 2⁻²⁵ turn); the 24-bit
//! `u` truncates the tail at `|z|² = σ²·ln 2²⁴ = 16.6·σ²`, a missing
//! probability of 2⁻²⁴ ≈ 6·10⁻⁸.
//!
//! **Accuracy** against the same transform in f64, per sample: at most
//! 1.5·10⁻⁶·|z| (the largest over all 2²⁴ radius and 2²⁵ phase values is
//! 1.11·10⁻⁶). `−ln u` uses the exponent bits and a degree-6 polynomial
//! `−ln(1+f) ≈ f·Q(f)` on the mantissa folded onto `[√½, √2)` by an integer
//! offset (relative error 1.1·10⁻⁶, halved by the square root; no division,
//! no compare); `cos θ`, `sin θ` are degree-6 and degree-5 polynomials
//! (absolute errors 2·10⁻⁸ and 4·10⁻⁷). Noise needs no more: these errors
//! are 10⁻⁶ of one deviate, far below a 16-bit ADC's quantization, and
//! shift tail probabilities by ~10⁻⁶ of themselves.
//!
//! `√` is IEEE; no FMA, so the SIMD backend is bit-identical to the scalar
//! one.
//!
//! [`add_complex_gaussian`] takes the words from a generator of the
//! caller's choice; [`add_complex_gaussian_lanes`] draws them itself from
//! [`NoiseLanes`], eight xoshiro128+ generators stepped side by side in one
//! vector (two steps per 8 samples: radius words, then phase words), seeded
//! by the caller (the core seeds them from ChaCha8, `rand_chacha`). Both
//! are deterministic and allocation-free. xoshiro128+ (Blackman and Vigna)
//! is their generator for floating-point use: only its lowest bits are weak
//! (linear), and the transform uses the top 24 bits of the radius word and
//! bits 7…31 of the phase word.
//!
//! Within a block of 8 samples, sample position `i` takes the words of
//! generator `[0, 1, 4, 5, 2, 3, 6, 7][i]`: the SIMD kernel interleaves real
//! and imaginary parts inside the 128-bit halves of its vectors, without a
//! cross-half shuffle.

use num_complex::Complex32;

use crate::error::KernelError;
use crate::simd::active;

/// `out[i] += σ·√(−ln u_i)·e^{jφ_i}` from `bits[2i]` (radius) and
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
/// // u ≈ ½; phase bits 7…29 at ½ (φ₀ = π/4), then the cosine's sign flipped.
/// let bits = [0x8000_0000_u32, 0x2000_0000, 0x8000_0000, 0xa000_0000];
/// let mut out = [Complex32::new(0.0, 0.0); 2];
/// add_complex_gaussian(&bits, 1.0, &mut out).unwrap();
/// let a = (2.0_f32.ln()).sqrt() * core::f32::consts::FRAC_1_SQRT_2; // √(−ln ½)/√2
/// assert!((out[0].re - a).abs() < 1e-5 && (out[0].im - a).abs() < 1e-5);
/// assert!((out[1].re + a).abs() < 1e-5 && (out[1].im - a).abs() < 1e-5);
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

/// Eight xoshiro128+ generators (Blackman and Vigna), one per SIMD lane:
/// 128 bits of state each, period 2¹²⁸ − 1, stepped together.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NoiseLanes {
    state: [[u32; 8]; 4],
}

impl NoiseLanes {
    /// Lane `i` takes words `4i … 4i + 3` as its state; an all-zero lane
    /// state (the one xoshiro cannot leave) is replaced by `[1, 0, 0, 0]`.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::noise::NoiseLanes;
    /// let a = NoiseLanes::from_seed_words([7; 32]);
    /// assert_eq!(a, NoiseLanes::from_seed_words([7; 32]));
    /// ```
    pub fn from_seed_words(words: [u32; 32]) -> Self {
        let mut state = [[0u32; 8]; 4];
        for lane in 0..8 {
            for (j, s) in state.iter_mut().enumerate() {
                s[lane] = words[4 * lane + j];
            }
            if (0..4).all(|j| state[j][lane] == 0) {
                state[0][lane] = 1;
            }
        }
        NoiseLanes { state }
    }

    /// The words of the next block of 8 samples, as
    /// [`add_complex_gaussian_lanes`] would draw them: `[radius, phase]` in
    /// sample order (element `i` for sample position `i`, already taken from
    /// its generator as in the [module docs](self)), for callers that split
    /// blocks across calls.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::noise::NoiseLanes;
    /// let mut a = NoiseLanes::from_seed_words([3; 32]);
    /// let [radius, phase] = a.next_block_words();
    /// assert_ne!(radius, phase);
    /// ```
    pub fn next_block_words(&mut self) -> [[u32; 8]; 2] {
        crate::simd::scalar::noise::block_words(&mut self.state)
    }
}

/// `out[i] += σ·√(−ln u_i)·e^{jφ_i}` with the words drawn from `lanes`:
/// per block of 8 samples one step of the eight generators gives the radius
/// words, the next the phase words (sample position `i` takes generator
/// `[0, 1, 4, 5, 2, 3, 6, 7][i]`); a last partial block uses the first
/// positions of its two steps. See the [module docs](self).
///
/// # Errors
/// [`KernelError::NotFinite`] for a non-finite `sigma`.
///
/// # Examples
/// ```
/// use beatsim_kernels::noise::{NoiseLanes, add_complex_gaussian_lanes};
/// use num_complex::Complex32;
/// let mut lanes = NoiseLanes::from_seed_words([1; 32]);
/// let mut out = [Complex32::new(0.0, 0.0); 20];
/// add_complex_gaussian_lanes(&mut lanes, 1.0, &mut out).unwrap();
/// assert!(out.iter().all(|z| z.re.is_finite() && z.norm() < 4.1));
/// ```
pub fn add_complex_gaussian_lanes(
    lanes: &mut NoiseLanes,
    sigma: f32,
    out: &mut [Complex32],
) -> Result<(), KernelError> {
    if !sigma.is_finite() {
        return Err(KernelError::NotFinite { parameter: "sigma" });
    }
    active::noise::add_complex_gaussian_lanes(&mut lanes.state, sigma, out);
    Ok(())
}
