//! Small dense complex linear algebra in f64 for the angle estimators:
//! Hermitian eigen-decomposition (cyclic complex Jacobi), Cholesky
//! factorisation, triangular solves and the Hermitian inverse.
//!
//! Matrices are `n × n`, row-major in caller-provided slices
//! (`a[i·n + j]` is row `i`, column `j`); nothing allocates.
//!
//! # Limits
//! - [`hermitian_eigen`]: `n ≤` [`MAX_EIGEN_DIM`] (64). One cyclic sweep
//!   costs about `4n³` complex multiply-adds; the method converges
//!   quadratically (measured: 7–12 sweeps for `16 ≤ n ≤ 64`). It stops when the
//!   off-diagonal Frobenius norm is at most [`JACOBI_TOLERANCE`] times the
//!   Frobenius norm of the input, and gives up after [`JACOBI_MAX_SWEEPS`].
//! - Cholesky: any `n`; a pivot that is not positive and larger than
//!   `n·ε·max|a_ii|` is reported as not positive definite.

use num_complex::Complex;

use crate::error::{Error, buffer_len, checked_size};

type C64 = Complex<f64>;

/// Largest matrix order [`hermitian_eigen`] accepts.
pub const MAX_EIGEN_DIM: usize = 64;
/// Relative off-diagonal norm at which the Jacobi iteration stops.
pub const JACOBI_TOLERANCE: f64 = 1e-15;
/// Sweeps after which the Jacobi iteration reports [`Error::NotConverged`].
pub const JACOBI_MAX_SWEEPS: usize = 60;

/// What [`hermitian_eigen`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EigenReport {
    /// Cyclic sweeps performed.
    pub sweeps: usize,
    /// Off-diagonal Frobenius norm left, relative to the input's Frobenius
    /// norm (≤ [`JACOBI_TOLERANCE`]).
    pub relative_off_diagonal: f64,
}

/// Checks that `a` is an `n × n` finite Hermitian matrix (to a relative
/// `1e-12` of its largest entry) and returns its Frobenius norm.
///
/// # Errors
/// [`Error::SizeOverflow`] if `n²` overflows `usize`;
/// [`Error::BufferSize`] for a wrong length, [`Error::NotFinite`] for a
/// non-finite entry, [`Error::Inconsistent`] when it is not Hermitian.
///
/// # Examples
/// ```
/// use beatsim::Complex;
/// use beatsim::angle::linalg::check_hermitian;
/// let c = |re: f64, im: f64| Complex::new(re, im);
/// assert_eq!(check_hermitian("r", &[c(3.0, 0.0), c(0.0, 4.0), c(0.0, -4.0), c(0.0, 0.0)], 2), Ok(41f64.sqrt()));
/// assert!(check_hermitian("r", &[c(1.0, 0.0), c(1.0, 0.0), c(0.0, 0.0), c(1.0, 0.0)], 2).is_err());
/// ```
pub fn check_hermitian(parameter: &'static str, a: &[C64], n: usize) -> Result<f64, Error> {
    buffer_len(parameter, checked_size(parameter, &[n, n])?, a.len())?;
    let mut frob2 = 0.0;
    let mut max_abs: f64 = 0.0;
    for x in a {
        if !(x.re.is_finite() && x.im.is_finite()) {
            return Err(Error::NotFinite { parameter });
        }
        frob2 += x.norm_sqr();
        max_abs = max_abs.max(x.norm());
    }
    let tol = 1e-12 * max_abs;
    for i in 0..n {
        for j in i..n {
            if (a[i * n + j] - a[j * n + i].conj()).norm() > tol {
                return Err(Error::Inconsistent {
                    what: "matrix is not Hermitian",
                });
            }
        }
    }
    Ok(libm::sqrt(frob2))
}

