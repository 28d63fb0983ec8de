//! Factored (separable) synthesis: the rows of a cube as small complex
//! matrix products over paths, without a sine or cosine per sample.
//!
//! When a path's phase along one chirp is `ψ(k) = θ_row + φ(k) + ε_row·k` —
//! a per-row constant, a fast-time function shared by the rows of the chirp
//! and a per-row frequency offset — its contribution to row `r` is
//! `c_r · g[k] · e^{j2π ε_r k}` with `g[k] = e^{j2πφ(k)}`. Two kernels
//! evaluate such sums:
//!
//! - [`accumulate_pairs`]: the offset factor is an exact vector `e[k]` per
//!   path and row group ("pair"): `out[r][k] += Σ_p c[p][r]·g_p[k]·e_{p,pair(r)}[k]`
//!   (two complex products per path and sample, no approximation);
//! - [`accumulate_taylor`]: the offset is expanded around `k₀ = (K − 1)/2`,
//!   `e^{j2πε(k − k₀)} = Σ_q (j2π(k − k₀))^q ε^q / q!`, so
//!   `out[r][k] += Σ_q basis_q(k) Σ_p coef[p][r][q]·g_p[k]` (`order` complex
//!   multiply-adds per path and sample); rows fed by several transmitters
//!   (CDM) simply sum their coefficients. The truncation error of order `Q`
//!   is at most `(π|ε|(K − 1))^Q / Q!` relative to the path amplitude.
//!
//! Both can rotate the shared vectors in the same pass
//! (`g ← g ⊙ w`, the chirp-to-chirp recurrence), and [`tones_to_tiled`]
//! seeds vectors exactly from [`QuadraticTone`]s.
//!
//! # Tiled layout
//! A set of `count` complex vectors of `samples` values is stored as two
//! planes (real, imaginary) **tile-major**: element `(v, k)` at index
//! `((k / 8)·count + v)·8 + k % 8` ([`tiled_index`]), so one SIMD vector
//! holds 8 consecutive samples of one vector and the 8-sample tiles of all
//! vectors are contiguous. [`tiled_len`] rounds the samples up to whole tiles
//! (the padding lanes are computed but never written out).
//!
//! `coef` is path-major: `coef[(p·rows + r)·order + q]`
//! ([`accumulate_taylor`]) or `coef[p·rows + r]` ([`accumulate_pairs`]);
//! `out[r·samples + k]` is interleaved complex (the cube's rows).

use num_complex::Complex32;

use crate::error::KernelError;
use crate::simd::active;
use crate::tone::QuadraticTone;

/// Highest Taylor order of [`accumulate_taylor`] (basis functions `0..MAX_ORDER`).
pub const MAX_ORDER: usize = 4;

/// Samples per tile of the tiled layout.
pub const TILE: usize = 8;

/// Number of whole tiles covering `samples`.
pub const fn tiles(samples: usize) -> usize {
    samples.div_ceil(TILE)
}

/// Length of each plane of a tiled set of `count` vectors of `samples` values.
pub const fn tiled_len(count: usize, samples: usize) -> usize {
    tiles(samples) * count * TILE
}

/// Index of element `k` of vector `v` in a tiled set of `count` vectors.
pub const fn tiled_index(count: usize, v: usize, k: usize) -> usize {
    ((k / TILE) * count + v) * TILE + k % TILE
}

/// The shared vectors of a [`accumulate_pairs`] / [`accumulate_taylor`] call.
#[derive(Debug)]
pub struct Shared<'a> {
    /// Real plane, [`tiled_len`]`(paths, samples)` values.
    pub re: &'a mut [f32],
    /// Imaginary plane.
    pub im: &'a mut [f32],
    /// Number of vectors (paths).
    pub paths: usize,
    /// Samples per vector.
    pub samples: usize,
    /// If given, `g ← g ⊙ w` after use (same tiled layout and length).
    pub rotate_by: Option<(&'a [f32], &'a [f32])>,
}

