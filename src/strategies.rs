//! [proptest](https://docs.rs/proptest) strategies for valid radars, paths,
//! point targets and CFAR settings (feature `proptest`).
//!
//! Every strategy builds its value from bounded ranges through `prop_map`
//! and `prop_flat_map`, never by rejecting samples, so every value it
//! generates — and every value proptest shrinks a failing case to — passes
//! the core's constructors and its band screen:
//!
//! - [`arb_radar_config`]: a valid [`RadarConfig`] (20–80 GHz FMCW waveform
//!   given by slope or by ramp bandwidth, a ULA or planar array of 1–4
//!   transmitters and 1–4 receivers, TDM, DDM, BPM or FDM);
//! - [`arb_path_in_band`]: far-field [`Path`]s whose beat frequency stays
//!   inside the ADC band `[0, fs)` at every sample of the frame, on every
//!   virtual channel and every FDM carrier, with a margin (see
//!   [`InBandLimits`]), so [`OutOfBand::Reject`](crate::OutOfBand::Reject)
//!   accepts them;
//! - [`arb_point_target`]: moving, accelerating [`PointTarget`]s around a
//!   [`Platform`] whose path is in band in the same sense;
//! - [`arb_cfar`]: valid [`DetectOptions`] (every CFAR kind, window and edge
//!   policy, false-alarm probability, looks, peak grouping);
//! - helpers: [`arb_mimo_scheme`], [`each_mimo_scheme`], [`arb_direction`],
//!   [`arb_vec3`], [`arb_radar_with_paths`].
//!
//! Shrinking moves towards the simplest value of each range: fewer
//! samples, chirps and antennas, TDM, boresight, the lowest in-band range.
//!
//! # Example: a property over every radar and in-band path
//! For any valid radar and in-band path, the synthesized cube is finite
//! and the first chirp's spectrum peaks at the path's beat frequency
//! (range plus the Doppler shift), within one bin:
//! ```
//! use beatsim::reference::{SynthesisOptions, synthesize_raw};
//! use beatsim::strategies::arb_radar_with_paths;
//! use beatsim::{Complex, OutOfBand};
//! use proptest::prelude::*;
//!
//! proptest! {
//!     #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]
//!     fn peak_at_the_beat_frequency((cfg, paths) in arb_radar_with_paths(1..2)) {
//!         let mut cube = vec![Complex::new(0.0, 0.0); cfg.raw_shape().len()];
//!         let reject = SynthesisOptions { out_of_band: OutOfBand::Reject, ..SynthesisOptions::default() };
//!         synthesize_raw(&cfg, &paths, reject, &mut cube).unwrap();
//!         prop_assert!(cube.iter().all(|x| x.re.is_finite() && x.im.is_finite()));
//!
//!         // The first chirp of channel 0 (the reference pair): a naive DFT.
//!         let (w, n) = (cfg.waveform(), cfg.waveform().samples_per_chirp());
//!         let power = |k: usize| cube[..n].iter().enumerate()
//!             .map(|(i, x)| x * Complex::from_polar(1.0, -std::f64::consts::TAU * (k * i % n) as f64 / n as f64))
//!             .sum::<Complex<f64>>().norm();
//!         let peak = (0..n).max_by(|&a, &b| power(a).total_cmp(&power(b))).unwrap();
//!         let p = paths[0];
//!         // The range at the middle of the ADC window, plus the Doppler shift.
//!         let mid_s = 0.5 * (w.sample_time_s(0) + w.last_sample_time_s());
//!         let beat_hz = w.beat_frequency_hz(p.range_at_m(mid_s))
//!             + 2.0 * p.range_rate_mps * w.centre_frequency_hz() / w.wave_speed_mps();
//!         let expected = beat_hz / w.sample_rate_hz() * n as f64;
//!         prop_assert!((peak as f64 - expected).abs() <= 1.0, "peak {} expected {}", peak, expected);
//!     }
//! }
//! peak_at_the_beat_frequency();
//! ```

use core::f64::consts::PI;
use core::ops::Range;

use proptest::prelude::*;
use std::vec::Vec;

