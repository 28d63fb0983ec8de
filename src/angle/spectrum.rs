//! Spatial spectra over a scan grid: Bartlett (conventional beamformer),
//! Capon/MVDR with diagonal loading, and MUSIC; and a peak picker.
//!
//! All take the `N × N` sample covariance `R` (row-major, Hermitian; see
//! [`sample_covariance`](super::sample_covariance)), a [`Steering`] and a
//! [`ScanGrid`], and write one real value per direction into `out`
//! (`[elevation][azimuth]`). Scratch space is caller-provided; its length
//! is given by the `*_scratch_len` functions.
//!
//! | method | spectrum | unit |
//! |---|---|---|
//! | Bartlett | `P_B(u) = aᴴ R a / N²` | power (a unit-power plane wave from `u` gives 1) |
//! | Capon | `P_C(u) = 1 / (aᴴ (R + δI)⁻¹ a)`, `δ = loading·tr(R)/N` | power |
//! | MUSIC | `P_M(u) = aᴴa / (aᴴ E_n E_nᴴ a)` | dimensionless pseudo-spectrum |

use num_complex::Complex;

use super::linalg::{EigenReport, MAX_EIGEN_DIM, check_hermitian, cholesky_in_place};
use super::linalg::{forward_substitute, hermitian_eigen};
use super::steering::{ScanGrid, Steering};
use crate::error::{Error, buffer_len, non_negative};

type C64 = Complex<f64>;

/// Scratch length (complex elements) of [`bartlett_spectrum`]: `N`.
pub const fn bartlett_scratch_len(channels: usize) -> usize {
    channels
}

/// Scratch length (complex elements) of [`capon_spectrum`]: `N² + N`
/// (saturating at `usize::MAX`, which no buffer has).
pub const fn capon_scratch_len(channels: usize) -> usize {
    channels.saturating_mul(channels).saturating_add(channels)
}

/// Scratch length (complex elements) of [`music_spectrum`]: `2N² + N`
/// (saturating at `usize::MAX`).
pub const fn music_scratch_len(channels: usize) -> usize {
    channels
        .saturating_mul(channels)
        .saturating_mul(2)
        .saturating_add(channels)
}

/// Validates the common inputs; returns N.
fn check_common(
    steering: &Steering<'_>,
    covariance: &[C64],
    grid: &ScanGrid<'_>,
    scratch_len: usize,
    scratch: &[C64],
    out: &[f64],
) -> Result<usize, Error> {
    let n = steering.channels();
    check_hermitian("covariance", covariance, n)?;
    grid.validate()?;
    buffer_len("scratch", scratch_len, scratch.len())?;
    buffer_len("spectrum", grid.len(), out.len())?;
    Ok(n)
}

/// Bartlett (conventional, delay-and-sum) spectrum
/// `P_B(u) = a(u)ᴴ R a(u) / N²`: the output power of the beamformer
/// `w = a/N`. Its main lobe is the array's Fourier resolution: for a
/// λ/2 ULA of N elements the first nulls sit at `±2/N` in `sin θ`.
///
/// `scratch` holds [`bartlett_scratch_len`]`(N)` elements.
///
/// # Errors
/// [`Error::BufferSize`] for a wrong covariance, scratch or output length;
/// [`Error::NotFinite`] / [`Error::Inconsistent`] for a non-finite or
/// non-Hermitian covariance; as [`ScanGrid::validate`].
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, Complex};
/// use beatsim::angle::{bartlett_spectrum, ScanGrid, Steering};
/// let array = AntennaArray::ula(1, 4, 0.004).unwrap();
/// let s = Steering::new(&array, 0.004).unwrap();
/// // One unit-power snapshot from 30°: R = a aᴴ.
/// let mut a = [Complex::new(0.0, 0.0); 4];
/// s.vector_az_el_deg(30.0, 0.0, &mut a).unwrap();
/// let r: Vec<Complex<f64>> = (0..16).map(|k| a[k / 4] * a[k % 4].conj()).collect();
/// let az = [0.0, 30.0];
/// let (mut scratch, mut p) = ([Complex::new(0.0, 0.0); 4], [0.0; 2]);
/// bartlett_spectrum(&s, &r, ScanGrid::azimuth_cut(&az), &mut scratch, &mut p).unwrap();
/// assert!((p[1] - 1.0).abs() < 1e-12 && p[0] < 0.1);
/// ```
pub fn bartlett_spectrum(
    steering: &Steering<'_>,
    covariance: &[C64],
    grid: ScanGrid<'_>,
    scratch: &mut [C64],
    out: &mut [f64],
) -> Result<(), Error> {
    let n = steering.channels();
    check_common(steering, covariance, &grid, n, scratch, out)?;
    let norm = 1.0 / (n * n) as f64;
    for (k, p) in out.iter_mut().enumerate() {
        steering.fill(grid.direction(k), scratch);
        *p = quadratic_form(covariance, scratch, n) * norm;
    }
    Ok(())
}

