//! SIMD factored synthesis on `wide` (8 lanes of `f32`, fused multiply-add
//! where the target has it).
//!
//! A tile is 8 consecutive samples of `RT` rows with `Q` correction orders:
//! `RT·Q` complex accumulators (two `f32x8` each) stay in registers while
//! the loop over paths streams the shared fast-time vectors once per tile.
//! `RT = 4/Q` rows (at least 1) keeps 8 accumulator vectors plus the loaded
//! and broadcast operands within the 16 AVX registers. Results agree with
//! the scalar backend to f32 rounding (not bit for bit: FMA rounds once).

use num_complex::Complex32;
use wide::f32x8;

use crate::factored::basis;

const LANES: usize = 8;

#[inline(always)]
fn load(s: &[f32]) -> f32x8 {
    let mut a = [0.0_f32; LANES];
    a.copy_from_slice(&s[..LANES]);
    f32x8::from(a)
}

/// See [`crate::factored::accumulate_factored`]; lengths already checked.
pub fn accumulate(
    g_re: &[f32],
    g_im: &[f32],
    paths: usize,
    samples: usize,
    coef: &[Complex32],
    order: usize,
    out: &mut [Complex32],
) {
    let rows = out.len() / samples;
    let mut r0 = 0;
    while r0 < rows {
        let left = rows - r0;
        let step = match order {
            1 if left >= 4 => {
                tile::<4, 1>(g_re, g_im, paths, samples, coef, rows, r0, out);
                4
            }
            1 if left >= 2 => {
                tile::<2, 1>(g_re, g_im, paths, samples, coef, rows, r0, out);
                2
            }
            1 => {
                tile::<1, 1>(g_re, g_im, paths, samples, coef, rows, r0, out);
                1
            }
            2 if left >= 2 => {
                tile::<2, 2>(g_re, g_im, paths, samples, coef, rows, r0, out);
                2
            }
            2 => {
                tile::<1, 2>(g_re, g_im, paths, samples, coef, rows, r0, out);
                1
            }
            3 => {
                tile::<1, 3>(g_re, g_im, paths, samples, coef, rows, r0, out);
                1
            }
            _ => {
                tile::<1, 4>(g_re, g_im, paths, samples, coef, rows, r0, out);
                1
            }
        };
        r0 += step;
    }
}

/// Rows `r0..r0 + RT` with `Q` orders.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn tile<const RT: usize, const Q: usize>(
    g_re: &[f32],
    g_im: &[f32],
    paths: usize,
    samples: usize,
    coef: &[Complex32],
    rows: usize,
    r0: usize,
    out: &mut [Complex32],
) {
    let mut k = 0;
    while k + LANES <= samples {
        let mut acc_re = [[f32x8::ZERO; Q]; RT];
        let mut acc_im = [[f32x8::ZERO; Q]; RT];
        for p in 0..paths {
            let gr = load(&g_re[p * samples + k..]);
            let gi = load(&g_im[p * samples + k..]);
            let base = (p * rows + r0) * Q;
            for rt in 0..RT {
                for q in 0..Q {
                    let c = coef[base + rt * Q + q];
                    let (cr, ci) = (f32x8::splat(c.re), f32x8::splat(c.im));
                    acc_re[rt][q] = ci.mul_neg_add(gi, cr.mul_add(gr, acc_re[rt][q]));
                    acc_im[rt][q] = ci.mul_add(gr, cr.mul_add(gi, acc_im[rt][q]));
                }
            }
        }
        // Basis functions of the 8 lanes (exactly as the scalar code forms them).
        let mut b_re = [[0.0_f32; LANES]; 4];
        let mut b_im = [[0.0_f32; LANES]; 4];
        if Q > 1 {
            for lane in 0..LANES {
                let b = basis(k + lane, samples, Q);
                for q in 1..Q {
                    b_re[q][lane] = b[q].re;
                    b_im[q][lane] = b[q].im;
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
            let (xr, xi) = (xr.to_array(), xi.to_array());
            let row = &mut out[(r0 + rt) * samples + k..(r0 + rt) * samples + k + LANES];
            for (lane, o) in row.iter_mut().enumerate() {
                o.re += xr[lane];
                o.im += xi[lane];
            }
        }
        k += LANES;
    }
    if k < samples {
        tail::<RT, Q>(g_re, g_im, paths, samples, coef, rows, r0, k, out);
    }
}

/// The last `samples mod 8` samples of the tile's rows, one at a time.
#[allow(clippy::too_many_arguments)]
fn tail<const RT: usize, const Q: usize>(
    g_re: &[f32],
    g_im: &[f32],
    paths: usize,
    samples: usize,
    coef: &[Complex32],
    rows: usize,
    r0: usize,
    k0: usize,
    out: &mut [Complex32],
) {
    for k in k0..samples {
        let b = basis(k, samples, Q);
        for rt in 0..RT {
            let mut acc = [Complex32::new(0.0, 0.0); Q];
            for p in 0..paths {
                let g = Complex32::new(g_re[p * samples + k], g_im[p * samples + k]);
                for (q, a) in acc.iter_mut().enumerate() {
                    *a += coef[(p * rows + r0 + rt) * Q + q] * g;
                }
            }
            let mut x = acc[0];
            for q in 1..Q {
                x += acc[q] * b[q];
            }
            out[(r0 + rt) * samples + k] += x;
        }
    }
}

/// See [`crate::factored::rotate_planes`]; lengths already checked.
pub fn rotate(g_re: &mut [f32], g_im: &mut [f32], w_re: &[f32], w_im: &[f32]) {
    let n = g_re.len();
    let mut k = 0;
    while k + LANES <= n {
        let (a, b) = (load(&g_re[k..]), load(&g_im[k..]));
        let (wr, wi) = (load(&w_re[k..]), load(&w_im[k..]));
        let re = (a * wr - b * wi).to_array();
        let im = (a * wi + b * wr).to_array();
        g_re[k..k + LANES].copy_from_slice(&re);
        g_im[k..k + LANES].copy_from_slice(&im);
        k += LANES;
    }
    super::super::scalar::factored::rotate(&mut g_re[k..], &mut g_im[k..], &w_re[k..], &w_im[k..]);
}
