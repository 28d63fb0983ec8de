//! Scalar factored synthesis: the reference the SIMD version is tested
//! against. Plain `f32` arithmetic (multiply, then add).

use num_complex::Complex32;

use crate::factored::{MAX_ORDER, basis};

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
    for r in 0..rows {
        for k in 0..samples {
            let mut acc = [Complex32::new(0.0, 0.0); MAX_ORDER];
            for p in 0..paths {
                let g = Complex32::new(g_re[p * samples + k], g_im[p * samples + k]);
                for (q, a) in acc.iter_mut().enumerate().take(order) {
                    *a += coef[(p * rows + r) * order + q] * g;
                }
            }
            let b = basis(k, samples, order);
            let mut x = acc[0];
            for q in 1..order {
                x += acc[q] * b[q];
            }
            out[r * samples + k] += x;
        }
    }
}

/// See [`crate::factored::rotate_planes`]; lengths already checked.
pub fn rotate(g_re: &mut [f32], g_im: &mut [f32], w_re: &[f32], w_im: &[f32]) {
    for (((gr, gi), wr), wi) in g_re.iter_mut().zip(g_im.iter_mut()).zip(w_re).zip(w_im) {
        let (a, b) = (*gr, *gi);
        *gr = a * wr - b * wi;
        *gi = a * wi + b * wr;
    }
}
