//! Range-time map (S3 eq 9): range profiles stacked over slow time.

use beatsim_kernels::fft::FftPlan;
use num_complex::Complex32;

use super::layout::FrameLayout;
use super::slow_time::TimeAxis;
use super::{check_plan, range_row};
use crate::error::{Error, buffer_len, nonzero};
use crate::processing::maps::LinearAxis;

/// Window and averaging of [`range_time`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeTimeSpec<'a> {
    /// Window over a chirp's fast-time samples (`shape.samples` values).
    pub range_window: &'a [f32],
    /// Consecutive chirps whose power is averaged into one row (1: a row
    /// per chirp; the chirps per frame: one CPI-averaged row per frame).
    /// Must divide the chirps per frame.
    pub chirps_per_row: usize,
}

/// Axes of a `[time][range bin]` product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeRangeAxes {
    /// Time of each row, s.
    pub time: TimeAxis,
    /// Range of each bin, m.
    pub range: LinearAxis,
}

impl TimeRangeAxes {
    /// Values of the map, `rows·range bins`.
    pub fn len(&self) -> usize {
        self.time.len * self.range.len
    }

    /// Whether the map is empty (never, for axes from [`range_time_axes`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Axes of [`range_time`] over `frames` frames: `F·L/g` rows (`g` chirps
/// per row), row `j` of frame `f` at `f·T_F + (j·g + (g − 1)/2)·T` (the
/// centre of its chirps' start times), and the range axis of a
/// `range_fft_len`-point FFT.
///
/// # Errors
/// [`Error::ZeroCount`] for zero frames, `chirps_per_row` or FFT length;
/// [`Error::Inconsistent`] when `chirps_per_row` does not divide the chirps
/// per frame.
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::microdoppler::{FrameLayout, range_time_axes};
/// let shape = CubeShape { chirps: 8, channels: 1, samples: 16 };
/// let layout = FrameLayout::new(shape, 1e-4, 5e-3, 4e-3, 12.8).unwrap();
/// let axes = range_time_axes(&layout, 3, 4, 32).unwrap();
/// assert_eq!(axes.time.len, 6);
/// assert!((axes.time.value(3) - (5e-3 + 5.5e-4)).abs() < 1e-15);
/// assert_eq!(axes.range.step, 0.4);
/// ```
pub fn range_time_axes(
    layout: &FrameLayout,
    frames: usize,
    chirps_per_row: usize,
    range_fft_len: usize,
) -> Result<TimeRangeAxes, Error> {
    nonzero("frames", frames)?;
    nonzero("chirps_per_row", chirps_per_row)?;
    let chirps = layout.shape().chirps;
    if chirps % chirps_per_row != 0 {
        return Err(Error::Inconsistent {
            what: "chirps_per_row must divide the chirps per frame",
        });
    }
    let per_frame = chirps / chirps_per_row;
    let t = layout.chirp_interval_s();
    Ok(TimeRangeAxes {
        time: TimeAxis {
            first_s: 0.5 * (chirps_per_row - 1) as f64 * t,
            step_s: chirps_per_row as f64 * t,
            per_frame,
            frame_period_s: layout.frame_period_s(),
            len: frames * per_frame,
        },
        range: layout.range_axis(range_fft_len)?,
    })
}

/// Range-time map of `frames` (`[frame][chirp][channel][sample]`): every
/// chirp's range FFT (window, zero padding to `plan.len()`), power summed
/// over the channels and averaged over groups of `chirps_per_row`
/// consecutive chirps, into `out` laid out `[row][range bin]`
/// ([`range_time_axes`]: rows in slow-time order over all frames). `row`
/// (`plan.len()`) is scratch.
///
/// Calling it frame by frame gives the same rows, with the time axis of
/// frame `f` shifted by `f·T_F`.
///
/// # Errors
/// As [`FrameLayout::frame_count`] and [`range_time_axes`];
/// [`Error::BufferSize`] when `range_window`, `row` or `out` have the
/// wrong length; [`Error::OutOfRange`] when the plan is shorter than a
/// chirp's samples.
///
/// # Examples
/// ```
/// use beatsim::CubeShape;
/// use beatsim::processing::FftPlan;
/// use beatsim::processing::microdoppler::{FrameLayout, RangeTimeSpec, range_time};
/// use num_complex::Complex32;
/// // Two frames of 2 chirps of a tone at 1 cycle per 4 samples: bin 1.
/// let shape = CubeShape { chirps: 2, channels: 1, samples: 4 };
/// let layout = FrameLayout::new(shape, 1e-4, 1e-3, 4e-3, 10.0).unwrap();
/// let tone: Vec<Complex32> = (0..16).map(|n| Complex32::from_polar(1.0, std::f32::consts::FRAC_PI_2 * n as f32)).collect();
/// let spec = RangeTimeSpec { range_window: &[1.0; 4], chirps_per_row: 1 };
/// let (mut row, mut out) = ([Complex32::new(0.0, 0.0); 4], [0.0_f32; 16]);
/// range_time(&layout, &tone, &spec, &mut FftPlan::new(4).unwrap(), &mut row, &mut out).unwrap();
/// assert!(out.chunks(4).all(|r| (r[1] - 16.0).abs() < 1e-3 && r[0] < 1e-6));
/// ```
pub fn range_time(
    layout: &FrameLayout,
    frames: &[Complex32],
    spec: &RangeTimeSpec<'_>,
    plan: &mut FftPlan,
    row: &mut [Complex32],
    out: &mut [f32],
) -> Result<(), Error> {
    let n_frames = layout.frame_count(frames.len())?;
    let shape = layout.shape();
    let nr = check_plan("range FFT length", plan, shape.samples)?;
    let axes = range_time_axes(layout, n_frames, spec.chirps_per_row, nr)?;
    buffer_len("range window", shape.samples, spec.range_window.len())?;
    buffer_len("row", nr, row.len())?;
    buffer_len("range-time map", axes.len(), out.len())?;
    let g = spec.chirps_per_row;
    let scale = 1.0 / g as f32;
    // Each group of g chirps (all channels) is contiguous in the input.
    let group_len = g * shape.channels * shape.samples;
    for (chirps, acc) in frames.chunks_exact(group_len).zip(out.chunks_exact_mut(nr)) {
        acc.fill(0.0);
        for samples in chirps.chunks_exact(shape.samples) {
            range_row(samples, spec.range_window, plan, row)?;
            for (a, v) in acc.iter_mut().zip(row.iter()) {
                *a += v.norm_sqr();
            }
        }
        for a in acc.iter_mut() {
            *a *= scale;
        }
    }
    Ok(())
}
