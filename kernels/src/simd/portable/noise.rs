//! SIMD complex Gaussian transform on `wide`, bit-identical to the scalar one.

use bytemuck::cast;
use num_complex::Complex32;
use wide::{CmpGt, f32x8, i32x8, u32x8};

use super::sincos_turns_i32;
use crate::simd::scalar::noise::LN_COEFFS;

const LANES: usize = 8;

#[inline(always)]
fn ln_unit(u: f32x8) -> f32x8 {
    let bits: i32x8 = cast(u);
    let e = ((bits >> 23_u32) & i32x8::splat(0xff)) - i32x8::splat(127);
    let m: f32x8 = cast((bits & i32x8::splat(0x007f_ffff)) | i32x8::splat(0x3f80_0000));
    let big = m.cmp_gt(f32x8::splat(core::f32::consts::SQRT_2));
    let m = big.blend(m * f32x8::splat(0.5), m);
    let e = e + (cast::<f32x8, i32x8>(big) & i32x8::splat(1));
    let f = m - f32x8::splat(1.0);
    let c = LN_COEFFS.map(f32x8::splat);
    let p = c[0]
        + f * (c[1] + f * (c[2] + f * (c[3] + f * (c[4] + f * (c[5] + f * (c[6] + f * c[7]))))));
    e.round_float() * f32x8::splat(core::f32::consts::LN_2) + f * p
}

/// `σ·√(−ln u)·e^{j2πh}` for 8 radius and phase words (lane-wise
/// [`super::super::scalar::noise`]).
#[inline(always)]
fn transform(radius_words: i32x8, phase_words: i32x8, sigma: f32) -> (f32x8, f32x8) {
    let mant = (radius_words >> 9_u32) & i32x8::splat(0x007f_ffff);
    let u = (mant.round_float() + f32x8::splat(0.5)) * f32x8::splat(1.0 / 8_388_608.0);
    let r = f32x8::splat(sigma) * (-ln_unit(u)).sqrt();
    let (s, c) = sincos_turns_i32(phase_words);
    (r * c, r * s)
}

/// Adds 8 lanes to 8 interleaved outputs (fixed length: vector shuffles).
#[inline(always)]
fn add_lanes(re: f32x8, im: f32x8, out: &mut [Complex32; LANES]) {
    let (re, im) = (re.to_array(), im.to_array());
    for lane in 0..LANES {
        out[lane].re += re[lane];
        out[lane].im += im[lane];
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
    fn load(state: &[[u32; 8]; 4]) -> Self {
        Lanes(state.map(u32x8::from))
    }

    fn store(self, state: &mut [[u32; 8]; 4]) {
        for (dst, v) in state.iter_mut().zip(self.0) {
            *dst = v.to_array();
        }
    }

    #[inline(always)]
    fn step(&mut self) -> i32x8 {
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
        cast(out)
    }
}

/// See [`crate::noise::add_complex_gaussian_lanes`].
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
        let (re, im) = (re.to_array(), im.to_array());
        for (lane, z) in tail.iter_mut().enumerate() {
            z.re += re[lane];
            z.im += im[lane];
        }
    }
    lanes.store(state);
}

/// See [`crate::noise::add_complex_gaussian`]; lengths already checked.
pub fn add_complex_gaussian(bits: &[u32], sigma: f32, out: &mut [Complex32]) {
    let whole = out.len() / LANES * LANES;
    let (head, tail) = out.split_at_mut(whole);
    for (o, w) in head
        .chunks_exact_mut(LANES)
        .zip(bits.chunks_exact(2 * LANES))
    {
        let radius_words: [i32; LANES] = core::array::from_fn(|i| w[2 * i] as i32);
        let phase_words: [i32; LANES] = core::array::from_fn(|i| w[2 * i + 1] as i32);
        let (re, im) = transform(i32x8::from(radius_words), i32x8::from(phase_words), sigma);
        let (re, im) = (re.to_array(), im.to_array());
        for (lane, z) in o.iter_mut().enumerate() {
            z.re += re[lane];
            z.im += im[lane];
        }
    }
    super::super::scalar::noise::add_complex_gaussian(&bits[2 * whole..], sigma, tail);
}
