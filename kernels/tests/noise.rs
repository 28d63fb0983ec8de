//! The complex Gaussian transform: distribution, exactness of its pieces,
//! and SIMD against scalar bit for bit.

use beatsim_kernels::KernelError;
use beatsim_kernels::backends::{portable, scalar};
use beatsim_kernels::noise::add_complex_gaussian;
use num_complex::Complex32;

/// splitmix64 words for the tests.
fn words(n: usize, seed: u64) -> Vec<u32> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            (z ^ (z >> 31)) as u32
        })
        .collect()
}

#[test]
fn simd_is_bit_identical_to_scalar_including_tails_and_extremes() {
    let mut bits = words(2 * 1003, 1);
    // Extreme words: smallest and largest u, phases at quadrant boundaries.
    bits[..8].copy_from_slice(&[
        0,
        0,
        u32::MAX,
        u32::MAX,
        0xff,
        0x4000_0000,
        0xffff_ff00,
        0xc000_0000,
    ]);
    for n in [0usize, 1, 7, 8, 9, 1003] {
        let (mut a, mut b) = (
            vec![Complex32::new(0.5, -0.5); n],
            vec![Complex32::new(0.5, -0.5); n],
        );
        scalar::noise::add_complex_gaussian(&bits[..2 * n], 3.0, &mut a);
        portable::noise::add_complex_gaussian(&bits[..2 * n], 3.0, &mut b);
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(
                (x.re.to_bits(), x.im.to_bits()),
                (y.re.to_bits(), y.im.to_bits())
            );
        }
    }
}

#[test]
fn every_sample_matches_the_f64_transform() {
    // z = σ√(−ln u)·e^{j2πh/2³²} in f64 against the f32 kernel: the radius is
    // exact to a few ulp, the phasor to the sincos bound (8e-8).
    let bits = words(2 * 4096, 9);
    let mut out = vec![Complex32::new(0.0, 0.0); 4096];
    add_complex_gaussian(&bits, 1.0, &mut out).unwrap();
    for (z, w) in out.iter().zip(bits.chunks_exact(2)) {
        let u = ((w[0] >> 9) as f64 + 0.5) / 8_388_608.0;
        let r = (-u.ln()).sqrt();
        let phase = std::f64::consts::TAU * w[1] as f64 / 4_294_967_296.0;
        let (re, im) = (r * phase.cos(), r * phase.sin());
        let err = ((z.re as f64 - re).powi(2) + (z.im as f64 - im).powi(2)).sqrt();
        assert!(err <= 4.2 * (1e-6 * r + 8e-8 * r), "{err} at r = {r}");
    }
}

#[test]
fn power_and_its_distribution_match_a_circular_gaussian() {
    // 10⁶ samples of CN(0, σ²) with σ = 2: E|z|² = 4 (rel. sd 1/√N = 0.1 %),
    // E[Re²] = E[Im²] = 2, E[Re·Im] = 0, and |z|²/σ² exponential: the
    // fraction above 1, 3 and 9 is e^{−1}, e^{−3}, e^{−9} within 5 binomial σ.
    const N: usize = 1_000_000;
    let bits = words(2 * N, 42);
    let mut z = vec![Complex32::new(0.0, 0.0); N];
    add_complex_gaussian(&bits, 2.0, &mut z).unwrap();
    let n = N as f64;
    let p: f64 = z.iter().map(|v| v.norm_sqr() as f64).sum::<f64>() / n;
    assert!((p / 4.0 - 1.0).abs() < 5.0 / n.sqrt(), "{p}");
    let re2: f64 = z.iter().map(|v| (v.re as f64).powi(2)).sum::<f64>() / n;
    assert!((re2 / 2.0 - 1.0).abs() < 5.0 * (2.0 / n).sqrt(), "{re2}");
    let cross: f64 = z.iter().map(|v| v.re as f64 * v.im as f64).sum::<f64>() / n;
    assert!(cross.abs() < 5.0 * 2.0 / n.sqrt(), "{cross}");
    for t in [1.0f64, 3.0, 9.0] {
        let frac = z.iter().filter(|v| v.norm_sqr() as f64 / 4.0 > t).count() as f64 / n;
        let q = (-t).exp();
        assert!(
            (frac - q).abs() < 5.0 * (q * (1.0 - q) / n).sqrt(),
            "tail {t}: {frac} vs {q}"
        );
    }
}

#[test]
fn bad_inputs_are_errors() {
    let mut out = [Complex32::new(0.0, 0.0); 2];
    assert_eq!(
        add_complex_gaussian(&[0; 3], 1.0, &mut out),
        Err(KernelError::LengthMismatch {
            expected: 4,
            actual: 3
        })
    );
    assert!(add_complex_gaussian(&[0; 4], f32::NAN, &mut out).is_err());
}
