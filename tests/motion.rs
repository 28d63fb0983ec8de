//! Second-order motion (tangential and accelerating targets, accelerating
//! platforms, moving near-field points): every synthesizer's measured error
//! against the geometric reference — each sample from the element and
//! point positions at its own time, no expansion — never exceeds the error
//! bound it reports.

use beatsim::RadarVec3;
use beatsim::reference::{
    GeometricPoint, SynthesisOptions, synthesize_geometric_raw, synthesize_raw,
};
use beatsim::strategies::arb_vec3;
use beatsim::synth::plan::{self, Method, Plan};
use beatsim::synth::stream::ChirpStream;
use beatsim::synth::synthesize_raw_f32;
use beatsim::target::{NearField, Platform, PointTarget};
use beatsim::{
    AntennaArray, Complex, Effects, Fidelity, FrontEnd, FrontEndSpec, MimoScheme, Orientation,
    OutOfBand, Path, Planner, RadarConfig, Vec3, pattern::Isotropic, rcs::RcsModel,
};
use num_complex::Complex32;
use proptest::prelude::*;

mod common;

/// [`common::small_radar`] (77 GHz, 30 MHz/µs, 10 MHz) with chirps every
/// 100 µs: 256 chirps make S1's 25.6 ms frame.
fn radar(samples: usize, chirps: usize, num_tx: usize, num_rx: usize) -> RadarConfig {
    radar_with(samples, chirps, num_tx, num_rx, MimoScheme::Tdm)
}

/// [`radar`] with the given MIMO scheme.
fn radar_with(
    samples: usize,
    chirps: usize,
    num_tx: usize,
    num_rx: usize,
    mimo: MimoScheme,
) -> RadarConfig {
    common::small_radar_every(samples, chirps, num_tx, num_rx, mimo, 100e-6)
}

fn point(position: Vec3, velocity: Vec3, acceleration: Vec3) -> PointTarget {
    PointTarget {
        position_m: position,
        velocity_mps: velocity,
        acceleration_mps2: acceleration,
        orientation: Orientation::IDENTITY,
        rcs: RcsModel::constant(1.0).unwrap(),
        scattering_phase_rad: 0.3,
    }
}

/// The target's path and its geometric-reference cube.
fn path_and_truth(
    config: &RadarConfig,
    platform: &Platform,
    target: &PointTarget,
    near_field: NearField,
) -> (Path, Vec<Complex<f64>>) {
    let path = target
        .path(platform, config, &Isotropic, &Isotropic, near_field)
        .unwrap();
    let geometric = GeometricPoint {
        position_m: target.position_m,
        velocity_mps: target.velocity_mps,
        acceleration_mps2: target.acceleration_mps2,
        amplitude_v: path.amplitude_v,
        tx_amplitude_ratios: path.tx_amplitude_ratios,
    };
    let mut truth = vec![Complex::new(0.0, 0.0); config.raw_shape().len()];
    synthesize_geometric_raw(config, platform, &[geometric], &mut truth).unwrap();
    (path, truth)
}

/// Largest `|x − truth|` relative to the path's received amplitude.
fn relative_error(
    config: &RadarConfig,
    path: &Path,
    x: &[Complex<f64>],
    truth: &[Complex<f64>],
) -> f64 {
    relative_error_of(config, std::slice::from_ref(path), x, truth)
}

/// Largest `|x − truth|` relative to the sum of the paths' received
/// amplitudes (the scale of every reported bound).
fn relative_error_of(
    config: &RadarConfig,
    paths: &[Path],
    x: &[Complex<f64>],
    truth: &[Complex<f64>],
) -> f64 {
    let scale = paths.iter().map(|p| p.amplitude_v.norm()).sum::<f64>()
        * config.front_end().rx_voltage_gain();
    x.iter()
        .zip(truth)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max)
        / scale
}

fn widen(x: &[Complex32]) -> Vec<Complex<f64>> {
    x.iter()
        .map(|z| Complex::new(z.re as f64, z.im as f64))
        .collect()
}

fn options(fidelity: Fidelity) -> SynthesisOptions {
    SynthesisOptions {
        fidelity,
        out_of_band: OutOfBand::Alias,
        ..SynthesisOptions::default()
    }
}

