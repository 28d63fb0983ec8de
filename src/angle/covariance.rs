//! Sample covariance of virtual-array snapshots and forward–backward
//! averaging.
//!
//! A snapshot `x_l ∈ ℂᴺ` is the vector of the `N` virtual channels at one
//! range bin (or one sample) of one chirp `l`; the sample covariance of `L`
//! snapshots is `R = (1/L) Σ_l x_l x_lᴴ`, i.e. `R[i][j] = (1/L) Σ_l
//! x_l[i]·conj(x_l[j])`, accumulated in f64 whatever the input precision.
//! `R` is stored row-major in an `N × N` caller buffer and is exactly
//! Hermitian (the lower triangle is the conjugate of the upper).

use num_complex::Complex;
use num_traits::Float;

use crate::array::AntennaArray;
use crate::error::{Error, buffer_len, checked_size};
use crate::mimo::CubeShape;

type C64 = Complex<f64>;

/// Largest number of virtual channels the angle estimators accept.
pub const MAX_CHANNELS: usize = 256;

/// Sample covariance of snapshots stored `[snapshot][channel]`
/// (`snapshots[l·channels + c]`) into the `channels × channels` buffer
/// `out`. Returns the number of snapshots `L`.
///
/// # Errors
/// [`Error::ZeroCount`] for no channel or no snapshot, [`Error::TooMany`]
/// beyond [`MAX_CHANNELS`], [`Error::Inconsistent`] when the snapshot
/// buffer is not a whole number of snapshots, [`Error::BufferSize`] for
/// `out`, [`Error::NotFinite`] for a NaN or infinite sample.
///
/// # Examples
/// ```
/// use beatsim::Complex;
/// use beatsim::angle::sample_covariance;
/// // Two snapshots of two channels: x₀ = (1, j), x₁ = (1, −j).
/// let j = Complex::new(0.0, 1.0);
/// let x = [Complex::new(1.0, 0.0), j, Complex::new(1.0, 0.0), -j];
/// let mut r = [Complex::new(0.0, 0.0); 4];
/// assert_eq!(sample_covariance(&x, 2, &mut r).unwrap(), 2);
/// // R = [[1, 0], [0, 1]]: the two phase patterns average out.
/// assert_eq!(r[1], Complex::new(0.0, 0.0));
/// assert_eq!(r[3], Complex::new(1.0, 0.0));
/// ```
pub fn sample_covariance<F: Float>(
    snapshots: &[Complex<F>],
    channels: usize,
    out: &mut [C64],
) -> Result<usize, Error> {
    check_channels(channels)?;
    if snapshots.len() % channels != 0 {
        return Err(Error::Inconsistent {
            what: "snapshot buffer length is not a multiple of the channel count",
        });
    }
    let count = snapshots.len() / channels;
    accumulate(channels, count, out, |l, c| snapshots[l * channels + c])?;
    Ok(count)
}

/// Sample covariance at range bin (or sample) `range_bin` of a cube laid
/// out `[chirp][channel][sample]` ([`CubeShape`]): the snapshots are the
/// chirps, `x_l[c] = cube[shape.index(l, c, range_bin)]`. Returns the number
/// of snapshots (`shape.chirps`).
///
/// # Errors
/// As [`sample_covariance`]; [`Error::BufferSize`] when `cube` does not
/// hold `shape`; [`Error::OutOfRange`] for a bin past `shape.samples`.
///
/// # Examples
/// ```
/// use beatsim::Complex;
/// use beatsim::angle::covariance_at_range_bin;
/// use beatsim::mimo::CubeShape;
/// let shape = CubeShape { chirps: 1, channels: 2, samples: 3 };
/// let mut cube = [Complex::new(0.0_f32, 0.0); 6];
/// cube[shape.index(0, 1, 2)] = Complex::new(2.0, 0.0);
/// let mut r = [Complex::new(0.0, 0.0); 4];
/// covariance_at_range_bin(&cube, shape, 2, &mut r).unwrap();
/// assert_eq!(r[3].re, 4.0);
/// ```
pub fn covariance_at_range_bin<F: Float>(
    cube: &[Complex<F>],
    shape: CubeShape,
    range_bin: usize,
    out: &mut [C64],
) -> Result<usize, Error> {
    check_channels(shape.channels)?;
    buffer_len("cube", shape.len(), cube.len())?;
    if range_bin >= shape.samples {
        return Err(Error::OutOfRange {
            parameter: "range_bin",
            value: range_bin as f64,
            min: 0.0,
            max: shape.samples as f64 - 1.0,
        });
    }
    accumulate(shape.channels, shape.chirps, out, |l, c| {
        cube[shape.index(l, c, range_bin)]
    })?;
    Ok(shape.chirps)
}

