//! SIMD oscillator bank on 8-lane `f32` vectors (fused multiply-add where
//! the backend has it).
//!
//! Tile by tile (8 samples), groups of up to `G = 4` vectors (the last
//! group of a tile holds the remaining 1–3) stay in
//! registers through every step: per step and vector the phasor tile is
//! loaded (two vectors), the group's sum formed and the vectors rotated;
//! the first group writes the step's sums tile (with the base), the others
//! add to it, and
//! the weight is applied once the tile's groups are done. Results agree
//! with the scalar backend to f32 rounding (FMA rounds once; the sum over
//! vectors is grouped differently).

use super::lanes::f32x8;
use num_complex::Complex32;

use crate::factored::{TILE, tiles};
use crate::oscillator::{Bank, RowUpdate, tile_stride};

use super::{load8 as load, store8 as store};

/// See [`crate::oscillator::advance_sum`]; lengths already checked.
#[inline(always)]
pub fn advance_sum(
    bank: Bank<'_>,
    steps: usize,
    base: Option<(&[f32], &[f32])>,
    weights: Option<&[Complex32]>,
    sums_re: &mut [f32],
    sums_im: &mut [f32],
) {
    let count = bank.count;
    let chain = steps * TILE;
    let stride = tile_stride(steps);
    for t in 0..tiles(bank.samples) {
        let (sr, si) = (
            &mut sums_re[t * stride..t * stride + chain],
            &mut sums_im[t * stride..t * stride + chain],
        );
        // The base tile starts every step's sum (zero without one).
        let (b_re, b_im) = match base {
            Some((br, bi)) => (load(&br[t * TILE..]), load(&bi[t * TILE..])),
            None => (f32x8::ZERO, f32x8::ZERO),
        };
        if count == 0 {
            for (r, i) in sr.chunks_exact_mut(TILE).zip(si.chunks_exact_mut(TILE)) {
                store(b_re, r);
                store(b_im, i);
            }
        }
        let mut v0 = 0;
        while v0 < count {
            let at = (t * count + v0) * TILE;
            let planes = (&mut *bank.re, &mut *bank.im, bank.step_re, bank.step_im);
            let first = (v0 == 0).then_some((b_re, b_im));
            let left = count - v0;
            v0 += if left >= 4 {
                group::<4>(planes, at, first, sr, si)
            } else if left == 3 {
                group::<3>(planes, at, first, sr, si)
            } else if left == 2 {
                group::<2>(planes, at, first, sr, si)
            } else {
                group::<1>(planes, at, first, sr, si)
            };
        }
        if let Some(w) = weights {
            weigh_steps(sr, si, w);
        }
    }
}

/// Multiplies each step's tile of one tile's sums (`sums_re`, `sums_im`,
/// step after step) by its weight: the MIMO codes of [`advance_sum`] and
/// of the resonator bank.
#[inline(always)]
pub(super) fn weigh_steps(sums_re: &mut [f32], sums_im: &mut [f32], weights: &[Complex32]) {
    for ((r, i), w) in sums_re
        .chunks_exact_mut(TILE)
        .zip(sums_im.chunks_exact_mut(TILE))
        .zip(weights)
    {
        let (a, b) = (load(r), load(i));
        let (cr, ci) = (f32x8::splat(w.re), f32x8::splat(w.im));
        store(b.mul_neg_add(ci, a * cr), r);
        store(b.mul_add(cr, a * ci), i);
    }
}

type Planes<'a> = (&'a mut [f32], &'a mut [f32], &'a [f32], &'a [f32]);

/// Every step for `G` vectors starting at plane index `at`; the first group
/// of a tile writes the sums (plus the base tile it carries), later ones add
/// to them. Returns `G`.
#[inline(always)]
fn group<const G: usize>(
    (re, im, step_re, step_im): Planes<'_>,
    at: usize,
    first: Option<(f32x8, f32x8)>,
    sums_re: &mut [f32],
    sums_im: &mut [f32],
) -> usize {
    let span = G * TILE;
    let (re, im) = (&mut re[at..at + span], &mut im[at..at + span]);
    let (wr, wi) = (&step_re[at..at + span], &step_im[at..at + span]);
    let mut zr = [f32x8::ZERO; G];
    let mut zi = [f32x8::ZERO; G];
    for g in 0..G {
        zr[g] = load(&re[g * TILE..]);
        zi[g] = load(&im[g * TILE..]);
    }
    for (or, oi) in sums_re
        .chunks_exact_mut(TILE)
        .zip(sums_im.chunks_exact_mut(TILE))
    {
        let (mut sr, mut si) = (zr[0], zi[0]);
        for g in 1..G {
            sr += zr[g];
            si += zi[g];
        }
        for g in 0..G {
            let (c, d) = (load(&wr[g * TILE..]), load(&wi[g * TILE..]));
            let (a, b) = (zr[g], zi[g]);
            zr[g] = b.mul_neg_add(d, a * c);
            zi[g] = b.mul_add(c, a * d);
        }
        if let Some((br, bi)) = first {
            store(br + sr, or);
            store(bi + si, oi);
        } else {
            store(load(or) + sr, or);
            store(load(oi) + si, oi);
        }
    }
    for g in 0..G {
        store(zr[g], &mut re[g * TILE..]);
        store(zi[g], &mut im[g * TILE..]);
    }
    G
}

/// See [`crate::simd::scalar::oscillator::tiles_to_row`]: whole tiles are
/// scaled as vectors and interleaved by lane shuffles (multiply, then add,
/// as the scalar version, so the rows agree bit for bit).
#[inline(always)]
pub fn tiles_to_row(
    re: &[f32],
    im: &[f32],
    steps: usize,
    j: usize,
    update: RowUpdate,
    scale: f32,
    out: &mut [Complex32],
) {
    let factor = f32x8::splat(scale);
    let whole = out.len() / TILE;
    let mut tiles = out.chunks_exact_mut(TILE);
    for (t, tile) in (&mut tiles).enumerate() {
        let at = t * tile_stride(steps) + j * TILE;
        let r = (load(&re[at..]) * factor).to_array();
        let i = (load(&im[at..]) * factor).to_array();
        let tile: &mut [Complex32; TILE] = tile.try_into().expect("whole tile");
        match update {
            RowUpdate::Write => {
                for lane in 0..TILE {
                    tile[lane] = Complex32::new(r[lane], i[lane]);
                }
            }
            RowUpdate::Add => {
                for lane in 0..TILE {
                    tile[lane].re += r[lane];
                    tile[lane].im += i[lane];
                }
            }
        }
    }
    let rest = tiles.into_remainder();
    if !rest.is_empty() {
        let at = whole * tile_stride(steps) + j * TILE;
        crate::simd::scalar::oscillator::scale_tile(&re[at..], &im[at..], update, scale, rest);
    }
}
