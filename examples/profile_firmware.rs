//! Profiling helper (not part of the report): the firmware scene with the planner.
fn main() {
    let cfg = beatsim::bench::scenes::s1_chamber_radar().unwrap();
    let paths = beatsim::bench::scenes::firmware_paths().unwrap();
    let mut cube = vec![num_complex::Complex32::new(0.0, 0.0); cfg.raw_shape().len()];
    let plan = beatsim::synth::plan::plan(&cfg, &paths, 1e-5).unwrap();
    eprintln!("{plan:?}");
    let t = std::time::Instant::now();
    for _ in 0..50 {
        beatsim::synth::plan::run(&cfg, &paths, plan, beatsim::OutOfBand::Reject, &mut cube)
            .unwrap();
    }
    eprintln!("{:.3} ms per cube", t.elapsed().as_secs_f64() / 50.0 * 1e3);
    let t = std::time::Instant::now();
    for f in 0..50 {
        beatsim::noise::add_thermal_noise_f32(&cfg, 1, f, &mut cube).unwrap();
    }
    eprintln!(
        "noise {:.3} ms per cube",
        t.elapsed().as_secs_f64() / 50.0 * 1e3
    );
}
