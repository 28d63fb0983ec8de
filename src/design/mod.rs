//! Radar parameter design from requirements (S2 section 2.3).
//!
//! The design runs in the three steps the seed takes:
//!
//! 1. [`bounds`]: from the [`Requirements`] (range and velocity resolution,
//!    maximum range and speed, carrier, β = Tp/Tc) the admissible bandwidth
//!    B ≥ c/(2Δr) (eq 2.33) and chirp repetition interval Tp ≤ c/(4 f v_max)
//!    (eq 2.34).
//! 2. [`chirp_bounds`]: for a chosen B and Tp, the admissible chirp counts
//!    λ/(2 Tp Δv) ≤ N ≤ Δr/(2 v_max Tp) (eqs 2.35, 2.36), the chirp duration
//!    Tc = Tp/β (eq 2.37) and the sample count Ns ≥ 2B r_max/c (eq 2.38).
//! 3. [`design`]: for a full [`Choice`] (B, Tp, N, Ns), every choice is checked
//!    against its bound, the [`Waveform`] is built with fs = Ns/Tc (eq 2.39),
//!    no ADC start delay and a frame period N·Tp, and the resulting
//!    [`Design`] reports the achieved figures (eqs 2.40–2.44, 2.26) by asking
//!    the waveform.
//!
//! A bound is met when the value lies inside it up to a relative slack of
//! 10⁻¹², so a choice written exactly at the bound (B = 1.5 GHz for
//! Δr = 0.1 m) is accepted despite the rounding of the bound's arithmetic.
//!
//! # Examples
//! ```
//! use beatsim::design::{self, Choice, Requirements};
//! let req = Requirements::s2_section_2_3();
//! let b = design::bounds(&req).unwrap();
//! assert!((b.min_bandwidth_hz - 1.5e9).abs() < 1.0);
//! assert!((b.max_chirp_interval_s - 250e-6).abs() < 1e-12);
//!
//! let chirps = design::chirp_bounds(&req, 2e9, 220e-6).unwrap();
//! assert_eq!((chirps.min_chirp_count(), chirps.max_chirp_count()), (23, 45));
//!
//! let d = design::design(&req, &Choice::s2_table_2_1()).unwrap();
//! assert!((d.sample_rate_hz() - 1.28e6).abs() < 1e-6);
//! assert!((d.range_resolution_m() - 0.075).abs() < 1e-12);
//! ```

use crate::error::{Error, nonzero, positive};
use crate::waveform::{Sweep, VelocityFigures, Waveform, WaveformSpec};

/// Relative slack within which a value at a bound counts as meeting it.
const BOUND_SLACK: f64 = 1e-12;

/// What the radar must achieve (S2 eqs 2.27–2.32), plus the two design
/// constants the seed fixes up front: the ratio β = Tp/Tc and the wave speed.
///
/// Validated by [`Requirements::validate`], which every function of this
/// module calls first.
///
/// # Examples
/// ```
/// use beatsim::{Error, design::Requirements};
/// let req = Requirements::s2_section_2_3();
/// assert!(req.validate().is_ok());
/// assert!((req.wavelength_m() - 5e-3).abs() < 1e-15);
/// let bad = Requirements { interval_to_duration_ratio: 0.9, ..req };
/// assert!(matches!(
///     bad.validate(),
///     Err(Error::OutOfRange { parameter: "interval_to_duration_ratio", .. })
/// ));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Requirements {
    /// Required range resolution Δr_spec, m (eq 2.27).
    pub range_resolution_m: f64,
    /// Required velocity resolution Δv_spec, m/s (eq 2.28).
    pub velocity_resolution_mps: f64,
    /// Maximum detection range r_max, m (eq 2.29).
    pub max_range_m: f64,
    /// Maximum radial speed |v_max| to measure unambiguously, m/s (eq 2.30).
    pub max_speed_mps: f64,
    /// Carrier (ramp start) frequency f_c, Hz (eq 2.31).
    pub carrier_frequency_hz: f64,
    /// β = Tp/Tc ≥ 1, the ratio of chirp repetition interval to chirp
    /// duration (section 2.3 item 4).
    pub interval_to_duration_ratio: f64,
    /// Propagation speed c, m/s.
    pub wave_speed_mps: f64,
}

