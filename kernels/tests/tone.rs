//! Quadratic-phase tone accumulation against an `f64` evaluation with exact
//! fractional reduction, each term of the documented error budget, and the
//! SIMD backend against the scalar one (bit for bit).

mod common;

use beatsim_kernels::backends::scalar;
use beatsim_kernels::{QuadraticTone, accumulate_tones, accumulate_tones_from, backend};
use common::{RefTone, SplitMix64, c64, centred, exact_phase, random_tone, tone_bound};
use num_complex::{Complex32, Complex64};

type Kernel = fn(&[QuadraticTone], u64, &mut [Complex32]);

/// The scalar backend and every SIMD backend this CPU runs.
fn backends() -> Vec<(&'static str, Kernel)> {
    let mut all: Vec<(&str, Kernel)> = vec![("scalar", scalar::accumulate_tones_from)];
    all.extend(simd_backends!(accumulate_tones_from));
    all
}
const ZERO: Complex32 = Complex32::new(0.0, 0.0);

fn kernels(tones: &[RefTone]) -> Vec<QuadraticTone> {
    tones.iter().map(RefTone::kernel).collect()
}

fn bits(z: &[Complex32]) -> Vec<(u32, u32)> {
    z.iter().map(|z| (z.re.to_bits(), z.im.to_bits())).collect()
}

/// Runs every backend and the public entry on a copy of `init`, asserts
/// they agree bit for bit, and returns the result.
fn run_all(tones: &[QuadraticTone], first: u64, init: &[Complex32]) -> Vec<Complex32> {
    let mut want = init.to_vec();
    scalar::accumulate_tones_from(tones, first, &mut want);
    for (name, kernel) in backends() {
        let mut simd = init.to_vec();
        kernel(tones, first, &mut simd);
        assert_eq!(bits(&want), bits(&simd), "{name} differs from scalar");
    }
    let mut public = init.to_vec();
    accumulate_tones_from(tones, first, &mut public);
    assert_eq!(bits(&want), bits(&public), "public entry differs");
    want
}

/// Asserts every sample is within the documented bound of the f64 reference;
/// returns the largest error / bound ratio seen.
fn check_against_reference(
    tones: &[RefTone],
    first: u64,
    init: &[Complex32],
    out: &[Complex32],
) -> f64 {
    let mut worst = 0.0_f64;
    for (i, (z, z0)) in out.iter().zip(init).enumerate() {
        let k = first + i as u64;
        let mut want = c64(*z0);
        for t in tones {
            want += t.value(k);
        }
        let err = (c64(*z) - want).norm();
        let bound = tone_bound(tones, k, c64(*z0));
        assert!(
            err <= bound,
            "k = {k}: |err| {err:e} > bound {bound:e} (got {z}, want {want})"
        );
        worst = worst.max(err / bound);
    }
    worst
}

#[test]
fn random_tones_within_bound_and_backends_identical() {
    let mut rng = SplitMix64(0x70e5_0001);
    let mut worst = 0.0_f64;
    for case in 0..60 {
        // up to 40 tones (more than one on-stack chunk of 16), odd lengths
        let n_tones = (rng.next_u64() % 41) as usize;
        let len = (rng.next_u64() % 300) as usize;
        let first = if case % 3 == 0 {
            0
        } else {
            rng.next_u64() % 5_000
        };
        let tones: Vec<RefTone> = (0..n_tones).map(|_| random_tone(&mut rng)).collect();
        let init: Vec<Complex32> = (0..len)
            .map(|_| Complex32::new(rng.range(-1.0, 1.0) as f32, rng.range(-1.0, 1.0) as f32))
            .collect();
        let out = run_all(&kernels(&tones), first, &init);
        worst = worst.max(check_against_reference(&tones, first, &init, &out));
    }
    println!("random tones: worst error / bound = {worst:.3}");
}

#[test]
fn recurrence_is_exact_over_a_million_samples() {
    // A unit tone into zeros gives exactly (cos, sin) of the top 32 bits of
    // phase_at(k): the recurrence reproduces the direct fixed-point
    // polynomial bit for bit, also from a start far into the record.
    let mut rng = SplitMix64(0x70e5_0002);
    for first in [0_u64, 1 << 40, u64::MAX - 500_000] {
        let t = random_tone(&mut rng);
        let tone = QuadraticTone::from_turns(t.p0, t.p1, t.p2, Complex32::new(1.0, 0.0));
        let out = run_all(&[tone], first, &vec![ZERO; 1_000_000]);
        for (i, z) in out.iter().enumerate() {
            let k = first.wrapping_add(i as u64);
            let (s, c) = scalar::sincos_turns_u32((tone.phase_at(k) >> 32) as u32);
            assert!(z.re == c && z.im == s, "first {first}, i {i}");
        }
    }
}

