//! The FMCW chirp-sequence waveform and the figures derived from it.
//!
//! # Timing model
//! Every chirp is a linear ramp that starts at `start_frequency_hz` and rises
//! at `slope_hz_per_s` for `chirp_duration_s` (Tc). Chirps repeat every
//! `chirp_interval_s` (Tp ≥ Tc; the difference is the idle time). Inside each
//! chirp the ADC takes `samples_per_chirp` (Ns) complex samples at
//! `sample_rate_hz` (fs), the first one `adc_start_delay_s` after the ramp
//! starts. A frame holds `chirps_per_frame` (L) chirps starting at the frame
//! start and frames repeat every `frame_period_s`.
//!
//! # Bandwidths
//! The ramp sweeps `slope·Tc`, but only the part swept while the ADC samples,
//! `slope·Ns/fs`, sets the range resolution: S1 Table II's radar ramps 1.8 GHz
//! yet samples 30 MHz/µs × 25.6 µs = 768 MHz.

use crate::constants::SPEED_OF_LIGHT_MPS;
use crate::error::{Error, finite, non_negative, nonzero, positive};

/// How the chirp's frequency sweep is specified.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sweep {
    /// Ramp slope in Hz/s.
    Slope {
        /// Slope μ in Hz/s.
        hz_per_s: f64,
    },
    /// Bandwidth swept over the whole ramp duration Tc, in Hz (slope = B/Tc,
    /// as S2 defines it).
    RampBandwidth {
        /// Bandwidth in Hz.
        hz: f64,
    },
}

/// The waveform's parameters as a user writes them; validated by
/// [`Waveform::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveformSpec {
    /// Frequency at the start of each ramp, Hz.
    pub start_frequency_hz: f64,
    /// The sweep: slope or ramp bandwidth.
    pub sweep: Sweep,
    /// Ramp duration Tc, s.
    pub chirp_duration_s: f64,
    /// Chirp repetition interval Tp ≥ Tc, s.
    pub chirp_interval_s: f64,
    /// Delay from ramp start to the first ADC sample, s.
    pub adc_start_delay_s: f64,
    /// ADC sample rate fs, Hz (complex I/Q sampling).
    pub sample_rate_hz: f64,
    /// ADC samples per chirp Ns.
    pub samples_per_chirp: usize,
    /// Chirps per frame L (all transmit slots included).
    pub chirps_per_frame: usize,
    /// Frame period, s; at least `L·Tp`.
    pub frame_period_s: f64,
    /// Propagation speed, m/s: [`SPEED_OF_LIGHT_MPS`] unless a seed's rounded
    /// value is to be reproduced.
    pub wave_speed_mps: f64,
}

impl WaveformSpec {
    /// The S2 Table 2.1 radar: 60 GHz, 2 GHz over 200 µs, Tp = 220 µs,
    /// 32 chirps, 256 samples at 1.28 MHz, with the seed's c = 3·10⁸ m/s.
    /// The frame period is the chirp train, 32 × 220 µs.
    pub fn s2_table_2_1() -> Self {
        WaveformSpec {
            start_frequency_hz: 60e9,
            sweep: Sweep::RampBandwidth { hz: 2e9 },
            chirp_duration_s: 200e-6,
            chirp_interval_s: 220e-6,
            adc_start_delay_s: 0.0,
            sample_rate_hz: 1.28e6,
            samples_per_chirp: 256,
            chirps_per_frame: 32,
            frame_period_s: 32.0 * 220e-6,
            wave_speed_mps: crate::constants::SEED_SPEED_OF_LIGHT_MPS,
        }
    }
}

/// A validated FMCW waveform.
///
/// # Examples
/// ```
/// use beatsim::{Waveform, WaveformSpec};
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// assert!((w.range_resolution_m() - 0.075).abs() < 1e-12);
/// assert!((w.max_range_m() - 19.2).abs() < 1e-9);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waveform {
    spec: WaveformSpec,
    slope_hz_per_s: f64,
}

