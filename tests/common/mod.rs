//! Shared helpers for the integration tests: small radar configurations and
//! a slow, obviously-right DFT.
#![allow(dead_code)]

use beatsim::{
    AntennaArray, Complex, FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Sweep, Waveform,
    WaveformSpec, constants::SPEED_OF_LIGHT_MPS,
};

/// A small 77 GHz radar: `samples` samples at 10 MHz, 30 MHz/µs, `chirps`
/// chirps every 40 µs, `num_tx` × `num_rx` ULA, the given MIMO scheme.
pub fn small_radar(
    samples: usize,
    chirps: usize,
    num_tx: usize,
    num_rx: usize,
    mimo: MimoScheme,
) -> RadarConfig {
    small_radar_every(samples, chirps, num_tx, num_rx, mimo, 40e-6)
}

/// [`small_radar`] with chirps every `chirp_interval_s` (≥ 30 µs).
pub fn small_radar_every(
    samples: usize,
    chirps: usize,
    num_tx: usize,
    num_rx: usize,
    mimo: MimoScheme,
    chirp_interval_s: f64,
) -> RadarConfig {
    let spec = WaveformSpec {
        start_frequency_hz: 77e9,
        sweep: Sweep::Slope { hz_per_s: 30e12 },
        chirp_duration_s: 30e-6,
        chirp_interval_s,
        adc_start_delay_s: 4e-6,
        sample_rate_hz: 10e6,
        samples_per_chirp: samples,
        chirps_per_frame: chirps,
        frame_period_s: 40e-3,
        wave_speed_mps: SPEED_OF_LIGHT_MPS,
    };
    let w = Waveform::new(spec).expect("valid waveform");
    let a = AntennaArray::ula(num_tx, num_rx, w.wavelength_m()).expect("valid array");
    let fe = FrontEnd::new(FrontEndSpec::default()).expect("valid front end");
    RadarConfig::new(w, a, mimo, fe).expect("valid config")
}

/// Naive DFT `X[k] = Σ_n x[n]·e^{−j2πkn/N}` in f64.
pub fn dft(x: &[Complex<f64>]) -> Vec<Complex<f64>> {
    let n = x.len();
    (0..n)
        .map(|k| {
            x.iter()
                .enumerate()
                .map(|(i, v)| {
                    let turns = ((k * i) % n) as f64 / n as f64;
                    let (s, c) = (std::f64::consts::TAU * turns).sin_cos();
                    v * Complex::new(c, -s)
                })
                .sum()
        })
        .collect()
}

/// Index of the largest magnitude.
pub fn argmax(x: &[Complex<f64>]) -> usize {
    let mut best = 0;
    for (i, v) in x.iter().enumerate() {
        if v.norm() > x[best].norm() {
            best = i;
        }
    }
    best
}

/// Circular distance between bin indices on an N-bin axis.
pub fn bin_distance(a: usize, b: usize, n: usize) -> usize {
    let d = a.abs_diff(b) % n;
    d.min(n - d)
}

/// Largest |a − b| over two equal-length slices.
pub fn max_abs_diff(a: &[Complex<f64>], b: &[Complex<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max)
}

/// The virtual cube `[chirp][channel][sample]` of an f32 raw cube, decoded
/// without TDM motion compensation.
pub fn decode_virtual_f32(cfg: &RadarConfig, raw: &[Complex<f32>]) -> Vec<Complex<f32>> {
    let (a, w) = (cfg.array(), cfg.waveform());
    let mut virt = vec![Complex::new(0.0_f32, 0.0); cfg.virtual_shape().len()];
    beatsim::mimo::decode(
        cfg.mimo(),
        a.num_tx(),
        a.num_rx(),
        w.chirps_per_frame(),
        w.samples_per_chirp(),
        raw,
        &mut virt,
        beatsim::mimo::TdmCompensation::None,
        w.wavelength_m(),
        w.chirp_interval_s(),
    )
    .unwrap();
    virt
}

/// Where a target's energy sits in a range-Doppler map: the beat frequency
/// carries the Doppler shift (range–Doppler coupling,
/// `f_b = 2μR/c + 2v f_c/c`) and the range at mid-frame; the slow-time
/// frequency is `2v f_c/c` while the velocity axis uses λ₀. Returns the
/// apparent range (m) and the apparent velocity before aliasing (m/s).
pub fn apparent_position(cfg: &RadarConfig, range_m: f64, rate_mps: f64) -> (f64, f64) {
    let w = cfg.waveform();
    let fc = w.centre_frequency_hz();
    let mid_frame_s = 0.5 * cfg.last_chirp_start_s();
    let r = range_m + rate_mps * (fc / w.slope_hz_per_s() + mid_frame_s);
    (r, rate_mps * fc / w.start_frequency_hz())
}
