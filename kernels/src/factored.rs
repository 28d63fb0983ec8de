//! Factored (separable) synthesis: rows of a cube as small complex
//! matrix products over paths, with a polynomial correction in fast time.
//!
//! When a path's phase along one chirp is `ψ(k) = θ_row + φ(k) + ε_row·k`
//! — a per-row constant, a fast-time function shared by every row of the
//! chirp, and a small per-row frequency offset — its contribution to row `r`
//! is `c_r · g[k] · e^{j2π ε_r k}` with `g[k] = e^{j2πφ(k)}`. Centring the
//! offset at `k₀ = (K − 1)/2` and expanding
//! `e^{j2πε(k − k₀)} = Σ_q (j2π(k − k₀))^q ε^q / q!` gives
//!
//! `out[r][k] += Σ_q basis_q(k) · Σ_p coef[p][r][q] · g[p][k]`,
//! `basis_q(k) = (j2π(k − k₀))^q / q!`,
//!
//! so every row is `order` complex matrix–vector products over the paths
//! (the caller folds `c_r ε_r^q e^{j2πε_r k₀}` into `coef`), and no sample
//! needs a sine or cosine. The truncation error of order `Q` is at most
//! `(π|ε|(K − 1))^Q / Q!` relative to the path amplitude (the first omitted
//! Taylor term bounds the alternating tail for arguments below 1).
//!
//! [`rotate_planes`] advances the shared fast-time vectors from chirp to
//! chirp (`g ← g ⊙ w`, a rotating phasor per sample), and
//! [`tones_to_planes`] seeds them exactly from [`QuadraticTone`]s.
//!
//! # Layout
//! - `g` is a set of `paths` complex vectors of `samples` elements stored as
//!   two planes, `g_re[p·samples + k]` and `g_im[p·samples + k]`.
//! - `coef[(p·rows + r)·order + q]`, path-major so one path's coefficients
//!   for every row and order are contiguous.
//! - `out[r·samples + k]`, interleaved complex (the cube's row layout).

use num_complex::Complex32;

use crate::error::KernelError;
use crate::simd::active;
use crate::tone::QuadraticTone;

/// Highest correction order supported by [`accumulate_factored`] (basis
/// functions `0..MAX_ORDER`).
pub const MAX_ORDER: usize = 4;

/// Checks the planes of `paths × samples` values.
fn check_planes(re: usize, im: usize, paths: usize, samples: usize) -> Result<(), KernelError> {
    let n = paths * samples;
    for actual in [re, im] {
        if actual != n {
            return Err(KernelError::LengthMismatch {
                expected: n,
                actual,
            });
        }
    }
    Ok(())
}

/// `out[r][k] += Σ_q basis_q(k) · Σ_p coef[p][r][q] · g[p][k]` for every row
/// `r < out.len() / samples` (see the [module docs](self)).
///
/// # Errors
/// [`KernelError::LengthMismatch`] when the planes are not
/// `paths × samples`, `out` is not a whole number of rows, or `coef` is not
/// `paths × rows × order`; [`KernelError::UnsupportedOrder`] for an order of
/// 0 or above [`MAX_ORDER`].
///
/// # Examples
/// ```
/// use beatsim_kernels::factored::accumulate_factored;
/// use num_complex::Complex32;
/// // One path, g = [1, j], two rows with coefficients 2 and −j, order 1.
/// let (g_re, g_im) = ([1.0, 0.0], [0.0, 1.0]);
/// let coef = [Complex32::new(2.0, 0.0), Complex32::new(0.0, -1.0)];
/// let mut out = [Complex32::new(0.0, 0.0); 4];
/// accumulate_factored(&g_re, &g_im, 1, 2, &coef, 1, &mut out).unwrap();
/// assert_eq!(out[1], Complex32::new(0.0, 2.0));
/// assert_eq!(out[3], Complex32::new(1.0, 0.0));
/// ```
pub fn accumulate_factored(
    g_re: &[f32],
    g_im: &[f32],
    paths: usize,
    samples: usize,
    coef: &[Complex32],
    order: usize,
    out: &mut [Complex32],
) -> Result<(), KernelError> {
    if order == 0 || order > MAX_ORDER {
        return Err(KernelError::UnsupportedOrder {
            order,
            max: MAX_ORDER,
        });
    }
    check_planes(g_re.len(), g_im.len(), paths, samples)?;
    if samples == 0 {
        return Ok(());
    }
    if out.len() % samples != 0 {
        return Err(KernelError::LengthMismatch {
            expected: (out.len() / samples + 1) * samples,
            actual: out.len(),
        });
    }
    let rows = out.len() / samples;
    let n = paths * rows * order;
    if coef.len() != n {
        return Err(KernelError::LengthMismatch {
            expected: n,
            actual: coef.len(),
        });
    }
    active::factored::accumulate(g_re, g_im, paths, samples, coef, order, out);
    Ok(())
}