use crate::constants::SPEED_OF_LIGHT_MPS;
use crate::geometry::{Orientation, RadarVec3, Vec3};
use crate::processing::detect::{AxisWindow, CfarKind, DetectOptions, EdgePolicy};
use crate::rcs::RcsModel;
use crate::target::{Platform, PointTarget};
use crate::{
    AntennaArray, Complex, FrontEnd, FrontEndSpec, MimoScheme, Path, RadarConfig, Sweep, Waveform,
    WaveformSpec,
};

/// Lowest beat frequency of the nominal range interval, as a fraction of
/// the sample rate (before aperture offsets).
const LOW_BEAT_FRACTION: f64 = 0.15;
/// Highest beat frequency of the nominal range interval, as a fraction of
/// the sample rate (before aperture offsets).
const HIGH_BEAT_FRACTION: f64 = 0.85;
/// The share of the band a path's motion (range migration over the frame
/// plus the Doppler shift) may take, as a fraction of the sample rate.
const MOTION_BEAT_FRACTION: f64 = 0.1;
/// Largest speed an in-band path or point target is given, m/s.
const SPEED_CAP_MPS: f64 = 60.0;

/// The four MIMO schemes with the given FDM carrier step, Hz: TDM, DDM,
/// BPM, FDM, drawn uniformly as an index `0..4` in that order (shrinking
/// towards TDM). `carrier_step_hz` must be positive for arrays of more
/// than one transmitter.
pub fn each_mimo_scheme(carrier_step_hz: f64) -> impl Strategy<Value = MimoScheme> + Clone {
    (0usize..4).prop_map(move |i| {
        [
            MimoScheme::Tdm,
            MimoScheme::Ddm,
            MimoScheme::Bpm,
            MimoScheme::Fdm { carrier_step_hz },
        ][i]
    })
}

/// TDM, DDM, BPM, or FDM with a carrier step of 0.1–2 GHz (shrinking
/// towards TDM).
pub fn arb_mimo_scheme() -> impl Strategy<Value = MimoScheme> {
    prop_oneof![
        Just(MimoScheme::Tdm),
        Just(MimoScheme::Ddm),
        Just(MimoScheme::Bpm),
        (0.1e9..2e9f64).prop_map(|carrier_step_hz| MimoScheme::Fdm { carrier_step_hz }),
    ]
}

