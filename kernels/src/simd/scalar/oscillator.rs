//! Scalar oscillator bank: the reference the SIMD version is tested
//! against. Plain `f32` arithmetic (multiply, then add), one vector and
//! sample at a time.

use num_complex::Complex32;

use crate::factored::tiled_index;
use crate::oscillator::Bank;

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
            let at = tiled_index(steps, j, k);
            sums_re[at] = sum.re;
            sums_im[at] = sum.im;
        }
    }
}
