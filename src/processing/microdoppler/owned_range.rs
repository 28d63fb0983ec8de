//! Owning range-time map and CPI sequence (feature `alloc`).

use alloc::vec;
use alloc::vec::Vec;

use beatsim_kernels::fft::{FftPlan, next_fft_len};
use beatsim_kernels::window::{Symmetry, Window};
use num_complex::Complex32;

use super::layout::FrameLayout;
use super::owned::{db, row, row_peak, window_f32};
use super::range_time::{RangeTimeSpec, TimeRangeAxes, range_time, range_time_axes};
use super::sliding::{
    CpiAxes, CpiSpec, CpiWork, range_doppler_sequence, range_doppler_sequence_axes,
};
use super::slow_time::SlidingWindow;
use super::{ZERO, argmax};
use crate::error::Error;
use crate::processing::maps::MapPeak;

/// Options of [`RangeTimeMap::compute`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeTimeOptions {
    /// Window over the fast-time samples (default Hann).
    pub range_window: Window,
    /// Form of the window (default symmetric).
    pub symmetry: Symmetry,
    /// Range FFT length (`None`: next power of two at least the samples).
    pub range_fft_len: Option<usize>,
    /// Chirps averaged per row (default 1).
    pub chirps_per_row: usize,
}

impl Default for RangeTimeOptions {
    fn default() -> Self {
        RangeTimeOptions {
            range_window: Window::Hann,
            symmetry: Symmetry::Symmetric,
            range_fft_len: None,
            chirps_per_row: 1,
        }
    }
}

/// Range-time map (S3 eq 9), `power[row][range bin]`, with its axes.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeTimeMap {
    /// Power per row and range bin.
    pub power: Vec<f32>,
    /// Row times and the range axis.
    pub axes: TimeRangeAxes,
}

impl RangeTimeMap {
    /// [`range_time`] over `frames` with the window and plan from `options`.
    ///
    /// # Errors
    /// As [`range_time`]; [`Error::Kernel`] for a bad window or FFT length.
    ///
    /// # Examples
    /// ```
    /// use beatsim::CubeShape;
    /// use beatsim::processing::microdoppler::{FrameLayout, RangeTimeMap, RangeTimeOptions};
    /// use num_complex::Complex32;
    /// let shape = CubeShape { chirps: 4, channels: 1, samples: 8 };
    /// let layout = FrameLayout::new(shape, 1e-4, 1e-3, 4e-3, 8.0).unwrap();
    /// // A tone at 2 cycles per 8 samples: range bin 2, 2 m.
    /// let x: Vec<Complex32> = (0..64).map(|i| Complex32::from_polar(1.0, std::f32::consts::FRAC_PI_2 * i as f32)).collect();
    /// let map = RangeTimeMap::compute(&layout, &x, &RangeTimeOptions::default()).unwrap();
    /// assert_eq!(map.rows(), 8);
    /// assert!((0..8).all(|i| map.peak_range_m(i) == Some(2.0)));
    /// ```
    pub fn compute(
        layout: &FrameLayout,
        frames: &[Complex32],
        options: &RangeTimeOptions,
    ) -> Result<Self, Error> {
        let n_frames = layout.frame_count(frames.len())?;
        let samples = layout.shape().samples;
        let nr = options.range_fft_len.unwrap_or(next_fft_len(samples));
        let axes = range_time_axes(layout, n_frames, options.chirps_per_row, nr)?;
        let window = window_f32(options.range_window, options.symmetry, samples)?;
        let spec = RangeTimeSpec {
            range_window: &window,
            chirps_per_row: options.chirps_per_row,
        };
        let mut plan = FftPlan::new(nr)?;
        let (mut scratch, mut power) = (vec![ZERO; nr], vec![0.0; axes.len()]);
        range_time(layout, frames, &spec, &mut plan, &mut scratch, &mut power)?;
        Ok(RangeTimeMap { power, axes })
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.axes.time.len
    }

    /// Range profile of row `i`.
    pub fn row(&self, i: usize) -> Option<&[f32]> {
        row(&self.power, self.axes.range.len, i)
    }

    /// Range of the strongest bin of row `i`, m.
    pub fn peak_range_m(&self, i: usize) -> Option<f64> {
        row_peak(&self.power, &self.axes.range, i)
    }

    /// The map in dB, `10·log₁₀ p`.
    pub fn power_db(&self) -> Vec<f32> {
        db(&self.power)
    }
}

/// Options of [`RangeDopplerSequence::compute`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CpiOptions {
    /// Window over the fast-time samples (default Hann).
    pub range_window: Window,
    /// Window over a CPI's chirps (default Hann).
    pub doppler_window: Window,
    /// Form of both windows (default symmetric).
    pub symmetry: Symmetry,
    /// CPI length in chirps (`None`: the chirps per frame).
    pub cpi_len: Option<usize>,
    /// Hop between CPIs in chirps (`None`: the CPI length, no overlap).
    pub hop: Option<usize>,
    /// Range FFT length (`None`: next power of two at least the samples).
    pub range_fft_len: Option<usize>,
    /// Doppler FFT length (`None`: next power of two at least the CPI).
    pub doppler_fft_len: Option<usize>,
}