impl Waveform {
    /// Validates a specification.
    ///
    /// # Errors
    /// - [`Error::NotFinite`] / [`Error::NotPositive`] / [`Error::Negative`]
    ///   for a non-finite, non-positive or negative parameter;
    /// - [`Error::ZeroCount`] for zero samples or chirps;
    /// - [`Error::ChirpIntervalTooShort`] when Tp < Tc;
    /// - [`Error::AdcWindowBeyondRamp`] when the last sample falls after the ramp;
    /// - [`Error::FramePeriodTooShort`] when the frame cannot hold L·Tp;
    /// - [`Error::NotFinite`] / [`Error::NotPositive`] (`derived …`) when
    ///   extreme parameters overflow or underflow a derived figure
    ///   (wavelength, bandwidths, range resolution, maximum range, range
    ///   migration limit, velocity resolution and Nyquist speed).
    pub fn new(spec: WaveformSpec) -> Result<Self, Error> {
        positive("start_frequency_hz", spec.start_frequency_hz)?;
        let chirp_duration_s = positive("chirp_duration_s", spec.chirp_duration_s)?;
        let slope_hz_per_s = match spec.sweep {
            Sweep::Slope { hz_per_s } => positive("slope_hz_per_s", hz_per_s)?,
            Sweep::RampBandwidth { hz } => positive("ramp_bandwidth_hz", hz)? / chirp_duration_s,
        };
        positive("slope_hz_per_s", slope_hz_per_s)?;
        let chirp_interval_s = positive("chirp_interval_s", spec.chirp_interval_s)?;
        if chirp_interval_s < chirp_duration_s {
            return Err(Error::ChirpIntervalTooShort {
                chirp_duration_s,
                chirp_interval_s,
            });
        }
        let adc_start_delay_s = non_negative("adc_start_delay_s", spec.adc_start_delay_s)?;
        let fs = positive("sample_rate_hz", spec.sample_rate_hz)?;
        let ns = nonzero("samples_per_chirp", spec.samples_per_chirp)?;
        let chirps = nonzero("chirps_per_frame", spec.chirps_per_frame)?;
        let last_sample_s = adc_start_delay_s + (ns - 1) as f64 / fs;
        // One part in 10⁹ of slack absorbs the rounding of Ns/fs = Tc set-ups.
        if last_sample_s > chirp_duration_s * (1.0 + 1e-9) {
            return Err(Error::AdcWindowBeyondRamp {
                last_sample_s,
                chirp_duration_s,
            });
        }
        let frame_period_s = positive("frame_period_s", spec.frame_period_s)?;
        let chirp_train_s = chirps as f64 * chirp_interval_s;
        if frame_period_s < chirp_train_s * (1.0 - 1e-12) {
            return Err(Error::FramePeriodTooShort {
                frame_period_s,
                chirp_train_s,
            });
        }
        positive("wave_speed_mps", spec.wave_speed_mps)?;
        finite("slope_hz_per_s", slope_hz_per_s)?;
        let w = Waveform {
            spec,
            slope_hz_per_s,
        };
        w.check_derived()?;
        Ok(w)
    }

    /// Checks that the figures derived from a valid specification are
    /// finite and positive (extreme but finite parameters can overflow or
    /// underflow them: a sample rate of 10³⁰² Hz gives an infinite maximum
    /// range).
    fn check_derived(&self) -> Result<(), Error> {
        let v = self.velocity();
        for (parameter, value) in [
            ("derived wavelength_m", self.wavelength_m()),
            ("derived centre_frequency_hz", self.centre_frequency_hz()),
            ("derived ramp_bandwidth_hz", self.ramp_bandwidth_hz()),
            ("derived sampled_bandwidth_hz", self.sampled_bandwidth_hz()),
            ("derived range_resolution_m", self.range_resolution_m()),
            ("derived max_range_m", self.max_range_m()),
            (
                "derived range_migration_speed_limit_mps",
                self.range_migration_speed_limit_mps(),
            ),
            ("derived velocity resolution_mps", v.resolution_mps()),
            ("derived velocity nyquist_speed_mps", v.nyquist_speed_mps()),
        ] {
            positive(parameter, value)?;
        }
        finite("derived max_range_last_bin_m", self.max_range_last_bin_m())?;
        Ok(())
    }

    /// The specification this waveform was built from.
    pub fn spec(&self) -> &WaveformSpec {
        &self.spec
    }

    /// Start frequency f₀ of each ramp, Hz.
    pub fn start_frequency_hz(&self) -> f64 {
        self.spec.start_frequency_hz
    }

    /// Ramp slope μ, Hz/s.
    pub fn slope_hz_per_s(&self) -> f64 {
        self.slope_hz_per_s
    }

    /// Ramp duration Tc, s.
    pub fn chirp_duration_s(&self) -> f64 {
        self.spec.chirp_duration_s
    }

    /// Chirp repetition interval Tp, s.
    pub fn chirp_interval_s(&self) -> f64 {
        self.spec.chirp_interval_s
    }

    /// Idle time Tp − Tc, s.
    pub fn idle_time_s(&self) -> f64 {
        self.spec.chirp_interval_s - self.spec.chirp_duration_s
    }