/// `Re(aᴴ R a)` for Hermitian `R`.
fn quadratic_form(r: &[C64], a: &[C64], n: usize) -> f64 {
    let mut acc = 0.0;
    for i in 0..n {
        let mut row = C64::new(0.0, 0.0);
        for j in 0..n {
            row += r[i * n + j] * a[j];
        }
        acc += (a[i].conj() * row).re;
    }
    acc
}

/// Capon / MVDR spectrum with diagonal loading,
/// `P_C(u) = 1 / (a(u)ᴴ (R + δI)⁻¹ a(u))`, `δ = loading·tr(R)/N`: the
/// output power of the minimum-variance distortionless beamformer
/// `w = R_δ⁻¹a / (aᴴR_δ⁻¹a)`.
///
/// `loading` is the fraction of the average channel power `tr(R)/N` added
/// to the diagonal (0 for none; 10⁻³–10⁻² is usual against few snapshots or
/// steering errors). With `δ → ∞` the spectrum tends to
/// `δ/N + P_B(u) + O(1/δ)`: Capon becomes Bartlett plus a constant.
/// `R + δI` is factorised once (Cholesky, `R_δ = L Lᴴ`) and each direction
/// costs one forward substitution: `aᴴR_δ⁻¹a = ‖L⁻¹a‖²`.
///
/// An all-zero covariance (no signal, no noise) gives an all-zero spectrum.
/// `scratch` holds [`capon_scratch_len`]`(N)` elements.
///
/// # Errors
/// As [`bartlett_spectrum`]; [`Error::Negative`] / [`Error::NotFinite`] for
/// a bad `loading`; [`Error::NotPositiveDefinite`] when `R + δI` is singular
/// (e.g. fewer snapshots than channels and no loading).
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, Complex};
/// use beatsim::angle::{capon_scratch_len, capon_spectrum, ScanGrid, Steering};
/// let array = AntennaArray::ula(1, 4, 0.004).unwrap();
/// let s = Steering::new(&array, 0.004).unwrap();
/// // White noise of unit power: R = I, so P_C = 1/(N/(1+δ)) everywhere.
/// let mut r = [Complex::new(0.0, 0.0); 16];
/// for i in 0..4 { r[i * 5] = Complex::new(1.0, 0.0); }
/// let az = [-20.0, 45.0];
/// let mut scratch = vec![Complex::new(0.0, 0.0); capon_scratch_len(4)];
/// let mut p = [0.0; 2];
/// capon_spectrum(&s, &r, 0.5, ScanGrid::azimuth_cut(&az), &mut scratch, &mut p).unwrap();
/// assert!((p[0] - 1.5 / 4.0).abs() < 1e-12 && (p[1] - 1.5 / 4.0).abs() < 1e-12);
/// ```
pub fn capon_spectrum(
    steering: &Steering<'_>,
    covariance: &[C64],
    loading: f64,
    grid: ScanGrid<'_>,
    scratch: &mut [C64],
    out: &mut [f64],
) -> Result<(), Error> {
    let n = steering.channels();
    check_common(
        steering,
        covariance,
        &grid,
        capon_scratch_len(n),
        scratch,
        out,
    )?;
    non_negative("loading", loading)?;
    if (0..n).all(|i| covariance[i * n + i].re == 0.0) {
        // A positive semi-definite matrix with zero trace is zero: no power.
        out.fill(0.0);
        return Ok(());
    }
    let (l, a) = scratch.split_at_mut(n * n);
    loaded_cholesky(covariance, loading, n, l)?;
    for (k, p) in out.iter_mut().enumerate() {
        steering.fill(grid.direction(k), a);
        forward_substitute(l, n, a)?;
        let q: f64 = a.iter().map(|x| x.norm_sqr()).sum();
        *p = 1.0 / q;
    }
    Ok(())
}