/// A vector with every component in `(-bound, bound)` (shrinking towards
/// zero), in the units the caller gives it (m, m/s, m/s²).
pub fn arb_vec3(bound: f64) -> impl Strategy<Value = Vec3> + Clone {
    (-bound..bound, -bound..bound, -bound..bound).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A unit direction with azimuth in `(-max_azimuth_rad, max_azimuth_rad)`
/// and elevation in `(-max_elevation_rad, max_elevation_rad)` (radar frame:
/// x boresight, azimuth from x towards y, elevation up; shrinking towards
/// boresight). Both limits must be positive; elevations beyond ±π/2 are
/// clamped.
pub fn arb_direction(
    max_azimuth_rad: f64,
    max_elevation_rad: f64,
) -> impl Strategy<Value = Vec3> + Clone {
    let el = max_elevation_rad.min(PI / 2.0);
    (-max_azimuth_rad..max_azimuth_rad, -el..el).prop_map(|(az, el)| Vec3::from_az_el(az, el))
}

/// A valid waveform for `chirps_per_frame` chirps: start frequency
/// 20–80 GHz, slope 5–100 MHz/µs (given as a slope or as a ramp
/// bandwidth), 16–128 samples (a power of two) at 1–20 MHz, ADC start
/// delay 0–5 µs, idle time 0–20 µs, frame period 1–2 chirp trains, the
/// speed of light.
pub fn arb_waveform(chirps_per_frame: usize) -> impl Strategy<Value = Waveform> {
    (
        20e9..80e9f64,
        5e12..100e12f64,
        any::<bool>(),
        4u32..8,
        1e6..20e6f64,
        0.0..5e-6f64,
        0.0..10e-6f64,
        0.0..20e-6f64,
        1.0..2.0f64,
    )
        .prop_map(
            move |(f0, slope, by_bandwidth, log2_ns, fs, delay, tail, idle, frame)| {
                let samples = 1usize << log2_ns;
                // The ramp holds the ADC window with room to spare (the core
                // allows 10⁻⁹ of slack; 10⁻⁶ keeps clear of it).
                let chirp_duration_s = (delay + (samples - 1) as f64 / fs + tail) * (1.0 + 1e-6);
                let chirp_interval_s = chirp_duration_s + idle;
                let sweep = if by_bandwidth {
                    Sweep::RampBandwidth {
                        hz: slope * chirp_duration_s,
                    }
                } else {
                    Sweep::Slope { hz_per_s: slope }
                };
                let spec = WaveformSpec {
                    start_frequency_hz: f0,
                    sweep,
                    chirp_duration_s,
                    chirp_interval_s,
                    adc_start_delay_s: delay,
                    sample_rate_hz: fs,
                    samples_per_chirp: samples,
                    chirps_per_frame,
                    frame_period_s: chirps_per_frame as f64 * chirp_interval_s * frame,
                    wave_speed_mps: SPEED_OF_LIGHT_MPS,
                };
                Waveform::new(spec).expect("arb_waveform builds valid waveforms")
            },
        )
}

/// The array shapes [`arb_radar_config`] draws: `(tx_cols, tx_rows,
/// rx_cols, rx_rows)` of [`AntennaArray::planar`], at most 4 transmitters
/// and 4 receivers (rows of 1: a ULA).
fn arb_array_shape(power_of_two_tx: bool) -> impl Strategy<Value = (usize, usize, usize, usize)> {
    let tx = if power_of_two_tx {
        prop_oneof![Just((1, 1)), Just((2, 1)), Just((4, 1)), Just((2, 2))].boxed()
    } else {
        prop_oneof![
            (1usize..5).prop_map(|cols| (cols, 1)),
            Just((2, 2)),
            Just((1, 2))
        ]
        .boxed()
    };
    let rx = prop_oneof![(1usize..5).prop_map(|cols| (cols, 1)), Just((2, 2))];
    (tx, rx).prop_map(|((tc, tr), (rc, rr))| (tc, tr, rc, rr))
}

/// A valid radar: a MIMO scheme ([`arb_mimo_scheme`]), an array of 1–4
/// transmitters (a power of two under BPM) and 1–4 receivers, ULA along y
/// or planar in y–z at half the start wavelength, `2^k · N_tx` chirps
/// (k = 0…3), a waveform as [`arb_waveform`], the default front end.
///
/// Sizes stay small (at most 128 samples, 32 chirps, 16 channels) so that
/// a property can synthesize the cube with the f64 reference in each case.
pub fn arb_radar_config() -> impl Strategy<Value = RadarConfig> {
    arb_mimo_scheme()
        .prop_flat_map(|mimo| {
            let bpm = mimo == MimoScheme::Bpm;
            (Just(mimo), arb_array_shape(bpm), 0u32..4)
        })
        .prop_flat_map(|(mimo, (tc, tr, rc, rr), log2_blocks)| {
            let chirps = (tc * tr) << log2_blocks;
            arb_waveform(chirps).prop_map(move |w| {
                let array = AntennaArray::planar(tc, tr, rc, rr, w.wavelength_m())
                    .expect("arb_radar_config builds valid arrays");
                let front_end =
                    FrontEnd::new(FrontEndSpec::default()).expect("the default front end");
                RadarConfig::new(w, array, mimo, front_end)
                    .expect("arb_radar_config builds valid radars")
            })
        })
}

/// The range and speed interval in which a far-field path's beat frequency
/// stays inside the ADC band of a radar over the whole frame, with margin.
///
/// With `B(R) = 2μR/c` and `f_top` the highest carrier (ramp end plus the
/// largest FDM offset), a path of range `R₀ ∈ [min_range_m, max_range_m]`
/// and `|Ṙ| ≤ max_speed_mps` keeps, at every sample `t ≤ T` of the frame
/// and on every element pair (aperture offsets `≤ D`, the largest virtual
/// element offset), a beat frequency in
/// `[B(R₀ − |Ṙ|T − D) − 2|Ṙ|f_top/c, B(R₀ + |Ṙ|T + D) + 2|Ṙ|f_top/c]`
/// ⊂ `[0.05·fs, 0.95·fs]`: the motion terms take at most 10 % of the band,
/// the nominal ranges span its 15–85 %.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InBandLimits {
    /// Lowest range, m.
    pub min_range_m: f64,
    /// Highest range, m.
    pub max_range_m: f64,
    /// Highest range-rate magnitude, m/s (at most 60 m/s).
    pub max_speed_mps: f64,
    /// Time of the frame's last sample after its reference time, s.
    pub frame_span_s: f64,
}

