//! Owning convenience types (feature `alloc`): each product in one call,
//! with its axes. Time × velocity products here, time × range and the CPI
//! sequence in `owned_range`.

use alloc::vec;
use alloc::vec::Vec;

use beatsim_kernels::fft::{FftPlan, next_fft_len};
use beatsim_kernels::window::{Symmetry, Window};
use num_complex::Complex32;

use super::layout::{FrameLayout, RangeSelection};
use super::sliding::{SpectrogramSpec, SpectrogramWork, doppler_time, doppler_time_axes};
use super::slow_time::SlidingWindow;
use super::time_doppler::{
    TimeDopplerPick, TimeDopplerSpec, TimeDopplerWork, TimeVelocityAxes, time_doppler,
    time_doppler_axes,
};
use super::{ZERO, argmax};
use crate::error::Error;
use crate::processing::maps::{LinearAxis, power_to_db};

pub(super) fn window_f32(
    window: Window,
    symmetry: Symmetry,
    len: usize,
) -> Result<Vec<f32>, Error> {
    let mut w = vec![0.0; len];
    window.fill(symmetry, &mut w)?;
    Ok(w)
}

pub(super) fn db(power: &[f32]) -> Vec<f32> {
    let mut out = power.to_vec();
    power_to_db(&mut out);
    out
}

/// Row `i` of a row-major map `width` wide.
pub(super) fn row(power: &[f32], width: usize, i: usize) -> Option<&[f32]> {
    power.get(i * width..(i + 1) * width)
}

/// Value of `axis` at the maximum of row `i`.
pub(super) fn row_peak(power: &[f32], axis: &LinearAxis, i: usize) -> Option<f64> {
    row(power, axis.len, i).map(|r| axis.value(argmax(r)))
}

/// Options of [`TimeDopplerMap::compute`]. FFT lengths of `None` mean the
/// next power of two at least the data length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeDopplerOptions {
    /// Window over the fast-time samples (default Hann).
    pub range_window: Window,
    /// Window over a frame's chirps (default Hamming, as S1 Fig. 14).
    pub doppler_window: Window,
    /// Form of both windows (default symmetric).
    pub symmetry: Symmetry,
    /// Range FFT length.
    pub range_fft_len: Option<usize>,
    /// Doppler FFT length.
    pub doppler_fft_len: Option<usize>,
    /// Range bins searched for the range-Doppler maximum (default all).
    pub gate: RangeSelection,
    /// Neighbouring range bins on each side added to the column (default 1).
    pub neighbours: usize,
}

impl Default for TimeDopplerOptions {
    fn default() -> Self {
        TimeDopplerOptions {
            range_window: Window::Hann,
            doppler_window: Window::Hamming,
            symmetry: Symmetry::Symmetric,
            range_fft_len: None,
            doppler_fft_len: None,
            gate: RangeSelection::All,
            neighbours: 1,
        }
    }
}

/// Continuous time-Doppler map (S1 section IV-B.3), `power[frame][velocity
/// bin]`, with the cell each column was taken at.
///
/// # Examples
/// ```
/// use beatsim::{Complex, MimoScheme, Path, RadarConfig, Vec3, Waveform, WaveformSpec};
/// use beatsim::{AntennaArray, FrontEnd, FrontEndSpec};
/// use beatsim::processing::microdoppler::{FrameLayout, TimeDopplerMap, TimeDopplerOptions};
/// use beatsim::reference::SynthesisOptions;
/// use beatsim::synth::synthesize_raw_f32;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let cfg = RadarConfig::new(w, AntennaArray::siso(), MimoScheme::Tdm,
///     FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
/// let layout = FrameLayout::virtual_frames(&cfg);
/// // Three frames of a target walking away at 1 m/s.
/// let n = layout.frame_len();
/// let mut frames = vec![num_complex::Complex32::new(0.0, 0.0); 3 * n];
/// for (f, frame) in frames.chunks_exact_mut(n).enumerate() {
///     let r = 4.0 + 1.0 * f as f64 * w.frame_period_s();
///     let p = Path::far_field(r, 1.0, Complex::new(1e-3, 0.0), Vec3::X).unwrap();
///     synthesize_raw_f32(&cfg, &[p], SynthesisOptions::default(), frame).unwrap();
/// }
/// let map = TimeDopplerMap::compute(&layout, &frames, &TimeDopplerOptions::default()).unwrap();
/// let dv = map.axes.velocity.step;
/// assert!((0..3).all(|f| (map.peak_velocity_mps(f).unwrap() - 1.0).abs() <= dv / 2.0));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TimeDopplerMap {
    /// Power per frame and velocity bin.
    pub power: Vec<f32>,
    /// Frame times and the velocity axis.
    pub axes: TimeVelocityAxes,
    /// Range axis of the range FFT (for [`picks`](Self::picks)).
    pub range_axis: LinearAxis,
    /// The range-Doppler maximum each column was taken at.
    pub picks: Vec<TimeDopplerPick>,
}

