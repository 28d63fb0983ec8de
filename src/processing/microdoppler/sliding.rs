//! Products that slide a window over slow time: the Doppler-time
//! spectrogram (S3 eq 10) and range-Doppler maps per CPI (S3 eq 11).

use beatsim_kernels::fft::FftPlan;
use num_complex::Complex32;

use super::layout::{FrameLayout, RangeSelection};
use super::slow_time::{Placement, SlidingWindow, TimeAxis};
use super::time_doppler::TimeVelocityAxes;
use super::{check_plan, range_row, shifted_spectrum};
use crate::error::{Error, buffer_len};
use crate::processing::maps::LinearAxis;

/// Range selection and short-time window of [`doppler_time`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectrogramSpec<'a> {
    /// Window over a chirp's fast-time samples (`shape.samples` values).
    pub range_window: &'a [f32],
    /// The range bin (or gate of bins, summed in power) analysed.
    pub range: RangeSelection,
    /// The short-time window over slow time; its length is the window
    /// length `W` in chirps.
    pub window: &'a [f32],
    /// Advance between windows, chirps (overlap `W − hop`).
    pub hop: usize,
}

impl SpectrogramSpec<'_> {
    /// Length of [`SpectrogramWork::series`] for `frames` frames and a
    /// `range_fft_len`-point range FFT: `channels·bins·F·L`.
    ///
    /// # Errors
    /// As [`RangeSelection::resolve`]; [`Error::ZeroCount`] for a zero
    /// FFT length.
    ///
    /// # Examples
    /// ```
    /// use beatsim::CubeShape;
    /// use beatsim::processing::microdoppler::{FrameLayout, RangeSelection, SpectrogramSpec};
    /// let shape = CubeShape { chirps: 16, channels: 4, samples: 32 };
    /// let layout = FrameLayout::new(shape, 1e-4, 16e-4, 4e-3, 16.0).unwrap();
    /// // A 1 m gate on a 0.25 m range grid holds 5 bins.
    /// let spec = SpectrogramSpec { range_window: &[1.0; 32], window: &[1.0; 16], hop: 4,
    ///     range: RangeSelection::Gate { min_m: 2.0, max_m: 3.0 } };
    /// assert_eq!(spec.series_len(&layout, 10, 64).unwrap(), 4 * 5 * 10 * 16);
    /// ```
    pub fn series_len(
        &self,
        layout: &FrameLayout,
        frames: usize,
        range_fft_len: usize,
    ) -> Result<usize, Error> {
        let bins = self.range.resolve(&layout.range_axis(range_fft_len)?)?;
        let shape = layout.shape();
        Ok(shape.channels * bins.len() * frames * shape.chirps)
    }
}

/// FFT plans and scratch of [`doppler_time`]; the scratch contents on
/// return are unspecified.
#[derive(Debug)]
pub struct SpectrogramWork<'a> {
    /// Range FFT (`N_r ≥ shape.samples` points).
    pub range_plan: &'a mut FftPlan,
    /// Short-time FFT (`N ≥ W` points; zero padding beyond `W`).
    pub doppler_plan: &'a mut FftPlan,
    /// One range profile, `N_r`.
    pub row: &'a mut [Complex32],
    /// Slow-time series of every channel and selected range bin,
    /// [`SpectrogramSpec::series_len`].
    pub series: &'a mut [Complex32],
    /// One spectrum, `N`.
    pub column: &'a mut [Complex32],
}

/// Axes of [`doppler_time`]: window centres ([`SlidingWindow::place`]) and
/// the velocity axis of an `fft_len`-point transform over chirps `T` apart.
///
/// # Errors
/// As [`SlidingWindow::place`]; [`Error::ZeroCount`] for `fft_len = 0`.
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::microdoppler::{FrameLayout, SlidingWindow, doppler_time_axes};
/// let shape = CubeShape { chirps: 64, channels: 1, samples: 8 };
/// let layout = FrameLayout::new(shape, 1e-4, 64e-4, 4e-3, 10.0).unwrap();
/// let axes = doppler_time_axes(&layout, 4, SlidingWindow { len: 32, hop: 8 }, 64).unwrap();
/// assert_eq!(axes.time.len, (256 - 32) / 8 + 1);
/// assert!((axes.time.value(2) - (2.0 * 8.0 + 15.5) * 1e-4).abs() < 1e-15);
/// ```
pub fn doppler_time_axes(
    layout: &FrameLayout,
    frames: usize,
    window: SlidingWindow,
    fft_len: usize,
) -> Result<TimeVelocityAxes, Error> {
    Ok(TimeVelocityAxes {
        time: window.place(layout, frames)?.time_axis(),
        velocity: layout.velocity_axis(fft_len)?,
    })
}

