//! The radar configuration: a plain C struct ([`BeatsimRadarSpec`]),
//! validated into an opaque [`BeatsimConfig`] handle by the core's
//! constructors, and the figures derived from it ([`BeatsimFigures`]).

use beatsim::frontend::{FrontEnd, FrontEndSpec};
use beatsim::{AntennaArray, MimoScheme, RadarConfig, Sweep, Waveform, WaveformSpec};

use crate::ptr::{get, non_null, put};
use crate::status::{
    BEATSIM_ERR_INCONSISTENT, BEATSIM_ERR_INVALID_VALUE, BEATSIM_OK, FfiError, guard,
};

/// MIMO scheme: time division (Tx `m` radiates in slot `m` of each block
/// of `num_tx` chirps).
pub const BEATSIM_MIMO_TDM: i32 = 0;
/// MIMO scheme: Doppler division (every Tx every chirp, Tx `m` with the
/// phase code `exp(-j2π·m·l/M)` on chirp `l`).
pub const BEATSIM_MIMO_DDM: i32 = 1;
/// MIMO scheme: binary phase (Hadamard) codes; the transmitter count must
/// be a power of two.
pub const BEATSIM_MIMO_BPM: i32 = 2;
/// MIMO scheme: frequency division, Tx `m`'s carrier offset by
/// `m·fdm_carrier_step_hz`; one raw channel per Tx–Rx pair.
pub const BEATSIM_MIMO_FDM: i32 = 3;

/// A radar as the C caller writes it: waveform, antenna grid, MIMO scheme
/// and front end. Validated by [`beatsim_config_new`]; fill it from
/// [`beatsim_radar_spec_s2_table_2_1`] and change what differs.
///
/// Units are SI: Hz, s, m/s, W, dB, K, Ω. Every value must be finite.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeatsimRadarSpec {
    /// Frequency at the start of each ramp, Hz (> 0).
    pub start_frequency_hz: f64,
    /// Ramp slope, Hz/s; set exactly one of `slope_hz_per_s` and
    /// `ramp_bandwidth_hz` (> 0), the other to 0.
    pub slope_hz_per_s: f64,
    /// Bandwidth swept over the whole ramp duration, Hz (slope =
    /// bandwidth / chirp_duration_s); see `slope_hz_per_s`.
    pub ramp_bandwidth_hz: f64,
    /// Ramp duration Tc, s (> 0).
    pub chirp_duration_s: f64,
    /// Chirp repetition interval Tp, s (≥ Tc).
    pub chirp_interval_s: f64,
    /// Delay from ramp start to the first ADC sample, s (≥ 0; the last
    /// sample must fall inside the ramp).
    pub adc_start_delay_s: f64,
    /// ADC sample rate fs, Hz (complex I/Q sampling, > 0).
    pub sample_rate_hz: f64,
    /// Frame period, s (≥ chirps_per_frame · chirp_interval_s).
    pub frame_period_s: f64,
    /// Propagation speed, m/s (> 0; 299 792 458 in vacuum).
    pub wave_speed_mps: f64,
    /// ADC samples per chirp Ns (≥ 1).
    pub samples_per_chirp: u32,
    /// Chirps per frame L, every transmit slot included (≥ 1).
    pub chirps_per_frame: u32,
    /// Transmitters along y (azimuth) of the planar grid (≥ 1). The
    /// receivers form a `rx_columns × rx_rows` grid at λ/2 in the y–z
    /// plane, the transmitters a grid spaced by the receive grid's extent,
    /// so the virtual array is filled at λ/2 (λ = wave_speed_mps /
    /// start_frequency_hz); 1×1 and 1×1 is SISO. At most 16 per side.
    pub tx_columns: u32,
    /// Transmitters along z (elevation) (≥ 1).
    pub tx_rows: u32,
    /// Receivers along y (≥ 1).
    pub rx_columns: u32,
    /// Receivers along z (≥ 1).
    pub rx_rows: u32,
    /// One of the `BEATSIM_MIMO_*` schemes.
    pub mimo: i32,
    /// Carrier step between consecutive transmitters for
    /// `BEATSIM_MIMO_FDM`, Hz (> 0 with several Tx); ignored otherwise.
    pub fdm_carrier_step_hz: f64,
    /// Power radiated by each transmitter while on, W (> 0).
    pub tx_power_w: f64,
    /// Receiver power gain from antenna port to ADC, dB.
    pub rx_gain_db: f64,
    /// Receiver noise figure, dB (≥ 0).
    pub noise_figure_db: f64,
    /// Noise reference temperature, K (> 0).
    pub noise_temperature_k: f64,
    /// Load resistance the sample voltages are referred to, Ω (> 0).
    pub load_resistance_ohm: f64,
}

