//! Scalar complex Gaussian transform (the reference for the SIMD one).

use num_complex::Complex32;

use super::sincos_turns_u32;

/// √2 as f32.
const SQRT_2: f32 = core::f32::consts::SQRT_2;
/// ln 2 as f32.
const LN_2: f32 = core::f32::consts::LN_2;

/// `ln u` for `u` in `(0, 1]` (positive normal `f32`).
#[inline(always)]
pub(crate) fn ln_unit(u: f32) -> f32 {
    let bits = u.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    if m > SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let series = s
        * (2.0
            + s2 * (2.0 / 3.0
                + s2 * (2.0 / 5.0 + s2 * (2.0 / 7.0 + s2 * (2.0 / 9.0 + s2 * (2.0 / 11.0))))));
    e as f32 * LN_2 + series
}

/// The uniform `u ∈ (0, 1)` of a 32-bit word.
#[inline(always)]
pub(crate) fn unit_from_bits(w: u32) -> f32 {
    // ⌊w/2⁹⌋ + ½ is exact in f32 (24 significant bits), and so is the scaling.
    ((w >> 9) as f32 + 0.5) * (1.0 / 8_388_608.0)
}

/// See [`crate::noise::add_complex_gaussian`]; lengths already checked.
pub fn add_complex_gaussian(bits: &[u32], sigma: f32, out: &mut [Complex32]) {
    for (o, w) in out.iter_mut().zip(bits.chunks_exact(2)) {
        let r = sigma * libm::sqrtf(-ln_unit(unit_from_bits(w[0])));
        let (s, c) = sincos_turns_u32(w[1]);
        o.re += r * c;
        o.im += r * s;
    }
}
