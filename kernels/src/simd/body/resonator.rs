//! SIMD resonator bank on 8-lane `f32` vectors (fused multiply-add where
//! the backend has it).
//!
//! Tile by tile (8 samples), groups of up to `G = 3` vectors (4 as 2 + 2:
//! a lone vector's two chains would leave the multiply-add pipes waiting
//! on their latency) keep their current and next tiles in registers
//! (twelve) through every step, two steps per loop turn so that the two
//! tiles swap roles without moves: per step and vector the coefficient tile
//! is loaded, the group's sum formed (a tree for three vectors) and the
//! older tile replaced by the recurrence's new one (`c·newer − older`, or
//! `older ± j·c·newer` in the shifted form). The first group of a tile
//! writes the step's sums tile (with the base), the others add to it, and
//! the weight is applied once the tile's groups are done. The group's
//! forms (a mask, bit `i` for its vector `i`) and the first-group case are
//! compile-time parameters, so the step loop has no branches. Results
//! agree with the scalar backend to f32 rounding (FMA rounds once; the sum
//! over vectors is grouped differently).

use super::lanes::f32x8;
use num_complex::Complex32;

use super::oscillator::weigh_steps;
use crate::factored::{TILE, tiles};
use crate::oscillator::tile_stride;
use crate::resonator::{ResonatorBank, Successors};

use super::{load8 as load, store8 as store};

/// Whether this backend's multiply-adds are fused.
pub const FUSED: bool = super::lanes::FUSED;

/// The group of up to three vectors that starts at vector `v0` of `count`:
/// 3, but 4 as 2 + 2 (a lone vector's two chains would leave the
/// multiply-add pipes waiting on their latency).
const fn group_size(count: usize, v0: usize) -> usize {
    match count - v0 {
        4 => 2,
        left if left < 3 => left,
        _ => 3,
    }
}

/// See [`crate::resonator::sum_depth`]: two roundings per group.
#[inline(always)]
pub fn sum_depth(count: usize) -> usize {
    let (mut v0, mut groups) = (0, 0);
    while v0 < count {
        v0 += group_size(count, v0);
        groups += 1;
    }
    2 * groups
}

/// See [`crate::resonator::advance`]; lengths already checked.
#[allow(clippy::too_many_arguments)] // the public kernel's arguments
#[inline(always)]
pub fn advance(
    bank: ResonatorBank<'_>,
    steps: usize,
    backwards: bool,
    successors: Successors<'_>,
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
        let base_tile =
            base.map(|(br, bi)| (&br[t * TILE..(t + 1) * TILE], &bi[t * TILE..(t + 1) * TILE]));
        if count == 0 {
            let (b_re, b_im) =
                base_tile.map_or((f32x8::ZERO, f32x8::ZERO), |(br, bi)| (load(br), load(bi)));
            for (r, i) in sr.chunks_exact_mut(TILE).zip(si.chunks_exact_mut(TILE)) {
                store(b_re, r);
                store(b_im, i);
            }
        }
        let mut v0 = 0;
        while v0 < count {
            let at = (t * count + v0) * TILE;
            let planes = Planes {
                re: &mut *bank.re,
                im: &mut *bank.im,
                next_re: &mut *bank.next_re,
                next_im: &mut *bank.next_im,
                coefficient: bank.coefficient,
                phasors: match successors {
                    Successors::Held => None,
                    Successors::Phasors { re, im } => Some((re, im)),
                },
            };
            let g = group_size(count, v0);
            // The group's forms, bit i for vector v0 + i.
            let forms = &bank.shifted[t * count + v0..t * count + v0 + g];
            let mask = forms
                .iter()
                .enumerate()
                .fold(0_u8, |m, (i, &s)| m | (u8::from(s) << i));
            let out = (&mut *sr, &mut *si);
            let first = v0 == 0;
            // The base (zeros without one) goes into the tile's last group.
            let last = v0 + g == count;
            let zeros = [0.0_f32; TILE];
            let base = base_tile.unwrap_or((&zeros, &zeros));
            macro_rules! dispatch {
                ($($g:literal, $m:literal);*) => {
                    match (g, mask, backwards, first, last) {
                        $(
                            ($g, $m, false, true, true) => group::<$g, $m, false, true, true>(planes, at, base, out),
                            ($g, $m, false, true, false) => group::<$g, $m, false, true, false>(planes, at, base, out),
                            ($g, $m, false, false, true) => group::<$g, $m, false, false, true>(planes, at, base, out),
                            ($g, $m, false, false, false) => group::<$g, $m, false, false, false>(planes, at, base, out),
                            ($g, $m, true, true, true) => group::<$g, $m, true, true, true>(planes, at, base, out),
                            ($g, $m, true, true, false) => group::<$g, $m, true, true, false>(planes, at, base, out),
                            ($g, $m, true, false, true) => group::<$g, $m, true, false, true>(planes, at, base, out),
                            ($g, $m, true, false, false) => group::<$g, $m, true, false, false>(planes, at, base, out),
                        )*
                        _ => unreachable!("groups of 1 to 3 vectors"),
                    }
                };
            }
            v0 += dispatch!(
                3, 0; 3, 1; 3, 2; 3, 3; 3, 4; 3, 5; 3, 6; 3, 7;
                2, 0; 2, 1; 2, 2; 2, 3;
                1, 0; 1, 1
            );
        }
        if let Some(w) = weights {
            weigh_steps(sr, si, w);
        }
    }
}