/// A validated radar configuration (opaque). Made by
/// [`beatsim_config_new`], released by [`beatsim_config_free`].
#[derive(Debug)]
pub struct BeatsimConfig {
    pub(crate) config: RadarConfig,
}

/// Figures of a configuration, for sizing buffers and converting FFT bins.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeatsimFigures {
    /// Chirps per frame L (raw chirps the stream produces).
    pub raw_chirps: usize,
    /// Raw channels per chirp (N_rx; N_tx·N_rx for FDM).
    pub raw_channels: usize,
    /// ADC samples per chirp and channel Ns.
    pub samples_per_chirp: usize,
    /// Complex samples of one streamed chirp, raw_channels · samples_per_chirp.
    pub chirp_len: usize,
    /// Chirps per virtual channel after MIMO decoding.
    pub virtual_chirps: usize,
    /// Virtual channels N_tx·N_rx.
    pub virtual_channels: usize,
    /// Ramp slope μ, Hz/s.
    pub slope_hz_per_s: f64,
    /// Wavelength at the start frequency c/f₀, m.
    pub wavelength_m: f64,
    /// Range resolution c/(2B) with B the sampled bandwidth μ·Ns/fs, m:
    /// the bin spacing of an Ns-point range FFT.
    pub range_resolution_m: f64,
    /// Largest unambiguous range fs·c/(2μ) for complex sampling, m.
    pub max_range_m: f64,
    /// Velocity resolution of the decoded virtual channels, m/s.
    pub velocity_resolution_mps: f64,
    /// Nyquist speed of the virtual channels, m/s (unambiguous interval
    /// `[-v, v)`).
    pub nyquist_speed_mps: f64,
    /// Thermal-noise variance E|n|² of one complex sample, V², referred to
    /// the receiver input times the receiver gain (k·T·F·fs·R_load·G).
    pub noise_variance_v2: f64,
}

impl BeatsimRadarSpec {
    /// The S2 Table 2.1 waveform, SISO, TDM, the core's default front end.
    pub fn s2_table_2_1() -> Self {
        let w = WaveformSpec::s2_table_2_1();
        let hz = match w.sweep {
            Sweep::RampBandwidth { hz } => hz,
            Sweep::Slope { hz_per_s } => hz_per_s * w.chirp_duration_s,
        };
        let fe = FrontEndSpec::default();
        BeatsimRadarSpec {
            start_frequency_hz: w.start_frequency_hz,
            slope_hz_per_s: 0.0,
            ramp_bandwidth_hz: hz,
            chirp_duration_s: w.chirp_duration_s,
            chirp_interval_s: w.chirp_interval_s,
            adc_start_delay_s: w.adc_start_delay_s,
            sample_rate_hz: w.sample_rate_hz,
            frame_period_s: w.frame_period_s,
            wave_speed_mps: w.wave_speed_mps,
            samples_per_chirp: w.samples_per_chirp as u32,
            chirps_per_frame: w.chirps_per_frame as u32,
            tx_columns: 1,
            tx_rows: 1,
            rx_columns: 1,
            rx_rows: 1,
            mimo: BEATSIM_MIMO_TDM,
            fdm_carrier_step_hz: 0.0,
            tx_power_w: fe.tx_power_w,
            rx_gain_db: fe.rx_gain_db,
            noise_figure_db: fe.noise_figure_db,
            noise_temperature_k: fe.noise_temperature_k,
            load_resistance_ohm: fe.load_resistance_ohm,
        }
    }

