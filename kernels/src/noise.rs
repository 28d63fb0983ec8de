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
//! (linear), and the transform takes the radius from the top 23 bits and
//! uses the low bits of the phase word only at 2⁻³² turn.
//!
//! `ln` uses the exponent bits and a degree-7 polynomial `ln(1+f) ≈ f·P(f)`
//! on the mantissa reduced to `[√½, √2)` (relative error 2.7·10⁻⁷ in f32; no
//! division).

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
    /// [`add_complex_gaussian_lanes`] would draw them: `[radius, phase]`,
    /// lane `i` → sample `i` (for callers that split blocks across calls).
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::noise::NoiseLanes;
    /// let mut a = NoiseLanes::from_seed_words([3; 32]);
    /// let [radius, phase] = a.next_block_words();
    /// assert_ne!(radius, phase);
    /// ```
    pub fn next_block_words(&mut self) -> [[u32; 8]; 2] {
        let radius = crate::simd::scalar::noise::xoshiro_step(&mut self.state);
        let phase = crate::simd::scalar::noise::xoshiro_step(&mut self.state);
        [radius, phase]
    }
}

/// `out[i] += σ·√(−ln u_i)·e^{j2πh_i}` with the words drawn from `lanes`:
/// per block of 8 samples one step of the eight generators gives the radius
/// words (lane `i` → sample `i`), the next the phase words; a last partial
/// block uses the first lanes of its two steps. See the
/// [module docs](self).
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