impl Requirements {
    /// The requirements of S2 section 2.3: Δr = 0.1 m, Δv = 0.5 m/s,
    /// r_max = 10 m, |v_max| = 5 m/s, f_c = 60 GHz, β = 1.1, with the seed's
    /// c = 3·10⁸ m/s.
    pub fn s2_section_2_3() -> Self {
        Requirements {
            range_resolution_m: 0.1,
            velocity_resolution_mps: 0.5,
            max_range_m: 10.0,
            max_speed_mps: 5.0,
            carrier_frequency_hz: 60e9,
            interval_to_duration_ratio: 1.1,
            wave_speed_mps: crate::constants::SEED_SPEED_OF_LIGHT_MPS,
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// - [`Error::NotFinite`] for a NaN or infinite field;
    /// - [`Error::NotPositive`] for a zero or negative field;
    /// - [`Error::OutOfRange`] (parameter `"interval_to_duration_ratio"`) for
    ///   β < 1: the chirp cannot outlast its repetition interval.
    pub fn validate(&self) -> Result<(), Error> {
        positive("range_resolution_m", self.range_resolution_m)?;
        positive("velocity_resolution_mps", self.velocity_resolution_mps)?;
        positive("max_range_m", self.max_range_m)?;
        positive("max_speed_mps", self.max_speed_mps)?;
        positive("carrier_frequency_hz", self.carrier_frequency_hz)?;
        let beta = positive(
            "interval_to_duration_ratio",
            self.interval_to_duration_ratio,
        )?;
        if beta < 1.0 {
            return Err(Error::OutOfRange {
                parameter: "interval_to_duration_ratio",
                value: beta,
                min: 1.0,
                max: f64::INFINITY,
            });
        }
        positive("wave_speed_mps", self.wave_speed_mps)?;
        Ok(())
    }

    /// Wavelength at the carrier, λ = c/f_c, m (eq 2.32). Meaningful only
    /// for validated requirements.
    pub fn wavelength_m(&self) -> f64 {
        self.wave_speed_mps / self.carrier_frequency_hz
    }
}

/// The admissible bandwidth and chirp repetition interval (step 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignBounds {
    /// Smallest bandwidth meeting the range resolution, c/(2Δr_spec), Hz
    /// (eq 2.33).
    pub min_bandwidth_hz: f64,
    /// Longest chirp repetition interval measuring |v_max| unambiguously,
    /// c/(4 f_c v_max), s (eq 2.34 with the factor 4 of eq 2.22).
    pub max_chirp_interval_s: f64,
}

/// Step 1: the admissible bandwidth and chirp repetition interval.
///
/// # Errors
/// - any error of [`Requirements::validate`];
/// - [`Error::Inconsistent`] when λ·v_max > Δr_spec·Δv_spec: the lower chirp
///   count bound of eq 2.35 then exceeds the upper one of eq 2.36 whatever
///   Tp is chosen (both scale with 1/Tp), so no design meets the
///   requirements.
///
/// # Examples
/// ```
/// use beatsim::design::{bounds, Requirements};
/// let b = bounds(&Requirements::s2_section_2_3()).unwrap();
/// // S2 eqs 2.33 and 2.34.
/// assert_eq!(format!("{:.1} GHz", b.min_bandwidth_hz / 1e9), "1.5 GHz");
/// assert_eq!(format!("{:.0} µs", b.max_chirp_interval_s * 1e6), "250 µs");
/// ```
pub fn bounds(requirements: &Requirements) -> Result<DesignBounds, Error> {
    requirements.validate()?;
    let r = requirements;
    if r.wavelength_m() * r.max_speed_mps
        > r.range_resolution_m * r.velocity_resolution_mps * (1.0 + BOUND_SLACK)
    {
        return Err(Error::Inconsistent {
            what: "wavelength × max speed exceeds range resolution × velocity resolution: \
                   no chirp count meets both S2 eqs 2.35 and 2.36",
        });
    }
    Ok(DesignBounds {
        min_bandwidth_hz: r.wave_speed_mps / (2.0 * r.range_resolution_m),
        max_chirp_interval_s: r.wave_speed_mps / (4.0 * r.carrier_frequency_hz * r.max_speed_mps),
    })
}

/// The bounds that follow from a chosen bandwidth and chirp repetition
/// interval (step 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChirpBounds {
    /// Smallest chirp count reaching the velocity resolution,
    /// λ/(2 Tp Δv_spec) (eq 2.35; real-valued).
    pub min_chirps: f64,
    /// Largest chirp count for which a target at v_max stays within half the
    /// *specified* range resolution over the chirp train,
    /// Δr_spec/(2 v_max Tp) (eqs 2.26, 2.36; real-valued).
    pub max_chirps: f64,
    /// Chirp duration Tc = Tp/β, s (eq 2.37).
    pub chirp_duration_s: f64,
    /// Smallest sample count per chirp reaching r_max, 2B·r_max/c (eq 2.38;
    /// real-valued: the seed prints 133 for 133.33).
    pub min_samples_per_chirp: f64,
}