    /// Validates the specification through the core's constructors.
    pub(crate) fn to_config(self) -> Result<RadarConfig, FfiError> {
        let (slope, bandwidth) = (self.slope_hz_per_s, self.ramp_bandwidth_hz);
        if !slope.is_finite() {
            return Err(beatsim::Error::NotFinite {
                parameter: "slope_hz_per_s",
            }
            .into());
        }
        if !bandwidth.is_finite() {
            return Err(beatsim::Error::NotFinite {
                parameter: "ramp_bandwidth_hz",
            }
            .into());
        }
        let sweep = if slope != 0.0 && bandwidth == 0.0 {
            Sweep::Slope { hz_per_s: slope }
        } else if slope == 0.0 {
            Sweep::RampBandwidth { hz: bandwidth }
        } else {
            return Err(FfiError::new(
                BEATSIM_ERR_INCONSISTENT,
                format!(
                    "set exactly one of slope_hz_per_s ({slope}) and ramp_bandwidth_hz ({bandwidth}), the other to 0"
                ),
            ));
        };
        let waveform = Waveform::new(WaveformSpec {
            start_frequency_hz: self.start_frequency_hz,
            sweep,
            chirp_duration_s: self.chirp_duration_s,
            chirp_interval_s: self.chirp_interval_s,
            adc_start_delay_s: self.adc_start_delay_s,
            sample_rate_hz: self.sample_rate_hz,
            samples_per_chirp: self.samples_per_chirp as usize,
            chirps_per_frame: self.chirps_per_frame as usize,
            frame_period_s: self.frame_period_s,
            wave_speed_mps: self.wave_speed_mps,
        })?;
        let grid = [
            ("tx_columns", self.tx_columns),
            ("tx_rows", self.tx_rows),
            ("rx_columns", self.rx_columns),
            ("rx_rows", self.rx_rows),
        ];
        for (parameter, n) in grid {
            if n == 0 {
                return Err(beatsim::Error::ZeroCount { parameter }.into());
            }
        }
        let array = AntennaArray::planar(
            self.tx_columns as usize,
            self.tx_rows as usize,
            self.rx_columns as usize,
            self.rx_rows as usize,
            waveform.wavelength_m(),
        )?;
        let mimo = match self.mimo {
            BEATSIM_MIMO_TDM => MimoScheme::Tdm,
            BEATSIM_MIMO_DDM => MimoScheme::Ddm,
            BEATSIM_MIMO_BPM => MimoScheme::Bpm,
            BEATSIM_MIMO_FDM => MimoScheme::Fdm {
                carrier_step_hz: self.fdm_carrier_step_hz,
            },
            other => {
                return Err(FfiError::new(
                    BEATSIM_ERR_INVALID_VALUE,
                    format!("mimo = {other} is none of the BEATSIM_MIMO_* schemes"),
                ));
            }
        };
        let front_end = FrontEnd::new(FrontEndSpec {
            tx_power_w: self.tx_power_w,
            rx_gain_db: self.rx_gain_db,
            noise_figure_db: self.noise_figure_db,
            noise_temperature_k: self.noise_temperature_k,
            load_resistance_ohm: self.load_resistance_ohm,
        })?;
        Ok(RadarConfig::new(waveform, array, mimo, front_end)?)
    }
}

