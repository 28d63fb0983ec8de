//! `sincos_turns`: accuracy against `f64`, special values, and the SIMD
//! backend against the scalar one (bit for bit).

mod common;

use beatsim_kernels::backends::scalar;
use beatsim_kernels::{KernelError, sincos_turns, sincos_turns_fixed_slice, sincos_turns_slice};
use common::{SINCOS_BOUND, SplitMix64, centred};

type SliceKernel = fn(&[f32], &mut [f32], &mut [f32]);
type FixedKernel = fn(&[u32], &mut [f32], &mut [f32]);
/// A slice kernel over inputs of type `T`, by backend name.
type Named<T> = (&'static str, fn(&[T], &mut [f32], &mut [f32]));

/// `(name, sin, cos)` of every SIMD backend's slice kernel on `x`.
fn simd_outputs<T>(kernels: Vec<Named<T>>, x: &[T]) -> Vec<(&'static str, Vec<f32>, Vec<f32>)> {
    kernels
        .into_iter()
        .map(|(name, kernel)| {
            let (mut s, mut c) = (vec![0.0_f32; x.len()], vec![0.0_f32; x.len()]);
            kernel(x, &mut s, &mut c);
            (name, s, c)
        })
        .collect()
}

/// Arguments: an even grid, random values, every f32 near each octant
/// boundary in [−1/2, 1/2], every f32 in [15/128, 1/8], and tiny values.
fn dense_points() -> Vec<f32> {
    let mut pts = Vec::new();
    let n = 1 << 22;
    for i in 0..=n {
        pts.push(-0.5 + i as f32 / n as f32);
    }
    let mut rng = SplitMix64(0x5eed_0001);
    for _ in 0..(1 << 21) {
        pts.push(rng.range(-0.5, 0.5) as f32);
    }
    for b in [0.125_f32, 0.25, 0.375, 0.5] {
        for sign in [1.0_f32, -1.0] {
            let centre = (sign * b).to_bits() as i64;
            for d in -4096..=4096_i64 {
                let x = f32::from_bits((centre + d) as u32);
                if x.abs() <= 0.5 {
                    pts.push(x);
                }
            }
        }
    }
    // every f32 in the top binade of the reduced interval, [15/128, 1/8]
    // (where the polynomial errors peak), of both signs
    for b in 0x3df0_0000_u32..=0x3e00_0000 {
        let x = f32::from_bits(b);
        pts.push(x);
        pts.push(-x);
    }
    for e in [1e-38_f32, 1e-30, 1e-10, 1e-7, 1e-5] {
        pts.push(e);
        pts.push(-e);
    }
    pts
}

/// Max |error| of (sin, cos) against f64 over `pts`, computed by the scalar
/// function, after checking every SIMD backend and the public slice path
/// agree with it bit for bit.
fn max_errors(pts: &[f32]) -> (f64, f64) {
    let kernels: Vec<(_, SliceKernel)> = simd_backends!(sincos_turns_slice);
    let simd = simd_outputs(kernels, pts);
    let mut s_pub = vec![0.0_f32; pts.len()];
    let mut c_pub = vec![0.0_f32; pts.len()];
    sincos_turns_slice(pts, &mut s_pub, &mut c_pub).unwrap();
    let (mut es, mut ec) = (0.0_f64, 0.0_f64);
    for (i, &x) in pts.iter().enumerate() {
        let (s, c) = scalar::sincos_turns(x);
        for (name, s_simd, c_simd) in &simd {
            assert_eq!(s.to_bits(), s_simd[i].to_bits(), "sin {name} x={x:e}");
            assert_eq!(c.to_bits(), c_simd[i].to_bits(), "cos {name} x={x:e}");
        }
        assert_eq!(s.to_bits(), s_pub[i].to_bits(), "sin public x={x:e}");
        assert_eq!(c.to_bits(), c_pub[i].to_bits(), "cos public x={x:e}");
        let a = core::f64::consts::TAU * centred(x as f64);
        es = es.max((s as f64 - a.sin()).abs());
        ec = ec.max((c as f64 - a.cos()).abs());
    }
    (es, ec)
}

#[test]
fn sincos_error_dense() {
    let pts = dense_points();
    let (es, ec) = max_errors(&pts);
    println!(
        "sincos_turns over {} points: max |err| sin {es:.3e}, cos {ec:.3e}",
        pts.len()
    );
    assert!(es <= SINCOS_BOUND, "sin error {es:e}");
    assert!(ec <= SINCOS_BOUND, "cos error {ec:e}");
}

#[test]
fn sincos_error_outside_half_turn() {
    // The reduction is exact, so the bound holds as a function of the f32
    // value for any finite argument.
    let mut rng = SplitMix64(0x5eed_0002);
    let mut pts = Vec::new();
    for scale in [1.0, 10.0, 1.0e3, 1.0e5, 4.0e6, 1.0e7] {
        for _ in 0..50_000 {
            pts.push(rng.range(-scale, scale) as f32);
        }
    }
    let (es, ec) = max_errors(&pts);
    assert!(es <= SINCOS_BOUND && ec <= SINCOS_BOUND, "{es:e} {ec:e}");
}

#[test]
fn exact_values_at_quarter_turns_and_integers() {
    assert_eq!(sincos_turns(0.0), (0.0, 1.0));
    assert_eq!(sincos_turns(-0.0).0.to_bits(), (-0.0_f32).to_bits());
    assert_eq!(sincos_turns(3.0), (0.0, 1.0));
    assert_eq!(sincos_turns(-7.0), (0.0, 1.0));
    for (x, want_s, want_c) in [
        (0.25_f32, 1.0_f32, 0.0_f32),
        (-0.25, -1.0, 0.0),
        (0.5, 0.0, -1.0),
        (-0.5, 0.0, -1.0),
        (2.75, -1.0, 0.0),
        (4_194_304.5, 0.0, -1.0), // 2^22 + 1/2: ulp is 1/2 there
    ] {
        let (s, c) = sincos_turns(x);
        assert_eq!((s, c), (want_s, want_c), "x = {x}"); // ±0 compare equal
    }
    // Every |x| >= 2^23 is an integer.
    for x in [
        8_388_608.0_f32,
        8_388_609.0,
        -1.0e20,
        1.0e30,
        f32::MAX,
        f32::MIN,
    ] {
        assert_eq!(sincos_turns(x), (0.0, 1.0), "x = {x:e}");
    }
}

#[test]
fn nan_and_infinity_give_nan() {
    let inputs = [f32::NAN, -f32::NAN, f32::INFINITY, f32::NEG_INFINITY];
    for x in inputs {
        let (s, c) = sincos_turns(x);
        assert!(s.is_nan() && c.is_nan(), "x = {x}");
    }
    let (mut s, mut c) = ([0.0_f32; 9], [0.0_f32; 9]);
    let mut xs = [0.1_f32; 9];
    xs[..4].copy_from_slice(&inputs);
    let kernels: Vec<(_, SliceKernel)> = simd_backends!(sincos_turns_slice);
    for (name, kernel) in kernels {
        kernel(&xs, &mut s, &mut c);
        for i in 0..9 {
            assert_eq!(s[i].is_nan() && c[i].is_nan(), i < 4, "{name} lane {i}");
        }
    }
}

#[test]
fn odd_sine_and_even_cosine_bit_for_bit() {
    let mut rng = SplitMix64(0x5eed_0003);
    for _ in 0..100_000 {
        let x = rng.range(-3.0, 3.0) as f32;
        let (s, c) = sincos_turns(x);
        let (sn, cn) = sincos_turns(-x);
        assert_eq!((-s).to_bits(), sn.to_bits(), "x = {x:e}");
        assert_eq!(c.to_bits(), cn.to_bits(), "x = {x:e}");
    }
}

#[test]
fn slice_tails_match_scalar_for_every_length() {
    let mut rng = SplitMix64(0x5eed_0004);
    for len in 0..=35 {
        let x: Vec<f32> = (0..len).map(|_| rng.range(-2.0, 2.0) as f32).collect();
        let mut s = vec![f32::NAN; len];
        let mut c = vec![f32::NAN; len];
        sincos_turns_slice(&x, &mut s, &mut c).unwrap();
        for i in 0..len {
            let (ws, wc) = scalar::sincos_turns(x[i]);
            assert_eq!(
                (s[i].to_bits(), c[i].to_bits()),
                (ws.to_bits(), wc.to_bits())
            );
        }
    }
}

#[test]
fn slice_length_mismatch_is_an_error_and_writes_nothing() {
    let x = [0.1_f32; 5];
    let mut s = [7.0_f32; 4];
    let mut c = [7.0_f32; 5];
    assert_eq!(
        sincos_turns_slice(&x, &mut s, &mut c),
        Err(KernelError::LengthMismatch {
            expected: 5,
            actual: 4
        })
    );
    let mut s5 = [7.0_f32; 5];
    let mut c6 = [7.0_f32; 6];
    assert_eq!(
        sincos_turns_slice(&x, &mut s5, &mut c6),
        Err(KernelError::LengthMismatch {
            expected: 5,
            actual: 6
        })
    );
    assert!(s.iter().chain(&c).chain(&s5).chain(&c6).all(|&v| v == 7.0));
    assert_eq!(sincos_turns_slice(&[], &mut [], &mut []), Ok(()));
}

#[test]
fn fixed_point_entry_matches_float_entry_on_exact_turns() {
    // h · 2⁻³² is exact in f32 when h has at most 24 significant bits; both
    // entry points then see the same reduced argument.
    let mut rng = SplitMix64(0x5eed_0005);
    for _ in 0..100_000 {
        let h = (rng.next_u64() as u32) & 0xffff_ff00;
        let x = (h as i32) as f32 * (1.0 / 4_294_967_296.0);
        let a = scalar::sincos_turns_u32(h);
        let b = scalar::sincos_turns(x);
        assert_eq!(a, b, "h = {h:#x}");
    }
}

#[test]
fn fixed_point_slice_matches_scalar_bit_for_bit() {
    // Octant and quadrant boundaries (±few units), the extremes, then random
    // words; odd lengths exercise the SIMD remainder.
    let mut h: Vec<u32> = Vec::new();
    for q in 0..8_u32 {
        let centre = q.wrapping_mul(1 << 29);
        for d in -3_i32..=3 {
            h.push(centre.wrapping_add(d as u32));
        }
    }
    h.extend([u32::MAX, 0x7fff_ffff, 0x8000_0000]);
    let mut rng = SplitMix64(0x5eed_0006);
    h.extend((0..10_001).map(|_| rng.next_u64() as u32));
    for len in [0, 1, 7, 8, 9, h.len()] {
        let x = &h[..len];
        let kernels: Vec<(_, FixedKernel)> = simd_backends!(sincos_turns_fixed_slice);
        let simd = simd_outputs(kernels, x);
        let (mut s_pub, mut c_pub) = (vec![0.0_f32; len], vec![0.0_f32; len]);
        sincos_turns_fixed_slice(x, &mut s_pub, &mut c_pub).unwrap();
        let mut worst = 0.0_f64;
        for (i, &v) in x.iter().enumerate() {
            let (s, c) = scalar::sincos_turns_u32(v);
            for (name, s_simd, c_simd) in &simd {
                assert_eq!(s.to_bits(), s_simd[i].to_bits(), "sin {name} h={v:#x}");
                assert_eq!(c.to_bits(), c_simd[i].to_bits(), "cos {name} h={v:#x}");
            }
            assert_eq!((s, c), (s_pub[i], c_pub[i]), "public h={v:#x}");
            let a = core::f64::consts::TAU * (v as i32) as f64 / 4_294_967_296.0;
            worst = worst.max((s as f64 - a.sin()).abs().max((c as f64 - a.cos()).abs()));
        }
        assert!(worst <= SINCOS_BOUND, "max |err| {worst:e}");
    }
    assert_eq!(
        sincos_turns_fixed_slice(&[0, 1], &mut [0.0; 1], &mut [0.0; 2]),
        Err(KernelError::LengthMismatch {
            expected: 2,
            actual: 1
        })
    );
}

/// The nearest 2⁻³² turn modulo one turn, from the exact rational value of
/// `turns` (i128 arithmetic on its mantissa and exponent; ties to even).
fn fixed32_reference(turns: f64) -> u32 {
    let bits = turns.to_bits();
    let negative = bits >> 63 == 1;
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let mantissa = if exponent == 0 {
        (bits & ((1 << 52) - 1)) as i128
    } else {
        ((bits & ((1 << 52) - 1)) | (1 << 52)) as i128
    };
    // turns · 2³² = mantissa · 2^(e − 1075 + 32).
    let shift = exponent.max(1) - 1075 + 32;
    let magnitude: i128 = if shift >= 0 {
        if shift > 60 {
            0
        } else {
            (mantissa << shift) & 0xffff_ffff
        }
    } else if -shift >= 100 {
        0
    } else {
        let s = -shift as u32;
        let whole = mantissa >> s;
        let rest = mantissa - (whole << s);
        let half = 1_i128 << (s - 1);
        if rest > half || (rest == half && whole & 1 == 1) {
            whole + 1
        } else {
            whole
        }
    };
    let v = (magnitude & 0xffff_ffff) as u32;
    if negative { v.wrapping_neg() } else { v }
}

#[test]
fn turns_to_fixed32_is_the_nearest_fixed_point_turn() {
    use beatsim_kernels::turns_to_fixed32;
    let mut rng = SplitMix64(0x5eed_0007);
    let mut values = vec![
        0.0,
        -0.0,
        0.5,
        -0.5,
        0.25,
        1.0,
        -1.0,
        524_287.999_999,
        524_288.0,
        -524_288.5,
        1e6 + 0.375,
        -3.0e9 - 0.125,
        1e-12,
        -1e-12,
        2.0_f64.powi(-33),
        3.0 * 2.0_f64.powi(-33),
        2.0_f64.powi(-33) * -5.0,
        1e15 + 0.5,
        1e300,
    ];
    for _ in 0..200_000 {
        let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let scale = [1.0, 1e3, 1e5, 6e5, 1e9][(rng.next_u64() % 5) as usize];
        values.push((2.0 * u - 1.0) * scale);
    }
    for &t in &values {
        assert_eq!(turns_to_fixed32(t), fixed32_reference(t), "turns = {t:e}");
    }
    for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(turns_to_fixed32(t), 0);
    }
}