struct Planes<'a> {
    re: &'a mut [f32],
    im: &'a mut [f32],
    next_re: &'a mut [f32],
    next_im: &'a mut [f32],
    coefficient: &'a [f32],
    /// Step phasors to set the successors from (conjugated backwards).
    phasors: Option<(&'a [f32], &'a [f32])>,
}

/// One recurrence step of a vector's tile: `(older, newer)` → the tile
/// after `newer`, written over `older`: plain (`c·newer − older`) or, if
/// `shifted`, `older ± j·c·newer` (`−` when `back`).
#[inline(always)]
fn step(
    shifted: bool,
    back: bool,
    c: f32x8,
    older: (&mut f32x8, &mut f32x8),
    newer: (f32x8, f32x8),
) {
    let (or, oi) = older;
    let (nr, ni) = newer;
    match (shifted, back) {
        (false, _) => {
            *or = c.mul_sub(nr, *or);
            *oi = c.mul_sub(ni, *oi);
        }
        (true, false) => {
            *or = c.mul_neg_add(ni, *or);
            *oi = c.mul_add(nr, *oi);
        }
        (true, true) => {
            *or = c.mul_add(ni, *or);
            *oi = c.mul_neg_add(nr, *oi);
        }
    }
}

/// `Σ x + p + b` (the partial sum `p` and base `b` where given) as a tree of
/// depth two: every term passes through at most two roundings, except the
/// first two of three vectors with both `p` and `b` (three).
#[inline(always)]
fn tree<const G: usize>(x: &[f32x8; G], p: Option<f32x8>, b: Option<f32x8>) -> f32x8 {
    match G {
        1 => match (p, b) {
            (None, None) => x[0],
            (Some(p), None) => p + x[0],
            (None, Some(b)) => x[0] + b,
            (Some(p), Some(b)) => (p + x[0]) + b,
        },
        2 => match (p, b) {
            (None, None) => x[0] + x[1],
            (Some(p), None) => (p + x[0]) + x[1],
            (None, Some(b)) => (x[0] + x[1]) + b,
            (Some(p), Some(b)) => (p + x[0]) + (x[1] + b),
        },
        _ => {
            let pair = x[0] + x[1];
            match (p, b) {
                (None, None) => pair + x[2],
                (Some(p), None) => (p + x[2]) + pair,
                (None, Some(b)) => pair + (x[2] + b),
                (Some(p), Some(b)) => (p + x[2]) + (pair + b),
            }
        }
    }
}

