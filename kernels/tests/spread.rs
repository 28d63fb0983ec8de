//! Spreading kernels: polynomial weights against the exact kernel, the SIMD
//! backend bit-identical to the scalar one, the spread against a direct
//! f64 sum, and typed errors.

mod common;

use beatsim_kernels::KernelError;
use beatsim_kernels::backends::scalar;
use beatsim_kernels::spread::{MAX_WIDTH, PlanarShape, SpreadKernel, spread_point_planar};
use num_complex::Complex32;

type HornerKernel = fn(&[[f32; MAX_WIDTH]], usize, f32, &mut [f32; MAX_WIDTH]);
type PairKernel =
    fn(&[[f32; MAX_WIDTH]], usize, (f32, f32), (&mut [f32; MAX_WIDTH], &mut [f32; MAX_WIDTH]));
type BatchKernel = fn(&[[f32; MAX_WIDTH]], usize, &mut [f32]);
type PlanarKernel = fn(&mut [f32], PlanarShape, usize, usize, &[f32], &[f32], &[Complex32]);

fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// β = 2.3·w, the shape the NUFFT uses from w = 6 on.
fn kernel(w: usize) -> SpreadKernel {
    SpreadKernel::exponential_semicircle(w, 2.3 * w as f64).unwrap()
}

#[test]
fn weights_follow_the_exact_kernel() {
    for w in 2..=MAX_WIDTH {
        let k = kernel(w);
        // The fit error sits at the support's edge, where φ jumps from
        // e^{−β} to 0 with a square-root singularity: measured 1.45–1.53
        // e^{−β} for w ≤ 7, then the f32 evaluation (4–8·10⁻⁸) takes over.
        let edge = (-k.beta()).exp();
        assert!(
            k.fit_error() <= 1.6 * edge + 1e-7,
            "w {w}: {}",
            k.fit_error()
        );
        let mut st = 11u64;
        for _ in 0..200 {
            let x = 1000.0 * lcg(&mut st);
            let (weights, first) = k.weights(x);
            assert_eq!(first, (x - w as f64 / 2.0).ceil() as i64);
            for (i, v) in weights.iter().enumerate() {
                if i >= w {
                    assert_eq!(*v, 0.0);
                    continue;
                }
                let z = 2.0 * ((first + i as i64) as f64 - x) / w as f64;
                assert!((*v as f64 - k.phi(z)).abs() <= k.fit_error() * 1.5 + 1e-7);
            }
        }
    }
}

#[test]
fn simd_weights_are_bit_identical_to_scalar() {
    let mut st = 3u64;
    for w in 2..=MAX_WIDTH {
        let k = kernel(w);
        let scalar_weights = |x: f64| {
            // The scalar backend on the same coefficients, through the same
            // public entry (the active backend) and directly.
            let (wv, _) = k.weights(x);
            wv
        };
        for x in [0.0, 0.5, -0.5, 1e-9, 7.499999, 1e6 + 0.25]
            .into_iter()
            .chain((0..100).map(|_| 500.0 * lcg(&mut st)))
        {
            let a = scalar_weights(x);
            // Re-evaluate with each backend on the kernel's offset.
            let half = 0.5 * w as f64;
            let s = ((x - half).ceil() - x + half - 0.5) as f32;
            let coef = k.coefficients();
            let mut p = [0.0_f32; MAX_WIDTH];
            scalar::spread::horner(coef, w, s, &mut p);
            let singles: Vec<(_, HornerKernel)> = simd_backends!(spread::horner);
            for (name, horner) in singles {
                let mut q = [0.0_f32; MAX_WIDTH];
                horner(coef, w, s, &mut q);
                assert_eq!(
                    p.map(f32::to_bits),
                    q.map(f32::to_bits),
                    "{name} w {w} x {x}"
                );
            }
            assert_eq!(a.map(f32::to_bits), p.map(f32::to_bits));
            // Pairs: each backend's pair equals its single evaluations.
            let other = -0.37 - 0.5 * x;
            let s2 = ((other - half).ceil() - other + half - 0.5) as f32;
            let mut p2 = [0.0_f32; MAX_WIDTH];
            scalar::spread::horner(coef, w, s2, &mut p2);
            let (mut pa, mut pb) = ([0.0_f32; MAX_WIDTH], [0.0_f32; MAX_WIDTH]);
            scalar::spread::horner_pair(coef, w, (s, s2), (&mut pa, &mut pb));
            assert_eq!((pa, pb), (p, p2), "scalar pair w {w} x {x}");
            let pairs: Vec<(_, PairKernel)> = simd_backends!(spread::horner_pair);
            for (name, horner_pair) in pairs {
                let (mut q, mut q2) = ([0.0_f32; MAX_WIDTH], [0.0_f32; MAX_WIDTH]);
                horner_pair(coef, w, (s, s2), (&mut q, &mut q2));
                assert_eq!(
                    q.map(f32::to_bits),
                    p.map(f32::to_bits),
                    "{name} pair w {w} x {x}"
                );
                assert_eq!(
                    q2.map(f32::to_bits),
                    p2.map(f32::to_bits),
                    "{name} pair w {w} x {x}"
                );
            }
            assert_eq!(k.weights_pair(x, other), (k.weights(x), k.weights(other)));
        }
    }
}