impl InBandLimits {
    /// The limits of `config`, or `None` when its band is too narrow for
    /// its aperture (the maximum range under 3 times the largest virtual
    /// element offset); every radar of [`arb_radar_config`] has limits.
    pub fn of(config: &RadarConfig) -> Option<Self> {
        let w = config.waveform();
        let fs = w.sample_rate_hz();
        let aperture_m = config.array().max_virtual_offset_m();
        let num_tx = config.array().num_tx();
        let max_offset_hz = (0..num_tx)
            .map(|m| config.mimo().carrier_offset_hz(m))
            .fold(0.0, f64::max);
        let top_hz = w.start_frequency_hz() + w.ramp_bandwidth_hz() + max_offset_hz;
        let frame_span_s = config.last_chirp_start_s() + w.last_sample_time_s();
        // Beat-frequency change per m/s of range rate over the frame:
        // migration 2μT/c and Doppler 2f_top/c.
        let hz_per_mps = 2.0 * (w.slope_hz_per_s() * frame_span_s + top_hz) / w.wave_speed_mps();
        let max_speed_mps = (MOTION_BEAT_FRACTION * fs / hz_per_mps).min(SPEED_CAP_MPS);
        let min_range_m = w.range_for_beat_m(LOW_BEAT_FRACTION * fs) + aperture_m;
        let max_range_m = w.range_for_beat_m(HIGH_BEAT_FRACTION * fs) - aperture_m;
        (min_range_m < max_range_m && max_speed_mps.is_finite() && max_speed_mps > 0.0).then_some(
            InBandLimits {
                min_range_m,
                max_range_m,
                max_speed_mps,
                frame_span_s,
            },
        )
    }
}

fn limits_or_panic(config: &RadarConfig, caller: &str) -> InBandLimits {
    match InBandLimits::of(config) {
        Some(limits) => limits,
        None => panic!("{caller}: the radar's band cannot hold a path beside its aperture"),
    }
}

/// Far-field paths of `config` inside its ADC band over the whole frame
/// (see [`InBandLimits`]): range and range rate within the limits,
/// direction within ±60° azimuth and ±30° elevation, amplitude
/// 10⁻⁶–1 V (log-uniform) at any phase. Shrinks towards the lowest range,
/// zero range rate and boresight.
///
/// # Panics
/// When [`InBandLimits::of`] has no limits for `config` (never for a radar
/// of [`arb_radar_config`]).
pub fn arb_path_in_band(config: &RadarConfig) -> impl Strategy<Value = Path> + Clone + use<> {
    let l = limits_or_panic(config, "arb_path_in_band");
    (
        0.0..1.0f64,
        -l.max_speed_mps..l.max_speed_mps,
        -6.0..0.0f64,
        -PI..PI,
        arb_direction(60f64.to_radians(), 30f64.to_radians()),
    )
        .prop_map(move |(at, rate, log_amplitude, phase, direction)| {
            let range_m = l.min_range_m + at * (l.max_range_m - l.min_range_m);
            let amplitude = Complex::from_polar(10f64.powf(log_amplitude), phase);
            Path::far_field(range_m, rate, amplitude, direction)
                .expect("arb_path_in_band builds valid paths")
        })
}

/// A valid radar with `count` in-band paths of it ([`arb_radar_config`],
/// [`arb_path_in_band`]).
pub fn arb_radar_with_paths(
    count: Range<usize>,
) -> impl Strategy<Value = (RadarConfig, Vec<Path>)> {
    arb_radar_config().prop_flat_map(move |config| {
        let paths = prop::collection::vec(arb_path_in_band(&config), count.clone());
        (Just(config), paths)
    })
}

/// A platform at most 10 m from the scene origin, moving at up to 5 m/s,
/// accelerating at up to 2 m/s², yaw ±π, pitch and roll ±0.3 rad.
pub fn arb_platform() -> impl Strategy<Value = Platform> {
    (
        arb_vec3(10.0),
        arb_vec3(5.0),
        arb_vec3(2.0),
        (-PI..PI, -0.3..0.3f64, -0.3..0.3f64),
    )
        .prop_map(|(p, v, a, (yaw, pitch, roll))| Platform {
            position_m: p,
            velocity_mps: v,
            acceleration_mps2: a,
            orientation: Orientation::from_yaw_pitch_roll(yaw, pitch, roll),
        })
}