/// Eigen-decomposition `A = V Λ Vᴴ` of a Hermitian matrix by the cyclic
/// complex Jacobi method.
///
/// `a` is overwritten (it ends diagonal). On return `eigenvalues` holds the
/// eigenvalues in **ascending** order and column `k` of `eigenvectors`
/// (`eigenvectors[i·n + k]`, `i = 0..n`) the unit eigenvector of
/// `eigenvalues[k]`; `V` is unitary to rounding.
///
/// Each rotation zeroes one off-diagonal pair `(p, q)`: the phase of
/// `a_pq` is removed by `diag(1, e^{−jφ})`, then a real Jacobi rotation with
/// `t = sgn(ζ)/(|ζ| + √(1 + ζ²))`, `ζ = (a_qq − a_pp)/(2|a_pq|)` diagonalises
/// the 2 × 2 block.
///
/// # Errors
/// [`Error::ZeroCount`] for `n = 0`, [`Error::TooMany`] for
/// `n >` [`MAX_EIGEN_DIM`], [`Error::BufferSize`] for wrong buffer lengths,
/// as [`check_hermitian`] for the input, [`Error::NotConverged`] after
/// [`JACOBI_MAX_SWEEPS`] sweeps (not observed for finite Hermitian input).
///
/// # Examples
/// ```
/// use beatsim::Complex;
/// use beatsim::angle::linalg::hermitian_eigen;
/// // [[2, j], [−j, 2]] has eigenvalues 1 and 3.
/// let j = Complex::new(0.0, 1.0);
/// let mut a = [Complex::new(2.0, 0.0), j, -j, Complex::new(2.0, 0.0)];
/// let (mut w, mut v) = ([0.0; 2], [Complex::new(0.0, 0.0); 4]);
/// hermitian_eigen(&mut a, 2, &mut w, &mut v).unwrap();
/// assert!((w[0] - 1.0).abs() < 1e-14 && (w[1] - 3.0).abs() < 1e-14);
/// ```
pub fn hermitian_eigen(
    a: &mut [C64],
    n: usize,
    eigenvalues: &mut [f64],
    eigenvectors: &mut [C64],
) -> Result<EigenReport, Error> {
    if n == 0 {
        return Err(Error::ZeroCount {
            parameter: "matrix order",
        });
    }
    if n > MAX_EIGEN_DIM {
        return Err(Error::TooMany {
            parameter: "matrix order (Jacobi eigen-decomposition)",
            count: n,
            max: MAX_EIGEN_DIM,
        });
    }
    buffer_len("eigenvalues", n, eigenvalues.len())?;
    buffer_len(
        "eigenvectors",
        checked_size("eigenvectors", &[n, n])?,
        eigenvectors.len(),
    )?;
    let frob = check_hermitian("matrix", a, n)?;
    for i in 0..n {
        // Exactly Hermitian from here on: real diagonal.
        a[i * n + i].im = 0.0;
        for j in 0..n {
            eigenvectors[i * n + j] = C64::new(if i == j { 1.0 } else { 0.0 }, 0.0);
        }
    }
    let off = |a: &[C64]| {
        let mut s = 0.0;
        for i in 0..n {
            for j in 0..n {
                if i != j {
                    s += a[i * n + j].norm_sqr();
                }
            }
        }
        libm::sqrt(s)
    };
    let scale = if frob > 0.0 { frob } else { 1.0 };
    let mut sweeps = 0;
    let mut rel = off(a) / scale;
    while rel > JACOBI_TOLERANCE {
        if sweeps == JACOBI_MAX_SWEEPS {
            return Err(Error::NotConverged {
                what: "Jacobi eigen-decomposition",
                iterations: sweeps,
            });
        }
        for p in 0..n {
            for q in (p + 1)..n {
                rotate(a, eigenvectors, n, p, q);
            }
        }
        sweeps += 1;
        rel = off(a) / scale;
    }
    for (i, w) in eigenvalues.iter_mut().enumerate() {
        *w = a[i * n + i].re;
    }
    sort_ascending(eigenvalues, eigenvectors, n);
    Ok(EigenReport {
        sweeps,
        relative_off_diagonal: rel,
    })
}

