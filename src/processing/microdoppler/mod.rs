//! Micro-Doppler and time-varying products over sequences of frames, with
//! physical axes (s, m, m/s).
//!
//! Input is a run of frames, `[frame][chirp][channel][sample]`, described
//! by a [`FrameLayout`] (decoded virtual cubes or raw cubes of a
//! [`RadarConfig`](crate::RadarConfig)). Every function writes into caller
//! buffers and takes caller [`FftPlan`]s, so
//! nothing here allocates; with `alloc`, [`TimeDopplerMap`],
//! [`RangeTimeMap`], [`Spectrogram`] and [`RangeDopplerSequence`] do the
//! whole chain and carry their axes.
//!
//! | product | function | output | time of index |
//! |---|---|---|---|
//! | continuous time-Doppler (S1 IV-B.3) | [`time_doppler`] | `[frame][velocity bin]` | `f·T_F` |
//! | range-time (S3 eq 9) | [`range_time`] | `[row][range bin]` | centre of the row's chirps |
//! | Doppler-time spectrogram (S3 eq 10) | [`doppler_time`] | `[column][velocity bin]` | window centre |
//! | range-Doppler per CPI (S3 eq 11) | [`range_doppler_sequence`] | `[CPI][Doppler bin][range bin]` | CPI centre |
//!
//! All outputs are power, integrated non-coherently (`Σ|x|²`) over the
//! channels (and over range bins where a product sums several). Velocity
//! spectra are fftshifted: zero velocity at index `⌊N/2⌋`, positive
//! (receding) above it.
//!
//! **Slow-time gaps.** Products that slide a window over slow time (the
//! spectrogram and the CPI sequence) follow one rule, see
//! [`SlidingWindow::place`]: across frames only when the frame period
//! equals the chirp train, otherwise within each frame's chirps.

mod layout;
#[cfg(feature = "alloc")]
mod owned;
#[cfg(feature = "alloc")]
mod owned_range;
mod range_time;
mod sliding;
mod slow_time;
mod time_doppler;

pub use layout::{CONTINUITY_TOLERANCE, FrameLayout, RangeBins, RangeSelection};
#[cfg(feature = "alloc")]
pub use owned::{Spectrogram, SpectrogramOptions, TimeDopplerMap, TimeDopplerOptions};
#[cfg(feature = "alloc")]
pub use owned_range::{CpiOptions, RangeDopplerSequence, RangeTimeMap, RangeTimeOptions};
pub use range_time::{RangeTimeSpec, TimeRangeAxes, range_time, range_time_axes};
pub use sliding::{
    CpiAxes, CpiSpec, CpiWork, SpectrogramSpec, SpectrogramWork, doppler_time, doppler_time_axes,
    range_doppler_sequence, range_doppler_sequence_axes,
};
pub use slow_time::{Placement, SlidingWindow, TimeAxis};
pub use time_doppler::{
    TimeDopplerPick, TimeDopplerSpec, TimeDopplerWork, TimeVelocityAxes, time_doppler,
    time_doppler_axes, time_doppler_frame,
};

use beatsim_kernels::fft::{FftPlan, fftshift, zero_pad_windowed};
use num_complex::Complex32;

use crate::error::Error;

const ZERO: Complex32 = Complex32::new(0.0, 0.0);

/// The plan's length, at least `minimum`.
fn check_plan(parameter: &'static str, plan: &FftPlan, minimum: usize) -> Result<usize, Error> {
    let n = plan.len();
    if n < minimum {
        return Err(Error::OutOfRange {
            parameter,
            value: n as f64,
            min: minimum as f64,
            max: f64::INFINITY,
        });
    }
    Ok(n)
}

/// `column ← fftshift(FFT(zero-pad(window[j]·sample(j))))`; `column.len()`
/// must equal the plan's (checked by the plan).
fn shifted_spectrum(
    window: &[f32],
    plan: &mut FftPlan,
    column: &mut [Complex32],
    sample: impl Fn(usize) -> Complex32,
) -> Result<(), Error> {
    for (j, (v, w)) in column.iter_mut().zip(window).enumerate() {
        *v = sample(j) * *w;
    }
    let used = window.len().min(column.len());
    column[used..].fill(ZERO);
    plan.forward(column)?;
    fftshift(column);
    Ok(())
}

/// Range FFT of one row of fast-time samples into `out` (`plan.len()`).
fn range_row(
    samples: &[Complex32],
    window: &[f32],
    plan: &mut FftPlan,
    out: &mut [Complex32],
) -> Result<(), Error> {
    zero_pad_windowed(samples, window, out)?;
    plan.forward(out)?;
    Ok(())
}

/// Index of the largest value (the first on ties; NaN skipped; 0 if none).
fn argmax(values: &[f32]) -> usize {
    let mut best = (0, f32::NEG_INFINITY);
    for (i, &p) in values.iter().enumerate() {
        if p > best.1 {
            best = (i, p);
        }
    }
    best.0
}
