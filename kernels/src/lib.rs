//! # beatsim-kernels
//!
//! `no_std`, allocation-free numeric kernels on slices for beatsim: the
//! callers pass every output buffer, nothing allocates, and nothing panics on
//! user input (length mismatches are a [`KernelError`]).
//!
//! - [`sincos_turns`], [`sincos_turns_slice`]: sine and cosine of angles in
//!   turns, max abs error 7.4·10⁻⁸.
//! - [`QuadraticTone`], [`accumulate_tones`], [`accumulate_tones_from`]: sums
//!   of complex tones with exactly quadratic phase, the beat-signal hot path,
//!   with 64-bit fixed-point phase.
//! - [`cfar`]: CFAR detection (CA, GO, SO, OS; 1-D and 2-D; cyclic,
//!   truncated or skipped edges) with threshold factors from the design
//!   false-alarm probability, into fixed-capacity detection lists, masks or
//!   threshold maps.
//!
//! # Units
//! - Angles and phases are in **turns** (1 turn = 2π rad = 360°).
//! - Phase coefficients are per **sample index** `k` (turns/sample,
//!   turns/sample²), not per second: the caller folds in the sample rate.
//! - Fixed-point phases are `u64` in units of 2⁻⁶⁴ turn (wrapping = modulo
//!   one turn).
//! - Amplitudes are unitless multipliers; outputs carry the amplitude's unit.
//! - CFAR maps are row-major `map[i0·n1 + i1]` (axis 1 contiguous) of
//!   powers (square law) or envelopes (linear law); every CFAR level it
//!   reports (CUT, noise, threshold) is a power in the input's unit squared
//!   for envelopes, SNRs are in dB, and cell indices are the caller's to map
//!   to metres or m/s ([`cfar::AxisScale`]).
//!
//! # Sign conventions
//! - A tone is `a·e^{+j2πψ(k)} = a·(cos 2πψ + j sin 2πψ)`: a positive rate
//!   `p1` is a positive frequency.
//! - `sincos_turns` returns `(sin, cos)` in that order.
//!
//! # NaN behaviour
//! - `sincos_turns(NaN)` and `sincos_turns(±∞)` are `(NaN, NaN)`.
//! - NaN or infinite amplitudes propagate into the output samples they add
//!   to; NaN in `out` stays NaN.
//! - [`QuadraticTone::from_turns`] maps non-finite coefficients to 0;
//!   [`QuadraticTone::try_from_turns`] rejects them.
//! - CFAR kernels reject NaN, infinite and negative samples
//!   ([`KernelError::InvalidSample`], first offending index) before writing
//!   any output; threshold maps hold NaN where a cell is not tested.
//!
//! # Backends
//! Every kernel has a scalar version and a SIMD version on `wide`, chosen in
//! one place (the `simd` module): the `scalar` feature forces the scalar
//! one. [`backend`] names the active one. The SIMD results are
//! **bit-identical** to the scalar ones (no FMA in either). The synthesis
//! inner loops use only `f32` and integer arithmetic (suitable for the
//! Cortex-M4F); `f64` is used in set-up code ([`QuadraticTone::from_turns`],
//! CFAR threshold factors) and in the CFAR window sums, which need its
//! range of exact accumulation (see [`cfar`]). The CFAR kernels have no
//! explicit SIMD version (the OS counting loop is auto-vectorised).
//!
//! # Features
//! - `std` (default): nothing beyond `core` yet; kept for the workspace.
//! - `scalar`: force the scalar backend.
#![no_std]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate std;

pub mod cfar;
mod coeffs;
pub mod error;
mod simd;
pub mod tone;
pub mod trig;

pub use error::KernelError;
pub use simd::backend;
pub use tone::{QuadraticTone, accumulate_tones, accumulate_tones_from};
pub use trig::{sincos_turns, sincos_turns_slice};

/// Both backends, always compiled, for tests and benches that compare them in
/// one build. Not part of the stable API.
#[doc(hidden)]
pub mod backends {
    pub use crate::simd::{portable, scalar};
}
