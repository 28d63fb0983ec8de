//! Continuous time-Doppler (S1 section IV-B.3): per frame, the Doppler
//! spectrum of the range bin holding the range-Doppler map's maximum and
//! its neighbours.

use beatsim_kernels::fft::FftPlan;
use num_complex::Complex32;

use super::layout::{FrameLayout, RangeSelection};
use super::slow_time::TimeAxis;
use super::{argmax, check_plan, range_row, shifted_spectrum};
use crate::error::{Error, buffer_len, nonzero};
use crate::processing::maps::LinearAxis;

/// Windows, gate and neighbourhood of [`time_doppler`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeDopplerSpec<'a> {
    /// Window over a chirp's fast-time samples (`shape.samples` values).
    pub range_window: &'a [f32],
    /// Window over a frame's chirps (`shape.chirps` values; S1 uses Hamming).
    pub doppler_window: &'a [f32],
    /// Range bins searched for the maximum.
    pub gate: RangeSelection,
    /// Range bins on each side of the maximum's bin added to the column
    /// (clipped to the range axis).
    pub neighbours: usize,
}

/// FFT plans and scratch of [`time_doppler`]; the scratch contents on
/// return are unspecified.
#[derive(Debug)]
pub struct TimeDopplerWork<'a> {
    /// Range FFT (`N_r ≥ shape.samples` points).
    pub range_plan: &'a mut FftPlan,
    /// Doppler FFT (`N_d ≥ shape.chirps` points).
    pub doppler_plan: &'a mut FftPlan,
    /// Range-transformed frame, `shape.chirps·shape.channels·N_r`.
    pub range_cube: &'a mut [Complex32],
    /// One Doppler column, `N_d`.
    pub column: &'a mut [Complex32],
    /// Range-Doppler power of the frame, `N_r·N_d`.
    pub power: &'a mut [f32],
}

/// The cell a frame's column was taken at.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TimeDopplerPick {
    /// Range bin of the range-Doppler maximum within the gate.
    pub range_bin: usize,
    /// Doppler bin (fftshifted) of that maximum.
    pub doppler_bin: usize,
    /// Its power, summed over the channels.
    pub power: f32,
}

/// Axes of a `[time][velocity bin]` product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeVelocityAxes {
    /// Time of each column, s.
    pub time: TimeAxis,
    /// Radial velocity of each bin, m/s (positive receding).
    pub velocity: LinearAxis,
}

impl TimeVelocityAxes {
    /// Values of the map, `columns·velocity bins`.
    pub fn len(&self) -> usize {
        self.time.len * self.velocity.len
    }

