//! Scalar resonator bank: the reference the SIMD version is tested against.
//! Plain `f32` arithmetic (multiply, then add or subtract), one vector and
//! sample at a time.

use num_complex::Complex32;

use crate::factored::{TILE, tiled_index};
use crate::oscillator::sums_index;
use crate::resonator::{ResonatorBank, Successors};

/// This backend rounds the product and the sum separately.
pub const FUSED: bool = false;

/// See [`crate::resonator::sum_depth`]: one vector after another.
pub fn sum_depth(count: usize) -> usize {
    count
}

/// See [`crate::resonator::advance`]; lengths already checked.
#[allow(clippy::too_many_arguments)] // the public kernel's arguments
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
    let (count, samples) = (bank.count, bank.samples);
    if let Successors::Phasors { re: wr, im: wi } = successors {
        // next = u·w (u·w̄ backwards), multiply then add.
        let sign = if backwards { -1.0 } else { 1.0 };
        for i in 0..bank.re.len() {
            let (a, b) = (bank.re[i], bank.im[i]);
            let (c, d) = (wr[i], sign * wi[i]);
            bank.next_re[i] = a * c - b * d;
            bank.next_im[i] = a * d + b * c;
        }
    }
    // The sign of the shifted form, ±j·c.
    let turn = if backwards { -1.0 } else { 1.0 };
    for m in 0..steps {
        for k in 0..samples {
            // The vectors, then the base (as the SIMD backend, which adds
            // the base last).
            let mut sum = Complex32::new(0.0, 0.0);
            for v in 0..count {
                let i = tiled_index(count, v, k);
                let (a, b) = (bank.re[i], bank.im[i]);
                let (an, bn) = (bank.next_re[i], bank.next_im[i]);
                let c = bank.coefficient[i];
                sum.re += a;
                sum.im += b;
                bank.re[i] = an;
                bank.im[i] = bn;
                if !bank.shifted[(k / TILE) * count + v] {
                    bank.next_re[i] = c * an - a;
                    bank.next_im[i] = c * bn - b;
                } else {
                    let tc = turn * c;
                    bank.next_re[i] = a - tc * bn;
                    bank.next_im[i] = b + tc * an;
                }
            }
            if let Some((br, bi)) = base {
                sum.re += br[k];
                sum.im += bi[k];
            }
            if let Some(w) = weights {
                sum *= w[m];
            }
            let at = sums_index(steps, m, k);
            sums_re[at] = sum.re;
            sums_im[at] = sum.im;
        }
    }
}
