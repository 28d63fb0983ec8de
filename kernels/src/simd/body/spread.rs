//! Spreading kernels on `f32x8`: 8 cells per Horner vector, 4 complex
//! values of a cell's group per spreading vector; the scalar operations in
//! the same order, so bit-identical to [`crate::simd::scalar::spread`].

use super::lanes::f32x8;
use num_complex::Complex32;

use crate::spread::{MAX_WIDTH, PlanarShape};

use super::load8 as load;

/// See [`crate::simd::scalar::spread::horner`].
#[inline(always)]
pub fn horner(coefficients: &[[f32; MAX_WIDTH]], width: usize, s: f32, out: &mut [f32; MAX_WIDTH]) {
    let Some((top, rest)) = coefficients.split_last() else {
        return;
    };
    let sv = f32x8::splat(s);
    for (half, o) in out.chunks_exact_mut(8).enumerate().take(width.div_ceil(8)) {
        let lanes = half * 8..half * 8 + 8;
        let mut acc = load(&top[lanes.clone()]);
        for c in rest.iter().rev() {
            acc = acc * sv + load(&c[lanes.clone()]);
        }
        o.copy_from_slice(&acc.to_array());
    }
    // Lanes past the width hold zero coefficients, hence zero weights, as
    // the scalar version leaves them.
}

/// See [`crate::simd::scalar::spread::horner_pair`]: both chains in one
/// loop, sharing the coefficient loads.
#[inline(always)]
pub fn horner_pair(
    coefficients: &[[f32; MAX_WIDTH]],
    width: usize,
    (s_a, s_b): (f32, f32),
    (out_a, out_b): (&mut [f32; MAX_WIDTH], &mut [f32; MAX_WIDTH]),
) {
    let Some((top, rest)) = coefficients.split_last() else {
        return;
    };
    let (sa, sb) = (f32x8::splat(s_a), f32x8::splat(s_b));
    let halves = out_a.chunks_exact_mut(8).zip(out_b.chunks_exact_mut(8));
    for (half, (oa, ob)) in halves.enumerate().take(width.div_ceil(8)) {
        let lanes = half * 8..half * 8 + 8;
        let mut acc_a = load(&top[lanes.clone()]);
        let mut acc_b = acc_a;
        for c in rest.iter().rev() {
            let c = load(&c[lanes.clone()]);
            acc_a = acc_a * sa + c;
            acc_b = acc_b * sb + c;
        }
        oa.copy_from_slice(&acc_a.to_array());
        ob.copy_from_slice(&acc_b.to_array());
    }
}

/// See [`crate::simd::scalar::spread::horner_batch`]: eight offsets per
/// vector, the same operations per lane.
#[inline(always)]
pub fn horner_batch(coefficients: &[[f32; MAX_WIDTH]], width: usize, out: &mut [f32]) {
    let Some((top, rest)) = coefficients.split_last() else {
        return;
    };
    let n = out.len() / width;
    let full = n / 8 * 8;
    for i in (0..full).step_by(8) {
        let s = load(&out[i..i + 8]);
        for c in (0..width).rev() {
            let mut acc = f32x8::splat(top[c]);
            for q in rest.iter().rev() {
                acc = acc * s + f32x8::splat(q[c]);
            }
            out[c * n + i..c * n + i + 8].copy_from_slice(&acc.to_array());
        }
    }
    for i in full..n {
        let s = out[i];
        for c in (0..width).rev() {
            let mut acc = top[c];
            for q in rest.iter().rev() {
                acc = acc * s + q[c];
            }
            out[c * n + i] = acc;
        }
    }
}

/// See [`crate::spread::spread_point_planar`]: four cells (one complex pair
/// of weights per cell) per vector, the scalar operations per lane.
#[inline(always)]
pub fn spread_point_planar(
    grid: &mut [f32],
    shape: PlanarShape,
    row0: usize,
    col0: usize,
    row_weights: &[f32],
    col_weights: &[f32],
    strengths: &[Complex32],
) {
    let plane_len = shape.stride * 2;
    let w = col_weights.len();
    let full = w / 4 * 4;
    // The column weights doubled for (re, im), four cells per vector.
    let mut doubled = [f32x8::ZERO; MAX_WIDTH / 4];
    for (v, cells) in doubled.iter_mut().zip(col_weights[..full].chunks_exact(4)) {
        *v = f32x8::new([
            cells[0], cells[0], cells[1], cells[1], cells[2], cells[2], cells[3], cells[3],
        ]);
    }
    for (u, &wu) in row_weights.iter().enumerate() {
        let mut row = row0 + u;
        if row >= shape.rows {
            row -= shape.rows;
        }
        for (g, s) in strengths.iter().enumerate() {
            let base = (row * shape.planes + g) * plane_len + col0 * 2;
            let cells = &mut grid[base..base + w * 2];
            let (re, im) = (s.re * wu, s.im * wu);
            let pattern = f32x8::new([re, im, re, im, re, im, re, im]);
            let (head, tail) = cells.split_at_mut(full * 2);
            for (c, wv) in head.chunks_exact_mut(8).zip(&doubled) {
                let r = load(c) + pattern * *wv;
                c.copy_from_slice(&r.to_array());
            }
            for (c, &wv) in tail.chunks_exact_mut(2).zip(&col_weights[full..]) {
                c[0] += re * wv;
                c[1] += im * wv;
            }
        }
    }
}