/// Copies `R + δI` (δ = loading·tr(R)/N) into `l` and factorises it.
pub(crate) fn loaded_cholesky(
    covariance: &[C64],
    loading: f64,
    n: usize,
    l: &mut [C64],
) -> Result<(), Error> {
    let trace: f64 = (0..n).map(|i| covariance[i * n + i].re).sum();
    let delta = loading * trace / n as f64;
    if !delta.is_finite() {
        return Err(Error::NotFinite {
            parameter: "loading",
        });
    }
    l.copy_from_slice(covariance);
    for i in 0..n {
        l[i * n + i] += C64::new(delta, 0.0);
    }
    cholesky_in_place(l, n).map_err(|e| match e {
        Error::NotPositiveDefinite { pivot, .. } => Error::NotPositiveDefinite {
            parameter: "loaded covariance",
            pivot,
        },
        other => other,
    })
}

/// MUSIC pseudo-spectrum `P_M(u) = aᴴa / (aᴴ E_n E_nᴴ a)` for `sources`
/// uncorrelated sources.
///
/// The covariance is eigen-decomposed ([`hermitian_eigen`], cyclic Jacobi,
/// `N ≤ 64`); the eigenvectors of the `N − sources` smallest eigenvalues span
/// the noise subspace `E_n`, to which every source's steering vector is
/// orthogonal when `R = A S Aᴴ + σ²I` exactly. The denominator is floored
/// at `N·ε²` (so the value is at most `1/ε² ≈ 2·10³¹`).
/// `eigenvalues` receives all N eigenvalues in ascending order (useful to
/// choose `sources`); the return value reports the Jacobi iteration.
/// Works for any array geometry on the grid; for coherent sources apply
/// [`forward_backward_average`](super::forward_backward_average) first
/// (ULA).
///
/// `scratch` holds [`music_scratch_len`]`(N)` elements.
///
/// # Errors
/// As [`bartlett_spectrum`]; [`Error::TooMany`] for `N > 64`;
/// [`Error::OutOfRange`] unless `1 ≤ sources ≤ N − 1` (at least one noise
/// eigenvector is needed); [`Error::BufferSize`] for `eigenvalues`; as
/// [`hermitian_eigen`].
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, Complex};
/// use beatsim::angle::{music_scratch_len, music_spectrum, ScanGrid, Steering};
/// let array = AntennaArray::ula(1, 4, 0.004).unwrap();
/// let s = Steering::new(&array, 0.004).unwrap();
/// // One source at −12° in unit noise: R = a aᴴ + I.
/// let mut a = [Complex::new(0.0, 0.0); 4];
/// s.vector_az_el_deg(-12.0, 0.0, &mut a).unwrap();
/// let r: Vec<Complex<f64>> = (0..16)
///     .map(|k| a[k / 4] * a[k % 4].conj() + if k % 5 == 0 { 1.0 } else { 0.0 })
///     .collect();
/// let az = [-12.0, 0.0];
/// let mut scratch = vec![Complex::new(0.0, 0.0); music_scratch_len(4)];
/// let (mut w, mut p) = ([0.0; 4], [0.0; 2]);
/// music_spectrum(&s, &r, 1, ScanGrid::azimuth_cut(&az), &mut scratch, &mut w, &mut p).unwrap();
/// assert!(p[0] > 1e10 && p[1] < 10.0);
/// assert!((w[3] - 5.0).abs() < 1e-12); // N·1 + σ²
/// ```
pub fn music_spectrum(
    steering: &Steering<'_>,
    covariance: &[C64],
    sources: usize,
    grid: ScanGrid<'_>,
    scratch: &mut [C64],
    eigenvalues: &mut [f64],
    out: &mut [f64],
) -> Result<EigenReport, Error> {
    let n = steering.channels();
    if n > MAX_EIGEN_DIM {
        return Err(Error::TooMany {
            parameter: "channels (MUSIC)",
            count: n,
            max: MAX_EIGEN_DIM,
        });
    }
    check_common(
        steering,
        covariance,
        &grid,
        music_scratch_len(n),
        scratch,
        out,
    )?;
    if sources == 0 || sources >= n {
        return Err(Error::OutOfRange {
            parameter: "sources",
            value: sources as f64,
            min: 1.0,
            max: n as f64 - 1.0,
        });
    }
    let (work, rest) = scratch.split_at_mut(n * n);
    let (v, a) = rest.split_at_mut(n * n);
    work.copy_from_slice(covariance);
    let report = hermitian_eigen(work, n, eigenvalues, v)?;
    let noise = n - sources;
    let floor = n as f64 * f64::EPSILON * f64::EPSILON;
    for (k, p) in out.iter_mut().enumerate() {
        steering.fill(grid.direction(k), a);
        let mut denom = 0.0;
        for col in 0..noise {
            let mut dot = C64::new(0.0, 0.0);
            for (i, ai) in a.iter().enumerate() {
                dot += v[i * n + col].conj() * ai;
            }
            denom += dot.norm_sqr();
        }
        *p = n as f64 / denom.max(floor);
    }
    Ok(report)
}