/// Doppler-time spectrogram of `frames` (`[frame][chirp][channel][sample]`):
/// each chirp's range FFT gives the slow-time series `x_{c,r}[p]` of every
/// channel `c` and selected range bin `r` over the record; at each window
/// position `p₀` ([`SlidingWindow::place`], gap rule included)
/// `out[k][d] = Σ_c Σ_r |fftshift(FFT_N(w[j]·x_{c,r}[p₀ + j]))[d]|²`, laid
/// out `[column][velocity bin]` ([`doppler_time_axes`]).
///
/// # Errors
/// As [`FrameLayout::frame_count`], [`SlidingWindow::place`] (zero hop or
/// window, window too long) and [`RangeSelection::resolve`];
/// [`Error::BufferSize`] when `range_window`, a scratch buffer or `out`
/// has the wrong length; [`Error::OutOfRange`] for a plan shorter than
/// its data.
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::FftPlan;
/// use beatsim::processing::microdoppler::*;
/// use num_complex::Complex32;
/// // One sample per chirp (range bin 0), rotating +1/8 turn per chirp over
/// // 2 continuous frames of 8 chirps: Doppler bin +1 of 8 in every window.
/// let shape = CubeShape { chirps: 8, channels: 1, samples: 1 };
/// let layout = FrameLayout::new(shape, 1e-4, 8e-4, 4e-3, 10.0).unwrap();
/// let x: Vec<Complex32> = (0..16).map(|p| Complex32::from_polar(1.0, std::f32::consts::FRAC_PI_4 * p as f32)).collect();
/// let spec = SpectrogramSpec { range_window: &[1.0], range: RangeSelection::All, window: &[1.0; 8], hop: 4 };
/// let (mut rp, mut sp) = (FftPlan::new(1).unwrap(), FftPlan::new(8).unwrap());
/// let (mut row, mut series, mut col) = ([Complex32::new(0.0, 0.0); 1], [Complex32::new(0.0, 0.0); 16], [Complex32::new(0.0, 0.0); 8]);
/// let mut work = SpectrogramWork { range_plan: &mut rp, doppler_plan: &mut sp,
///     row: &mut row, series: &mut series, column: &mut col };
/// let mut out = [0.0_f32; 3 * 8];
/// doppler_time(&layout, &x, &spec, &mut work, &mut out).unwrap();
/// assert!(out.chunks(8).all(|c| (c[5] - 64.0).abs() < 1e-3 && c[4] < 1e-6));
/// ```
pub fn doppler_time(
    layout: &FrameLayout,
    frames: &[Complex32],
    spec: &SpectrogramSpec<'_>,
    work: &mut SpectrogramWork<'_>,
    out: &mut [f32],
) -> Result<(), Error> {
    let n_frames = layout.frame_count(frames.len())?;
    let placement = SlidingWindow {
        len: spec.window.len(),
        hop: spec.hop,
    }
    .place(layout, n_frames)?;
    let shape = layout.shape();
    let nr = check_plan("range FFT length", work.range_plan, shape.samples)?;
    let n = check_plan("STFT length", work.doppler_plan, spec.window.len())?;
    let bins = spec.range.resolve(&layout.range_axis(nr)?)?;
    buffer_len("range window", shape.samples, spec.range_window.len())?;
    buffer_len("row", nr, work.row.len())?;
    let record = n_frames * shape.chirps;
    let series_len = shape.channels * bins.len() * record;
    buffer_len("series", series_len, work.series.len())?;
    buffer_len("column", n, work.column.len())?;
    buffer_len("spectrogram", placement.columns() * n, out.len())?;
    // Slow-time series [channel][bin][chirp of the record]: chirp row i of
    // the input is chirp p = i / channels, channel i % channels.
    for (i, samples) in frames.chunks_exact(shape.samples).enumerate() {
        let (p, c) = (i / shape.channels, i % shape.channels);
        range_row(samples, spec.range_window, work.range_plan, work.row)?;
        for (b, v) in work.row[bins.first..=bins.last].iter().enumerate() {
            work.series[(c * bins.len() + b) * record + p] = *v;
        }
    }
    for (k, acc) in out.chunks_exact_mut(n).enumerate() {
        let start = placement.start_chirp(k);
        acc.fill(0.0);
        for series in work.series.chunks_exact(record) {
            shifted_spectrum(spec.window, work.doppler_plan, work.column, |j| {
                series[start + j]
            })?;
            for (a, v) in acc.iter_mut().zip(work.column.iter()) {
                *a += v.norm_sqr();
            }
        }
    }
    Ok(())
}

