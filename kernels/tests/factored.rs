//! The factored-synthesis kernels against slow f64 references, and the SIMD
//! backend against the scalar one.

use beatsim_kernels::backends::{portable, scalar};
use beatsim_kernels::factored::{
    MAX_ORDER, accumulate_factored, basis, rotate_planes, tones_to_planes,
};
use beatsim_kernels::{KernelError, QuadraticTone, accumulate_tones};
use num_complex::{Complex32, Complex64};

/// splitmix64: a tiny deterministic generator for test inputs.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

struct Case {
    paths: usize,
    samples: usize,
    rows: usize,
    order: usize,
    g_re: Vec<f32>,
    g_im: Vec<f32>,
    coef: Vec<Complex32>,
}

fn case(rng: &mut Rng, paths: usize, samples: usize, rows: usize, order: usize) -> Case {
    let n = paths * samples;
    Case {
        paths,
        samples,
        rows,
        order,
        g_re: (0..n).map(|_| rng.uniform() as f32).collect(),
        g_im: (0..n).map(|_| rng.uniform() as f32).collect(),
        coef: (0..paths * rows * order)
            .map(|_| Complex32::new(rng.uniform() as f32, rng.uniform() as f32) * 1e-3)
            .collect(),
    }
}

/// The f64 reference with the basis in f64.
fn reference(c: &Case) -> Vec<Complex64> {
    let mut out = vec![Complex64::new(0.0, 0.0); c.rows * c.samples];
    for r in 0..c.rows {
        for k in 0..c.samples {
            let x = std::f64::consts::TAU * (k as f64 - 0.5 * (c.samples as f64 - 1.0));
            let mut term = Complex64::new(1.0, 0.0);
            for q in 0..c.order {
                let mut acc = Complex64::new(0.0, 0.0);
                for p in 0..c.paths {
                    let g = Complex64::new(
                        c.g_re[p * c.samples + k] as f64,
                        c.g_im[p * c.samples + k] as f64,
                    );
                    let cf = c.coef[(p * c.rows + r) * c.order + q];
                    acc += Complex64::new(cf.re as f64, cf.im as f64) * g;
                }
                out[r * c.samples + k] += acc * term;
                term = term * Complex64::new(0.0, x) / (q as f64 + 1.0);
            }
        }
    }
    out
}

type Kernel = fn(&[f32], &[f32], usize, usize, &[Complex32], usize, &mut [Complex32]);

fn run(c: &Case, f: Kernel) -> Vec<Complex32> {
    let mut out = vec![Complex32::new(0.0, 0.0); c.rows * c.samples];
    f(
        &c.g_re, &c.g_im, c.paths, c.samples, &c.coef, c.order, &mut out,
    );
    out
}

