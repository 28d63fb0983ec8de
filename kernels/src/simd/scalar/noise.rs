//! Scalar complex Gaussian transform (the reference for the SIMD one).

use num_complex::Complex32;

use super::sincos_turns_u32;

/// √2 as f32.
const SQRT_2: f32 = core::f32::consts::SQRT_2;
/// ln 2 as f32.
const LN_2: f32 = core::f32::consts::LN_2;

/// Coefficients of `ln(1 + f) ≈ f·P(f)` on `f ∈ [√½ − 1, √2 − 1)`
/// (reweighted least squares on Chebyshev nodes, degree 7; relative error
/// 2.7·10⁻⁷ in f32 — 1.4·10⁻⁷ in the radius, far below the 2⁻²³
/// quantization of `u`).
pub(crate) const LN_COEFFS: [f32; 8] = [
    0.999_999_94,
    -0.500_003_6,
    0.333_350_6,
    -0.249_699_09,
    0.199_001_62,
    -0.172_508_24,
    0.162_226,
    -0.101_069_41,
];

/// `ln u` for `u` in `(0, 1]` (positive normal `f32`): exponent bits plus a
/// polynomial in the mantissa reduced to `[√½, √2)` (no division).
#[inline(always)]
pub(crate) fn ln_unit(u: f32) -> f32 {
    let bits = u.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    if m > SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let f = m - 1.0;
    let c = LN_COEFFS;
    let p = c[0]
        + f * (c[1] + f * (c[2] + f * (c[3] + f * (c[4] + f * (c[5] + f * (c[6] + f * c[7]))))));
    e as f32 * LN_2 + f * p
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

/// One step of eight xoshiro128+ lanes (`state = [s0, s1, s2, s3]`, lane
/// `i` in element `i` of each): the eight output words.
#[inline(always)]
pub(crate) fn xoshiro_step(state: &mut [[u32; 8]; 4]) -> [u32; 8] {
    let mut out = [0u32; 8];
    for (lane, o) in out.iter_mut().enumerate() {
        let [s0, s1, s2, s3] = [
            state[0][lane],
            state[1][lane],
            state[2][lane],
            state[3][lane],
        ];
        *o = s0.wrapping_add(s3);
        let t = s1 << 9;
        let s2 = s2 ^ s0;
        let s3 = s3 ^ s1;
        let s1 = s1 ^ s2;
        let s0 = s0 ^ s3;
        let s2 = s2 ^ t;
        let s3 = s3.rotate_left(11);
        [
            state[0][lane],
            state[1][lane],
            state[2][lane],
            state[3][lane],
        ] = [s0, s1, s2, s3];
    }
    out
}

/// See [`crate::noise::add_complex_gaussian_lanes`].
pub fn add_complex_gaussian_lanes(state: &mut [[u32; 8]; 4], sigma: f32, out: &mut [Complex32]) {
    for block in out.chunks_mut(8) {
        let radius = xoshiro_step(state);
        let phase = xoshiro_step(state);
        for (i, o) in block.iter_mut().enumerate() {
            let r = sigma * libm::sqrtf(-ln_unit(unit_from_bits(radius[i])));
            let (s, c) = sincos_turns_u32(phase[i]);
            o.re += r * c;
            o.im += r * s;
        }
    }
}
