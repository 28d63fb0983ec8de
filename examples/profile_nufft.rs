//! Profiling helper (not part of the report): the NUFFT on the S1 frame (S1 eq 21).
fn main() {
    use beatsim::synth::nufft::{Kernel, Plan};
    let cfg = beatsim::bench::scenes::s1_chamber_radar().unwrap();
    let paths = beatsim::bench::scenes::s1_frame_paths().unwrap();
    let w: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let mut plan = Plan::new(&cfg, Kernel::with_width(w), 1).unwrap();
    let opts = beatsim::reference::SynthesisOptions {
        fidelity: beatsim::Fidelity::Custom(beatsim::Effects::NONE),
        out_of_band: beatsim::OutOfBand::Reject,
    };
    let mut cube = vec![num_complex::Complex32::new(0.0, 0.0); cfg.raw_shape().len()];
    let iters: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    for _ in 0..iters {
        let t = std::time::Instant::now();
        plan.synthesize(&paths, opts, &mut cube).unwrap();
        eprintln!("w {w}: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    }
}