/// Windows and hop of [`range_doppler_sequence`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CpiSpec<'a> {
    /// Window over a chirp's fast-time samples (`shape.samples` values).
    pub range_window: &'a [f32],
    /// Window over a CPI's chirps; its length is the CPI length `P`.
    pub doppler_window: &'a [f32],
    /// Advance between CPIs, chirps.
    pub hop: usize,
}

/// FFT plans and scratch of [`range_doppler_sequence`]; the scratch
/// contents on return are unspecified.
#[derive(Debug)]
pub struct CpiWork<'a> {
    /// Range FFT (`N_r ≥ shape.samples` points).
    pub range_plan: &'a mut FftPlan,
    /// Doppler FFT (`N_d ≥ P` points).
    pub doppler_plan: &'a mut FftPlan,
    /// Range-transformed CPI, `P·channels·N_r`.
    pub range_cube: &'a mut [Complex32],
    /// One Doppler column, `N_d`.
    pub column: &'a mut [Complex32],
}

/// Axes of a `[CPI][Doppler bin][range bin]` sequence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CpiAxes {
    /// Time of each CPI's centre, s.
    pub time: TimeAxis,
    /// Range of each range bin, m.
    pub range: LinearAxis,
    /// Radial velocity of each Doppler bin, m/s.
    pub velocity: LinearAxis,
}

impl CpiAxes {
    /// Values of the sequence, `CPIs·Doppler bins·range bins`.
    pub fn len(&self) -> usize {
        self.time.len * self.velocity.len * self.range.len
    }

