//! Signal processing on synthesized (or measured) cubes: FFT maps with
//! physical axes.
//!
//! The numeric kernels (windows, FFTs) live in `beatsim-kernels`; this
//! module applies them to cubes laid out `[chirp][channel][sample]` and
//! labels the results with axes derived from the [`RadarConfig`](crate::RadarConfig).
//!
//! - [`maps`]: range, Doppler and angle FFTs, non-coherent integration,
//!   magnitude/power/dB maps, range/velocity/angle axes.

pub mod maps;

pub use beatsim_kernels::fft::FftPlan;
pub use beatsim_kernels::window::{Symmetry, Window, WindowMetrics};
