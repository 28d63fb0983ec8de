//! SIMD complex Gaussian transform on `wide`, bit-identical to the scalar one.

use bytemuck::cast;
use num_complex::Complex32;
use wide::{CmpGt, f32x8, i32x8};

use super::sincos_turns_i32;

const LANES: usize = 8;

#[inline(always)]
fn ln_unit(u: f32x8) -> f32x8 {
    let bits: i32x8 = cast(u);
    let e = ((bits >> 23_u32) & i32x8::splat(0xff)) - i32x8::splat(127);
    let m: f32x8 = cast((bits & i32x8::splat(0x007f_ffff)) | i32x8::splat(0x3f80_0000));
    let big = m.cmp_gt(f32x8::splat(core::f32::consts::SQRT_2));
    let m = big.blend(m * f32x8::splat(0.5), m);
    let e = e + (cast::<f32x8, i32x8>(big) & i32x8::splat(1));
    let one = f32x8::splat(1.0);
    let s = (m - one) / (m + one);
    let s2 = s * s;
    let k = |x: f32| f32x8::splat(x);
    let series = s
        * (k(2.0)
            + s2 * (k(2.0 / 3.0)
                + s2 * (k(2.0 / 5.0)
                    + s2 * (k(2.0 / 7.0) + s2 * (k(2.0 / 9.0) + s2 * k(2.0 / 11.0))))));
    e.round_float() * k(core::f32::consts::LN_2) + series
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
        let rw = i32x8::from(radius_words);
        let mant = (rw >> 9_u32) & i32x8::splat(0x007f_ffff);
        let u = (mant.round_float() + f32x8::splat(0.5)) * f32x8::splat(1.0 / 8_388_608.0);
        let r = f32x8::splat(sigma) * (-ln_unit(u)).sqrt();
        let (s, c) = sincos_turns_i32(i32x8::from(phase_words));
        let (re, im) = ((r * c).to_array(), (r * s).to_array());
        for (lane, z) in o.iter_mut().enumerate() {
            z.re += re[lane];
            z.im += im[lane];
        }
    }
    super::super::scalar::noise::add_complex_gaussian(&bits[2 * whole..], sigma, tail);
}