/// One Jacobi rotation zeroing `a[p][q]` and `a[q][p]`; accumulates `V ← V·G`.
fn rotate(a: &mut [C64], v: &mut [C64], n: usize, p: usize, q: usize) {
    let apq = a[p * n + q];
    let b = apq.norm();
    if b == 0.0 {
        return;
    }
    let e = apq / b; // e^{jφ}
    let (alpha, beta) = (a[p * n + p].re, a[q * n + q].re);
    let zeta = (beta - alpha) / (2.0 * b);
    let t = if zeta >= 0.0 {
        1.0 / (zeta + libm::sqrt(1.0 + zeta * zeta))
    } else {
        -1.0 / (-zeta + libm::sqrt(1.0 + zeta * zeta))
    };
    let c = 1.0 / libm::sqrt(1.0 + t * t);
    let s = t * c;
    // G = [[c, s], [−s·e^{−jφ}, c·e^{−jφ}]] on rows/columns p, q.
    let gqp = -e.conj() * s;
    let gqq = e.conj() * c;
    // A ← A·G (columns p and q).
    for k in 0..n {
        let (x, y) = (a[k * n + p], a[k * n + q]);
        a[k * n + p] = x * c + y * gqp;
        a[k * n + q] = x * s + y * gqq;
    }
    // A ← Gᴴ·A (rows p and q).
    for k in 0..n {
        let (x, y) = (a[p * n + k], a[q * n + k]);
        a[p * n + k] = x * c + y * gqp.conj();
        a[q * n + k] = x * s + y * gqq.conj();
    }
    a[p * n + q] = C64::new(0.0, 0.0);
    a[q * n + p] = C64::new(0.0, 0.0);
    a[p * n + p].im = 0.0;
    a[q * n + q].im = 0.0;
    for k in 0..n {
        let (x, y) = (v[k * n + p], v[k * n + q]);
        v[k * n + p] = x * c + y * gqp;
        v[k * n + q] = x * s + y * gqq;
    }
}

/// Selection sort of the eigenvalues, swapping eigenvector columns along.
fn sort_ascending(w: &mut [f64], v: &mut [C64], n: usize) {
    for i in 0..n {
        let mut best = i;
        for j in (i + 1)..n {
            if w[j] < w[best] {
                best = j;
            }
        }
        if best != i {
            w.swap(i, best);
            for k in 0..n {
                v.swap(k * n + i, k * n + best);
            }
        }
    }
}

/// In-place Cholesky factorisation `A = L Lᴴ` of a Hermitian positive
/// definite matrix: on return the lower triangle of `a` (diagonal included,
/// real and positive) holds `L`; the strict upper triangle is set to zero.
/// Only the lower triangle of the input is read.
///
/// # Errors
/// [`Error::SizeOverflow`] if `n²` overflows `usize`;
/// [`Error::BufferSize`] for a wrong length, [`Error::NotFinite`] for a
/// non-finite entry, [`Error::NotPositiveDefinite`] when a pivot is not
/// larger than `n·ε·max|a_ii|` (singular or indefinite matrix; a sample
/// covariance from fewer snapshots than channels needs diagonal loading).
///
/// # Examples
/// ```
/// use beatsim::Complex;
/// use beatsim::angle::linalg::cholesky_in_place;
/// let mut a = [Complex::new(4.0, 0.0), Complex::new(0.0, 2.0),
///              Complex::new(0.0, -2.0), Complex::new(2.0, 0.0)];
/// cholesky_in_place(&mut a, 2).unwrap();
/// assert_eq!(a[0].re, 2.0);
/// assert!((a[2] - Complex::new(0.0, -1.0)).norm() < 1e-15);
/// assert!((a[3].re - 1.0).abs() < 1e-15);
/// ```
pub fn cholesky_in_place(a: &mut [C64], n: usize) -> Result<(), Error> {
    buffer_len("matrix", checked_size("matrix", &[n, n])?, a.len())?;
    let mut max_diag: f64 = 0.0;
    for i in 0..n {
        for j in 0..=i {
            let x = a[i * n + j];
            if !(x.re.is_finite() && x.im.is_finite()) {
                return Err(Error::NotFinite {
                    parameter: "matrix",
                });
            }
        }
        max_diag = max_diag.max(a[i * n + i].re.abs());
    }
    let floor = n as f64 * f64::EPSILON * max_diag;
    for j in 0..n {
        let mut d = a[j * n + j].re;
        for k in 0..j {
            d -= a[j * n + k].norm_sqr();
        }
        // Also catches a NaN pivot.
        if d.is_nan() || d <= floor {
            return Err(Error::NotPositiveDefinite {
                parameter: "matrix",
                pivot: j,
            });
        }
        let l_jj = libm::sqrt(d);
        a[j * n + j] = C64::new(l_jj, 0.0);
        for i in (j + 1)..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k].conj();
            }
            a[i * n + j] = s / l_jj;
        }
        for i in 0..j {
            a[i * n + j] = C64::new(0.0, 0.0);
        }
    }
    Ok(())
}