impl Shared<'_> {
    fn check(&self) -> Result<usize, KernelError> {
        let n = tiled_len(self.paths, self.samples);
        let mut lens = [self.re.len(), self.im.len(), n, n];
        if let Some((wr, wi)) = self.rotate_by {
            lens[2] = wr.len();
            lens[3] = wi.len();
        }
        for actual in lens {
            if actual != n {
                return Err(KernelError::LengthMismatch {
                    expected: n,
                    actual,
                });
            }
        }
        Ok(n)
    }
}

fn check_rows(out: usize, samples: usize) -> Result<usize, KernelError> {
    if samples == 0 {
        return Ok(0);
    }
    if out % samples != 0 {
        return Err(KernelError::LengthMismatch {
            expected: (out / samples + 1) * samples,
            actual: out,
        });
    }
    Ok(out / samples)
}

/// `out[r][k] += Σ_q basis_q(k) · Σ_p coef[p][r][q] · g_p[k]` for every
/// row `r < out.len() / samples`, then the optional rotation of `g`.
///
/// # Errors
/// [`KernelError::LengthMismatch`] when the planes are not
/// [`tiled_len`]`(paths, samples)`, `out` is not a whole number of rows, or
/// `coef` is not `paths × rows × order`; [`KernelError::UnsupportedOrder`]
/// for an order of 0 or above [`MAX_ORDER`].
///
/// # Examples
/// ```
/// use beatsim_kernels::factored::{Shared, accumulate_taylor, tiled_len};
/// use num_complex::Complex32;
/// // One path, g = [1, j] (tiled: 8 lanes, 2 used), two rows with
/// // coefficients 2 and −j, order 1.
/// let (mut re, mut im) = ([0.0_f32; 8], [0.0_f32; 8]);
/// re[0] = 1.0;
/// im[1] = 1.0;
/// let g = Shared { re: &mut re, im: &mut im, paths: 1, samples: 2, rotate_by: None };
/// let coef = [Complex32::new(2.0, 0.0), Complex32::new(0.0, -1.0)];
/// let mut out = [Complex32::new(0.0, 0.0); 4];
/// accumulate_taylor(g, &coef, 1, &mut out).unwrap();
/// assert_eq!(out[1], Complex32::new(0.0, 2.0));
/// assert_eq!(out[3], Complex32::new(1.0, 0.0));
/// ```
pub fn accumulate_taylor(
    g: Shared<'_>,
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
    g.check()?;
    let rows = check_rows(out.len(), g.samples)?;
    let n = g.paths * rows * order;
    if coef.len() != n {
        return Err(KernelError::LengthMismatch {
            expected: n,
            actual: coef.len(),
        });
    }
    if g.samples > 0 {
        active::factored::taylor(g, coef, order, out);
    }
    Ok(())
}

/// Exact per-pair offset vectors for [`accumulate_pairs`]: `pairs` tiled
/// sets of `paths` vectors (set `e` holds `e_{p,e}` for every path),
/// concatenated: element `(e, p, k)` at `e·tiled_len(paths, samples) +
/// tiled_index(paths, p, k)`.
#[derive(Debug, Clone, Copy)]
pub struct PairVectors<'a> {
    /// Real plane, `pairs · tiled_len(paths, samples)` values.
    pub re: &'a [f32],
    /// Imaginary plane.
    pub im: &'a [f32],
    /// Number of pair sets.
    pub pairs: usize,
}