#[test]
fn batched_weights_equal_single_ones_on_both_backends() {
    let mut st = 17u64;
    for w in 2..=MAX_WIDTH {
        let k = kernel(w);
        let coef = k.coefficients();
        // Lengths around the vector width, edge offsets and non-finite input.
        for n in [0usize, 1, 7, 8, 9, 23, 64] {
            let mut positions: Vec<f64> = (0..n).map(|_| 600.0 * lcg(&mut st)).collect();
            let edges = [
                0.0,
                0.5,
                -0.5,
                2.5,
                1e-12,
                1e6 + 0.25,
                f64::NAN,
                f64::INFINITY,
            ];
            for (p, e) in positions.iter_mut().zip(edges.iter().cycle().skip(n % 3)) {
                if n % 2 == 1 {
                    *p = *e;
                }
            }
            let mut firsts = vec![7_i64; n];
            let mut weights = vec![9.0_f32; w * n];
            k.weights_batch(&positions, &mut firsts, &mut weights)
                .unwrap();
            for (i, x) in positions.iter().enumerate() {
                let (single, first) = k.weights(*x);
                assert_eq!(firsts[i], first, "w {w} n {n} x {x}");
                for c in 0..w {
                    assert_eq!(
                        weights[c * n + i].to_bits(),
                        single[c].to_bits(),
                        "w {w} n {n} x {x} cell {c}"
                    );
                }
            }
            // The backends directly, on the same offsets.
            let half = 0.5 * w as f64;
            let offsets: Vec<f32> = positions
                .iter()
                .filter(|x| x.is_finite())
                .map(|x| ((x - half).ceil() - x + half - 0.5) as f32)
                .collect();
            let m = offsets.len();
            let mut a = vec![0.0_f32; w * m];
            a[..m].copy_from_slice(&offsets);
            scalar::spread::horner_batch(coef, w, &mut a);
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let batches: Vec<(_, BatchKernel)> = simd_backends!(spread::horner_batch);
            for (name, horner_batch) in batches {
                let mut b = vec![0.0_f32; w * m];
                b[..m].copy_from_slice(&offsets);
                horner_batch(coef, w, &mut b);
                assert_eq!(bits(&a), bits(&b), "{name} w {w} n {n}");
            }
        }
    }
    let k = kernel(4);
    assert_eq!(
        k.weights_batch(&[1.0, 2.0], &mut [0; 1], &mut [0.0; 8]),
        Err(KernelError::LengthMismatch {
            expected: 2,
            actual: 1
        })
    );
    assert_eq!(
        k.weights_batch(&[1.0, 2.0], &mut [0; 2], &mut [0.0; 7]),
        Err(KernelError::LengthMismatch {
            expected: 8,
            actual: 7
        })
    );
}

fn random_strengths(st: &mut u64, n: usize) -> Vec<Complex32> {
    (0..n)
        .map(|_| Complex32::new(lcg(st) as f32, lcg(st) as f32 * 1e-3))
        .collect()
}