#[test]
fn both_backends_match_the_f64_reference_on_random_and_edge_shapes() {
    let mut rng = Rng(7);
    // Edge shapes: one path, one sample, tails (samples not a multiple of 8),
    // row counts that exercise every row tile, every order.
    let shapes = [
        (1, 1, 1),
        (1, 8, 1),
        (3, 13, 5),
        (16, 256, 4),
        (7, 31, 3),
        (40, 64, 8),
        (2, 7, 2),
    ];
    for &(paths, samples, rows) in &shapes {
        for order in 1..=MAX_ORDER {
            let c = case(&mut rng, paths, samples, rows, order);
            let want = reference(&c);
            // Bound: each of the paths·order products adds ≤ ~4u|c||g|·|basis|;
            // |g| ≤ √2, |c| ≤ √2·1e-3, |basis_q| ≤ (πK)^q/q!.
            let basis_max: f64 = (0..order)
                .map(|q| {
                    (std::f64::consts::PI * samples as f64).powi(q as i32)
                        / (1..=q).product::<usize>().max(1) as f64
                })
                .sum();
            let tol = 8.0 * f32::EPSILON as f64 * 2e-3 * (paths as f64 + 1.0) * basis_max;
            for (name, got) in [
                ("scalar", run(&c, scalar::factored::accumulate)),
                ("simd", run(&c, portable::factored::accumulate)),
            ] {
                for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                    let err = (Complex64::new(g.re as f64, g.im as f64) - w).norm();
                    assert!(
                        err <= tol,
                        "{name} {paths}x{samples}x{rows} order {order} sample {i}: {err} > {tol}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_basis_expansion_reproduces_a_small_frequency_offset_within_its_bound() {
    // One path with g = 1 and coef_q = ε^q: Σ_q basis_q(k)·ε^q ≈ e^{j2πε(k − k₀)}.
    let samples = 256;
    for &eps in &[1e-6, 1e-5, 1e-4] {
        for order in 1..=MAX_ORDER {
            let coef: Vec<Complex32> = (0..order)
                .map(|q| Complex32::new((eps as f32).powi(q as i32), 0.0))
                .collect();
            let (g_re, g_im) = (vec![1.0_f32; samples], vec![0.0_f32; samples]);
            let mut out = vec![Complex32::new(0.0, 0.0); samples];
            accumulate_factored(&g_re, &g_im, 1, samples, &coef, order, &mut out).unwrap();
            let arg = std::f64::consts::PI * eps * (samples as f64 - 1.0);
            let bound = arg.powi(order as i32) / (1..=order).product::<usize>() as f64 + 1e-6;
            for (k, z) in out.iter().enumerate() {
                let want =
                    Complex64::from_polar(1.0, std::f64::consts::TAU * eps * (k as f64 - 127.5));
                let err = (Complex64::new(z.re as f64, z.im as f64) - want).norm();
                assert!(
                    err <= bound,
                    "eps {eps} order {order} k {k}: {err} > {bound}"
                );
            }
        }
    }
}

#[test]
fn rotation_backends_agree_and_match_f64() {
    let mut rng = Rng(3);
    for n in [0usize, 1, 7, 8, 9, 255, 256] {
        let g: Vec<(f32, f32)> = (0..n)
            .map(|_| (rng.uniform() as f32, rng.uniform() as f32))
            .collect();
        let w: Vec<(f32, f32)> = (0..n)
            .map(|_| (rng.uniform() as f32, rng.uniform() as f32))
            .collect();
        let (wr, wi): (Vec<f32>, Vec<f32>) = w.iter().copied().unzip();
        let mut results = Vec::new();
        for f in [scalar::factored::rotate, portable::factored::rotate] {
            let (mut gr, mut gi): (Vec<f32>, Vec<f32>) = g.iter().copied().unzip();
            f(&mut gr, &mut gi, &wr, &wi);
            results.push((gr, gi));
        }
        // Both backends compute a·b − c·d without fusing: bit-identical.
        assert_eq!(results[0], results[1]);
        for k in 0..n {
            let want = Complex64::new(g[k].0 as f64, g[k].1 as f64)
                * Complex64::new(w[k].0 as f64, w[k].1 as f64);
            let got = Complex64::new(results[0].0[k] as f64, results[0].1[k] as f64);
            assert!((got - want).norm() < 4.0 * f32::EPSILON as f64);
        }
    }
}

#[test]
fn planes_seeded_from_tones_equal_the_tone_kernel() {
    let tones = [
        QuadraticTone::from_turns(0.1, 0.013, 1e-6, Complex32::new(1.0, 0.0)),
        QuadraticTone::from_turns(1.3e5 + 0.25, -0.3, -2e-7, Complex32::new(0.5, -0.5)),
    ];
    let samples = 300; // more than one internal chunk
    let (mut re, mut im) = (vec![0.0; 2 * samples], vec![0.0; 2 * samples]);
    tones_to_planes(&tones, samples, &mut re, &mut im).unwrap();
    for (p, t) in tones.iter().enumerate() {
        let mut want = vec![Complex32::new(0.0, 0.0); samples];
        accumulate_tones(std::slice::from_ref(t), &mut want);
        for k in 0..samples {
            assert_eq!(
                (re[p * samples + k], im[p * samples + k]),
                (want[k].re, want[k].im)
            );
        }
    }
}

#[test]
fn bad_lengths_and_orders_are_errors() {
    let g = [0.0_f32; 8];
    let mut out = [Complex32::new(0.0, 0.0); 8];
    let coef = [Complex32::new(0.0, 0.0); 2];
    assert!(matches!(
        accumulate_factored(&g, &g, 1, 8, &coef, 0, &mut out),
        Err(KernelError::UnsupportedOrder { order: 0, .. })
    ));
    assert!(matches!(
        accumulate_factored(&g, &g, 1, 8, &coef, MAX_ORDER + 1, &mut out),
        Err(KernelError::UnsupportedOrder { .. })
    ));
    assert!(matches!(
        accumulate_factored(&g, &g, 2, 8, &coef[..1], 1, &mut out),
        Err(KernelError::LengthMismatch { .. })
    ));
    assert!(matches!(
        accumulate_factored(&g, &g, 1, 8, &coef, 1, &mut out[..7]),
        Err(KernelError::LengthMismatch { .. })
    ));
    let (mut a, mut b) = ([0.0_f32; 4], [0.0_f32; 3]);
    assert!(rotate_planes(&mut a, &mut b, &[0.0; 4], &[0.0; 4]).is_err());
    assert_eq!(basis(0, 1, 1)[0], Complex32::new(1.0, 0.0));
}