fn check_channels(channels: usize) -> Result<(), Error> {
    if channels == 0 {
        return Err(Error::ZeroCount {
            parameter: "channels",
        });
    }
    if channels > MAX_CHANNELS {
        return Err(Error::TooMany {
            parameter: "channels",
            count: channels,
            max: MAX_CHANNELS,
        });
    }
    Ok(())
}

fn to_c64<F: Float>(x: Complex<F>) -> Result<C64, Error> {
    let re = x.re.to_f64().unwrap_or(f64::NAN);
    let im = x.im.to_f64().unwrap_or(f64::NAN);
    if re.is_finite() && im.is_finite() {
        Ok(C64::new(re, im))
    } else {
        Err(Error::NotFinite {
            parameter: "snapshots",
        })
    }
}

fn accumulate<F: Float>(
    n: usize,
    count: usize,
    out: &mut [C64],
    get: impl Fn(usize, usize) -> Complex<F>,
) -> Result<(), Error> {
    buffer_len(
        "covariance",
        checked_size("covariance", &[n, n])?,
        out.len(),
    )?;
    if count == 0 {
        return Err(Error::ZeroCount {
            parameter: "snapshots",
        });
    }
    out.fill(C64::new(0.0, 0.0));
    for l in 0..count {
        for i in 0..n {
            let xi = to_c64(get(l, i))?;
            for j in i..n {
                let xj = to_c64(get(l, j))?;
                out[i * n + j] += xi * xj.conj();
            }
        }
    }
    let inv = 1.0 / count as f64;
    for i in 0..n {
        out[i * n + i] = C64::new(out[i * n + i].re * inv, 0.0);
        for j in (i + 1)..n {
            out[i * n + j] *= inv;
            out[j * n + i] = out[i * n + j].conj();
        }
    }
    Ok(())
}

/// Forward–backward averaging in place, `R ← ½(R + J R* J)` with `J` the
/// exchange matrix (`(J R* J)[i][j] = conj(R[N−1−i][N−1−j])`).
///
/// For an array whose virtual positions are symmetric about their centre in
/// channel order (`p_c + p_{N−1−c}` the same for every `c`, e.g. a filled
/// ULA), `J·conj(a(u))` equals `a(u)` up to a common phase for every
/// steering vector, so the backward covariance has the same signal
/// subspace: the average doubles the effective snapshots and decorrelates
/// two coherent sources (unless their phase difference is 0 or π at the
/// array centre).
///
/// # Errors
/// [`Error::BufferSize`] when `r` is not `N × N` for the array's `N`
/// virtual channels; [`Error::Inconsistent`] when the virtual array is not
/// centro-symmetric in channel order (within 1 nm).
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, Complex};
/// use beatsim::angle::forward_backward_average;
/// let array = AntennaArray::ula(1, 2, 0.004).unwrap();
/// let mut r = [Complex::new(1.0, 0.0), Complex::new(0.0, 1.0),
///              Complex::new(0.0, -1.0), Complex::new(3.0, 0.0)];
/// forward_backward_average(&array, &mut r).unwrap();
/// assert_eq!(r[0].re, 2.0);
/// assert_eq!(r[1], Complex::new(0.0, 1.0));
/// ```
pub fn forward_backward_average(array: &AntennaArray, r: &mut [C64]) -> Result<(), Error> {
    let n = array.virtual_channels();
    buffer_len("covariance", checked_size("covariance", &[n, n])?, r.len())?;
    let ends = array
        .virtual_position_m(0)
        .zip(array.virtual_position_m(n - 1));
    let Some((first, last)) = ends else {
        return Err(Error::ZeroCount {
            parameter: "channels",
        });
    };
    let centre2 = first + last;
    for c in 0..n {
        let pair = array
            .virtual_position_m(c)
            .zip(array.virtual_position_m(n - 1 - c));
        let symmetric = pair.is_some_and(|(a, b)| (a + b).distance(centre2) <= 1e-9);
        if !symmetric {
            return Err(Error::Inconsistent {
                what: "forward-backward averaging needs a centro-symmetric virtual array",
            });
        }
    }
    let total = n * n;
    for k in 0..total.div_ceil(2) {
        let k2 = total - 1 - k;
        let (a, b) = (r[k], r[k2]);
        r[k] = (a + b.conj()) * 0.5;
        r[k2] = (b + a.conj()) * 0.5;
    }
    Ok(())
}