impl ChirpBounds {
    /// Smallest admissible integer chirp count, ⌈min_chirps⌉ (23 for S2).
    pub fn min_chirp_count(&self) -> usize {
        ceil_count(self.min_chirps)
    }

    /// Largest admissible integer chirp count, ⌊max_chirps⌋ (45 for S2).
    /// When it is below [`min_chirp_count`](Self::min_chirp_count) no integer
    /// chirp count fits this Tp.
    pub fn max_chirp_count(&self) -> usize {
        // `as` saturates; the bound is finite and positive for valid input.
        libm::floor(self.max_chirps * (1.0 + BOUND_SLACK)) as usize
    }

    /// Smallest admissible integer sample count, ⌈min_samples_per_chirp⌉
    /// (134 for S2: the seed's printed 133 falls just short of 10 m).
    pub fn min_samples_count(&self) -> usize {
        ceil_count(self.min_samples_per_chirp)
    }
}

/// ⌈x⌉ of a non-negative bound as a count, tolerant of the bound's rounding.
fn ceil_count(x: f64) -> usize {
    libm::ceil(x * (1.0 - BOUND_SLACK)) as usize
}

/// Checks `value ≥ min` up to the relative slack.
fn at_least(parameter: &'static str, value: f64, min: f64, max: f64) -> Result<(), Error> {
    if value < min * (1.0 - BOUND_SLACK) {
        Err(Error::OutOfRange {
            parameter,
            value,
            min,
            max,
        })
    } else {
        Ok(())
    }
}

/// Checks `value ≤ max` up to the relative slack.
fn at_most(parameter: &'static str, value: f64, min: f64, max: f64) -> Result<(), Error> {
    if value > max * (1.0 + BOUND_SLACK) {
        Err(Error::OutOfRange {
            parameter,
            value,
            min,
            max,
        })
    } else {
        Ok(())
    }
}

/// Step 2: the chirp-count interval, chirp duration and minimum sample count
/// for a chosen bandwidth and chirp repetition interval, after checking both
/// against [`bounds`].
///
/// # Errors
/// - any error of [`bounds`];
/// - [`Error::NotFinite`] / [`Error::NotPositive`] for a bad `bandwidth_hz`
///   or `chirp_interval_s`;
/// - [`Error::OutOfRange`] with parameter `"bandwidth_hz"` (min = the
///   bound of eq 2.33, max = ∞) when B is too small, or `"chirp_interval_s"`
///   (min = 0, max = the bound of eq 2.34) when Tp is too long.
///
/// # Examples
/// ```
/// use beatsim::design::{chirp_bounds, Requirements};
/// let cb = chirp_bounds(&Requirements::s2_section_2_3(), 2e9, 220e-6).unwrap();
/// // S2 eqs 2.35–2.38.
/// assert_eq!(format!("{:.2} ≤ N ≤ {:.2}", cb.min_chirps, cb.max_chirps), "22.73 ≤ N ≤ 45.45");
/// assert!((cb.chirp_duration_s - 200e-6).abs() < 1e-15);
/// assert_eq!((format!("{:.0}", cb.min_samples_per_chirp), cb.min_samples_count()), ("133".into(), 134));
/// ```
pub fn chirp_bounds(
    requirements: &Requirements,
    bandwidth_hz: f64,
    chirp_interval_s: f64,
) -> Result<ChirpBounds, Error> {
    let b = bounds(requirements)?;
    let bandwidth_hz = positive("bandwidth_hz", bandwidth_hz)?;
    let chirp_interval_s = positive("chirp_interval_s", chirp_interval_s)?;
    at_least(
        "bandwidth_hz",
        bandwidth_hz,
        b.min_bandwidth_hz,
        f64::INFINITY,
    )?;
    at_most(
        "chirp_interval_s",
        chirp_interval_s,
        0.0,
        b.max_chirp_interval_s,
    )?;
    let r = requirements;
    Ok(ChirpBounds {
        min_chirps: r.wavelength_m() / (2.0 * chirp_interval_s * r.velocity_resolution_mps),
        max_chirps: r.range_resolution_m / (2.0 * r.max_speed_mps * chirp_interval_s),
        chirp_duration_s: chirp_interval_s / r.interval_to_duration_ratio,
        min_samples_per_chirp: 2.0 * bandwidth_hz * r.max_range_m / r.wave_speed_mps,
    })
}

