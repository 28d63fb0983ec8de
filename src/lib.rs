//! # beatsim — FMCW MIMO radar simulation core
//!
//! From propagation paths to the exact complex baseband samples an FMCW MIMO
//! radar's ADCs deliver: radar configuration (waveform, arrays, MIMO scheme,
//! receiver), path records, point targets with RCS models and antenna
//! patterns, the f64 reference beat-signal synthesizer with switchable
//! second-order effects, MIMO decoding into the virtual array, thermal noise,
//! radar parameter design and the link budget.
//!
//! The crate is `#![no_std]`; the `alloc` feature adds owning cube types and
//! `std` (default) adds `std::error::Error` interop through `core::error::Error`.
//! The `proptest` feature (implies `std`) adds `strategies`: proptest
//! strategies for valid radars, in-band paths, point targets and CFAR
//! settings, for users' own property tests.
//!
//! # Units
//! SI everywhere: metres, seconds, hertz, watts, volts, ohms, kelvin,
//! radians. Names carry a unit suffix where ambiguity is possible
//! (`range_m`, `range_rate_mps`, `slope_hz_per_s`, `noise_figure_db`).
//! Decibel quantities say so (`_db` for ratios, `_dbm`, `_dbsm`, `_dbi`).
//!
//! # Sign conventions
//! - Radar frame: x along boresight, y to the left, z up; azimuth grows from
//!   x towards y, elevation upwards (S2 eqs 3.1–3.3).
//! - Radial velocity (range rate) is **negative for an approaching target**
//!   (S1 section IV-B).
//! - Dechirping multiplies the transmitted by the conjugate received signal,
//!   so the beat phase is `+2π(f τ + μ t τ − μ τ²/2)` (S1 eq 16): beat
//!   frequencies are positive, and a receding target (positive range rate)
//!   has a positive slow-time (Doppler-bin) frequency `2 v / λ`.
//! - Virtual channel `m·N_rx + n` is the pair Tx `m` → Rx `n`.
//!
//! # NaN and bad input
//! Every constructor validates its input and returns a typed [`Error`];
//! NaN or infinite inputs are rejected before any computation, and library
//! code does not panic on user input.

#![no_std]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

#[cfg(feature = "alloc")]
extern crate alloc;
// Unit tests use `std` in every feature combination.
#[cfg(any(feature = "std", test))]
extern crate std;

pub mod angle;
pub mod array;
pub mod budget;
pub mod config;
pub mod constants;
pub mod design;
pub mod effects;
pub mod error;
pub mod frontend;
pub mod geometry;
pub mod mimo;
pub mod noise;
pub mod options;
pub mod path;
pub mod pattern;
pub mod processing;
pub mod rcs;
pub mod reference;
pub mod scenes;
mod screen;
#[cfg(feature = "proptest")]
pub mod strategies;
pub mod synth;
pub mod target;
mod turns;
pub mod waveform;

pub use array::{AntennaArray, VirtualElement};
pub use budget::{BudgetTarget, LinkBudget, LinkBudgetRow, LinkBudgetTable};
pub use config::RadarConfig;
pub use design::{Choice, Design, DesignBounds, Requirements};
pub use effects::{EffectBounds, Effects, Fidelity};
pub use error::Error;
pub use frontend::{FrontEnd, FrontEndSpec};
pub use geometry::{DMat3, DQuat, DVec3, Orientation, RadarVec3, Vec3};
pub use mimo::{CubeShape, MimoScheme, TdmCompensation};
pub use options::{OutOfBand, SynthesisOptions, SynthesisReport};
pub use path::{PairOffset, Path, PathGeometry, PathMotion};
pub use pattern::{FieldOfView, GainPattern, Isotropic, Patch, TabulatedPattern};
pub use rcs::RcsModel;
#[cfg(feature = "alloc")]
pub use synth::Planner;
pub use synth::plan::{Method, Plan, Report};
pub use synth::stream::ChirpStream;
pub use target::{NearField, Platform, PointTarget};
pub use waveform::{Sweep, VelocityFigures, Waveform, WaveformSpec};

/// The SIMD backend the kernels run on (chosen once, at run time).
pub use beatsim_kernels::backend;
/// Re-export of the complex number type used throughout the API.
pub use num_complex::Complex;
/// Re-export of the f32 complex type of the synthesized cubes.
pub use num_complex::Complex32;
