//! Tone accumulation throughput: 16 tones × 256 samples × 1024 rows, the
//! scalar, `wide` and (where the CPU has AVX2 and FMA) AVX2 backends and the
//! public entry (the backend chosen at run time) in the same run, in
//! path-samples per second (tones × samples). Prints the median-based
//! speed-ups at the end.
//!
//! `cargo bench -p beatsim-kernels --bench tone`

use std::hint::black_box;
use std::time::Duration;

use beatsim_kernels::backends::{portable, scalar};
use beatsim_kernels::{QuadraticTone, accumulate_tones_from, backend};
use criterion::{Criterion, Throughput};
use num_complex::Complex32;

const TONES: usize = 16;
const SAMPLES: usize = 256;
const ROWS: usize = 1024;

type Kernel = fn(&[QuadraticTone], u64, &mut [Complex32]);

/// Deterministic, plausible beat tones: rates across the band, small chirp
/// curvature, amplitudes spread over 40 dB.
fn tones() -> [QuadraticTone; TONES] {
    core::array::from_fn(|i| {
        let f = i as f64;
        QuadraticTone::from_turns(
            0.137 * f + 1.3e5,
            0.003 + 0.029 * f,
            1.0e-7 * (f - 7.5),
            Complex32::new((1.0 / (1.0 + f)) as f32, (0.5 / (2.0 + f)) as f32),
        )
    })
}

/// One frame: each row is a chirp of `SAMPLES` samples into its own buffer.
fn frame(kernel: Kernel, tones: &[QuadraticTone], buf: &mut [Complex32]) {
    for row in buf.chunks_exact_mut(SAMPLES) {
        kernel(tones, 0, row);
    }
}

/// Median time per frame in seconds, from a short manual re-measurement
/// (criterion does not hand its estimates back to the bench code).
fn median_frame_seconds(kernel: Kernel, tones: &[QuadraticTone], buf: &mut [Complex32]) -> f64 {
    let mut times = [0.0_f64; 21];
    for t in times.iter_mut() {
        let start = std::time::Instant::now();
        frame(kernel, black_box(tones), black_box(&mut *buf));
        *t = start.elapsed().as_secs_f64();
    }
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() {
    // defaults first, so that command-line options override them
    let mut c = Criterion::default()
        .sample_size(30)
        .measurement_time(Duration::from_secs(5))
        .configure_from_args();
    let tones = tones();
    let mut buf = vec![Complex32::new(0.0, 0.0); SAMPLES * ROWS];
    let mut backends: Vec<(&str, Kernel)> = vec![
        ("scalar", scalar::accumulate_tones_from),
        ("wide", portable::accumulate_tones_from),
    ];
    #[cfg(target_arch = "x86_64")]
    if beatsim_kernels::backends::avx2::supported() {
        backends.push((
            "avx2",
            beatsim_kernels::backends::avx2::accumulate_tones_from,
        ));
    }
    backends.push(("public", accumulate_tones_from));
    {
        let mut group = c.benchmark_group("tone_16x256x1024");
        group.throughput(Throughput::Elements((TONES * SAMPLES * ROWS) as u64));
        for &(name, kernel) in &backends {
            group.bench_function(name, |b| {
                b.iter(|| frame(kernel, black_box(&tones), black_box(&mut buf)))
            });
        }
        group.finish();
    }
    c.final_summary();

    let path_samples = (TONES * SAMPLES * ROWS) as f64;
    let t_scalar = median_frame_seconds(scalar::accumulate_tones_from, &tones, &mut buf);
    println!(
        "active backend {}: scalar {:.1} Mpath-samples/s",
        backend(),
        path_samples / t_scalar / 1e6
    );
    for &(name, kernel) in &backends[1..] {
        let t = median_frame_seconds(kernel, &tones, &mut buf);
        println!(
            "{name} {:.1} Mpath-samples/s, {name}/scalar = {:.2}x",
            path_samples / t / 1e6,
            t_scalar / t
        );
    }
}