/// `g ← g ⊙ w` element-wise on split planes (the chirp-to-chirp rotation of
/// the shared fast-time vectors).
///
/// # Errors
/// [`KernelError::LengthMismatch`] unless all four planes have one length.
///
/// # Examples
/// ```
/// use beatsim_kernels::factored::rotate_planes;
/// let (mut re, mut im) = ([1.0_f32], [0.0_f32]);
/// rotate_planes(&mut re, &mut im, &[0.0], &[1.0]).unwrap(); // × j
/// assert_eq!((re[0], im[0]), (0.0, 1.0));
/// ```
pub fn rotate_planes(
    g_re: &mut [f32],
    g_im: &mut [f32],
    w_re: &[f32],
    w_im: &[f32],
) -> Result<(), KernelError> {
    let n = g_re.len();
    for actual in [g_im.len(), w_re.len(), w_im.len()] {
        if actual != n {
            return Err(KernelError::LengthMismatch {
                expected: n,
                actual,
            });
        }
    }
    active::factored::rotate(g_re, g_im, w_re, w_im);
    Ok(())
}

/// Writes `g[p][k] = amplitude_p · e^{j2πψ_p(k)}` for `k < samples` into the
/// planes, exactly as [`accumulate_tones`](crate::accumulate_tones) would
/// add it (same kernel, same rounding).
///
/// # Errors
/// [`KernelError::LengthMismatch`] unless both planes hold
/// `tones.len() × samples` values.
///
/// # Examples
/// ```
/// use beatsim_kernels::{QuadraticTone, factored::tones_to_planes};
/// use num_complex::Complex32;
/// let t = QuadraticTone::from_turns(0.0, 0.25, 0.0, Complex32::new(1.0, 0.0));
/// let (mut re, mut im) = ([0.0_f32; 2], [0.0_f32; 2]);
/// tones_to_planes(&[t], 2, &mut re, &mut im).unwrap();
/// assert!((im[1] - 1.0).abs() < 1e-7 && re[1].abs() < 1e-7);
/// ```
pub fn tones_to_planes(
    tones: &[QuadraticTone],
    samples: usize,
    g_re: &mut [f32],
    g_im: &mut [f32],
) -> Result<(), KernelError> {
    check_planes(g_re.len(), g_im.len(), tones.len(), samples)?;
    /// Samples converted per kernel call (on-stack buffer).
    const CHUNK: usize = 256;
    let mut buf = [Complex32::new(0.0, 0.0); CHUNK];
    for (p, tone) in tones.iter().enumerate() {
        let (re, im) = (
            &mut g_re[p * samples..(p + 1) * samples],
            &mut g_im[p * samples..(p + 1) * samples],
        );
        let mut start = 0;
        while start < samples {
            let len = CHUNK.min(samples - start);
            let chunk = &mut buf[..len];
            chunk.fill(Complex32::new(0.0, 0.0));
            crate::tone::accumulate_tones_from(core::slice::from_ref(tone), start as u64, chunk);
            for (i, z) in chunk.iter().enumerate() {
                re[start + i] = z.re;
                im[start + i] = z.im;
            }
            start += len;
        }
    }
    Ok(())
}

/// The basis functions `basis_q(k) = (j2π(k − k₀))^q / q!`, `k₀ = (K − 1)/2`,
/// for `q < order`, as used by [`accumulate_factored`] (f32, evaluated as
/// the kernel evaluates them).
pub fn basis(k: usize, samples: usize, order: usize) -> [Complex32; MAX_ORDER] {
    let x = core::f32::consts::TAU * (k as f32 - 0.5 * (samples as f32 - 1.0));
    let mut out = [Complex32::new(0.0, 0.0); MAX_ORDER];
    let mut term = Complex32::new(1.0, 0.0);
    for (q, o) in out.iter_mut().enumerate().take(order.min(MAX_ORDER)) {
        *o = term;
        // term ← term · jx / (q + 1)
        term = Complex32::new(-term.im * x, term.re * x) / (q as f32 + 1.0);
    }
    out
}
