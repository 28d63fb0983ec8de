//! Scalar factored synthesis: the reference the SIMD version is tested
//! against. Plain `f32` arithmetic (multiply, then add).

use num_complex::Complex32;

use crate::factored::{MAX_ORDER, PairVectors, Shared, basis, tiled_index, tiled_len};

fn at(re: &[f32], im: &[f32], count: usize, v: usize, k: usize) -> Complex32 {
    let i = tiled_index(count, v, k);
    Complex32::new(re[i], im[i])
}

/// See [`crate::factored::accumulate_taylor`]; lengths already checked.
pub fn taylor(g: Shared<'_>, coef: &[Complex32], order: usize, out: &mut [Complex32]) {
    let (paths, samples) = (g.paths, g.samples);
    let rows = out.len() / samples;
    for r in 0..rows {
        for k in 0..samples {
            let mut acc = [Complex32::new(0.0, 0.0); MAX_ORDER];
            for p in 0..paths {
                let gk = at(g.re, g.im, paths, p, k);
                for (q, a) in acc.iter_mut().enumerate().take(order) {
                    *a += coef[(p * rows + r) * order + q] * gk;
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
    if let Some((wr, wi)) = g.rotate_by {
        rotate(g.re, g.im, wr, wi);
    }
}

/// See [`crate::factored::accumulate_pairs`]; lengths already checked.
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
    for r in 0..rows {
        let (er, ei) = (&e.re[row_pair[r] * set..], &e.im[row_pair[r] * set..]);
        for k in 0..samples {
            let mut x = Complex32::new(0.0, 0.0);
            for p in 0..paths {
                x += coef[p * rows + r] * (at(g.re, g.im, paths, p, k) * at(er, ei, paths, p, k));
            }
            out[r * samples + k] += x;
        }
    }
    if let Some((wr, wi)) = g.rotate_by {
        rotate(g.re, g.im, wr, wi);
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
