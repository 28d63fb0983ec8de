//! Angles: the azimuth of each detection from its range-Doppler cell across
//! the virtual array (Bartlett scan with parabolic refinement), and the
//! range-angle map for `ram.png`.

use beatsim::angle::{
    Beamformer, RangeAngleOptions, Steering, range_angle_map, range_angle_scratch_len,
};
use beatsim::mimo::CubeShape;
use beatsim::processing::detect::log_parabolic_offset;
use beatsim::processing::maps::range_fft;
use beatsim::processing::{FftPlan, Symmetry, Window};
use beatsim::{Complex, MimoScheme, RadarConfig};
use num_complex::Complex32;

use crate::error::CliError;

/// Azimuth grid of the detection scan, degrees.
const SCAN_STEP_DEG: f64 = 0.1;

/// True when the virtual array has extent along y, so azimuth is
/// measurable.
pub fn has_azimuth(config: &RadarConfig) -> bool {
    let a = config.array();
    (0..a.virtual_channels()).any(|c| a.virtual_offset_m(c).is_some_and(|o| o.y.abs() > 1e-9))
}

/// The wavelength at the centre of the ADC window, m: what the array phases
/// of range-transformed data see (docs/MODEL.md §10).
pub fn centre_wavelength_m(config: &RadarConfig) -> f64 {
    let w = config.waveform();
    w.wave_speed_mps() / w.centre_frequency_hz()
}

/// Azimuth (degrees, elevation 0) of the snapshot `x` (one value per
/// virtual channel), optionally after removing the TDM slot phase of a
/// target at `velocity_mps`; `None` when the array has no azimuth extent.
pub fn detection_azimuth_deg(
    config: &RadarConfig,
    x: &[Complex32],
    weights: &[f32],
    velocity_mps: Option<f64>,
) -> Option<f64> {
    if !has_azimuth(config) {
        return None;
    }
    let array = config.array();
    let steering = Steering::new(array, centre_wavelength_m(config)).ok()?;
    let n_rx = array.num_rx();
    let w = config.waveform();
    let mut snap: Vec<Complex<f64>> = x
        .iter()
        .zip(weights)
        .map(|(v, &g)| Complex::new(v.re as f64 * g as f64, v.im as f64 * g as f64))
        .collect();
    if let (Some(v), MimoScheme::Tdm) = (velocity_mps, config.mimo()) {
        // Tx m radiates m·Tp after slot 0: remove 2π·(2v/λ)·m·Tp.
        for (c, s) in snap.iter_mut().enumerate() {
            let m = (c / n_rx) as f64;
            let phase =
                -std::f64::consts::TAU * 2.0 * v / w.wavelength_m() * m * w.chirp_interval_s();
            *s *= Complex::from_polar(1.0, phase);
        }
    }
    let n = (180.0 / SCAN_STEP_DEG).round() as usize + 1;
    let mut a = vec![Complex::new(0.0, 0.0); snap.len()];
    let mut power = Vec::with_capacity(n);
    for i in 0..n {
        let az = -90.0 + i as f64 * SCAN_STEP_DEG;
        steering.vector_az_el_deg(az, 0.0, &mut a).ok()?;
        let y: Complex<f64> = a.iter().zip(&snap).map(|(ai, xi)| ai.conj() * xi).sum();
        power.push(y.norm_sqr() as f32);
    }
    let k = (0..n).max_by(|&i, &j| power[i].total_cmp(&power[j]))?;
    let offset = if k > 0 && k + 1 < n {
        log_parabolic_offset(power[k - 1], power[k], power[k + 1])
    } else {
        0.0
    };
    Some(-90.0 + (k as f64 + offset) * SCAN_STEP_DEG)
}

/// A range-angle map: `power[range_bin·azimuths.len() + i]`, linear.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeAngle {
    /// Power per cell.
    pub power: Vec<f64>,
    /// Azimuths, degrees.
    pub azimuth_deg: Vec<f64>,
    /// Range bins.
    pub range_bins: usize,
}

/// The range-angle map of a virtual cube: range FFT (window, `nr` points),
/// then per range bin the covariance over the chirps and a Bartlett or
/// Capon (`capon_loading`) scan over −90…90° in 0.5° steps.
///
/// # Errors
/// [`CliError::Run`] if a core stage rejects its input.
pub fn range_angle(
    config: &RadarConfig,
    virtual_cube: &[Complex32],
    window: Window,
    nr: usize,
    capon_loading: Option<f64>,
) -> Result<RangeAngle, CliError> {
    let shape = config.virtual_shape();
    let mut w = vec![0.0f32; shape.samples];
    window
        .fill(Symmetry::Symmetric, &mut w)
        .map_err(|e| CliError::run("range window", e))?;
    let mut plan = FftPlan::new(nr).map_err(|e| CliError::run("range FFT", e))?;
    let mut range = vec![Complex32::new(0.0, 0.0); shape.chirps * shape.channels * nr];
    range_fft(shape, virtual_cube, &w, &mut plan, &mut range)
        .map_err(|e| CliError::run("range FFT", e))?;
    let rshape = CubeShape {
        samples: nr,
        ..shape
    };
    let steering = Steering::new(config.array(), centre_wavelength_m(config))
        .map_err(|e| CliError::run("steering", e))?;
    let azimuth_deg: Vec<f64> = (0..361).map(|i| -90.0 + 0.5 * i as f64).collect();
    let options = RangeAngleOptions {
        beamformer: match capon_loading {
            Some(loading) => Beamformer::Capon { loading },
            None => Beamformer::Bartlett,
        },
        forward_backward: false,
    };
    let mut scratch = vec![Complex::new(0.0, 0.0); range_angle_scratch_len(shape.channels)];
    let mut power = vec![0.0; nr * azimuth_deg.len()];
    range_angle_map(
        &steering,
        &range,
        rshape,
        options,
        &azimuth_deg,
        &mut scratch,
        &mut power,
    )
    .map_err(|e| CliError::run("range-angle map", e))?;
    Ok(RangeAngle {
        power,
        azimuth_deg,
        range_bins: nr,
    })
}