/// `out[r][k] += Σ_p coef[p][r] · g_p[k] · e_{p, row_pair[r]}[k]` for every
/// row `r < out.len() / samples`, then the optional rotation of `g`.
///
/// # Errors
/// [`KernelError::LengthMismatch`] for planes, `coef` (`paths × rows`),
/// `row_pair` (`rows`) or `out` of the wrong length, or a `row_pair` entry
/// that is not below `e.pairs`.
///
/// # Examples
/// ```
/// use beatsim_kernels::factored::{PairVectors, Shared, accumulate_pairs};
/// use num_complex::Complex32;
/// // g = 1 on one sample; two pairs with e = j and −1; rows use pairs 1, 0.
/// let (mut re, mut im) = ([0.0_f32; 8], [0.0_f32; 8]);
/// re[0] = 1.0;
/// let (mut er, mut ei) = ([0.0_f32; 16], [0.0_f32; 16]);
/// ei[0] = 1.0;
/// er[8] = -1.0;
/// let e = PairVectors { re: &er, im: &ei, pairs: 2 };
/// let g = Shared { re: &mut re, im: &mut im, paths: 1, samples: 1, rotate_by: None };
/// let coef = [Complex32::new(1.0, 0.0); 2];
/// let mut out = [Complex32::new(0.0, 0.0); 2];
/// accumulate_pairs(g, e, &[1, 0], &coef, &mut out).unwrap();
/// assert_eq!(out, [Complex32::new(-1.0, 0.0), Complex32::new(0.0, 1.0)]);
/// ```
pub fn accumulate_pairs(
    g: Shared<'_>,
    e: PairVectors<'_>,
    row_pair: &[usize],
    coef: &[Complex32],
    out: &mut [Complex32],
) -> Result<(), KernelError> {
    let set = g.check()?;
    let rows = check_rows(out.len(), g.samples)?;
    for (actual, expected) in [
        (e.re.len(), e.pairs * set),
        (e.im.len(), e.pairs * set),
        (row_pair.len(), rows),
        (coef.len(), g.paths * rows),
    ] {
        if actual != expected {
            return Err(KernelError::LengthMismatch { expected, actual });
        }
    }
    if let Some(&bad) = row_pair.iter().find(|&&pair| pair >= e.pairs) {
        return Err(KernelError::LengthMismatch {
            expected: e.pairs,
            actual: bad + 1,
        });
    }
    if g.samples > 0 {
        active::factored::pairs(g, e, row_pair, coef, out);
    }
    Ok(())
}

/// `g ← g ⊙ w` element-wise (any layout; all four planes one length).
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

/// Writes `v_p[k] = amplitude_p · e^{j2πψ_p(k)}` for `k < samples` into a
/// tiled set of `tones.len()` vectors, exactly as
/// [`accumulate_tones`](crate::accumulate_tones) would add them (same
/// kernel, same rounding). Padding lanes are set to 0.
///
/// # Errors
/// [`KernelError::LengthMismatch`] unless both planes hold
/// [`tiled_len`]`(tones.len(), samples)` values.
///
/// # Examples
/// ```
/// use beatsim_kernels::{QuadraticTone, factored::{tiled_index, tiled_len, tones_to_tiled}};
/// use num_complex::Complex32;
/// let t = QuadraticTone::from_turns(0.0, 0.25, 0.0, Complex32::new(1.0, 0.0));
/// let (mut re, mut im) = ([0.0_f32; 8], [0.0_f32; 8]);
/// tones_to_tiled(&[t], 2, &mut re, &mut im).unwrap();
/// let k1 = tiled_index(1, 0, 1);
/// assert!((im[k1] - 1.0).abs() < 1e-7 && re[k1].abs() < 1e-7);
/// ```
pub fn tones_to_tiled(
    tones: &[QuadraticTone],
    samples: usize,
    re: &mut [f32],
    im: &mut [f32],
) -> Result<(), KernelError> {
    let n = tiled_len(tones.len(), samples);
    for actual in [re.len(), im.len()] {
        if actual != n {
            return Err(KernelError::LengthMismatch {
                expected: n,
                actual,
            });
        }
    }
    active::tones_to_tiled(tones, samples, re, im);
    Ok(())
}

/// The basis functions `basis_q(k) = (j2π(k − k₀))^q / q!`, `k₀ = (K − 1)/2`,
/// for `q < order`, as [`accumulate_taylor`] evaluates them (f32).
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