impl BeatsimFigures {
    pub(crate) fn of(config: &RadarConfig) -> Self {
        let raw = config.raw_shape();
        let virt = config.virtual_shape();
        let w = config.waveform();
        let velocity = config.velocity();
        let noise = config.front_end().noise_variance_v2(w.sample_rate_hz());
        BeatsimFigures {
            raw_chirps: raw.chirps,
            raw_channels: raw.channels,
            samples_per_chirp: raw.samples,
            chirp_len: raw.channels * raw.samples,
            virtual_chirps: virt.chirps,
            virtual_channels: virt.channels,
            slope_hz_per_s: w.slope_hz_per_s(),
            wavelength_m: w.wavelength_m(),
            range_resolution_m: w.range_resolution_m(),
            max_range_m: w.max_range_m(),
            velocity_resolution_mps: velocity.resolution_mps(),
            nyquist_speed_mps: velocity.nyquist_speed_mps(),
            noise_variance_v2: noise,
        }
    }
}

/// Fills `*spec` with the S2 Table 2.1 radar: 60 GHz start frequency, 2 GHz
/// over a 200 µs ramp, Tp = 220 µs, 32 chirps of 256 samples at 1.28 MHz,
/// frame period 32 × 220 µs, c = 3·10⁸ m/s (the paper's rounding); one Tx
/// and one Rx, TDM; 5 mW, 0 dB receiver gain, 12 dB noise figure, 290 K,
/// 50 Ω. Range resolution 7.5 cm, maximum range 19.2 m.
///
/// Returns `BEATSIM_OK`, or `BEATSIM_ERR_NULL_POINTER` for a null `spec`.
///
/// # Safety
/// A non-null `spec` must be valid for writing one `BeatsimRadarSpec`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_radar_spec_s2_table_2_1(spec: *mut BeatsimRadarSpec) -> i32 {
    guard(|| {
        non_null("spec", spec)?;
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(spec, BeatsimRadarSpec::s2_table_2_1()) };
        Ok(BEATSIM_OK)
    })
}

/// Validates `*spec` and makes a configuration handle in `*out` (`NULL`
/// on failure). Release it with `beatsim_config_free`.
///
/// Returns `BEATSIM_OK`; `BEATSIM_ERR_NULL_POINTER` for a null argument;
/// `BEATSIM_ERR_NOT_FINITE` for a NaN or infinite value;
/// `BEATSIM_ERR_INVALID_VALUE` for a value out of range (or an unknown
/// `mimo`); `BEATSIM_ERR_ZERO_SIZE` for a zero count;
/// `BEATSIM_ERR_TOO_LARGE` for more than 16 elements per side;
/// `BEATSIM_ERR_INCONSISTENT` for values that disagree (Tp < Tc, ADC window
/// beyond the ramp, frame shorter than the chirp train, chirps not a
/// multiple of the transmitters for TDM/DDM/BPM, both or neither sweep
/// given). `beatsim_last_error_message` names the parameter.
///
/// # Safety
/// A non-null `spec` must point to an initialised `BeatsimRadarSpec`; a
/// non-null `out` must be valid for writing one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_config_new(
    spec: *const BeatsimRadarSpec,
    out: *mut *mut BeatsimConfig,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, core::ptr::null_mut()) };
        // SAFETY: the caller's contract.
        let spec = unsafe { get("spec", spec) }?;
        let config = spec.to_config()?;
        let handle = Box::into_raw(Box::new(BeatsimConfig { config }));
        // SAFETY: as above.
        unsafe { put(out, handle) };
        Ok(BEATSIM_OK)
    })
}

/// Releases a configuration made by `beatsim_config_new`; `NULL` is a
/// no-op. Streams made from it stay valid (they hold their own copy).
///
/// # Safety
/// `config` must be `NULL` or a handle from `beatsim_config_new` not yet
/// freed; it must not be used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_config_free(config: *mut BeatsimConfig) {
    if !config.is_null() {
        // SAFETY: the caller's contract: a live handle from Box::into_raw.
        let handle = unsafe { Box::from_raw(config) };
        let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| drop(handle)));
    }
}