    /// ADC start delay after ramp start, s.
    pub fn adc_start_delay_s(&self) -> f64 {
        self.spec.adc_start_delay_s
    }

    /// ADC sample rate fs, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.spec.sample_rate_hz
    }

    /// ADC sample interval Ts = 1/fs, s (S2 eq 2.69).
    pub fn sample_interval_s(&self) -> f64 {
        1.0 / self.spec.sample_rate_hz
    }

    /// Samples per chirp Ns.
    pub fn samples_per_chirp(&self) -> usize {
        self.spec.samples_per_chirp
    }

    /// Chirps per frame L.
    pub fn chirps_per_frame(&self) -> usize {
        self.spec.chirps_per_frame
    }

    /// Frame period, s.
    pub fn frame_period_s(&self) -> f64 {
        self.spec.frame_period_s
    }

    /// Propagation speed c, m/s.
    pub fn wave_speed_mps(&self) -> f64 {
        self.spec.wave_speed_mps
    }

    /// Time of the `sample`-th ADC sample after ramp start, s.
    pub fn sample_time_s(&self, sample: usize) -> f64 {
        self.spec.adc_start_delay_s + sample as f64 / self.spec.sample_rate_hz
    }

    /// Time of the last ADC sample after ramp start, s.
    pub fn last_sample_time_s(&self) -> f64 {
        self.sample_time_s(self.spec.samples_per_chirp - 1)
    }

    /// Bandwidth swept by the whole ramp, μ·Tc, Hz.
    pub fn ramp_bandwidth_hz(&self) -> f64 {
        self.slope_hz_per_s * self.spec.chirp_duration_s
    }

    /// Bandwidth swept while the ADC samples, μ·Ns/fs, Hz. This sets the
    /// range resolution.
    pub fn sampled_bandwidth_hz(&self) -> f64 {
        self.slope_hz_per_s * self.spec.samples_per_chirp as f64 / self.spec.sample_rate_hz
    }

    /// Wavelength at the ramp start frequency, m (λ = c/f₀, S2 eq 2.32).
    /// The seeds' derived figures (velocity resolution, v_max) use it.
    pub fn wavelength_m(&self) -> f64 {
        self.spec.wave_speed_mps / self.spec.start_frequency_hz
    }

    /// Frequency at the middle of the ADC window, Hz: the single carrier
    /// that best represents the sampled sweep (used for path amplitudes).
    pub fn centre_frequency_hz(&self) -> f64 {
        self.spec.start_frequency_hz
            + self.slope_hz_per_s * 0.5 * (self.spec.adc_start_delay_s + self.last_sample_time_s())
    }

    /// Range resolution c/(2B) with B the sampled bandwidth, m (S2 eq 2.12,
    /// 2.40). It is also the spacing of range-FFT bins of an Ns-point FFT.
    pub fn range_resolution_m(&self) -> f64 {
        self.spec.wave_speed_mps / (2.0 * self.sampled_bandwidth_hz())
    }

    /// Beat frequency 2μR/c of a static target at range `range_m`, Hz (S2 eq 2.13).
    pub fn beat_frequency_hz(&self, range_m: f64) -> f64 {
        2.0 * self.slope_hz_per_s * range_m / self.spec.wave_speed_mps
    }

    /// Range whose beat frequency is `beat_hz`, m.
    pub fn range_for_beat_m(&self, beat_hz: f64) -> f64 {
        beat_hz * self.spec.wave_speed_mps / (2.0 * self.slope_hz_per_s)
    }

    /// Maximum range fs·c/(2μ) = c·Ns/(2B) for complex sampling, m (S2 eq 2.15).
    pub fn max_range_m(&self) -> f64 {
        self.range_for_beat_m(self.spec.sample_rate_hz)
    }

    /// Maximum range with one bin reserved for r = 0, c(Ns − 1)/(2B), m
    /// (S2 eq 2.41): the centre of the last range bin.
    pub fn max_range_last_bin_m(&self) -> f64 {
        (self.spec.samples_per_chirp as f64 - 1.0) * self.range_resolution_m()
    }

    /// Slow-time figures of the raw chirp train (every chirp, one channel):
    /// interval Tp, L chirps, wavelength λ₀. For MIMO use
    /// [`RadarConfig::velocity`](crate::RadarConfig::velocity).
    pub fn velocity(&self) -> VelocityFigures {
        VelocityFigures::new(
            self.wavelength_m(),
            self.spec.chirp_interval_s,
            self.spec.chirps_per_frame,
        )
    }

    /// Highest radial speed for which a target moves at most half a range
    /// bin over the chirp train, Δr/(2·L·Tp), m/s (S2 eqs 2.24–2.26).
    pub fn range_migration_speed_limit_mps(&self) -> f64 {
        self.range_resolution_m()
            / (2.0 * self.spec.chirp_interval_s * self.spec.chirps_per_frame as f64)
    }
}