/// Every step for `G` vectors starting at plane index `at`, of the forms
/// in `MASK` (bit `g` set: vector `g` shifted), running backwards in time
/// if `BACK`; `FIRST`: the tile's first group, which writes its sum, the
/// others add theirs to the sums tile; `LAST`: the tile's last group, which
/// adds the base tile too. Returns `G`.
///
/// Each step's sum is a tree of depth two over the group's vectors, the
/// partial sum and the base, so a vector's value passes through at most
/// two roundings in its group and two in each later one, the base through
/// at most two ([`sum_depth`]).
#[inline(always)]
fn group<const G: usize, const MASK: u8, const BACK: bool, const FIRST: bool, const LAST: bool>(
    planes: Planes<'_>,
    at: usize,
    (base_re, base_im): (&[f32], &[f32]),
    (sums_re, sums_im): (&mut [f32], &mut [f32]),
) -> usize {
    let span = G * TILE;
    let (re, im) = (&mut planes.re[at..at + span], &mut planes.im[at..at + span]);
    let (nre, nim) = (
        &mut planes.next_re[at..at + span],
        &mut planes.next_im[at..at + span],
    );
    let c = &planes.coefficient[at..at + span];
    // (a, b) = (u_m, u_{m+1}) at even steps, (u_{m+1}, u_m) at odd ones.
    let mut ar = [f32x8::ZERO; G];
    let mut ai = [f32x8::ZERO; G];
    let mut br = [f32x8::ZERO; G];
    let mut bi = [f32x8::ZERO; G];
    for g in 0..G {
        ar[g] = load(&re[g * TILE..]);
        ai[g] = load(&im[g * TILE..]);
        (br[g], bi[g]) = match planes.phasors {
            // next = u·w (u·w̄ backwards), multiply then add as the scalar
            // backend.
            Some((wr, wi)) => {
                let c = load(&wr[at + g * TILE..]);
                let d = load(&wi[at + g * TILE..]);
                let d = if BACK { -d } else { d };
                (ar[g] * c - ai[g] * d, ar[g] * d + ai[g] * c)
            }
            None => (load(&nre[g * TILE..]), load(&nim[g * TILE..])),
        };
    }
    let base = (base_re, base_im);
    let steps = sums_re.len() / TILE;
    let mut out = sums_re
        .chunks_exact_mut(TILE)
        .zip(sums_im.chunks_exact_mut(TILE));
    for _ in 0..steps / 2 {
        let (or, oi) = out.next().expect("step tile");
        emit::<G, FIRST, LAST>((&ar, &ai), (or, oi), base);
        for g in 0..G {
            let cg = load(&c[g * TILE..]);
            step(
                MASK >> g & 1 == 1,
                BACK,
                cg,
                (&mut ar[g], &mut ai[g]),
                (br[g], bi[g]),
            );
        }
        let (or, oi) = out.next().expect("step tile");
        emit::<G, FIRST, LAST>((&br, &bi), (or, oi), base);
        for g in 0..G {
            let cg = load(&c[g * TILE..]);
            step(
                MASK >> g & 1 == 1,
                BACK,
                cg,
                (&mut br[g], &mut bi[g]),
                (ar[g], ai[g]),
            );
        }
    }
    if steps % 2 == 1 {
        let (or, oi) = out.next().expect("step tile");
        emit::<G, FIRST, LAST>((&ar, &ai), (or, oi), base);
        for g in 0..G {
            let cg = load(&c[g * TILE..]);
            step(
                MASK >> g & 1 == 1,
                BACK,
                cg,
                (&mut ar[g], &mut ai[g]),
                (br[g], bi[g]),
            );
        }
        // Now b holds u_{m+1} (current) and a holds u_{m+2} (next).
        core::mem::swap(&mut ar, &mut br);
        core::mem::swap(&mut ai, &mut bi);
    }
    for g in 0..G {
        store(ar[g], &mut re[g * TILE..]);
        store(ai[g], &mut im[g * TILE..]);
        store(br[g], &mut nre[g * TILE..]);
        store(bi[g], &mut nim[g * TILE..]);
    }
    G
}

/// Writes one step's sums tile `(or, oi)` from the group's vectors `x`:
/// the tree of [`tree`] over them, the tile's partial sum unless `FIRST`
/// and the `base` tile if `LAST`.
#[inline(always)]
fn emit<const G: usize, const FIRST: bool, const LAST: bool>(
    (xr, xi): (&[f32x8; G], &[f32x8; G]),
    (or, oi): (&mut [f32], &mut [f32]),
    (base_re, base_im): (&[f32], &[f32]),
) {
    let (pr, pi) = if FIRST {
        (None, None)
    } else {
        (Some(load(or)), Some(load(oi)))
    };
    let (br, bi) = if LAST {
        (Some(load(base_re)), Some(load(base_im)))
    } else {
        (None, None)
    };
    store(tree(xr, pr, br), or);
    store(tree(xi, pi, bi), oi);
}
