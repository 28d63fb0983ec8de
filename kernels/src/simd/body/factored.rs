//! SIMD factored synthesis on 8-lane `f32` vectors (fused multiply-add
//! where the backend has it).
//!
//! Work goes tile by tile (8 consecutive samples, the tiled layout's unit):
//! for each group of `RT` rows, `RT·Q` complex accumulators (two `f32x8`
//! each) stay in registers while the loop over paths streams the tile of
//! every shared vector once; after the last row group the tile of the
//! shared vectors is rotated in place if asked. `RT = 4/Q` rows keeps 8
//! accumulator vectors plus the operands within the 16 AVX registers.
//! Results agree with the scalar backend to f32 rounding (not bit for bit:
//! FMA rounds once).

use super::lanes::f32x8;
use num_complex::Complex32;

use crate::factored::{PairVectors, Shared, TILE, basis, tiled_len};

use super::{load8 as load, store8 as store};

/// Adds the 8 lanes of `(xr, xi)` to `out[k0..]`, at most `len` of them.
#[inline(always)]
fn add_out(xr: f32x8, xi: f32x8, out: &mut [Complex32]) {
    let (xr, xi) = (xr.to_array(), xi.to_array());
    for (lane, o) in out.iter_mut().enumerate() {
        o.re += xr[lane];
        o.im += xi[lane];
    }
}

/// Rotates one tile of the shared vectors: `g ← g ⊙ w`.
#[inline(always)]
fn rotate_tile(g_re: &mut [f32], g_im: &mut [f32], w_re: &[f32], w_im: &[f32]) {
    for (((gr, gi), wr), wi) in g_re
        .chunks_exact_mut(TILE)
        .zip(g_im.chunks_exact_mut(TILE))
        .zip(w_re.chunks_exact(TILE))
        .zip(w_im.chunks_exact(TILE))
    {
        let (a, b, c, d) = (load(gr), load(gi), load(wr), load(wi));
        store(a * c - b * d, gr);
        store(a * d + b * c, gi);
    }
}

/// See [`crate::factored::accumulate_taylor`]; lengths already checked.
#[inline(always)]
pub fn taylor(g: Shared<'_>, coef: &[Complex32], order: usize, out: &mut [Complex32]) {
    match order {
        1 => taylor_q::<1>(g, coef, out),
        2 => taylor_q::<2>(g, coef, out),
        3 => taylor_q::<3>(g, coef, out),
        _ => taylor_q::<4>(g, coef, out),
    }
}

#[inline(always)]
fn taylor_q<const Q: usize>(g: Shared<'_>, coef: &[Complex32], out: &mut [Complex32]) {
    let (paths, samples) = (g.paths, g.samples);
    let rows = out.len() / samples;
    let span = paths * TILE;
    for t in 0..crate::factored::tiles(samples) {
        let k0 = t * TILE;
        let lanes = TILE.min(samples - k0);
        let (gt_re, gt_im) = (
            &g.re[t * span..(t + 1) * span],
            &g.im[t * span..(t + 1) * span],
        );
        // Basis functions of the tile's lanes.
        let mut b_re = [[0.0_f32; TILE]; 4];
        let mut b_im = [[0.0_f32; TILE]; 4];
        if Q > 1 {
            for lane in 0..TILE {
                let b = basis(k0 + lane, samples, Q);
                for q in 1..Q {
                    b_re[q][lane] = b[q].re;
                    b_im[q][lane] = b[q].im;
                }
            }
        }
        let mut r0 = 0;
        while r0 < rows {
            let left = rows - r0;
            r0 += if Q == 1 && left >= 4 {
                taylor_rows::<4, Q>(
                    gt_re, gt_im, coef, rows, r0, &b_re, &b_im, samples, k0, lanes, out,
                )
            } else if Q <= 2 && left >= 2 {
                taylor_rows::<2, Q>(
                    gt_re, gt_im, coef, rows, r0, &b_re, &b_im, samples, k0, lanes, out,
                )
            } else {
                taylor_rows::<1, Q>(
                    gt_re, gt_im, coef, rows, r0, &b_re, &b_im, samples, k0, lanes, out,
                )
            };
        }
        if let Some((wr, wi)) = g.rotate_by {
            let (wr, wi) = (&wr[t * span..(t + 1) * span], &wi[t * span..(t + 1) * span]);
            rotate_tile(
                &mut g.re[t * span..(t + 1) * span],
                &mut g.im[t * span..(t + 1) * span],
                wr,
                wi,
            );
        }
    }
}

/// One tile of rows `r0..r0 + RT`; returns `RT`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn taylor_rows<const RT: usize, const Q: usize>(
    gt_re: &[f32],
    gt_im: &[f32],
    coef: &[Complex32],
    rows: usize,
    r0: usize,
    b_re: &[[f32; TILE]; 4],
    b_im: &[[f32; TILE]; 4],
    samples: usize,
    k0: usize,
    lanes: usize,
    out: &mut [Complex32],
) -> usize {
    let mut acc_re = [[f32x8::ZERO; Q]; RT];
    let mut acc_im = [[f32x8::ZERO; Q]; RT];
    for ((gr, gi), cp) in gt_re
        .chunks_exact(TILE)
        .zip(gt_im.chunks_exact(TILE))
        .zip(coef.chunks_exact(rows * Q))
    {
        let (gr, gi) = (load(gr), load(gi));
        let cs = &cp[r0 * Q..(r0 + RT) * Q];
        for rt in 0..RT {
            for q in 0..Q {
                let c = cs[rt * Q + q];
                let (cr, ci) = (f32x8::splat(c.re), f32x8::splat(c.im));
                acc_re[rt][q] = ci.mul_neg_add(gi, cr.mul_add(gr, acc_re[rt][q]));
                acc_im[rt][q] = ci.mul_add(gr, cr.mul_add(gi, acc_im[rt][q]));
            }
        }
    }
    for rt in 0..RT {
        let (mut xr, mut xi) = (acc_re[rt][0], acc_im[rt][0]);
        for q in 1..Q {
            let (br, bi) = (f32x8::from(b_re[q]), f32x8::from(b_im[q]));
            let (ar, ai) = (acc_re[rt][q], acc_im[rt][q]);
            xr += ar * br - ai * bi;
            xi += ar * bi + ai * br;
        }
        let start = (r0 + rt) * samples + k0;
        add_out(xr, xi, &mut out[start..start + lanes]);
    }
    RT
}