/// The designer's choice of the four free parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choice {
    /// Bandwidth B swept over the chirp duration (and sampled), Hz.
    pub bandwidth_hz: f64,
    /// Chirp repetition interval Tp, s.
    pub chirp_interval_s: f64,
    /// Chirps per frame N (N_p in S2).
    pub chirps: usize,
    /// ADC samples per chirp Ns.
    pub samples_per_chirp: usize,
}

impl Choice {
    /// The choice of S2 Table 2.1: B = 2 GHz, Tp = 220 µs, N = 32, Ns = 256.
    pub fn s2_table_2_1() -> Self {
        Choice {
            bandwidth_hz: 2e9,
            chirp_interval_s: 220e-6,
            chirps: 32,
            samples_per_chirp: 256,
        }
    }
}

/// A checked design: the requirements, the choice, the bounds it was checked
/// against and the waveform it yields. The achieved figures come from the
/// [`Waveform`] and its [`VelocityFigures`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    requirements: Requirements,
    choice: Choice,
    bounds: DesignBounds,
    chirp_bounds: ChirpBounds,
    waveform: Waveform,
}

/// Step 3: checks a full choice against every bound and builds the waveform:
/// start frequency f_c, ramp bandwidth B over Tc = Tp/β, fs = Ns/Tc
/// (eq 2.39), ADC start delay 0, N chirps, frame period N·Tp.
///
/// # Errors
/// - any error of [`chirp_bounds`] (bad requirements, B too small, Tp too
///   long);
/// - [`Error::ZeroCount`] for zero chirps or samples;
/// - [`Error::OutOfRange`] with parameter `"chirps"` (min/max = the real
///   bounds of eqs 2.35/2.36) for too few or too many chirps, or
///   `"samples_per_chirp"` (min = the real bound of eq 2.38, max = ∞) for
///   too few samples;
/// - any error of [`Waveform::new`] (not expected for valid input).
///
/// # Examples
/// ```
/// use beatsim::{Error, design::{design, Choice, Requirements}};
/// let req = Requirements::s2_section_2_3();
/// let d = design(&req, &Choice::s2_table_2_1()).unwrap();
/// // S2 Table 2.1, row 2.
/// assert!((d.max_range_m() - 19.2).abs() < 1e-9);
/// assert!((d.velocity_resolution_mps() - 0.3551).abs() < 5e-5);
/// assert!((d.min_velocity_mps() - -5.68).abs() < 5e-3);
/// assert!((d.max_velocity_mps() - 5.33).abs() < 5e-3);
/// // 16 chirps miss the 0.5 m/s velocity resolution.
/// let few = Choice { chirps: 16, ..Choice::s2_table_2_1() };
/// assert!(matches!(
///     design(&req, &few),
///     Err(Error::OutOfRange { parameter: "chirps", .. })
/// ));
/// ```
pub fn design(requirements: &Requirements, choice: &Choice) -> Result<Design, Error> {
    let bounds = bounds(requirements)?;
    let cb = chirp_bounds(requirements, choice.bandwidth_hz, choice.chirp_interval_s)?;
    let chirps = nonzero("chirps", choice.chirps)?;
    let samples = nonzero("samples_per_chirp", choice.samples_per_chirp)?;
    at_least("chirps", chirps as f64, cb.min_chirps, cb.max_chirps)?;
    at_most("chirps", chirps as f64, cb.min_chirps, cb.max_chirps)?;
    at_least(
        "samples_per_chirp",
        samples as f64,
        cb.min_samples_per_chirp,
        f64::INFINITY,
    )?;
    let spec = WaveformSpec {
        start_frequency_hz: requirements.carrier_frequency_hz,
        sweep: Sweep::RampBandwidth {
            hz: choice.bandwidth_hz,
        },
        chirp_duration_s: cb.chirp_duration_s,
        chirp_interval_s: choice.chirp_interval_s,
        adc_start_delay_s: 0.0,
        sample_rate_hz: samples as f64 / cb.chirp_duration_s,
        samples_per_chirp: samples,
        chirps_per_frame: chirps,
        frame_period_s: chirps as f64 * choice.chirp_interval_s,
        wave_speed_mps: requirements.wave_speed_mps,
    };
    let waveform = Waveform::new(spec)?;
    Ok(Design {
        requirements: *requirements,
        choice: *choice,
        bounds,
        chirp_bounds: cb,
        waveform,
    })
}