    /// Whether the map is empty (never, for axes built here).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Axes of [`time_doppler`]: frame `f` at `f·T_F` (the frame's reference
/// time; its chirps are centred `(L − 1)·T/2` later) and the velocity axis
/// of a `doppler_fft_len`-point transform over the frame's chirps.
///
/// # Errors
/// [`Error::ZeroCount`] for zero frames or FFT length.
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::microdoppler::{FrameLayout, time_doppler_axes};
/// let shape = CubeShape { chirps: 32, channels: 4, samples: 64 };
/// let layout = FrameLayout::new(shape, 1e-4, 20e-3, 4e-3, 10.0).unwrap();
/// let axes = time_doppler_axes(&layout, 10, 64).unwrap();
/// assert_eq!(axes.time.value(3), 3.0 * 20e-3);
/// assert_eq!(axes.velocity.value(32), 0.0);
/// assert_eq!(axes.velocity.step, 4e-3 / (2.0 * 64.0 * 1e-4));
/// ```
pub fn time_doppler_axes(
    layout: &FrameLayout,
    frames: usize,
    doppler_fft_len: usize,
) -> Result<TimeVelocityAxes, Error> {
    nonzero("frames", frames)?;
    Ok(TimeVelocityAxes {
        time: TimeAxis {
            first_s: 0.0,
            step_s: layout.frame_period_s(),
            per_frame: 1,
            frame_period_s: layout.frame_period_s(),
            len: frames,
        },
        velocity: layout.velocity_axis(doppler_fft_len)?,
    })
}

/// One frame's time-Doppler column into `out` (`N_d` values): range FFT of
/// every chirp and channel; Doppler power spectrum (window, zero padding,
/// fftshift), summed over channels, of every range bin in the gate and
/// within `neighbours` of it; the maximum cell of that range-Doppler map
/// inside the gate picks the range bin `r*`; `out[d] = Σ_{|r − r*| ≤
/// neighbours} Σ_c |X_c[d, r]|²`.
///
/// # Errors
/// [`Error::BufferSize`] when `frame`, a window, a scratch buffer or `out`
/// has the wrong length; [`Error::OutOfRange`] for a plan shorter than
/// the data; as [`RangeSelection::resolve`].
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::FftPlan;
/// use beatsim::processing::microdoppler::*;
/// use num_complex::Complex32;
/// // Streaming: one frame at a time. Two tones: range bin 1 at Doppler
/// // bin −1, and a weaker one at range bin 3; the gate keeps bins 2…3.
/// let shape = CubeShape { chirps: 4, channels: 1, samples: 4 };
/// let layout = FrameLayout::new(shape, 1e-4, 1e-3, 4e-3, 10.0).unwrap();
/// let q = std::f32::consts::FRAC_PI_2;
/// let frame: Vec<Complex32> = (0..16)
///     .map(|i| {
///         let (l, n) = ((i / 4) as f32, (i % 4) as f32);
///         Complex32::from_polar(1.0, q * (n - l)) + Complex32::from_polar(0.5, q * 3.0 * n)
///     })
///     .collect();
/// let spec = TimeDopplerSpec { range_window: &[1.0; 4], doppler_window: &[1.0; 4],
///     gate: RangeSelection::Bins { first: 2, last: 3 }, neighbours: 0 };
/// let (mut rp, mut dp) = (FftPlan::new(4).unwrap(), FftPlan::new(4).unwrap());
/// let (mut cube, mut col, mut pw) = (vec![Complex32::new(0.0, 0.0); 16], [Complex32::new(0.0, 0.0); 4], [0.0; 16]);
/// let mut work = TimeDopplerWork { range_plan: &mut rp, doppler_plan: &mut dp,
///     range_cube: &mut cube, column: &mut col, power: &mut pw };
/// let mut column = [0.0_f32; 4];
/// let pick = time_doppler_frame(&layout, &frame, &spec, &mut work, &mut column).unwrap();
/// // The weak static tone: range bin 3, zero Doppler (index 2).
/// assert_eq!((pick.range_bin, pick.doppler_bin), (3, 2));
/// assert!((column[2] - 64.0).abs() < 1e-3);
/// ```
pub fn time_doppler_frame(
    layout: &FrameLayout,
    frame: &[Complex32],
    spec: &TimeDopplerSpec<'_>,
    work: &mut TimeDopplerWork<'_>,
    out: &mut [f32],
) -> Result<TimeDopplerPick, Error> {
    buffer_len("frame", layout.frame_len(), frame.len())?;
    let (_, nd) = check_frame(layout, spec, work)?;
    buffer_len("time-Doppler column", nd, out.len())?;
    frame_column(layout, frame, spec, work, out)
}

/// Continuous time-Doppler map of `frames` (`[frame][chirp][channel][sample]`):
/// [`time_doppler_frame`] for each frame, into `out` laid out `[frame][velocity
/// bin]` (`F·N_d` values, axes [`time_doppler_axes`]) and the cell each
/// column was taken at into `picks` (`F` values).
///
/// # Errors
/// As [`FrameLayout::frame_count`] and [`time_doppler_frame`];
/// [`Error::BufferSize`] when `out` or `picks` has the wrong length.
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::FftPlan;
/// use beatsim::processing::microdoppler::*;
/// use num_complex::Complex32;
/// // 1 channel, 4 chirps of 4 samples: range bin 1, rotating +1/4 turn per
/// // chirp (Doppler bin +1, index 3).
/// let shape = CubeShape { chirps: 4, channels: 1, samples: 4 };
/// let layout = FrameLayout::new(shape, 1e-4, 1e-3, 4e-3, 10.0).unwrap();
/// let frame: Vec<Complex32> = (0..16)
///     .map(|i| Complex32::from_polar(1.0, std::f32::consts::FRAC_PI_2 * (i / 4 + i % 4) as f32))
///     .collect();
/// let spec = TimeDopplerSpec { range_window: &[1.0; 4], doppler_window: &[1.0; 4],
///     gate: RangeSelection::All, neighbours: 0 };
/// let (mut rp, mut dp) = (FftPlan::new(4).unwrap(), FftPlan::new(4).unwrap());
/// let (mut cube, mut col, mut pw) = (vec![Complex32::new(0.0, 0.0); 16], [Complex32::new(0.0, 0.0); 4], [0.0; 16]);
/// let mut work = TimeDopplerWork { range_plan: &mut rp, doppler_plan: &mut dp,
///     range_cube: &mut cube, column: &mut col, power: &mut pw };
/// let (mut out, mut picks) = ([0.0_f32; 4], [TimeDopplerPick::default(); 1]);
/// time_doppler(&layout, &frame, &spec, &mut work, &mut out, &mut picks).unwrap();
/// assert_eq!((picks[0].range_bin, picks[0].doppler_bin), (1, 3));
/// assert!((out[3] - 256.0).abs() < 1e-2);
/// ```
pub fn time_doppler(
    layout: &FrameLayout,
    frames: &[Complex32],
    spec: &TimeDopplerSpec<'_>,
    work: &mut TimeDopplerWork<'_>,
    out: &mut [f32],
    picks: &mut [TimeDopplerPick],
) -> Result<(), Error> {
    let n_frames = layout.frame_count(frames.len())?;
    let (_, nd) = check_frame(layout, spec, work)?;
    buffer_len("time-Doppler map", n_frames * nd, out.len())?;
    buffer_len("picks", n_frames, picks.len())?;
    for ((frame, column), pick) in frames
        .chunks_exact(layout.frame_len())
        .zip(out.chunks_exact_mut(nd))
        .zip(picks.iter_mut())
    {
        *pick = frame_column(layout, frame, spec, work, column)?;
    }
    Ok(())
}

/// Checks windows, plans and scratch; returns `(N_r, N_d)`.
fn check_frame(
    layout: &FrameLayout,
    spec: &TimeDopplerSpec<'_>,
    work: &TimeDopplerWork<'_>,
) -> Result<(usize, usize), Error> {
    let shape = layout.shape();
    buffer_len("range window", shape.samples, spec.range_window.len())?;
    buffer_len("Doppler window", shape.chirps, spec.doppler_window.len())?;
    let nr = check_plan("range FFT length", work.range_plan, shape.samples)?;
    let nd = check_plan("Doppler FFT length", work.doppler_plan, shape.chirps)?;
    buffer_len(
        "range cube",
        shape.chirps * shape.channels * nr,
        work.range_cube.len(),
    )?;
    buffer_len("column", nd, work.column.len())?;
    buffer_len("range-Doppler power", nr * nd, work.power.len())?;
    Ok((nr, nd))
}

/// The column of one frame; sizes already checked.
fn frame_column(
    layout: &FrameLayout,
    frame: &[Complex32],
    spec: &TimeDopplerSpec<'_>,
    work: &mut TimeDopplerWork<'_>,
    out: &mut [f32],
) -> Result<TimeDopplerPick, Error> {
    let shape = layout.shape();
    let (nr, nd) = (work.range_plan.len(), work.doppler_plan.len());
    let gate = spec.gate.resolve(&layout.range_axis(nr)?)?;
    for (samples, dst) in frame
        .chunks_exact(shape.samples)
        .zip(work.range_cube.chunks_exact_mut(nr))
    {
        range_row(samples, spec.range_window, work.range_plan, dst)?;
    }
    // Power spectra, stored [range bin][Doppler bin], for the gate and its
    // neighbourhood.
    let lo = gate.first.saturating_sub(spec.neighbours);
    let hi = gate.last.saturating_add(spec.neighbours).min(nr - 1);
    let channels = shape.channels;
    for r in lo..=hi {
        let acc = &mut work.power[r * nd..(r + 1) * nd];
        acc.fill(0.0);
        for c in 0..channels {
            let cube = &*work.range_cube;
            shifted_spectrum(spec.doppler_window, work.doppler_plan, work.column, |l| {
                cube[(l * channels + c) * nr + r]
            })?;
            for (a, v) in acc.iter_mut().zip(work.column.iter()) {
                *a += v.norm_sqr();
            }
        }
    }
    let gated = &work.power[gate.first * nd..(gate.last + 1) * nd];
    let best = argmax(gated);
    let pick = TimeDopplerPick {
        range_bin: gate.first + best / nd,
        doppler_bin: best % nd,
        power: gated[best],
    };
    out.fill(0.0);
    let first = pick.range_bin.saturating_sub(spec.neighbours);
    let last = pick.range_bin.saturating_add(spec.neighbours).min(nr - 1);
    for spectrum in work.power[first * nd..(last + 1) * nd].chunks_exact(nd) {
        for (o, p) in out.iter_mut().zip(spectrum) {
            *o += *p;
        }
    }
    Ok(pick)
}
