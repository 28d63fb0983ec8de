//! The NUFFT problem exported for the peers is the S1 eq 21 frame exactly.

use beatsim::Complex;
use beatsim::bench::scenes::{s1_chamber_radar, s1_frame_paths};
use beatsim::bench::{NufftProblem, Reference};
use beatsim::effects::{Effects, Fidelity};

#[test]
fn exported_problem_reproduces_the_s1_model_reference() {
    let cfg = s1_chamber_radar().unwrap();
    let paths = &s1_frame_paths().unwrap()[..50];
    let reference = Reference::new(&cfg, paths, Fidelity::Custom(Effects::NONE)).unwrap();
    let problem = NufftProblem::s1_model(&cfg, paths).unwrap();
    let rms = (reference.values.iter().map(|v| v.norm_sqr()).sum::<f64>()
        / reference.values.len() as f64)
        .sqrt();
    for i in (0..reference.values.len()).step_by(997) {
        let d: Complex<f64> = problem.evaluate(i) - reference.values[i];
        assert!(d.norm() < 1e-9 * rms, "cell {i}: {}", d.norm() / rms);
    }
}

#[test]
fn the_frame_has_40000_paths_within_the_band() {
    let cfg = s1_chamber_radar().unwrap();
    let paths = s1_frame_paths().unwrap();
    assert_eq!(paths.len(), 40_000);
    let moving = paths.iter().filter(|p| p.range_rate_mps != 0.0).count();
    assert!(moving > 2_000 && moving < 12_000, "{moving} moving pixels");
    assert!(beatsim::synth::plan::plan(&cfg, &paths, 1e-3).is_ok());
}