impl Design {
    /// The requirements the design was checked against.
    pub fn requirements(&self) -> &Requirements {
        &self.requirements
    }

    /// The choice the design was built from.
    pub fn choice(&self) -> &Choice {
        &self.choice
    }

    /// The bounds of step 1.
    pub fn bounds(&self) -> &DesignBounds {
        &self.bounds
    }

    /// The bounds of step 2.
    pub fn chirp_bounds(&self) -> &ChirpBounds {
        &self.chirp_bounds
    }

    /// The waveform.
    pub fn waveform(&self) -> &Waveform {
        &self.waveform
    }

    /// Chirp duration Tc = Tp/β, s (eq 2.37).
    pub fn chirp_duration_s(&self) -> f64 {
        self.waveform.chirp_duration_s()
    }

    /// ADC sample rate fs = Ns/Tc, Hz (eq 2.39).
    pub fn sample_rate_hz(&self) -> f64 {
        self.waveform.sample_rate_hz()
    }

    /// Frame period N·Tp, s.
    pub fn frame_period_s(&self) -> f64 {
        self.waveform.frame_period_s()
    }

    /// Achieved range resolution c/(2B), m (eq 2.40).
    pub fn range_resolution_m(&self) -> f64 {
        self.waveform.range_resolution_m()
    }

    /// Achieved maximum range c·Ns/(2B), m (eq 2.15).
    pub fn max_range_m(&self) -> f64 {
        self.waveform.max_range_m()
    }

    /// Maximum range with one bin reserved for r = 0, c(Ns − 1)/(2B), m
    /// (eq 2.41).
    pub fn max_range_last_bin_m(&self) -> f64 {
        self.waveform.max_range_last_bin_m()
    }

    /// Slow-time figures of the chirp train.
    pub fn velocity(&self) -> VelocityFigures {
        self.waveform.velocity()
    }

    /// Achieved velocity resolution λ/(2 N Tp), m/s (eq 2.42).
    pub fn velocity_resolution_mps(&self) -> f64 {
        self.velocity().resolution_mps()
    }

    /// Lowest velocity on the Doppler-FFT grid, −⌊N/2⌋Δv, m/s (eq 2.43).
    pub fn min_velocity_mps(&self) -> f64 {
        self.velocity().min_mps()
    }

    /// Highest velocity on the Doppler-FFT grid, (⌈N/2⌉ − 1)Δv, m/s (eq 2.44).
    pub fn max_velocity_mps(&self) -> f64 {
        self.velocity().max_mps()
    }

    /// Highest radial speed that migrates at most half an (achieved) range
    /// bin over the chirp train, Δr/(2 N Tp), m/s (eq 2.26).
    pub fn range_migration_speed_limit_mps(&self) -> f64 {
        self.waveform.range_migration_speed_limit_mps()
    }
}

#[cfg(test)]
mod tests;
