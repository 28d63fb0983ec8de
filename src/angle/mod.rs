//! Direction-of-arrival estimation from virtual-array snapshots.
//!
//! A **snapshot** is the vector of the N virtual channels (channel
//! `m·N_rx + n` is Tx `m` → Rx `n`) at one range bin of one chirp; the
//! chirps of a frame are the snapshots. From their sample covariance `R`
//! ([`sample_covariance`], [`covariance_at_range_bin`], optionally
//! [`forward_backward_average`]) the estimators scan a grid of directions:
//!
//! - [`bartlett_spectrum`]: conventional beamformer `aᴴRa/N²`;
//! - [`capon_spectrum`]: Capon/MVDR `1/(aᴴ(R + δI)⁻¹a)` with diagonal
//!   loading `δ = loading·tr(R)/N`;
//! - [`music_spectrum`]: MUSIC `aᴴa/(aᴴE_nE_nᴴa)` from the noise subspace
//!   of a Hermitian eigen-decomposition ([`linalg::hermitian_eigen`]);
//! - [`range_angle_map`]: Bartlett or Capon power per (range bin, azimuth)
//!   of a range-transformed virtual cube.
//!
//! # Steering convention
//! The steering vector is the crate's far-field model exactly
//! ([`AntennaArray::steering_phase_turns`](crate::AntennaArray::steering_phase_turns)):
//! `a_c(u) = exp(j2π·(−u·(p_c − p_0)/λ))` for unit direction `u`, `p_c` the
//! virtual position of channel `c`. Angles are in degrees in the radar frame:
//! azimuth grows from boresight (+x) towards +y (left), elevation upwards;
//! `u = (cos el cos az, cos el sin az, sin el)`. For the ULA helper (elements
//! along +y at λ/2) channel `c` carries `exp(−jπ c sin az)`: a target to the
//! left has positive azimuth.
//!
//! # Sizes and numerics
//! N ≤ [`MAX_CHANNELS`] (256) for covariance, Bartlett and Capon; MUSIC's
//! Jacobi eigen-decomposition takes N ≤ [`linalg::MAX_EIGEN_DIM`] (64).
//! Covariances and spectra are f64 whatever the sample type (f32 or f64).
//! All buffers are the caller's; the `*_scratch_len` functions give the
//! scratch sizes. Nothing allocates.

pub mod covariance;
pub mod linalg;
pub mod map;
pub mod spectrum;
pub mod steering;

pub use covariance::{
    MAX_CHANNELS, covariance_at_range_bin, forward_backward_average, sample_covariance,
};
pub use map::{Beamformer, RangeAngleOptions, range_angle_map, range_angle_scratch_len};
pub use spectrum::{
    bartlett_scratch_len, bartlett_spectrum, capon_scratch_len, capon_spectrum, find_peaks,
    music_scratch_len, music_spectrum,
};
pub use steering::{ScanGrid, Steering, uniform_grid_deg};

#[cfg(test)]
mod tests;