/// Slow-time (Doppler) figures of a chirp train: resolution, unambiguous
/// interval, with the FFT's asymmetric bins (S2 eqs 2.20–2.23, 2.42–2.44).
///
/// Radial velocity is positive for a receding target (S1 section IV-B).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityFigures {
    /// Wavelength used, m.
    pub wavelength_m: f64,
    /// Interval between the chirps of one channel, s.
    pub interval_s: f64,
    /// Chirps per channel in the frame.
    pub chirps: usize,
}

impl VelocityFigures {
    /// Figures for `chirps` chirps `interval_s` apart at `wavelength_m`.
    pub fn new(wavelength_m: f64, interval_s: f64, chirps: usize) -> Self {
        VelocityFigures {
            wavelength_m,
            interval_s,
            chirps,
        }
    }

    /// Velocity resolution λ/(2·N·T), m/s (S2 eq 2.20): the Doppler-FFT bin spacing.
    pub fn resolution_mps(&self) -> f64 {
        self.wavelength_m / (2.0 * self.interval_s * self.chirps as f64)
    }

    /// Nyquist speed λ/(4T), m/s (S2 eq 2.22): the unambiguous interval is
    /// `[-v_nyq, v_nyq)`.
    pub fn nyquist_speed_mps(&self) -> f64 {
        self.wavelength_m / (4.0 * self.interval_s)
    }

    /// Lowest velocity on the FFT grid, −⌊N/2⌋·Δv, m/s (S2 eq 2.43).
    pub fn min_mps(&self) -> f64 {
        -((self.chirps / 2) as f64) * self.resolution_mps()
    }

    /// Highest velocity on the FFT grid, (⌈N/2⌉ − 1)·Δv, m/s (S2 eq 2.44: one
    /// bin is reserved for v = 0).
    pub fn max_mps(&self) -> f64 {
        ((self.chirps - self.chirps / 2) as f64 - 1.0) * self.resolution_mps()
    }

    /// The velocity a target of radial velocity `v_mps` appears at after
    /// slow-time sampling: folded into `[-v_nyq, v_nyq)`.
    pub fn alias_mps(&self, v_mps: f64) -> f64 {
        let span = 2.0 * self.nyquist_speed_mps();
        let shifted = v_mps + 0.5 * span;
        shifted - span * libm::floor(shifted / span) - 0.5 * span
    }
}

/// The default wave speed, re-exported for specification literals.
pub const DEFAULT_WAVE_SPEED_MPS: f64 = SPEED_OF_LIGHT_MPS;

#[cfg(test)]
mod tests {
    use super::*;

    fn s2() -> Waveform {
        Waveform::new(WaveformSpec::s2_table_2_1()).unwrap()
    }

    #[test]
    fn s2_table_2_1_derived_figures() {
        let w = s2();
        // Table 2.1 row 2 and eqs 2.39–2.44, to the printed digits.
        assert!((w.sample_rate_hz() - 1.28e6).abs() < 1.0);
        assert!((w.range_resolution_m() - 0.075).abs() < 5e-5);
        assert!((w.max_range_m() - 19.2).abs() < 0.05);
        assert!((w.max_range_last_bin_m() - 19.125).abs() < 5e-4);
        let v = w.velocity();
        assert!((v.resolution_mps() - 0.3551).abs() < 5e-5);
        assert!((v.min_mps() - -5.6816).abs() < 5e-4);
        assert!((v.max_mps() - 5.3265).abs() < 5e-4);
        // eq 2.22: v_max = c/(4 f Tp) = 5.68 m/s
        assert!((v.nyquist_speed_mps() - 5.6818).abs() < 5e-4);
    }

    #[test]
    fn s1_chamber_sampled_bandwidth_is_768_mhz() {
        // S1 Table II: 30 MHz/µs ramp, 10 MHz ADC, 256 samples.
        let spec = WaveformSpec {
            start_frequency_hz: 77e9,
            sweep: Sweep::Slope { hz_per_s: 30e12 },
            chirp_duration_s: 60e-6,
            chirp_interval_s: 100e-6,
            adc_start_delay_s: 6e-6,
            sample_rate_hz: 10e6,
            samples_per_chirp: 256,
            chirps_per_frame: 128,
            frame_period_s: 40e-3,
            wave_speed_mps: SPEED_OF_LIGHT_MPS,
        };
        let w = Waveform::new(spec).unwrap();
        assert!((w.ramp_bandwidth_hz() - 1.8e9).abs() < 1.0);
        assert!((w.sampled_bandwidth_hz() - 768e6).abs() < 1.0);
        assert!((w.range_resolution_m() - SPEED_OF_LIGHT_MPS / 1.536e9).abs() < 1e-12);
    }