#[test]
fn quantisation_error_grows_as_documented() {
    // p2 sits exactly half a fixed-point unit off the grid, the worst case:
    // its quantisation error is 2⁻⁶⁵ turn and the phase error reaches
    // 2⁻⁶⁵·k² ≈ 2.7e-8 turn at k = 10⁶.
    let m = (1.0e-7 * 2.0_f64.powi(64)).round();
    let p2 = (m + 0.5) * 2.0_f64.powi(-64);
    let p1 = 0.123_456_789_012_345_6;
    let p0 = 12_345.678_901_234_5;
    let tone = QuadraticTone::from_turns(p0, p1, p2, Complex32::new(1.0, 0.0));
    let mut max_ratio = 0.0_f64;
    for k in (0..=1_000_000_u64).step_by(997).chain([1_000_000]) {
        let fixed = tone.phase_at(k) as f64 * 2.0_f64.powi(-64);
        let err = centred(fixed - exact_phase(p0, p1, p2, k)).abs();
        let kf = k as f64;
        let bound = 2.0_f64.powi(-65) * (1.0 + kf + kf * kf);
        assert!(err <= bound + 1e-15, "k = {k}: {err:e} > {bound:e}");
        if k >= 100_000 {
            max_ratio = max_ratio.max(err / bound);
        }
    }
    // the bound is attained (up to the small p0/p1 terms), not just respected
    assert!(max_ratio > 0.99, "max ratio {max_ratio}");
}

#[test]
fn million_sample_record_within_bound() {
    let mut rng = SplitMix64(0x70e5_0003);
    let mut tones: Vec<RefTone> = (0..3).map(|_| random_tone(&mut rng)).collect();
    // plus the worst-case quantised curvature of the previous test
    let m = (1.0e-7 * 2.0_f64.powi(64)).round();
    tones.push(RefTone {
        p0: -0.3,
        p1: 0.01,
        p2: (m + 0.5) * 2.0_f64.powi(-64),
        amp: Complex32::new(0.6, -0.8),
    });
    let n = 1_000_000;
    let init = vec![ZERO; n];
    let out = run_all(&kernels(&tones), 0, &init);
    let worst = check_against_reference(&tones, 0, &init, &out);
    println!("10^6 samples: worst error / bound = {worst:.3}");
}

#[test]
fn long_record_in_pieces_is_identical_to_one_call() {
    let mut rng = SplitMix64(0x70e5_0004);
    let tones: Vec<QuadraticTone> = (0..20).map(|_| random_tone(&mut rng).kernel()).collect();
    let n = 10_007;
    for (name, kernel) in backends() {
        let mut whole = vec![ZERO; n];
        kernel(&tones, 0, &mut whole);
        let mut pieces = vec![ZERO; n];
        let mut start = 0;
        while start < n {
            let len = ((rng.next_u64() % 700) as usize).min(n - start);
            kernel(&tones, start as u64, &mut pieces[start..start + len]);
            start += len;
        }
        assert_eq!(bits(&whole), bits(&pieces), "{name}");
    }
}

#[test]
fn phases_at_half_a_turn() {
    let a = Complex32::new(0.75, 0.5);
    for p0 in [
        0.5,
        -0.5,
        0.5 - 1e-12,
        -0.5 + 1e-12,
        0.5 - 2.0_f64.powi(-33),
        1.5,
        -2.5,
    ] {
        let tones = [RefTone {
            p0,
            p1: 0.0,
            p2: 0.0,
            amp: a,
        }];
        let init = vec![ZERO; 19];
        let out = run_all(&kernels(&tones), 0, &init);
        check_against_reference(&tones, 0, &init, &out);
        for z in &out {
            assert!((*z + a).norm() < 1e-6, "p0 = {p0}: {z}");
        }
    }
    // a rate of exactly 1/2 turn per sample alternates ±a exactly
    let tone = QuadraticTone::from_turns(0.0, -0.5, 0.0, Complex32::new(1.0, 0.0));
    let out = run_all(&[tone], 0, &[ZERO; 9]);
    for (k, z) in out.iter().enumerate() {
        let want = if k % 2 == 0 { 1.0 } else { -1.0 };
        assert!(z.re == want && z.im == 0.0, "k = {k}: {z}");
    }
}

#[test]
fn zero_tones_and_zero_length_are_no_ops() {
    let mut rng = SplitMix64(0x70e5_0005);
    let init: Vec<Complex32> = (0..37)
        .map(|_| Complex32::new(rng.range(-1.0, 1.0) as f32, f32::NAN))
        .collect();
    for (name, kernel) in backends() {
        let mut out = init.clone();
        kernel(&[], 12, &mut out);
        assert_eq!(bits(&out), bits(&init), "{name}");
        let tones = [random_tone(&mut rng).kernel(); 3];
        kernel(&tones, 5, &mut []);
    }
    let mut empty: [Complex32; 0] = [];
    accumulate_tones(&[], &mut empty);
}

