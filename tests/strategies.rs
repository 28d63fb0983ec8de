//! The exported proptest strategies (`beatsim::strategies`): every value
//! they generate, and every value a failing case shrinks to, passes the
//! core's constructors and its band screen (`OutOfBand::Reject`), and the
//! CFAR settings detect a lone strong cell.

use beatsim::pattern::Isotropic;
use beatsim::processing::detect::{Detections, MapShape};
use beatsim::reference::{SynthesisOptions, synthesize_raw};
use beatsim::strategies::{
    InBandLimits, arb_cfar, arb_path_in_band, arb_platform, arb_point_target, arb_radar_config,
    arb_radar_with_paths,
};
use beatsim::target::NearField;
use beatsim::{Complex, Fidelity, OutOfBand, Path, RadarConfig};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

fn reject(fidelity: Fidelity) -> SynthesisOptions {
    SynthesisOptions {
        fidelity,
        out_of_band: OutOfBand::Reject,
        ..SynthesisOptions::default()
    }
}

/// Synthesizes `paths` with the band screen on; the cube must be finite.
fn check_in_band(cfg: &RadarConfig, paths: &[Path]) -> Result<(), TestCaseError> {
    let mut cube = vec![Complex::new(0.0, 0.0); cfg.raw_shape().len()];
    let synthesized = synthesize_raw(cfg, paths, reject(Fidelity::Exact), &mut cube);
    prop_assert!(synthesized.is_ok(), "{synthesized:?} for {paths:?}");
    prop_assert!(cube.iter().all(|x| x.re.is_finite() && x.im.is_finite()));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    /// Every radar is small enough to synthesize per case and has in-band
    /// limits with room for motion.
    #[test]
    fn radars_are_small_and_have_a_band(cfg in arb_radar_config()) {
        let shape = cfg.raw_shape();
        prop_assert!(shape.samples <= 128 && shape.chirps <= 32 && shape.channels <= 16);
        let w = cfg.waveform();
        prop_assert!(w.chirps_per_frame() % cfg.array().num_tx() == 0);
        let limits = InBandLimits::of(&cfg);
        prop_assert!(limits.is_some(), "{cfg:?}");
        let l = limits.unwrap();
        prop_assert!(0.0 < l.min_range_m && l.min_range_m < l.max_range_m && l.max_range_m < w.max_range_m());
        prop_assert!(l.max_speed_mps > 0.0 && l.max_speed_mps <= 60.0);
    }

    /// In-band paths pass the band screen and synthesize to a finite cube.
    #[test]
    fn paths_in_band_pass_the_screen((cfg, paths) in arb_radar_with_paths(1..4)) {
        check_in_band(&cfg, &paths)?;
    }

    /// Point targets around any platform give in-band paths, far field and
    /// with exact element distances.
    #[test]
    fn point_targets_give_in_band_paths(
        (cfg, platform, target) in (arb_radar_config(), arb_platform()).prop_flat_map(|(cfg, platform)| {
            let target = arb_point_target(&cfg, &platform);
            (Just(cfg), Just(platform), target)
        }),
    ) {
        for near_field in [NearField::Never, NearField::Always] {
            let path = target.path(&platform, &cfg, &Isotropic, &Isotropic, near_field);
            prop_assert!(path.is_ok(), "{path:?}");
            let path = path.unwrap();
            let l = InBandLimits::of(&cfg).unwrap();
            prop_assert!(path.range_rate_mps.abs() <= 0.25 * l.max_speed_mps * (1.0 + 1e-9));
            check_in_band(&cfg, &[path])?;
        }
    }

    /// Every CFAR setting is accepted and detects a lone strong cell in a
    /// flat 32 × 32 map (its window fits: at most 23 cells per axis).
    #[test]
    fn cfar_settings_are_valid_and_detect_a_spike(options in arb_cfar()) {
        let cfar = options.cfar();
        prop_assert!(cfar.is_ok(), "{cfar:?}");
        let cfar = cfar.unwrap();
        let shape = MapShape::new(32, 32);
        let mut map = vec![1.0_f32; 32 * 32];
        map[16 * 32 + 16] = 1e15;
        let mut scratch = vec![0.0; cfar.scratch_len(shape)];
        let mut hits = Box::new(Detections::<2, 1024>::new());
        prop_assert!(cfar.detect(&map, shape, &mut scratch, &mut hits).is_ok());
        prop_assert!(hits.iter().any(|d| d.cell == [16, 16]), "{options:?}");
    }
}

/// Walks `strategy`'s shrinking from `cases` random values, `steps` steps
/// each, and checks every value met on the way with `valid`.
fn shrinks_stay_valid<S: Strategy>(
    strategy: S,
    cases: usize,
    steps: usize,
    valid: impl Fn(&S::Value) -> Result<(), TestCaseError>,
) {
    let mut runner = TestRunner::deterministic();
    for _ in 0..cases {
        let mut tree = strategy.new_tree(&mut runner).unwrap();
        valid(&tree.current()).unwrap();
        for step in 0..steps {
            // Alternate simplifying and backing off, as a shrink does when
            // a simpler value passes.
            let moved = if step % 3 == 2 {
                tree.complicate()
            } else {
                tree.simplify()
            };
            if !moved {
                break;
            }
            valid(&tree.current()).unwrap();
        }
    }
}

/// Shrinking a radar with paths, a point target or a CFAR setting never
/// leaves the valid set.
#[test]
fn shrunk_values_stay_valid() {
    shrinks_stay_valid(arb_radar_with_paths(1..4), 12, 60, |(cfg, paths)| {
        check_in_band(cfg, paths)
    });
    let targets = (arb_radar_config(), arb_platform()).prop_flat_map(|(cfg, platform)| {
        let target = arb_point_target(&cfg, &platform);
        (Just(cfg), Just(platform), target)
    });
    shrinks_stay_valid(targets, 12, 60, |(cfg, platform, target)| {
        let path = target
            .path(platform, cfg, &Isotropic, &Isotropic, NearField::Always)
            .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
        check_in_band(cfg, &[path])
    });
    shrinks_stay_valid(arb_cfar(), 50, 60, |options| {
        options
            .cfar()
            .map(|_| ())
            .map_err(|e| TestCaseError::fail(format!("{e:?}")))
    });
}

/// A path strategy of one radar stays in band for that radar alone.
#[test]
fn paths_of_a_fixed_radar_stay_in_its_band() {
    let mut runner = TestRunner::deterministic();
    let cfg = arb_radar_config().new_tree(&mut runner).unwrap().current();
    let strategy = prop::collection::vec(arb_path_in_band(&cfg), 8);
    for _ in 0..32 {
        let paths = strategy.new_tree(&mut runner).unwrap().current();
        check_in_band(&cfg, &paths).unwrap();
    }
}
