//! SIMD complex Gaussian transform on 8-lane vectors, bit-identical to the
//! scalar one.

use super::lanes::{f32x8, i32x8, u32x8};
use bytemuck::cast;
use num_complex::Complex32;

use crate::simd::scalar::noise::{
    COS_COEFFS, LN_EXPONENT_BIAS, LN_OFFSET, NEG_LN_2, NEG_LN_COEFFS, SAMPLE_LANE, SIGN,
    SIN_COEFFS, SQRT_HALF_BITS,
};

const LANES: usize = 8;

/// Lane-wise [`crate::simd::scalar::noise::neg_ln_unit`].
#[inline(always)]
fn neg_ln_unit(w: u32x8) -> f32x8 {
    let v: i32x8 = cast((w >> 8_u32) | u32x8::splat(1));
    let ix = cast::<f32x8, i32x8>(v.round_float()) + i32x8::splat(LN_OFFSET as i32);
    let k = (ix >> 23_u32) - i32x8::splat(LN_EXPONENT_BIAS);
    let m: f32x8 = cast((ix & i32x8::splat(0x007f_ffff)) + i32x8::splat(SQRT_HALF_BITS as i32));
    let f = m - f32x8::splat(1.0);
    let c = NEG_LN_COEFFS.map(f32x8::splat);
    let q = c[0] + f * (c[1] + f * (c[2] + f * (c[3] + f * (c[4] + f * (c[5] + f * c[6])))));
    k.round_float() * f32x8::splat(NEG_LN_2) + f * q
}

/// Lane-wise [`crate::simd::scalar::noise::phasor`].
#[inline(always)]
fn phasor(w: u32x8) -> (f32x8, f32x8) {
    let x: f32x8 = cast(((w << 2_u32) >> 9_u32) | u32x8::splat(0x3f80_0000));
    let x = x - f32x8::splat(1.5);
    let x2 = x * x;
    let [s0, s1, s2] = SIN_COEFFS.map(f32x8::splat);
    let [c0, c1, c2, c3] = COS_COEFFS.map(f32x8::splat);
    let s = x * (s0 + x2 * (s1 + x2 * s2));
    let c = c0 + x2 * (c1 + x2 * (c2 + x2 * c3));
    let sign = u32x8::splat(SIGN);
    let cos: f32x8 = cast(cast::<f32x8, u32x8>(c - s) ^ (w & sign));
    let sin: f32x8 = cast(cast::<f32x8, u32x8>(c + s) ^ ((w << 1_u32) & sign));
    (cos, sin)
}

/// `σ·√(−ln u)·e^{jφ}` for 8 radius and phase words.
#[inline(always)]
fn transform(radius_words: u32x8, phase_words: u32x8, sigma: f32) -> (f32x8, f32x8) {
    let r = f32x8::splat(sigma) * neg_ln_unit(radius_words).sqrt();
    let (cos, sin) = phasor(phase_words);
    (r * cos, r * sin)
}

/// The 16 interleaved floats of lanes `(re, im)` in sample order
/// [`SAMPLE_LANE`]: the interleave stays inside 128-bit halves.
#[inline(always)]
fn interleave(re: f32x8, im: f32x8) -> [f32; 2 * LANES] {
    let (re, im) = (re.to_array(), im.to_array());
    core::array::from_fn(|i| {
        let lane = SAMPLE_LANE[i / 2];
        if i % 2 == 0 { re[lane] } else { im[lane] }
    })
}

/// Adds 8 lanes to 8 outputs (fixed length: in-half unpacks).
#[inline(always)]
fn add_lanes(re: f32x8, im: f32x8, out: &mut [Complex32; LANES]) {
    let add: &mut [f32; 2 * LANES] = bytemuck::cast_mut(out);
    let v = interleave(re, im);
    for (o, x) in add.iter_mut().zip(v) {
        *o += x;
    }
}

/// `rotl(x, k)` on 32-bit lanes.
#[inline(always)]
fn rotl<const K: u32>(x: u32x8) -> u32x8 {
    (x << K) | (x >> (32 - K))
}