/// Writes the configuration's derived figures (buffer sizes, range and
/// velocity resolution, noise variance) into `*out`.
///
/// Returns `BEATSIM_OK` or `BEATSIM_ERR_NULL_POINTER`.
///
/// # Safety
/// A non-null `config` must be a live handle; a non-null `out` must be
/// valid for writing one `BeatsimFigures`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_config_figures(
    config: *const BeatsimConfig,
    out: *mut BeatsimFigures,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: the caller's contract.
        let config = unsafe { get("config", config) }?;
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, BeatsimFigures::of(&config.config)) };
        Ok(BEATSIM_OK)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::status::{BEATSIM_ERR_NOT_FINITE, BEATSIM_ERR_NULL_POINTER, BEATSIM_ERR_ZERO_SIZE};

    fn make(spec: &BeatsimRadarSpec) -> (i32, *mut BeatsimConfig) {
        let mut handle = core::ptr::null_mut();
        // SAFETY: valid pointers.
        let code = unsafe { beatsim_config_new(spec, &mut handle) };
        (code, handle)
    }

    #[test]
    fn s2_spec_gives_the_papers_figures() {
        let (code, handle) = make(&BeatsimRadarSpec::s2_table_2_1());
        assert_eq!(code, BEATSIM_OK);
        let mut f = BeatsimFigures::default();
        // SAFETY: a live handle and a valid out-pointer.
        assert_eq!(
            unsafe { beatsim_config_figures(handle, &mut f) },
            BEATSIM_OK
        );
        assert_eq!((f.raw_chirps, f.raw_channels, f.chirp_len), (32, 1, 256));
        assert!((f.range_resolution_m - 0.075).abs() < 1e-12);
        assert!((f.max_range_m - 19.2).abs() < 1e-9);
        assert!((f.wavelength_m - 5e-3).abs() < 1e-15);
        // SAFETY: a live handle, freed once.
        unsafe { beatsim_config_free(handle) };
    }

    #[test]
    fn bad_specs_get_their_codes_and_a_null_handle() {
        let base = BeatsimRadarSpec::s2_table_2_1();
        type Edit = fn(&mut BeatsimRadarSpec);
        let cases: [(Edit, i32); 6] = [
            (|s| s.sample_rate_hz = f64::NAN, BEATSIM_ERR_NOT_FINITE),
            (|s| s.slope_hz_per_s = f64::INFINITY, BEATSIM_ERR_NOT_FINITE),
            (|s| s.samples_per_chirp = 0, BEATSIM_ERR_ZERO_SIZE),
            (|s| s.slope_hz_per_s = 1e13, BEATSIM_ERR_INCONSISTENT),
            (|s| s.mimo = 7, BEATSIM_ERR_INVALID_VALUE),
            (|s| s.chirp_interval_s = 100e-6, BEATSIM_ERR_INCONSISTENT),
        ];
        for (edit, expected) in cases {
            let mut spec = base;
            edit(&mut spec);
            let (code, handle) = make(&spec);
            assert_eq!(code, expected, "{spec:?}");
            assert!(handle.is_null());
        }
        let mut handle = core::ptr::null_mut();
        // SAFETY: null spec is checked.
        let code = unsafe { beatsim_config_new(core::ptr::null(), &mut handle) };
        assert_eq!(code, BEATSIM_ERR_NULL_POINTER);
        // SAFETY: null out is checked.
        let code = unsafe { beatsim_config_new(&base, core::ptr::null_mut()) };
        assert_eq!(code, BEATSIM_ERR_NULL_POINTER);
    }

    #[test]
    fn slope_and_bandwidth_give_the_same_radar() {
        let by_bandwidth = BeatsimRadarSpec::s2_table_2_1();
        let by_slope = BeatsimRadarSpec {
            slope_hz_per_s: 1e13,
            ramp_bandwidth_hz: 0.0,
            ..by_bandwidth
        };
        let a = by_bandwidth.to_config().unwrap();
        let b = by_slope.to_config().unwrap();
        assert_eq!(a.waveform().slope_hz_per_s(), b.waveform().slope_hz_per_s());
    }
}
