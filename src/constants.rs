//! Physical constants (SI, exact where the SI defines them).

/// Speed of light in vacuum, m/s (exact by the SI definition of the metre).
///
/// The seeds round it to 3·10⁸ m/s; every configuration carries its own wave
/// speed ([`WaveformSpec::wave_speed_mps`](crate::WaveformSpec::wave_speed_mps))
/// so that a seed's printed numbers can be reproduced exactly.
pub const SPEED_OF_LIGHT_MPS: f64 = 299_792_458.0;

/// The rounded speed of light the seeds S1 and S2 compute with, m/s.
pub const SEED_SPEED_OF_LIGHT_MPS: f64 = 3.0e8;

/// Boltzmann constant, J/K (exact by the 2019 SI).
pub const BOLTZMANN_J_PER_K: f64 = 1.380_649e-23;

/// Standard noise temperature T₀, K (IEEE).
pub const STANDARD_TEMPERATURE_K: f64 = 290.0;