/// Indices of the local maxima of a 1-D spectrum whose value is at least
/// `min_relative` times the global maximum, highest first; writes up to
/// `out.len()` of them and returns how many it wrote. A local maximum is
/// strictly above its left neighbour and not below its right one; the two
/// end points never count (a maximum at the edge of the scan is not a
/// resolved peak). NaN values are never peaks.
///
/// # Examples
/// ```
/// use beatsim::angle::find_peaks;
/// let p = [0.0, 1.0, 0.5, 3.0, 2.0, 2.5, 0.0];
/// let mut idx = [0; 4];
/// assert_eq!(find_peaks(&p, 0.3, &mut idx), 3);
/// assert_eq!(&idx[..3], &[3, 5, 1]);
/// assert_eq!(find_peaks(&p, 0.8, &mut idx), 2);
/// ```
pub fn find_peaks(spectrum: &[f64], min_relative: f64, out: &mut [usize]) -> usize {
    let max = spectrum
        .iter()
        .copied()
        .filter(|x| !x.is_nan())
        .fold(f64::NEG_INFINITY, f64::max);
    let threshold = min_relative * max;
    let mut written = 0;
    for i in 1..spectrum.len().saturating_sub(1) {
        let (l, c, r) = (spectrum[i - 1], spectrum[i], spectrum[i + 1]);
        if !(c > l && c >= r && c >= threshold) {
            continue;
        }
        // Insert into the descending list, dropping the smallest if full.
        let mut pos = written;
        while pos > 0 && spectrum[out[pos - 1]] < c {
            pos -= 1;
        }
        if pos >= out.len() {
            continue;
        }
        let end = written.min(out.len() - 1);
        let mut k = end;
        while k > pos {
            out[k] = out[k - 1];
            k -= 1;
        }
        out[pos] = i;
        written = (written + 1).min(out.len());
    }
    written
}