/// Eight xoshiro128+ lanes in vectors.
#[derive(Clone, Copy)]
struct Lanes([u32x8; 4]);

impl Lanes {
    #[inline(always)]
    fn load(state: &[[u32; 8]; 4]) -> Self {
        Lanes(state.map(u32x8::from))
    }

    #[inline(always)]
    fn store(self, state: &mut [[u32; 8]; 4]) {
        for (dst, v) in state.iter_mut().zip(self.0) {
            *dst = v.to_array();
        }
    }

    #[inline(always)]
    fn step(&mut self) -> u32x8 {
        let [s0, s1, s2, s3] = self.0;
        let out = s0 + s3;
        let t = s1 << 9_u32;
        let s2 = s2 ^ s0;
        let s3 = s3 ^ s1;
        let s1 = s1 ^ s2;
        let s0 = s0 ^ s3;
        let s2 = s2 ^ t;
        let s3 = rotl::<11>(s3);
        self.0 = [s0, s1, s2, s3];
        out
    }
}

/// See [`crate::noise::add_complex_gaussian_lanes`].
#[inline(always)]
pub fn add_complex_gaussian_lanes(state: &mut [[u32; 8]; 4], sigma: f32, out: &mut [Complex32]) {
    let mut lanes = Lanes::load(state);
    // Two blocks per pass: their transforms are independent chains (the
    // polynomials are latency-bound), so the core overlaps them; the words
    // are drawn in the same order as block by block.
    let mut pairs = out.chunks_exact_mut(2 * LANES);
    for pair in &mut pairs {
        let (radius_a, phase_a) = (lanes.step(), lanes.step());
        let (radius_b, phase_b) = (lanes.step(), lanes.step());
        let (re_a, im_a) = transform(radius_a, phase_a, sigma);
        let (re_b, im_b) = transform(radius_b, phase_b, sigma);
        let (a, b) = pair.split_at_mut(LANES);
        if let (Ok(a), Ok(b)) = (
            <&mut [Complex32; LANES]>::try_from(a),
            <&mut [Complex32; LANES]>::try_from(b),
        ) {
            add_lanes(re_a, im_a, a);
            add_lanes(re_b, im_b, b);
        }
    }
    let mut blocks = pairs.into_remainder().chunks_exact_mut(LANES);
    for block in &mut blocks {
        let radius = lanes.step();
        let phase = lanes.step();
        let (re, im) = transform(radius, phase, sigma);
        // chunks_exact: the block has LANES elements.
        if let Ok(block) = <&mut [Complex32; LANES]>::try_from(block) {
            add_lanes(re, im, block);
        }
    }
    let tail = blocks.into_remainder();
    if !tail.is_empty() {
        let radius = lanes.step();
        let phase = lanes.step();
        let (re, im) = transform(radius, phase, sigma);
        let v = interleave(re, im);
        for (z, x) in tail.iter_mut().zip(v.chunks_exact(2)) {
            z.re += x[0];
            z.im += x[1];
        }
    }
    lanes.store(state);
}

/// See [`crate::noise::add_complex_gaussian`]; lengths already checked.
#[inline(always)]
pub fn add_complex_gaussian(bits: &[u32], sigma: f32, out: &mut [Complex32]) {
    let whole = out.len() / LANES * LANES;
    let (head, tail) = out.split_at_mut(whole);
    for (o, w) in head
        .chunks_exact_mut(LANES)
        .zip(bits.chunks_exact(2 * LANES))
    {
        // Lane `SAMPLE_LANE[i]` carries sample `i` (the map is an involution).
        let radius: [u32; LANES] = core::array::from_fn(|l| w[2 * SAMPLE_LANE[l]]);
        let phase: [u32; LANES] = core::array::from_fn(|l| w[2 * SAMPLE_LANE[l] + 1]);
        let (re, im) = transform(u32x8::from(radius), u32x8::from(phase), sigma);
        if let Ok(o) = <&mut [Complex32; LANES]>::try_from(o) {
            add_lanes(re, im, o);
        }
    }
    crate::simd::scalar::noise::add_complex_gaussian(&bits[2 * whole..], sigma, tail);
}