impl Default for CpiOptions {
    fn default() -> Self {
        CpiOptions {
            range_window: Window::Hann,
            doppler_window: Window::Hann,
            symmetry: Symmetry::Symmetric,
            cpi_len: None,
            hop: None,
            range_fft_len: None,
            doppler_fft_len: None,
        }
    }
}

/// Range-Doppler power maps per CPI (S3 eq 11),
/// `power[CPI][Doppler bin][range bin]`, with their axes.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeDopplerSequence {
    /// Power per CPI, Doppler bin and range bin.
    pub power: Vec<f32>,
    /// CPI-centre times, range and velocity axes.
    pub axes: CpiAxes,
}

impl RangeDopplerSequence {
    /// [`range_doppler_sequence`] over `frames` with windows and plans from
    /// `options`.
    ///
    /// # Errors
    /// As [`range_doppler_sequence`]; [`Error::Kernel`] for a bad window or
    /// FFT length.
    ///
    /// # Examples
    /// ```
    /// use beatsim::CubeShape;
    /// use beatsim::processing::microdoppler::{CpiOptions, FrameLayout, RangeDopplerSequence};
    /// use num_complex::Complex32;
    /// let shape = CubeShape { chirps: 8, channels: 1, samples: 8 };
    /// let layout = FrameLayout::new(shape, 1e-4, 8e-4, 4e-3, 8.0).unwrap();
    /// // Range bin 2 (2 m), +1/8 turn per chirp: +λ/(2·8·T) = +2.5 m/s.
    /// let x: Vec<Complex32> = (0..128)
    ///     .map(|i| Complex32::from_polar(1.0, std::f32::consts::FRAC_PI_4 * ((i / 8) + 2 * (i % 8)) as f32))
    ///     .collect();
    /// let opts = CpiOptions { hop: Some(4), ..CpiOptions::default() };
    /// let seq = RangeDopplerSequence::compute(&layout, &x, &opts).unwrap();
    /// assert_eq!(seq.cpis(), 3);
    /// let peak = seq.peak(1).unwrap();
    /// assert_eq!(peak.range_m, 2.0);
    /// assert!((peak.velocity_mps - 2.5).abs() < 1e-12);
    /// ```
    pub fn compute(
        layout: &FrameLayout,
        frames: &[Complex32],
        options: &CpiOptions,
    ) -> Result<Self, Error> {
        let n_frames = layout.frame_count(frames.len())?;
        let shape = layout.shape();
        let len = options.cpi_len.unwrap_or(shape.chirps);
        let hop = options.hop.unwrap_or(len);
        let nr = options.range_fft_len.unwrap_or(next_fft_len(shape.samples));
        let nd = options.doppler_fft_len.unwrap_or(next_fft_len(len));
        let cpi = SlidingWindow { len, hop };
        let axes = range_doppler_sequence_axes(layout, n_frames, cpi, nr, nd)?;
        let range_window = window_f32(options.range_window, options.symmetry, shape.samples)?;
        let doppler_window = window_f32(options.doppler_window, options.symmetry, len)?;
        let spec = CpiSpec {
            range_window: &range_window,
            doppler_window: &doppler_window,
            hop,
        };
        let (mut range_plan, mut doppler_plan) = (FftPlan::new(nr)?, FftPlan::new(nd)?);
        let mut range_cube = vec![ZERO; len * shape.channels * nr];
        let mut column = vec![ZERO; nd];
        let mut work = CpiWork {
            range_plan: &mut range_plan,
            doppler_plan: &mut doppler_plan,
            range_cube: &mut range_cube,
            column: &mut column,
        };
        let mut power = vec![0.0; axes.len()];
        range_doppler_sequence(layout, frames, &spec, &mut work, &mut power)?;
        Ok(RangeDopplerSequence { power, axes })
    }

    /// Number of CPIs.
    pub fn cpis(&self) -> usize {
        self.axes.time.len
    }

    /// The map of CPI `k`, `[Doppler bin][range bin]`.
    pub fn map(&self, k: usize) -> Option<&[f32]> {
        row(&self.power, self.axes.velocity.len * self.axes.range.len, k)
    }

    /// The strongest cell of CPI `k` (the first on ties).
    pub fn peak(&self, k: usize) -> Option<MapPeak> {
        let map = self.map(k)?;
        let best = argmax(map);
        let nr = self.axes.range.len;
        let (d, r) = (best / nr, best % nr);
        Some(MapPeak {
            doppler_bin: d,
            range_bin: r,
            range_m: self.axes.range.value(r),
            velocity_mps: self.axes.velocity.value(d),
            power: map[best],
        })
    }

    /// The sequence in dB, `10·log₁₀ p`.
    pub fn power_db(&self) -> Vec<f32> {
        db(&self.power)
    }
}