    /// Whether the sequence is empty (never, for axes built here).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Axes of [`range_doppler_sequence`] for CPIs placed as `cpi`
/// ([`SlidingWindow::place`]).
///
/// # Errors
/// As [`SlidingWindow::place`]; [`Error::ZeroCount`] for a zero FFT length.
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::microdoppler::{FrameLayout, SlidingWindow, range_doppler_sequence_axes};
/// let shape = CubeShape { chirps: 32, channels: 2, samples: 16 };
/// let layout = FrameLayout::new(shape, 1e-4, 32e-4, 4e-3, 8.0).unwrap();
/// let axes = range_doppler_sequence_axes(&layout, 4, SlidingWindow { len: 32, hop: 16 }, 32, 64).unwrap();
/// assert_eq!(axes.time.len, 7);
/// assert!((axes.time.value(1) - (16.0 + 15.5) * 1e-4).abs() < 1e-15);
/// assert_eq!(axes.len(), 7 * 64 * 32);
/// ```
pub fn range_doppler_sequence_axes(
    layout: &FrameLayout,
    frames: usize,
    cpi: SlidingWindow,
    range_fft_len: usize,
    doppler_fft_len: usize,
) -> Result<CpiAxes, Error> {
    Ok(CpiAxes {
        time: cpi.place(layout, frames)?.time_axis(),
        range: layout.range_axis(range_fft_len)?,
        velocity: layout.velocity_axis(doppler_fft_len)?,
    })
}

/// Range-Doppler power maps of successive CPIs of `P` chirps, `hop` chirps
/// apart over slow time (gap rule of [`SlidingWindow::place`]): per CPI the
/// 2-D transform of S3 eq 11 (range window and FFT per chirp, Doppler
/// window, FFT and fftshift per range bin), power summed over channels,
/// into `out` laid out `[CPI][Doppler bin][range bin]`
/// ([`range_doppler_sequence_axes`]). Overlapping CPIs repeat the range
/// FFTs of their shared chirps.
///
/// # Errors
/// As [`FrameLayout::frame_count`] and [`SlidingWindow::place`];
/// [`Error::BufferSize`] when `range_window`, a scratch buffer or `out`
/// has the wrong length; [`Error::OutOfRange`] for a plan shorter than its
/// data.
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::FftPlan;
/// use beatsim::processing::microdoppler::*;
/// use num_complex::Complex32;
/// // Range bin 1 of 4, rotating +1/4 turn per chirp: Doppler bin +1 of 4.
/// let shape = CubeShape { chirps: 4, channels: 1, samples: 4 };
/// let layout = FrameLayout::new(shape, 1e-4, 4e-4, 4e-3, 10.0).unwrap();
/// let x: Vec<Complex32> = (0..32)
///     .map(|i| Complex32::from_polar(1.0, std::f32::consts::FRAC_PI_2 * (i / 4 + i % 4) as f32))
///     .collect();
/// let spec = CpiSpec { range_window: &[1.0; 4], doppler_window: &[1.0; 4], hop: 2 };
/// let (mut rp, mut dp) = (FftPlan::new(4).unwrap(), FftPlan::new(4).unwrap());
/// let (mut cube, mut col) = (vec![Complex32::new(0.0, 0.0); 16], [Complex32::new(0.0, 0.0); 4]);
/// let mut work = CpiWork { range_plan: &mut rp, doppler_plan: &mut dp, range_cube: &mut cube, column: &mut col };
/// let mut out = vec![0.0_f32; 3 * 16];
/// range_doppler_sequence(&layout, &x, &spec, &mut work, &mut out).unwrap();
/// assert!(out.chunks(16).all(|m| (m[3 * 4 + 1] - 256.0).abs() < 1e-2));
/// ```
pub fn range_doppler_sequence(
    layout: &FrameLayout,
    frames: &[Complex32],
    spec: &CpiSpec<'_>,
    work: &mut CpiWork<'_>,
    out: &mut [f32],
) -> Result<(), Error> {
    let n_frames = layout.frame_count(frames.len())?;
    let cpi = SlidingWindow {
        len: spec.doppler_window.len(),
        hop: spec.hop,
    };
    let placement: Placement = cpi.place(layout, n_frames)?;
    let shape = layout.shape();
    let nr = check_plan("range FFT length", work.range_plan, shape.samples)?;
    let nd = check_plan("Doppler FFT length", work.doppler_plan, cpi.len)?;
    buffer_len("range window", shape.samples, spec.range_window.len())?;
    let channels = shape.channels;
    buffer_len("range cube", cpi.len * channels * nr, work.range_cube.len())?;
    buffer_len("column", nd, work.column.len())?;
    buffer_len(
        "range-Doppler sequence",
        placement.columns() * nd * nr,
        out.len(),
    )?;
    let row_len = channels * shape.samples;
    for (k, map) in out.chunks_exact_mut(nd * nr).enumerate() {
        let start = placement.start_chirp(k);
        // Chirp p of the record is row p of the input (frames are contiguous).
        let chirps = &frames[start * row_len..(start + cpi.len) * row_len];
        for (samples, dst) in chirps
            .chunks_exact(shape.samples)
            .zip(work.range_cube.chunks_exact_mut(nr))
        {
            range_row(samples, spec.range_window, work.range_plan, dst)?;
        }
        map.fill(0.0);
        for r in 0..nr {
            for c in 0..channels {
                let cube = &*work.range_cube;
                shifted_spectrum(spec.doppler_window, work.doppler_plan, work.column, |j| {
                    cube[(j * channels + c) * nr + r]
                })?;
                for (d, v) in work.column.iter().enumerate() {
                    map[d * nr + r] += v.norm_sqr();
                }
            }
        }
    }
    Ok(())
}