/// See [`crate::factored::accumulate_pairs`]; lengths already checked.
#[inline(always)]
pub fn pairs(
    g: Shared<'_>,
    e: PairVectors<'_>,
    row_pair: &[usize],
    coef: &[Complex32],
    out: &mut [Complex32],
) {
    let (paths, samples) = (g.paths, g.samples);
    let rows = out.len() / samples;
    let set = tiled_len(paths, samples);
    let span = paths * TILE;
    for t in 0..crate::factored::tiles(samples) {
        let k0 = t * TILE;
        let lanes = TILE.min(samples - k0);
        let (gt_re, gt_im) = (
            &g.re[t * span..(t + 1) * span],
            &g.im[t * span..(t + 1) * span],
        );
        let mut r0 = 0;
        while r0 < rows {
            let left = rows - r0;
            r0 += if left >= 4 {
                pair_rows::<4>(
                    gt_re,
                    gt_im,
                    e,
                    set,
                    t * span,
                    row_pair,
                    coef,
                    rows,
                    r0,
                    samples,
                    k0,
                    lanes,
                    out,
                )
            } else if left >= 2 {
                pair_rows::<2>(
                    gt_re,
                    gt_im,
                    e,
                    set,
                    t * span,
                    row_pair,
                    coef,
                    rows,
                    r0,
                    samples,
                    k0,
                    lanes,
                    out,
                )
            } else {
                pair_rows::<1>(
                    gt_re,
                    gt_im,
                    e,
                    set,
                    t * span,
                    row_pair,
                    coef,
                    rows,
                    r0,
                    samples,
                    k0,
                    lanes,
                    out,
                )
            };
        }
        if let Some((wr, wi)) = g.rotate_by {
            let (wr, wi) = (&wr[t * span..(t + 1) * span], &wi[t * span..(t + 1) * span]);
            rotate_tile(
                &mut g.re[t * span..(t + 1) * span],
                &mut g.im[t * span..(t + 1) * span],
                wr,
                wi,
            );
        }
    }
}

/// One tile of rows `r0..r0 + RT`; returns `RT`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn pair_rows<const RT: usize>(
    gt_re: &[f32],
    gt_im: &[f32],
    e: PairVectors<'_>,
    set: usize,
    tile_offset: usize,
    row_pair: &[usize],
    coef: &[Complex32],
    rows: usize,
    r0: usize,
    samples: usize,
    k0: usize,
    lanes: usize,
    out: &mut [Complex32],
) -> usize {
    let span = gt_re.len();
    let mut e_tiles: [(&[f32], &[f32]); RT] = [(&[], &[]); RT];
    for (rt, et) in e_tiles.iter_mut().enumerate() {
        let base = row_pair[r0 + rt] * set + tile_offset;
        *et = (&e.re[base..base + span], &e.im[base..base + span]);
    }
    let mut acc_re = [f32x8::ZERO; RT];
    let mut acc_im = [f32x8::ZERO; RT];
    for (p, ((gr, gi), cp)) in gt_re
        .chunks_exact(TILE)
        .zip(gt_im.chunks_exact(TILE))
        .zip(coef.chunks_exact(rows))
        .enumerate()
    {
        let (gr, gi) = (load(gr), load(gi));
        let cs = &cp[r0..r0 + RT];
        for rt in 0..RT {
            let at = p * TILE;
            let (er, ei) = (load(&e_tiles[rt].0[at..]), load(&e_tiles[rt].1[at..]));
            // h = g·e, then acc += c·h.
            let hr = gi.mul_neg_add(ei, gr * er);
            let hi = gi.mul_add(er, gr * ei);
            let (cr, ci) = (f32x8::splat(cs[rt].re), f32x8::splat(cs[rt].im));
            acc_re[rt] = ci.mul_neg_add(hi, cr.mul_add(hr, acc_re[rt]));
            acc_im[rt] = ci.mul_add(hr, cr.mul_add(hi, acc_im[rt]));
        }
    }
    for rt in 0..RT {
        let start = (r0 + rt) * samples + k0;
        add_out(acc_re[rt], acc_im[rt], &mut out[start..start + lanes]);
    }
    RT
}

/// See [`crate::factored::rotate_planes`]; lengths already checked.
#[inline(always)]
pub fn rotate(g_re: &mut [f32], g_im: &mut [f32], w_re: &[f32], w_im: &[f32]) {
    let whole = g_re.len() / TILE * TILE;
    let (a, a_tail) = g_re.split_at_mut(whole);
    let (b, b_tail) = g_im.split_at_mut(whole);
    rotate_tile(a, b, &w_re[..whole], &w_im[..whole]);
    crate::simd::scalar::factored::rotate(a_tail, b_tail, &w_re[whole..], &w_im[whole..]);
}