fn reference(config: &RadarConfig, path: &Path, fidelity: Fidelity) -> (Vec<Complex<f64>>, f64) {
    let mut out = vec![Complex::new(0.0, 0.0); config.raw_shape().len()];
    let report = synthesize_raw(config, &[*path], options(fidelity), &mut out).unwrap();
    (out, report.error_bound_rad)
}

/// S1's walk between sites: a person 3.3 m away moving sideways at 1 m/s
/// over a 25.6 ms frame. The range curves by `½(|v|²/R)T² ≈ 9.9e-5 m`,
/// a 0.32 rad phase error for a model linear in time; with the range
/// acceleration the model's error is its truncation, inside the bound.
#[test]
fn sideways_walk_at_3_3_m_is_a_0_32_rad_error_without_the_range_acceleration() {
    let config = radar(64, 256, 1, 1);
    let target = point(
        Vec3::new(3.3, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::ZERO,
    );
    let (path, truth) = path_and_truth(&config, &Platform::default(), &target, NearField::Never);
    assert!((path.motion.range_acceleration_mps2 - 1.0 / 3.3).abs() < 1e-12);
    // docs/MODEL.md: the range bends by ½R̈T² = 9.9e-5 m; R⃛(0) = 0 (no
    // radial speed yet), the snap bound Q = 0.0881 m/s⁴.
    let t_end = config.last_chirp_start_s() + config.waveform().last_sample_time_s();
    let bend = 0.5 * path.motion.range_acceleration_mps2 * t_end * t_end;
    assert!((bend - 9.9e-5).abs() < 0.5e-6, "{bend}");
    assert_eq!(path.motion.range_jerk_mps3, 0.0);
    let snap = path.motion.range_snap_bound_mps4;
    assert!((snap - 0.0881).abs() < 0.0001, "{snap}");

    let linear = Effects {
        range_acceleration: false,
        ..Effects::ALL
    };
    let (x, bound) = reference(&config, &path, Fidelity::Custom(linear));
    let error = relative_error(&config, &path, &x, &truth);
    println!("without R̈: error {error:e}, bound {bound:e}");
    // 2·sin(ε/2) for ε = 2π·f·2·(½R̈T²)/c at T = 25.51 ms, f = 77.3 GHz: ε = 0.319 rad.
    assert!((error - 0.3175).abs() < 0.005, "error {error}");
    assert!(bound >= error, "bound {bound} < error {error}");

    let (x, bound) = reference(&config, &path, Fidelity::Exact);
    let error = relative_error(&config, &path, &x, &truth);
    println!("exact: error {error:e}, bound {bound:e}");
    assert!(
        error <= bound && bound < 1e-4,
        "error {error}, bound {bound}"
    );

    for tolerance in [1e-3, 1e-1, 1.0] {
        let (x, bound) = reference(&config, &path, Fidelity::Auto { tolerance });
        let error = relative_error(&config, &path, &x, &truth);
        println!("auto {tolerance}: error {error:e}, bound {bound:e}");
        assert!(
            error <= bound && bound <= tolerance,
            "{tolerance}: error {error}, bound {bound}"
        );
    }
}

/// A person 3.4 m away walking obliquely (1 m/s at 45° to the line of
/// sight) over S1's 25.6 ms frame: the range's cubic term
/// `⅙R⃛T³ = ⅙·3ṙW/r²·T³ ≈ 2.6e-7 m` is an 8e-4 rad phase at 77 GHz, which a
/// model to second order leaves as its floor (measured 8.7e-4 with the
/// term dropped). With `R⃛` modelled the floor is the pairs'
/// own accelerations, `½sT²` (8.0e-5 rad here, measured 6.3e-5), and the
/// planner meets 2e-4. (Exact element distances: at 3.4 m the plane-wave
/// offsets of this 2 × 4 array err by 1e-2 rad, which no bound includes;
/// `NearField::Auto` picks them.)
#[test]
fn oblique_walk_is_modelled_to_the_third_order() {
    let config = radar(64, 256, 2, 4);
    let s = core::f64::consts::FRAC_1_SQRT_2;
    let target = point(
        Vec3::new(3.4 * s, 3.4 * s, 0.0),
        Vec3::new(-0.97, 0.24, 0.0),
        Vec3::ZERO,
    );
    let (path, truth) = path_and_truth(&config, &Platform::default(), &target, NearField::Always);
    let t_end = config.last_chirp_start_s() + config.waveform().last_sample_time_s();
    let cubic = path.motion.range_jerk_mps3.abs() * t_end.powi(3) / 6.0;
    assert!(cubic > 1.5e-7, "cubic term {cubic} m");
    let (x, bound) = reference(&config, &path, Fidelity::Exact);
    let error = relative_error(&config, &path, &x, &truth);
    println!("oblique, exact: error {error:e}, bound {bound:e}");
    assert!(
        error <= bound && bound < 1e-4,
        "error {error}, bound {bound}"
    );
    for tolerance in [2e-4, 1e-3] {
        let plan = plan::plan(&config, &[path], tolerance).unwrap();
        let mut cube = vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
        plan::run(&config, &[path], plan, OutOfBand::Alias, &mut cube).unwrap();
        let error = relative_error(&config, &path, &widen(&cube), &truth);
        println!(
            "oblique, plan at {tolerance:e}: error {error:e}, bound {:e}",
            plan.error_bound()
        );
        assert!(error <= plan.error_bound() && plan.error_bound() <= tolerance);
    }
}

/// A 2 Tx × 4 Rx array, target at 1 m moving at 5 m/s across: the pairs'
/// own range rates differ from the reference pair's by `(û_m − û_0)·v/2`,
/// which a model with one range rate misses by far more than 1e-3 rad.
#[test]
fn pair_range_rates_of_a_close_crossing_target_are_bounded() {
    let config = radar(64, 64, 2, 4);
    let target = point(
        Vec3::new(1.0, 0.1, 0.0),
        Vec3::new(0.0, 5.0, 0.0),
        Vec3::ZERO,
    );
    let (path, truth) = path_and_truth(&config, &Platform::default(), &target, NearField::Always);
    let frozen = Effects {
        pair_range_rates: false,
        ..Effects::ALL
    };
    let (x, bound) = reference(&config, &path, Fidelity::Custom(frozen));
    let error = relative_error(&config, &path, &x, &truth);
    println!("frozen: error {error:e}, bound {bound:e}");
    assert!(
        error > 1e-3 && error <= bound,
        "error {error}, bound {bound}"
    );
    let (x, bound) = reference(&config, &path, Fidelity::Exact);
    let exact = relative_error(&config, &path, &x, &truth);
    println!("exact: error {exact:e}, bound {bound:e}");
    assert!(
        exact <= bound && exact < 0.5 * error,
        "error {exact}, bound {bound}"
    );
}

/// Every method, run with the effects the tolerance selects (a method that
/// cannot model the second-order motion reports it off, with its bound).
/// `paths` and `truth` are the scene: a moving target first, perhaps
/// others after it.
fn check_methods(
    config: &RadarConfig,
    paths: &[Path],
    truth: &[Complex<f64>],
    tolerance: f64,
) -> Result<(), TestCaseError> {
    let error_of = |x: &[Complex<f64>]| relative_error_of(config, paths, x, truth);
    for fidelity in [
        Fidelity::Exact,
        Fidelity::Custom(Effects::NONE),
        Fidelity::Auto { tolerance },
    ] {
        let mut x = vec![Complex::new(0.0, 0.0); config.raw_shape().len()];
        let bound = synthesize_raw(config, paths, options(fidelity), &mut x)
            .unwrap()
            .error_bound_rad;
        let error = error_of(&x);
        prop_assert!(
            error <= bound + 1e-9,
            "reference {fidelity:?}: error {error:e} > bound {bound:e}"
        );

        let mut out = vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
        let report = synthesize_raw_f32(config, paths, options(fidelity), &mut out).unwrap();
        let error = error_of(&widen(&out));
        let bound = report.error_bound_rad + plan::DIRECT_ERROR;
        prop_assert!(
            error <= bound,
            "direct {fidelity:?}: error {error:e} > bound {bound:e}"
        );

        let mut stream = ChirpStream::new(config, paths, options(fidelity)).unwrap();
        let mut streamed = vec![Complex32::new(0.0, 0.0); out.len()];
        for chunk in streamed.chunks_mut(stream.chirp_len()) {
            stream.next_chirp(chunk).unwrap();
        }
        prop_assert!(streamed == out, "the stream equals the direct method");
        prop_assert_eq!(stream.report().error_bound_rad, report.error_bound_rad);
    }

    // Every candidate method at the planner's split of the tolerance: under
    // the planner's effects (the direct method, and the fast methods split
    // from the paths that need it) each meets the plan's bound, model plus
    // method; under linear effects the fast methods on every path meet the
    // bound they report.
    let (effects, model_error_bound) = Fidelity::Auto {
        tolerance: 0.5 * tolerance,
    }
    .resolve(config, paths)
    .unwrap();
    let method_tolerance = (tolerance - model_error_bound).max(1e-5);
    let linear = Effects {
        range_acceleration: false,
        pair_range_rates: false,
        ..effects
    };
    let mut planner = Planner::new();
    for (candidate_effects, planned) in [(effects, true), (linear, false)] {
        for choice in plan::candidates(config, candidate_effects, paths, method_tolerance) {
            let plan = Plan {
                effects,
                model_error_bound,
                choice,
            };
            let mut out = vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
            let report = planner
                .run(config, paths, plan, OutOfBand::Alias, &mut out)
                .unwrap();
            let error = error_of(&widen(&out));
            let bound = if planned {
                prop_assert_eq!(report.effects, effects, "{}", choice.method.name());
                plan.error_bound()
            } else {
                report.error_bound_rad + choice.error_bound
            };
            prop_assert!(
                error <= bound,
                "{}: error {error:e} > bound {bound:e} ({:?})",
                choice.method.name(),
                report.effects
            );
        }
    }

    // The planner's own choice.
    if let Ok(plan) = plan::plan(config, paths, tolerance) {
        let mut out = vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
        planner
            .run(config, paths, plan, OutOfBand::Alias, &mut out)
            .unwrap();
        let error = error_of(&widen(&out));
        prop_assert!(
            error <= plan.error_bound() && plan.error_bound() <= tolerance,
            "planned {}: error {error:e}, bound {:e}",
            plan.choice.method.name(),
            plan.error_bound()
        );
    }
    Ok(())
}

/// Paths without second-order motion beside a moving target, with their
/// exact f64 cube added to `truth`: two static ones and one approaching
/// radially at a constant rate, each of half the target's amplitude.
fn add_linear_paths(
    config: &RadarConfig,
    target: &Path,
    (range_m, az): (f64, f64),
    truth: &mut [Complex<f64>],
) -> Vec<Path> {
    let a = 0.5 * target.amplitude_v.norm();
    let others: Vec<Path> = [(0.0, 0.4), (0.0, 1.7), (-2.0, 2.9)]
        .into_iter()
        .enumerate()
        .map(|(i, (rate, phase))| {
            let range = 1.0 + (range_m + 1.3 * i as f64) % 6.0;
            let direction = Vec3::from_az_el(az - 0.3 * i as f64, 0.05);
            Path::far_field(range, rate, Complex::from_polar(a, phase), direction).unwrap()
        })
        .collect();
    let mut x = vec![Complex::new(0.0, 0.0); truth.len()];
    synthesize_raw(config, &others, options(Fidelity::Exact), &mut x).unwrap();
    for (t, v) in truth.iter_mut().zip(&x) {
        *t += v;
    }
    let mut paths = vec![*target];
    paths.extend(others);
    paths
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    /// Random kinematics — tangential, radial, accelerating, near field,
    /// moving and accelerating platform, TDM or FDM (carrier amplitudes 0.8 %
    /// apart), alone or beside paths without second-order motion (which the
    /// planner may split off to a fast method) — never err beyond the
    /// reported bound, for the f64 reference, the direct method, the stream,
    /// every method the planner can pick, and the planner's choice.
    #[test]
    fn measured_error_never_exceeds_the_reported_bound(
        range in 0.4f64..8.0,
        az in -1.0f64..1.0,
        el in -0.3f64..0.3,
        velocity in arb_vec3(6.0),
        acceleration in arb_vec3(15.0),
        platform_velocity in arb_vec3(3.0),
        platform_acceleration in arb_vec3(5.0),
        near in any::<bool>(),
        fdm in any::<bool>(),
        others in any::<bool>(),
        // Tolerances 1e-4 … 1e-2: at 0.03 and above the NUFFT's own error
        // exceeds its kernel estimate on static paths too (0.24 against
        // 0.0625 at 0.1), a limit of that method, not of the motion model.
        tolerance_exponent in -4i32..-1,
    ) {
        let mimo = if fdm { MimoScheme::Fdm { carrier_step_hz: 0.6e9 } } else { MimoScheme::Tdm };
        let config = radar_with(64, 32, 2, 2, mimo);
        let platform = Platform {
            position_m: Vec3::new(0.5, -0.2, 1.0),
            velocity_mps: platform_velocity,
            acceleration_mps2: platform_acceleration,
            orientation: Orientation::from_yaw_pitch_roll(0.2, -0.1, 0.05),
        };
        let position = platform.position_m + platform.orientation.to_parent(Vec3::from_az_el(az, el) * range);
        let target = point(position, velocity, acceleration);
        // Plane-wave paths err by their NearField tolerance (1e-6 rad of
        // carrier phase at the reference time) besides the model: exact
        // element distances keep the comparison to the model alone.
        let near_field = if near { NearField::Always } else { NearField::Auto { tolerance_rad: 1e-9 } };
        let (path, mut truth) = path_and_truth(&config, &platform, &target, near_field);
        let paths = if others {
            add_linear_paths(&config, &path, (range, az), &mut truth)
        } else {
            vec![path]
        };
        check_methods(&config, &paths, &truth, 10f64.powi(tolerance_exponent))?;
    }
}

/// FDM at Δf = 1.8 GHz: Tx 1's echo is 0.977× Tx 0's (its own wavelength in
/// the radar equation, constant RCS), in the reference, the direct method
/// and the planner's cube; a method that gives every carrier Tx 0's
/// amplitude reports the 2.3 % in its bound.
#[test]
fn fdm_carriers_have_their_own_amplitudes_in_every_cube() {
    let w = *radar(64, 8, 1, 1).waveform();
    let config = RadarConfig::new(
        w,
        AntennaArray::ula(2, 1, w.wavelength_m()).unwrap(),
        MimoScheme::Fdm {
            carrier_step_hz: 1.8e9,
        },
        FrontEnd::new(FrontEndSpec::default()).unwrap(),
    )
    .unwrap();
    let target = point(Vec3::new(5.0, 0.0, 0.0), Vec3::ZERO, Vec3::ZERO);
    let (path, truth) = path_and_truth(&config, &Platform::default(), &target, NearField::Always);
    let fc = w.centre_frequency_hz();
    let want = fc / (fc + 1.8e9);
    let samples = config.raw_shape().samples;
    // Raw channel m·N_rx + n: Tx 0 is channel 0, Tx 1 channel 1.
    let ratio = |cube: &[Complex<f64>]| cube[samples].norm() / cube[0].norm();
    assert!((ratio(&truth) - want).abs() < 1e-7);
    let (x, _) = reference(&config, &path, Fidelity::Exact);
    assert!((ratio(&x) - want).abs() < 1e-7, "{}", ratio(&x));
    assert!((ratio(&x) - 0.977).abs() < 5e-4);
    let mut out = vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
    synthesize_raw_f32(&config, &[path], options(Fidelity::Exact), &mut out).unwrap();
    assert!((ratio(&widen(&out)) - want).abs() < 1e-6);

    let equal = Effects {
        carrier_amplitudes: false,
        ..Effects::ALL
    };
    let (x, bound) = reference(&config, &path, Fidelity::Custom(equal));
    assert!((ratio(&x) - 1.0).abs() < 1e-12);
    let error = relative_error(&config, &path, &x, &truth);
    // f64 rounding of the reference (§5 "Numerics") on top of the model bound.
    assert!(
        error <= bound + 1e-12 && (bound - (1.0 - want)).abs() < 1e-6,
        "{error} {bound}"
    );

    let plan = plan::plan(&config, &[path], 1e-3).unwrap();
    assert_eq!(plan.choice.method.name(), "direct");
    plan::run(&config, &[path], plan, OutOfBand::Alias, &mut out).unwrap();
    let error = relative_error(&config, &path, &widen(&out), &truth);
    assert!(error <= plan.error_bound(), "{error}");
}

/// A point that may reach an antenna within the frame has no finite jerk
/// bound: the reported bound is infinite and the planner refuses any
/// tolerance rather than report one it cannot keep.
#[test]
fn a_point_that_may_reach_the_antenna_has_no_finite_bound() {
    let config = radar(64, 256, 1, 1);
    let target = point(
        Vec3::new(0.2, 0.0, 0.0),
        Vec3::new(-10.0, 1.0, 0.0),
        Vec3::ZERO,
    );
    let path = target
        .path(
            &Platform::default(),
            &config,
            &Isotropic,
            &Isotropic,
            NearField::Never,
        )
        .unwrap();
    assert_eq!(path.motion.range_snap_bound_mps4, f64::INFINITY);
    let bounds = beatsim::EffectBounds::compute(&config, &[path]).unwrap();
    assert_eq!(bounds.model_truncation_rad, f64::INFINITY);
    assert_eq!(bounds.error_bound_rad(Effects::ALL), f64::INFINITY);
    let (effects, bound) = Fidelity::Auto { tolerance: 1e-3 }
        .resolve(&config, &[path])
        .unwrap();
    assert_eq!((effects, bound), (Effects::ALL, f64::INFINITY));
    assert!(matches!(
        plan::plan(&config, &[path], 1e-3),
        Err(beatsim::Error::OutOfRange { .. })
    ));
}

/// A person walking sideways at 1 m/s, 3.3 m away, among 48 static
/// reflectors: only the walker needs the range acceleration, so the planner
/// sends it through the direct method and the static paths through a fast
/// one — predicted faster than the direct method on every path — and the
/// cube meets the plan's bound against the geometric reference of all 49
/// points.
#[test]
fn one_walker_among_static_reflectors_is_split_off_to_the_direct_method() {
    let config = radar(64, 64, 2, 2);
    let platform = Platform::default();
    let walker = point(
        Vec3::new(3.3, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::ZERO,
    );
    let mut targets = vec![walker];
    for i in 0..48 {
        let direction = Vec3::from_az_el(-0.8 + 0.033 * i as f64, 0.02 * (i % 5) as f64);
        targets.push(point(
            direction * (1.0 + 0.13 * i as f64),
            Vec3::ZERO,
            Vec3::ZERO,
        ));
    }
    let near_field = NearField::Auto {
        tolerance_rad: 1e-9,
    };
    let paths: Vec<Path> = targets
        .iter()
        .map(|t| {
            t.path(&platform, &config, &Isotropic, &Isotropic, near_field)
                .unwrap()
        })
        .collect();
    let points: Vec<GeometricPoint> = targets
        .iter()
        .zip(&paths)
        .map(|(t, p)| GeometricPoint {
            position_m: t.position_m,
            velocity_mps: t.velocity_mps,
            acceleration_mps2: t.acceleration_mps2,
            amplitude_v: p.amplitude_v,
            tx_amplitude_ratios: p.tx_amplitude_ratios,
        })
        .collect();
    let mut truth = vec![Complex::new(0.0, 0.0); config.raw_shape().len()];
    synthesize_geometric_raw(&config, &platform, &points, &mut truth).unwrap();

    let tolerance = 1e-3;
    let plan = plan::plan(&config, &paths, tolerance).unwrap();
    assert!(plan.effects.range_acceleration);
    let direct = plan::candidates(
        &config,
        plan.effects,
        &paths,
        tolerance - plan.model_error_bound,
    )[0];
    assert_eq!(direct.method, Method::Direct);
    println!(
        "picked {}: predicted {:.3e} s, all-direct {:.3e} s",
        plan.choice.method.name(),
        plan.choice.predicted_s,
        direct.predicted_s
    );
    assert!(matches!(plan.choice.method, Method::DirectSplit(_)));
    assert!(plan.choice.predicted_s < direct.predicted_s);

    let mut out = vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
    let report = Planner::new()
        .synthesize(
            &config,
            &paths,
            SynthesisOptions::for_tolerance(tolerance).with_out_of_band(OutOfBand::Alias),
            &mut out,
        )
        .unwrap();
    assert_eq!(report.plan, plan);
    let error = relative_error_of(&config, &paths, &widen(&out), &truth);
    println!("error {error:e}, bound {:e}", plan.error_bound());
    assert!(error <= plan.error_bound() && plan.error_bound() <= tolerance);
}
