//! Signal processing on synthesized (or measured) cubes: FFT maps with
//! physical axes.
//!
//! The numeric kernels (windows, FFTs) live in `beatsim-kernels`; this
//! module applies them to cubes laid out `[chirp][channel][sample]` and
//! labels the results with axes derived from the [`RadarConfig`](crate::RadarConfig).
//!
//! - [`maps`]: range, Doppler and angle FFTs, non-coherent integration,
//!   magnitude/power/dB maps, range/velocity/angle axes.
//! - [`detect`]: CFAR detections on range-Doppler maps in physical
//!   coordinates (range, radial velocity, sub-bin interpolation; azimuth
//!   from the angle spectrum with `alloc`).
//! - [`microdoppler`]: products over sequences of frames: continuous
//!   time-Doppler, range-time, Doppler-time spectrogram, range-Doppler
//!   maps per CPI, with time axes.

pub mod detect;
pub mod maps;
pub mod microdoppler;

pub use beatsim_kernels::fft::FftPlan;
pub use beatsim_kernels::window::{Symmetry, Window, WindowMetrics};