/// Solves `L y = b` in place (`b ← L⁻¹ b`) for the lower-triangular `L`
/// [`cholesky_in_place`] leaves.
///
/// # Errors
/// [`Error::SizeOverflow`] if `n²` overflows `usize`;
/// [`Error::BufferSize`] for wrong lengths.
pub fn forward_substitute(l: &[C64], n: usize, b: &mut [C64]) -> Result<(), Error> {
    buffer_len("factor", checked_size("factor", &[n, n])?, l.len())?;
    buffer_len("right-hand side", n, b.len())?;
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i].re;
    }
    Ok(())
}

/// Solves `Lᴴ x = y` in place (`y ← L⁻ᴴ y`).
///
/// # Errors
/// [`Error::SizeOverflow`] if `n²` overflows `usize`;
/// [`Error::BufferSize`] for wrong lengths.
pub fn backward_substitute(l: &[C64], n: usize, y: &mut [C64]) -> Result<(), Error> {
    buffer_len("factor", checked_size("factor", &[n, n])?, l.len())?;
    buffer_len("right-hand side", n, y.len())?;
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in (i + 1)..n {
            s -= l[k * n + i].conj() * y[k];
        }
        y[i] = s / l[i * n + i].re;
    }
    Ok(())
}

/// Solves `A x = b` in place for the Cholesky factor `L` of `A`
/// ([`forward_substitute`] then [`backward_substitute`]).
///
/// # Errors
/// [`Error::SizeOverflow`] if `n²` overflows `usize`;
/// [`Error::BufferSize`] for wrong lengths.
///
/// # Examples
/// ```
/// use beatsim::Complex;
/// use beatsim::angle::linalg::{cholesky_in_place, cholesky_solve};
/// let c = |re: f64, im: f64| Complex::new(re, im);
/// let mut l = [c(4.0, 0.0), c(0.0, 2.0), c(0.0, -2.0), c(2.0, 0.0)];
/// cholesky_in_place(&mut l, 2).unwrap();
/// // A·(1, j) = (4 + 2j·j, −2j + 2j) = (2, 0).
/// let mut b = [c(2.0, 0.0), c(0.0, 0.0)];
/// cholesky_solve(&l, 2, &mut b).unwrap();
/// assert!((b[0] - c(1.0, 0.0)).norm() < 1e-15 && (b[1] - c(0.0, 1.0)).norm() < 1e-15);
/// ```
pub fn cholesky_solve(l: &[C64], n: usize, b: &mut [C64]) -> Result<(), Error> {
    forward_substitute(l, n, b)?;
    backward_substitute(l, n, b)
}

/// Inverse of a Hermitian positive definite matrix: `a` is overwritten by
/// its Cholesky factor and `inverse` receives `A⁻¹` (row-major);
/// `column` is an `n`-element scratch vector.
///
/// # Errors
/// As [`cholesky_in_place`]; [`Error::BufferSize`] for wrong lengths.
///
/// # Examples
/// ```
/// use beatsim::Complex;
/// use beatsim::angle::linalg::hermitian_inverse;
/// let mut a = [Complex::new(2.0, 0.0), Complex::new(1.0, 1.0),
///              Complex::new(1.0, -1.0), Complex::new(3.0, 0.0)];
/// let mut inv = [Complex::new(0.0, 0.0); 4];
/// let mut col = [Complex::new(0.0, 0.0); 2];
/// hermitian_inverse(&mut a, 2, &mut inv, &mut col).unwrap();
/// // det = 6 − 2 = 4: A⁻¹ = [[3, −1−j], [−1+j, 2]] / 4.
/// assert!((inv[1] - Complex::new(-0.25, -0.25)).norm() < 1e-15);
/// ```
pub fn hermitian_inverse(
    a: &mut [C64],
    n: usize,
    inverse: &mut [C64],
    column: &mut [C64],
) -> Result<(), Error> {
    buffer_len("inverse", checked_size("inverse", &[n, n])?, inverse.len())?;
    buffer_len("column scratch", n, column.len())?;
    cholesky_in_place(a, n)?;
    for j in 0..n {
        for (i, x) in column.iter_mut().enumerate() {
            *x = C64::new(if i == j { 1.0 } else { 0.0 }, 0.0);
        }
        cholesky_solve(a, n, column)?;
        for i in 0..n {
            inverse[i * n + j] = column[i];
        }
    }
    Ok(())
}