impl TimeDopplerMap {
    /// [`time_doppler`] over `frames` with windows and plans from `options`.
    ///
    /// # Errors
    /// As [`time_doppler`]; [`Error::Kernel`] for a bad window or an FFT
    /// length the build does not support.
    pub fn compute(
        layout: &FrameLayout,
        frames: &[Complex32],
        options: &TimeDopplerOptions,
    ) -> Result<Self, Error> {
        let n_frames = layout.frame_count(frames.len())?;
        let shape = layout.shape();
        let nr = options.range_fft_len.unwrap_or(next_fft_len(shape.samples));
        let nd = options
            .doppler_fft_len
            .unwrap_or(next_fft_len(shape.chirps));
        let axes = time_doppler_axes(layout, n_frames, nd)?;
        let range_axis = layout.range_axis(nr)?;
        let range_window = window_f32(options.range_window, options.symmetry, shape.samples)?;
        let doppler_window = window_f32(options.doppler_window, options.symmetry, shape.chirps)?;
        let spec = TimeDopplerSpec {
            range_window: &range_window,
            doppler_window: &doppler_window,
            gate: options.gate,
            neighbours: options.neighbours,
        };
        let (mut range_plan, mut doppler_plan) = (FftPlan::new(nr)?, FftPlan::new(nd)?);
        let mut range_cube = vec![ZERO; shape.chirps * shape.channels * nr];
        let (mut column, mut power_scratch) = (vec![ZERO; nd], vec![0.0; nr * nd]);
        let mut work = TimeDopplerWork {
            range_plan: &mut range_plan,
            doppler_plan: &mut doppler_plan,
            range_cube: &mut range_cube,
            column: &mut column,
            power: &mut power_scratch,
        };
        let mut power = vec![0.0; axes.len()];
        let mut picks = vec![TimeDopplerPick::default(); n_frames];
        time_doppler(layout, frames, &spec, &mut work, &mut power, &mut picks)?;
        Ok(TimeDopplerMap {
            power,
            axes,
            range_axis,
            picks,
        })
    }

    /// Number of columns (frames).
    pub fn columns(&self) -> usize {
        self.axes.time.len
    }

    /// The spectrum of frame `frame`.
    pub fn column(&self, frame: usize) -> Option<&[f32]> {
        row(&self.power, self.axes.velocity.len, frame)
    }

    /// Velocity of the strongest bin of frame `frame`, m/s.
    pub fn peak_velocity_mps(&self, frame: usize) -> Option<f64> {
        row_peak(&self.power, &self.axes.velocity, frame)
    }

    /// Range of the bin frame `frame`'s column was taken at, m.
    pub fn range_m(&self, frame: usize) -> Option<f64> {
        self.picks
            .get(frame)
            .map(|p| self.range_axis.value(p.range_bin))
    }

    /// The map in dB, `10·log₁₀ p`.
    pub fn power_db(&self) -> Vec<f32> {
        db(&self.power)
    }
}

/// Options of [`Spectrogram::compute`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectrogramOptions {
    /// Window over the fast-time samples (default Hann).
    pub range_window: Window,
    /// Short-time window over slow time (default Hann).
    pub window: Window,
    /// Form of both windows (default symmetric).
    pub symmetry: Symmetry,
    /// Window length in chirps (`None`: the chirps per frame).
    pub window_len: Option<usize>,
    /// Hop in chirps (`None`: a quarter of the window, at least 1).
    pub hop: Option<usize>,
    /// Short-time FFT length (`None`: next power of two at least the window).
    pub fft_len: Option<usize>,
    /// Range bin or gate analysed (default all bins, summed in power).
    pub range: RangeSelection,
    /// Range FFT length (`None`: next power of two at least the samples).
    pub range_fft_len: Option<usize>,
}

