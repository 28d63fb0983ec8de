//! Thermal noise: power k·T₀·F·fs per sample, determinism, and virtual
//! channels sharing their receiver's noise.

mod common;

use beatsim::constants::BOLTZMANN_J_PER_K;
use beatsim::mimo::decode;
use beatsim::noise::add_thermal_noise;
use beatsim::{Complex, MimoScheme, TdmCompensation};
use common::small_radar;

fn noise_cube(
    scheme: MimoScheme,
    seed: u64,
    frame: u64,
) -> (beatsim::RadarConfig, Vec<Complex<f64>>) {
    let cfg = small_radar(256, 64, 2, 4, scheme);
    let mut raw = vec![Complex::new(0.0, 0.0); cfg.raw_shape().len()];
    add_thermal_noise(&cfg, seed, frame, &mut raw).unwrap();
    (cfg, raw)
}

fn mean_power(x: &[Complex<f64>]) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>() / x.len() as f64
}

#[test]
fn noise_power_is_k_t0_f_fs_times_load() {
    let (cfg, raw) = noise_cube(MimoScheme::Tdm, 5, 0);
    let fe = cfg.front_end();
    let fs = cfg.waveform().sample_rate_hz();
    // 12 dB noise figure, 290 K, 50 Ω, 0 dB gain (FrontEndSpec::default()).
    let expect = BOLTZMANN_J_PER_K * 290.0 * 10f64.powf(1.2) * fs * 50.0;
    assert!((fe.noise_variance_v2(fs) / expect - 1.0).abs() < 1e-12);
    // 65 536 complex samples: relative standard deviation of the power
    // estimate 1/√N = 0.39 %; allow 5σ.
    let n = raw.len() as f64;
    let measured = mean_power(&raw);
    assert!(
        (measured / expect - 1.0).abs() < 5.0 / n.sqrt(),
        "{measured} vs {expect}"
    );
    // I and Q each carry half: E[re²] = E[im²] = σ²/2 within 5σ (rel. sd √(2/N)).
    let re = raw.iter().map(|v| v.re * v.re).sum::<f64>() / n;
    assert!((re / (expect / 2.0) - 1.0).abs() < 5.0 * (2.0 / n).sqrt());
}

#[test]
fn same_seed_and_frame_are_bit_identical_and_frames_differ() {
    let (_, a) = noise_cube(MimoScheme::Tdm, 9, 2);
    let (_, b) = noise_cube(MimoScheme::Tdm, 9, 2);
    let (_, c) = noise_cube(MimoScheme::Tdm, 9, 3);
    let (_, d) = noise_cube(MimoScheme::Tdm, 10, 2);
    assert!(
        a.iter()
            .zip(&b)
            .all(|(x, y)| x.re.to_bits() == y.re.to_bits() && x.im.to_bits() == y.im.to_bits())
    );
    assert_ne!(a, c);
    assert_ne!(a, d);
}

#[test]
fn bpm_virtual_channels_share_their_receivers_noise() {
    let (cfg, raw) = noise_cube(MimoScheme::Bpm, 3, 0);
    let w = cfg.waveform();
    let vs = cfg.virtual_shape();
    let rs = cfg.raw_shape();
    let mut virt = vec![Complex::new(0.0, 0.0); vs.len()];
    decode(
        cfg.mimo(),
        2,
        4,
        w.chirps_per_frame(),
        w.samples_per_chirp(),
        &raw,
        &mut virt,
        TdmCompensation::None,
        w.wavelength_m(),
        w.chirp_interval_s(),
    )
    .unwrap();
    // Both decoded channels of receiver n come from that receiver's samples:
    // z₀ + z₁ = y[2l̃] and z₀ − z₁ = y[2l̃ + 1] (inverse of S1 eqs 32–33).
    for lv in 0..vs.chirps {
        for n in 0..4 {
            for s in 0..vs.samples {
                let z0 = virt[vs.index(lv, n, s)];
                let z1 = virt[vs.index(lv, 4 + n, s)];
                assert!((z0 + z1 - raw[rs.index(2 * lv, n, s)]).norm() < 1e-18);
                assert!((z0 - z1 - raw[rs.index(2 * lv + 1, n, s)]).norm() < 1e-18);
            }
        }
    }
    // Decoding averages M = 2 chirps: the virtual noise power is σ²/2, and
    // the two channels of one receiver are uncorrelated.
    let sigma2 = cfg.front_end().noise_variance_v2(w.sample_rate_hz());
    let n = virt.len() as f64;
    assert!((mean_power(&virt) / (sigma2 / 2.0) - 1.0).abs() < 5.0 / n.sqrt());
    let mut cross = Complex::new(0.0, 0.0);
    for lv in 0..vs.chirps {
        for s in 0..vs.samples {
            cross += virt[vs.index(lv, 0, s)] * virt[vs.index(lv, 4, s)].conj();
        }
    }
    let count = (vs.chirps * vs.samples) as f64;
    // |mean of products| has standard deviation ≈ (σ²/2)/√count.
    assert!(cross.norm() / count < 5.0 * (sigma2 / 2.0) / count.sqrt());
}

#[test]
fn tdm_virtual_noise_keeps_the_receiver_noise_power() {
    let (cfg, raw) = noise_cube(MimoScheme::Tdm, 4, 0);
    let w = cfg.waveform();
    let mut virt = vec![Complex::new(0.0, 0.0); cfg.virtual_shape().len()];
    decode(
        cfg.mimo(),
        2,
        4,
        w.chirps_per_frame(),
        w.samples_per_chirp(),
        &raw,
        &mut virt,
        TdmCompensation::None,
        w.wavelength_m(),
        w.chirp_interval_s(),
    )
    .unwrap();
    // TDM only re-orders the chirps: the same samples, the same power.
    assert!((mean_power(&virt) / mean_power(&raw) - 1.0).abs() < 1e-12);
}

#[test]
fn noise_rejects_a_wrong_cube_size() {
    let cfg = small_radar(16, 4, 1, 1, MimoScheme::Tdm);
    let mut raw = vec![Complex::new(0.0, 0.0); 3];
    assert!(matches!(
        add_thermal_noise(&cfg, 0, 0, &mut raw),
        Err(beatsim::Error::BufferSize { .. })
    ));
}

#[test]
fn f32_noise_power_matches_and_is_deterministic() {
    use beatsim::noise::add_thermal_noise_f32;
    use num_complex::Complex32;
    let cfg = small_radar(256, 64, 2, 4, MimoScheme::Tdm);
    let mut a = vec![Complex32::new(0.0, 0.0); cfg.raw_shape().len()];
    let mut b = a.clone();
    add_thermal_noise_f32(&cfg, 5, 1, &mut a).unwrap();
    add_thermal_noise_f32(&cfg, 5, 1, &mut b).unwrap();
    assert_eq!(a, b);
    let sigma2 = cfg
        .front_end()
        .noise_variance_v2(cfg.waveform().sample_rate_hz());
    let n = a.len() as f64;
    let p = a.iter().map(|v| v.norm_sqr() as f64).sum::<f64>() / n;
    assert!((p / sigma2 - 1.0).abs() < 5.0 / n.sqrt(), "{p} vs {sigma2}");
    let mut wrong = vec![Complex32::new(0.0, 0.0); 3];
    assert!(add_thermal_noise_f32(&cfg, 0, 0, &mut wrong).is_err());
}
