//! Scalar oscillator bank: the reference the SIMD version is tested
//! against. Plain `f32` arithmetic (multiply, then add), one vector and
//! sample at a time.

use num_complex::Complex32;

use crate::factored::TILE;
use crate::factored::tiled_index;
use crate::oscillator::{Bank, RowUpdate, sums_index, tile_stride};

/// See [`crate::oscillator::advance_sum`]; lengths already checked.
pub fn advance_sum(
    bank: Bank<'_>,
    steps: usize,
    base: Option<(&[f32], &[f32])>,
    weights: Option<&[Complex32]>,
    sums_re: &mut [f32],
    sums_im: &mut [f32],
) {
    let (count, samples) = (bank.count, bank.samples);
    for j in 0..steps {
        for k in 0..samples {
            let mut sum = match base {
                Some((br, bi)) => Complex32::new(br[k], bi[k]),
                None => Complex32::new(0.0, 0.0),
            };
            for v in 0..count {
                let i = tiled_index(count, v, k);
                let (a, b) = (bank.re[i], bank.im[i]);
                let (c, d) = (bank.step_re[i], bank.step_im[i]);
                sum.re += a;
                sum.im += b;
                bank.re[i] = a * c - b * d;
                bank.im[i] = a * d + b * c;
            }
            if let Some(w) = weights {
                sum *= w[j];
            }
            let at = sums_index(steps, j, k);
            sums_re[at] = sum.re;
            sums_im[at] = sum.im;
        }
    }
}

/// Step `j` of the sums `re`, `im` (`steps` vectors of `out.len()`
/// samples) into the interleaved row `out`, scaled (see
/// [`crate::oscillator::tiled_to_rows`]); lengths already checked.
pub fn tiles_to_row(
    re: &[f32],
    im: &[f32],
    steps: usize,
    j: usize,
    update: RowUpdate,
    scale: f32,
    out: &mut [Complex32],
) {
    for (t, tile) in out.chunks_mut(TILE).enumerate() {
        let at = t * tile_stride(steps) + j * TILE;
        scale_tile(&re[at..], &im[at..], update, scale, tile);
    }
}

/// The first `out.len()` (≤ 8) values of `re`, `im`, scaled, into `out`
/// (one tile of [`tiles_to_row`]; the SIMD version's partial last tile).
pub fn scale_tile(re: &[f32], im: &[f32], update: RowUpdate, scale: f32, out: &mut [Complex32]) {
    for (lane, o) in out.iter_mut().enumerate() {
        let v = Complex32::new(scale * re[lane], scale * im[lane]);
        match update {
            RowUpdate::Write => *o = v,
            RowUpdate::Add => {
                o.re += v.re;
                o.im += v.im;
            }
        }
    }
}