impl Default for SpectrogramOptions {
    fn default() -> Self {
        SpectrogramOptions {
            range_window: Window::Hann,
            window: Window::Hann,
            symmetry: Symmetry::Symmetric,
            window_len: None,
            hop: None,
            fft_len: None,
            range: RangeSelection::All,
            range_fft_len: None,
        }
    }
}

/// Doppler-time spectrogram (S3 eq 10), `power[column][velocity bin]`,
/// with its axes (time at window centres).
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrogram {
    /// Power per column and velocity bin.
    pub power: Vec<f32>,
    /// Window-centre times and the velocity axis.
    pub axes: TimeVelocityAxes,
}

impl Spectrogram {
    /// [`doppler_time`] over `frames` with windows and plans from `options`.
    ///
    /// # Errors
    /// As [`doppler_time`]; [`Error::Kernel`] for a bad window or FFT length.
    ///
    /// # Examples
    /// ```
    /// use beatsim::CubeShape;
    /// use beatsim::processing::microdoppler::{FrameLayout, Spectrogram, SpectrogramOptions};
    /// use num_complex::Complex32;
    /// let shape = CubeShape { chirps: 16, channels: 1, samples: 1 };
    /// // Continuous chirping: the frame period is the chirp train.
    /// let layout = FrameLayout::new(shape, 1e-4, 16e-4, 4e-3, 8.0).unwrap();
    /// // −1/16 turn per chirp: Doppler bin −1 of 16, −λ/(2·16·T) = −1.25 m/s.
    /// let x: Vec<Complex32> = (0..64).map(|p| Complex32::from_polar(1.0, -std::f32::consts::TAU * p as f32 / 16.0)).collect();
    /// let s = Spectrogram::compute(&layout, &x, &SpectrogramOptions::default()).unwrap();
    /// assert_eq!(s.columns(), (64 - 16) / 4 + 1);
    /// assert!((0..s.columns()).all(|k| (s.peak_velocity_mps(k).unwrap() + 1.25).abs() < 1e-12));
    /// ```
    pub fn compute(
        layout: &FrameLayout,
        frames: &[Complex32],
        options: &SpectrogramOptions,
    ) -> Result<Self, Error> {
        let n_frames = layout.frame_count(frames.len())?;
        let shape = layout.shape();
        let len = options.window_len.unwrap_or(shape.chirps);
        let hop = options.hop.unwrap_or((len / 4).max(1));
        let n = options.fft_len.unwrap_or(next_fft_len(len));
        let nr = options.range_fft_len.unwrap_or(next_fft_len(shape.samples));
        let axes = doppler_time_axes(layout, n_frames, SlidingWindow { len, hop }, n)?;
        let range_window = window_f32(options.range_window, options.symmetry, shape.samples)?;
        let window = window_f32(options.window, options.symmetry, len)?;
        let spec = SpectrogramSpec {
            range_window: &range_window,
            range: options.range,
            window: &window,
            hop,
        };
        let mut series = vec![ZERO; spec.series_len(layout, n_frames, nr)?];
        let (mut range_plan, mut doppler_plan) = (FftPlan::new(nr)?, FftPlan::new(n)?);
        let (mut row, mut column) = (vec![ZERO; nr], vec![ZERO; n]);
        let mut work = SpectrogramWork {
            range_plan: &mut range_plan,
            doppler_plan: &mut doppler_plan,
            row: &mut row,
            series: &mut series,
            column: &mut column,
        };
        let mut power = vec![0.0; axes.len()];
        doppler_time(layout, frames, &spec, &mut work, &mut power)?;
        Ok(Spectrogram { power, axes })
    }

    /// Number of columns (window positions).
    pub fn columns(&self) -> usize {
        self.axes.time.len
    }

    /// The spectrum of column `k`.
    pub fn column(&self, k: usize) -> Option<&[f32]> {
        row(&self.power, self.axes.velocity.len, k)
    }

    /// Velocity of the strongest bin of column `k`, m/s.
    pub fn peak_velocity_mps(&self, k: usize) -> Option<f64> {
        row_peak(&self.power, &self.axes.velocity, k)
    }

    /// The spectrogram in dB, `10·log₁₀ p`.
    pub fn power_db(&self) -> Vec<f32> {
        db(&self.power)
    }
}