#[test]
fn huge_and_tiny_amplitudes_stay_finite_and_accurate() {
    let mut rng = SplitMix64(0x70e5_0006);
    for scale in [1.0e-30_f32, 1.0e10] {
        let tones: Vec<RefTone> = (0..16)
            .map(|_| {
                let mut t = random_tone(&mut rng);
                t.amp *= scale;
                t
            })
            .collect();
        let init = vec![ZERO; 257];
        let out = run_all(&kernels(&tones), 3, &init);
        assert!(out.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
        check_against_reference(&tones, 3, &init, &out);
    }
}

#[test]
fn bin_centred_rates() {
    // p1 = m/N: within the bound everywhere, and the N-point DFT of the
    // record is N·a at bin m and zero elsewhere up to N times the bound.
    let n = 256_usize;
    let a = Complex32::new(0.3, -0.4);
    for m in [0_usize, 1, 17, 64, 128, 200, 255] {
        let tones = [RefTone {
            p0: 0.2,
            p1: m as f64 / n as f64,
            p2: 0.0,
            amp: a,
        }];
        let init = vec![ZERO; n];
        let out = run_all(&kernels(&tones), 0, &init);
        check_against_reference(&tones, 0, &init, &out);
        let sum_bound: f64 = (0..n as u64)
            .map(|k| tone_bound(&tones, k, Complex64::new(0.0, 0.0)))
            .sum();
        for bin in [m, (m + 1) % n, (m + n - 1) % n, (m + n / 2) % n] {
            let mut acc = Complex64::new(0.0, 0.0);
            for (k, z) in out.iter().enumerate() {
                let w = Complex64::from_polar(
                    1.0,
                    -core::f64::consts::TAU * (bin * k % n) as f64 / n as f64,
                );
                acc += c64(*z) * w;
            }
            let want = if bin == m {
                c64(a) * Complex64::from_polar(n as f64, core::f64::consts::TAU * 0.2)
            } else {
                Complex64::new(0.0, 0.0)
            };
            assert!((acc - want).norm() <= sum_bound, "m {m} bin {bin}: {acc}");
        }
    }
    // a rate of exactly 1/4 turn per sample is exactly periodic
    let tone = QuadraticTone::from_turns(0.1, 0.25, 0.0, a);
    let out = run_all(&[tone], 0, &[ZERO; 64]);
    for k in 4..64 {
        assert_eq!(bits(&out[k..k + 1]), bits(&out[k - 4..k - 3]), "k = {k}");
    }
}

#[test]
fn nan_amplitude_touches_only_its_samples() {
    let good = random_tone(&mut SplitMix64(0x70e5_0007)).kernel();
    let bad = QuadraticTone::from_turns(0.0, 0.1, 0.0, Complex32::new(f32::NAN, 0.0));
    let mut out = vec![ZERO; 20];
    run_all(&[good], 0, &out);
    let (left, right) = out.split_at_mut(10);
    accumulate_tones_from(&[good], 0, left);
    accumulate_tones_from(&[good, bad], 10, right);
    assert!(
        out[..10]
            .iter()
            .all(|z| z.re.is_finite() && z.im.is_finite())
    );
    assert!(out[10..].iter().all(|z| z.re.is_nan() && z.im.is_nan()));
}

/// The name follows the feature and, on x86-64, the CPU as `std` detects
/// it (a check of the crate's own `CPUID` detection).
#[test]
fn backend_name_follows_the_feature_and_the_cpu() {
    println!("backend: {}", backend());
    if cfg!(feature = "scalar") {
        assert_eq!(backend(), "scalar");
        return;
    }
    #[cfg(target_arch = "x86_64")]
    {
        let avx2_fma =
            std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
        assert_eq!(beatsim_kernels::backends::avx2::supported(), avx2_fma);
        if avx2_fma {
            assert_eq!(backend(), "x86-avx2-fma");
        } else {
            assert!(backend().starts_with("x86-"), "{}", backend());
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    assert!(
        ["aarch64-", "wasm-", "x86-", "scalar"]
            .iter()
            .any(|p| backend().starts_with(p))
    );
}

#[test]
fn phase_truncation_and_residual_rounding_within_budget() {
    // Top-32-bit truncation (≤ 2⁻³² turn) plus f32 rounding of the residual
    // (≤ 2⁻²⁸ turn) plus the sincos bound, against the exact u64 phase.
    let bound =
        core::f64::consts::TAU * (2.0_f64.powi(-32) + 2.0_f64.powi(-28)) + common::SINCOS_BOUND;
    let mut rng = SplitMix64(0x70e5_0008);
    let mut worst = 0.0_f64;
    for i in 0..2_000_000_u64 {
        // random phases, plus phases just below each octant boundary
        let phase = if i % 2 == 0 {
            rng.next_u64()
        } else {
            ((i % 16) << 60).wrapping_sub(rng.next_u64() >> 40)
        };
        let (s, c) = scalar::sincos_turns_u32((phase >> 32) as u32);
        let a = core::f64::consts::TAU * (phase as f64 * 2.0_f64.powi(-64));
        let err = (s as f64 - a.sin()).abs().max((c as f64 - a.cos()).abs());
        assert!(err <= bound, "phase {phase:#x}: {err:e} > {bound:e}");
        worst = worst.max(err);
    }
    println!("sincos of 64-bit phases: max |err| {worst:.3e} (bound {bound:.3e})");
}