/// Point targets seen by `config`'s radar on `platform` whose path — far
/// field or exact element distances — is in band over the whole frame:
/// within ±60° azimuth and ±30° elevation of boresight, at a range of
/// [`InBandLimits`], moving relative to the platform at up to a quarter of
/// the limits' speed and accelerating relative to it by at most that
/// speed per frame span (so the range rate stays within the limits over
/// the frame), a constant RCS of 10⁻³–10 m² (log-uniform), any scattering
/// phase, any yaw.
///
/// # Panics
/// As [`arb_path_in_band`].
pub fn arb_point_target(
    config: &RadarConfig,
    platform: &Platform,
) -> impl Strategy<Value = PointTarget> + use<> {
    let l = limits_or_panic(config, "arb_point_target");
    let platform = *platform;
    // Per component, so that the vectors' lengths stay within the bounds.
    let speed = 0.25 * l.max_speed_mps / 3f64.sqrt();
    let accel = 0.25 * l.max_speed_mps / l.frame_span_s / 3f64.sqrt();
    (
        0.0..1.0f64,
        arb_direction(60f64.to_radians(), 30f64.to_radians()),
        arb_vec3(speed),
        arb_vec3(accel),
        -3.0..1.0f64,
        -PI..PI,
        -PI..PI,
    )
        .prop_map(
            move |(at, direction, velocity, acceleration, log_rcs, phase, yaw)| {
                let range_m = l.min_range_m + at * (l.max_range_m - l.min_range_m);
                let o = platform.orientation;
                PointTarget {
                    position_m: platform.position_m + o.to_parent(direction * range_m),
                    velocity_mps: platform.velocity_mps + o.to_parent(velocity),
                    acceleration_mps2: platform.acceleration_mps2 + o.to_parent(acceleration),
                    orientation: Orientation::from_yaw_pitch_roll(yaw, 0.0, 0.0),
                    rcs: RcsModel::constant(10f64.powf(log_rcs))
                        .expect("arb_point_target builds valid RCS models"),
                    scattering_phase_rad: phase,
                }
            },
        )
}

/// Valid CFAR settings of [`DetectOptions`]: cell averaging, greatest-of,
/// smallest-of or order statistic (rank anywhere in `1..=N` training
/// cells), 0–3 guard and 1–8 training cells on each side of both axes,
/// each axis cyclic, truncated or skipping, false-alarm probability
/// 10⁻⁸–10⁻², 1–4 looks, peak grouping 0–2 cells per axis; so
/// [`DetectOptions::cfar`] accepts every value. Shrinks towards CA with
/// the smallest window.
pub fn arb_cfar() -> impl Strategy<Value = DetectOptions> {
    let edge = prop_oneof![
        Just(EdgePolicy::Cyclic),
        Just(EdgePolicy::Truncated),
        Just(EdgePolicy::Skip),
    ];
    let window = (0usize..4, 1usize..9, edge).prop_map(|(g, t, e)| AxisWindow::new(g, t, e));
    (
        window.clone(),
        window,
        0usize..4,
        -8.0..-2.0f64,
        1usize..5,
        (0usize..3, 0usize..3),
    )
        .prop_flat_map(|(doppler, range, kind, log_pfa, looks, grouping)| {
            let side = |w: AxisWindow| 2 * w.reach() + 1;
            let guard = |w: AxisWindow| 2 * w.guard + 1;
            let cells = side(doppler) * side(range) - guard(doppler) * guard(range);
            let kind = match kind {
                0 => Just(CfarKind::CellAveraging).boxed(),
                1 => Just(CfarKind::GreatestOf).boxed(),
                2 => Just(CfarKind::SmallestOf).boxed(),
                _ => (1..=cells)
                    .prop_map(|rank| CfarKind::OrderStatistic { rank })
                    .boxed(),
            };
            kind.prop_map(move |kind| DetectOptions {
                kind,
                doppler_window: doppler,
                range_window: range,
                false_alarm_probability: 10f64.powf(log_pfa),
                looks,
                peak_grouping: [grouping.0, grouping.1],
            })
        })
}