    #[test]
    fn range_migration_limit_matches_eq_2_26() {
        // Tp·Np ≤ Δr/(2 v): with Δr = 0.075 m, Tp·Np = 7.04 ms → v ≤ 5.33 m/s.
        let w = s2();
        assert!((w.range_migration_speed_limit_mps() - 0.075 / (2.0 * 32.0 * 220e-6)).abs() < 1e-9);
    }

    #[test]
    fn alias_folds_into_the_unambiguous_interval() {
        let v = s2().velocity();
        let n = v.nyquist_speed_mps();
        assert!((v.alias_mps(1.0) - 1.0).abs() < 1e-12);
        assert!((v.alias_mps(n + 0.5) - (-n + 0.5)).abs() < 1e-9);
        assert!((v.alias_mps(-n) - -n).abs() < 1e-9);
        assert!((v.alias_mps(n) - -n).abs() < 1e-9);
    }

    fn rejects(mut f: impl FnMut(&mut WaveformSpec)) -> Error {
        let mut spec = WaveformSpec::s2_table_2_1();
        f(&mut spec);
        Waveform::new(spec).unwrap_err()
    }

    #[test]
    fn rejects_nan_start_frequency() {
        assert!(matches!(
            rejects(|s| s.start_frequency_hz = f64::NAN),
            Error::NotFinite { .. }
        ));
    }

    #[test]
    fn rejects_negative_slope() {
        assert!(matches!(
            rejects(|s| s.sweep = Sweep::Slope { hz_per_s: -1e12 }),
            Error::NotPositive { .. }
        ));
    }

    #[test]
    fn rejects_interval_shorter_than_chirp() {
        assert!(matches!(
            rejects(|s| s.chirp_interval_s = 100e-6),
            Error::ChirpIntervalTooShort { .. }
        ));
    }

    #[test]
    fn rejects_adc_window_beyond_ramp() {
        assert!(matches!(
            rejects(|s| s.adc_start_delay_s = 10e-6),
            Error::AdcWindowBeyondRamp { .. }
        ));
    }

    #[test]
    fn rejects_negative_adc_delay() {
        assert!(matches!(
            rejects(|s| s.adc_start_delay_s = -1e-6),
            Error::Negative { .. }
        ));
    }

    #[test]
    fn rejects_zero_samples_and_chirps() {
        assert!(matches!(
            rejects(|s| s.samples_per_chirp = 0),
            Error::ZeroCount { .. }
        ));
        assert!(matches!(
            rejects(|s| s.chirps_per_frame = 0),
            Error::ZeroCount { .. }
        ));
    }

    #[test]
    fn rejects_short_frame_period() {
        assert!(matches!(
            rejects(|s| s.frame_period_s = 1e-3),
            Error::FramePeriodTooShort { .. }
        ));
    }

    #[test]
    fn rejects_infinite_sample_rate_and_zero_wave_speed() {
        assert!(matches!(
            rejects(|s| s.sample_rate_hz = f64::INFINITY),
            Error::NotFinite { .. }
        ));
        assert!(matches!(
            rejects(|s| s.wave_speed_mps = 0.0),
            Error::NotPositive { .. }
        ));
    }
}

#[cfg(test)]
mod extreme_figures {
    use super::*;

    #[test]
    fn specifications_whose_derived_figures_overflow_are_refused() {
        // The fuzzer's reproducers (fuzz/crashes/radar_config/max_range,
        // wavelength): finite parameters, infinite figures.
        let ok = WaveformSpec::s2_table_2_1();
        assert!(Waveform::new(ok).is_ok());
        let huge_rate = WaveformSpec {
            sample_rate_hz: 3.3e302,
            ..ok
        };
        let tiny_carrier = WaveformSpec {
            start_frequency_hz: 7e-304,
            ..ok
        };
        for spec in [huge_rate, tiny_carrier] {
            let e = Waveform::new(spec).unwrap_err();
            assert!(
                matches!(e, Error::NotFinite { .. } | Error::NotPositive { .. }),
                "{e:?}"
            );
        }
    }
}
