//! Slow-time recurrences side by side: the complex phasor rotation
//! (`oscillator::advance_sum`) against the second-order resonator
//! (`resonator::advance`) on the firmware scene's shape — 11 moving paths
//! (4 plain, 7 shifted), 256 samples, 36 steps from a seed — in
//! path-samples per second. Prints the median-based ratio at the end.
//!
//! `cargo bench -p beatsim-kernels --bench recurrence`

use std::hint::black_box;
use std::time::Duration;

use beatsim_kernels::backend;
use beatsim_kernels::factored::{tiled_index, tiled_len};
use beatsim_kernels::oscillator::{Bank, advance_sum};
use beatsim_kernels::resonator::{self, ResonatorBank};
use criterion::{Criterion, Throughput};

const PATHS: usize = 11;
const PLAIN: usize = 4;
const SAMPLES: usize = 256;
const STEPS: usize = 36;

/// Tile forms: the first `PLAIN` vectors plain, the others shifted, in every
/// tile (`shifted[t·PATHS + v]`).
const SHIFTED: [bool; PATHS * SAMPLES / 8] = {
    let mut s = [false; PATHS * SAMPLES / 8];
    let mut i = 0;
    while i < s.len() {
        s[i] = i % PATHS >= PLAIN;
        i += 1;
    }
    s
};

/// Unit-magnitude state, step phasors and coefficients of `PATHS` tones
/// with step phases spread over the turn (the plain ones near ±π/2, the
/// shifted ones near 0 or π), planes in the order re, im, next re, next im,
/// phasor re, phasor im, coefficient.
fn inputs() -> [Vec<f32>; 7] {
    let n = tiled_len(PATHS, SAMPLES);
    let mut out = [0; 7].map(|_| vec![0.0_f32; n]);
    for v in 0..PATHS {
        let theta = if v < PLAIN {
            1.2 + 0.2 * v as f64
        } else {
            0.3 * (v - PLAIN) as f64 - 0.9
                + if v % 2 == 0 {
                    std::f64::consts::PI
                } else {
                    0.0
                }
        };
        for k in 0..SAMPLES {
            let i = tiled_index(PATHS, v, k);
            let t = theta + 1e-5 * k as f64;
            let phase = 0.37 * v as f64 + 0.01 * k as f64;
            out[0][i] = phase.cos() as f32;
            out[1][i] = phase.sin() as f32;
            out[2][i] = (phase + t).cos() as f32;
            out[3][i] = (phase + t).sin() as f32;
            out[4][i] = t.cos() as f32;
            out[5][i] = t.sin() as f32;
            out[6][i] = (2.0 * if v < PLAIN { t.cos() } else { t.sin() }) as f32;
        }
    }
    out
}

/// One of the kernels on the buffers.
type Kernel = fn(&mut Buffers);

struct Buffers {
    planes: [Vec<f32>; 7],
    sums_re: Vec<f32>,
    sums_im: Vec<f32>,
}

fn rotation(b: &mut Buffers) {
    let [re, im, _, _, wr, wi, _] = &mut b.planes;
    let bank = Bank {
        re,
        im,
        step_re: wr,
        step_im: wi,
        count: PATHS,
        samples: SAMPLES,
    };
    advance_sum(bank, None, None, &mut b.sums_re, &mut b.sums_im).expect("lengths");
}

fn resonators(b: &mut Buffers) {
    let [re, im, next_re, next_im, _, _, c] = &mut b.planes;
    let bank = ResonatorBank {
        re,
        im,
        next_re,
        next_im,
        coefficient: c,
        count: PATHS,
        samples: SAMPLES,
        shifted: &SHIFTED,
    };
    resonator::advance(
        bank,
        false,
        resonator::Successors::Held,
        None,
        None,
        &mut b.sums_re,
        &mut b.sums_im,
    )
    .expect("lengths");
}

/// Median seconds per call from a short manual re-measurement.
fn median_seconds(kernel: fn(&mut Buffers), b: &mut Buffers) -> f64 {
    let mut times = [0.0_f64; 201];
    for t in times.iter_mut() {
        let start = std::time::Instant::now();
        kernel(black_box(&mut *b));
        *t = start.elapsed().as_secs_f64();
    }
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() {
    // defaults first, so that command-line options override them
    let mut c = Criterion::default()
        .sample_size(30)
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    let m = beatsim_kernels::oscillator::sums_len(STEPS, SAMPLES);
    let fresh = || Buffers {
        planes: inputs(),
        sums_re: vec![0.0; m],
        sums_im: vec![0.0; m],
    };
    let kernels: [(&str, Kernel); 2] = [("rotation", rotation), ("resonator", resonators)];
    {
        let mut group = c.benchmark_group("recurrence_11x256x36");
        group.throughput(Throughput::Elements((PATHS * SAMPLES * STEPS) as u64));
        for (name, kernel) in kernels {
            let mut b = fresh();
            group.bench_function(name, |bench| bench.iter(|| kernel(black_box(&mut b))));
        }
        group.finish();
    }
    c.final_summary();

    let path_samples = (PATHS * SAMPLES * STEPS) as f64;
    let t_rotation = median_seconds(rotation, &mut fresh());
    let t_resonator = median_seconds(resonators, &mut fresh());
    println!(
        "active backend {}: rotation {:.3} ns, resonator {:.3} ns per path-sample, resonator/rotation = {:.2}",
        backend(),
        t_rotation / path_samples * 1e9,
        t_resonator / path_samples * 1e9,
        t_resonator / t_rotation
    );
}