#[test]
fn simd_spread_is_bit_identical_to_scalar_and_matches_a_direct_sum() {
    let mut st = 7u64;
    // Widths around the vector of four cells; groups of 1 to 132 values.
    for (rows, stride, planes) in [
        (4_usize, 8_usize, 4_usize),
        (16, 40, 8),
        (9, 30, 3),
        (5, 20, 132),
        (1, 3, 1),
        (6, 21, 12),
    ] {
        let shape = PlanarShape {
            rows,
            planes,
            stride,
        };
        let mut a = vec![0.0_f32; shape.len()];
        let kernels: Vec<(_, PlanarKernel)> = simd_backends!(spread::spread_point_planar);
        let mut simd: Vec<_> = kernels
            .into_iter()
            .map(|(name, kernel)| (name, kernel, vec![0.0_f32; shape.len()]))
            .collect();
        let mut want = vec![0.0_f64; shape.len()];
        for point in 0..40 {
            let nu = 1 + point % rows.min(6);
            let nv = 1 + point % stride.min(9);
            let row0 = point * 7 % rows;
            let col0 = point * 3 % (stride - nv + 1);
            let rw: Vec<f32> = (0..nu).map(|_| lcg(&mut st) as f32).collect();
            let cw: Vec<f32> = (0..nv).map(|_| lcg(&mut st) as f32).collect();
            let s = random_strengths(&mut st, planes);
            scalar::spread::spread_point_planar(&mut a, shape, row0, col0, &rw, &cw, &s);
            for (_, kernel, b) in &mut simd {
                kernel(b, shape, row0, col0, &rw, &cw, &s);
            }
            for (u, wu) in rw.iter().enumerate() {
                for (v, wv) in cw.iter().enumerate() {
                    for (g, sg) in s.iter().enumerate() {
                        let i = 2 * ((((row0 + u) % rows) * planes + g) * stride + col0 + v);
                        want[i] += sg.re as f64 * *wu as f64 * *wv as f64;
                        want[i + 1] += sg.im as f64 * *wu as f64 * *wv as f64;
                    }
                }
            }
        }
        for (name, _, b) in &simd {
            assert!(
                a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{name}"
            );
        }
        // Each product rounds twice and each sum once: ≤ 40 terms of ≤ 1.
        for (x, y) in a.iter().zip(&want) {
            assert!(
                (*x as f64 - y).abs() <= 40.0 * 3.0 * f32::EPSILON as f64,
                "{x} vs {y}"
            );
        }
        // The public entry runs the active backend on the same points.
        let mut c = vec![0.0_f32; shape.len()];
        let mut st2 = 11u64;
        let mut d = vec![0.0_f32; shape.len()];
        for point in 0..10 {
            let nv = 1 + point % stride.min(9);
            let col0 = point % (stride - nv + 1);
            let rw = [lcg(&mut st2) as f32];
            let cw: Vec<f32> = (0..nv).map(|_| lcg(&mut st2) as f32).collect();
            let s = random_strengths(&mut st2, planes);
            spread_point_planar(&mut c, shape, point % rows, col0, &rw, &cw, &s).unwrap();
            scalar::spread::spread_point_planar(&mut d, shape, point % rows, col0, &rw, &cw, &s);
        }
        assert!(c.iter().zip(&d).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}

#[test]
fn bad_arguments_are_typed_errors() {
    let shape = PlanarShape {
        rows: 4,
        planes: 4,
        stride: 8,
    };
    let mut grid = vec![0.0_f32; shape.len()];
    let s = [Complex32::new(1.0, 0.0); 4];
    let w = [1.0_f32; 2];
    assert_eq!(
        spread_point_planar(&mut grid[1..], shape, 0, 0, &w, &w, &s),
        Err(KernelError::LengthMismatch {
            expected: shape.len(),
            actual: shape.len() - 1
        })
    );
    assert_eq!(
        spread_point_planar(&mut grid, shape, 0, 0, &w, &w, &s[..3]),
        Err(KernelError::LengthMismatch {
            expected: 4,
            actual: 3
        })
    );
    assert_eq!(
        spread_point_planar(&mut grid, shape, 4, 0, &w, &w, &s),
        Err(KernelError::OutOfRange { parameter: "row0" })
    );
    assert_eq!(
        spread_point_planar(&mut grid, shape, 0, 7, &w, &w, &s),
        Err(KernelError::OutOfRange { parameter: "col0" })
    );
    assert!(spread_point_planar(&mut grid, shape, 0, 0, &[1.0; 5], &w, &s).is_err());
    assert!(grid.iter().all(|v| *v == 0.0), "failed calls write nothing");
    assert!(spread_point_planar(&mut grid, shape, 3, 6, &w, &w, &s).is_ok());
    assert!(SpreadKernel::exponential_semicircle(1, 2.0).is_err());
    assert!(SpreadKernel::exponential_semicircle(17, 2.0).is_err());
    assert!(SpreadKernel::exponential_semicircle(6, f64::NAN).is_err());
    assert!(SpreadKernel::exponential_semicircle(6, 0.0).is_err());
    assert_eq!(kernel(6).weights(f64::INFINITY), ([0.0; MAX_WIDTH], 0));
}
