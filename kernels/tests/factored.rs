//! The factored-synthesis kernels against slow f64 references, and the SIMD
//! backend against the scalar one.

mod common;

use beatsim_kernels::backends::scalar;
use beatsim_kernels::factored::{
    MAX_ORDER, PairVectors, Shared, accumulate_pairs, accumulate_taylor, basis, rotate_planes,
    tiled_index, tiled_len, tones_to_tiled,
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
    fn uniform(&mut self) -> f32 {
        ((self.next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) as f32
    }
    fn planes(&mut self, n: usize) -> (Vec<f32>, Vec<f32>) {
        (
            (0..n).map(|_| self.uniform()).collect(),
            (0..n).map(|_| self.uniform()).collect(),
        )
    }
}

fn c64(z: Complex32) -> Complex64 {
    Complex64::new(z.re as f64, z.im as f64)
}

fn get(re: &[f32], im: &[f32], count: usize, v: usize, k: usize) -> Complex64 {
    let i = tiled_index(count, v, k);
    Complex64::new(re[i] as f64, im[i] as f64)
}

/// Shapes covering one path, one sample, tails (samples not a multiple of
/// 8), every row-tile width and path counts on both sides of a tile.
const SHAPES: [(usize, usize, usize); 7] = [
    (1, 1, 1),
    (1, 8, 1),
    (3, 13, 5),
    (16, 256, 4),
    (7, 31, 3),
    (40, 64, 8),
    (2, 7, 2),
];

type TaylorKernel = fn(Shared<'_>, &[Complex32], usize, &mut [Complex32]);
type PairKernel = fn(Shared<'_>, PairVectors<'_>, &[usize], &[Complex32], &mut [Complex32]);

#[test]
fn taylor_backends_match_the_f64_reference_and_rotate_in_place() {
    let mut rng = Rng(7);
    for &(paths, samples, rows) in &SHAPES {
        for order in 1..=MAX_ORDER {
            let n = tiled_len(paths, samples);
            let (g_re, g_im) = rng.planes(n);
            let (w_re, w_im) = rng.planes(n);
            let coef: Vec<Complex32> = (0..paths * rows * order)
                .map(|_| Complex32::new(rng.uniform(), rng.uniform()) * 1e-3)
                .collect();
            let mut want = vec![Complex64::new(0.0, 0.0); rows * samples];
            for r in 0..rows {
                for k in 0..samples {
                    let x = std::f64::consts::TAU * (k as f64 - 0.5 * (samples as f64 - 1.0));
                    let mut term = Complex64::new(1.0, 0.0);
                    for q in 0..order {
                        let mut acc = Complex64::new(0.0, 0.0);
                        for p in 0..paths {
                            acc += c64(coef[(p * rows + r) * order + q])
                                * get(&g_re, &g_im, paths, p, k);
                        }
                        want[r * samples + k] += acc * term;
                        term = term * Complex64::new(0.0, x) / (q as f64 + 1.0);
                    }
                }
            }
            // Each of the paths·order products adds ≤ ~4u·|c||g||basis|;
            // |g| ≤ √2, |c| ≤ √2·1e-3, |basis_q| ≤ (πK)^q/q!.
            let basis_max: f64 = (0..order)
                .map(|q| {
                    (std::f64::consts::PI * samples as f64).powi(q as i32)
                        / (1..=q).product::<usize>().max(1) as f64
                })
                .sum();
            let tol = 8.0 * f32::EPSILON as f64 * 2e-3 * (paths as f64 + 1.0) * basis_max;
            let mut kernels: Vec<(&str, TaylorKernel)> = vec![("scalar", scalar::factored::taylor)];
            kernels.extend(simd_backends!(factored::taylor));
            for (name, f) in kernels {
                let (mut gr, mut gi) = (g_re.clone(), g_im.clone());
                let mut out = vec![Complex32::new(0.0, 0.0); rows * samples];
                let g = Shared {
                    re: &mut gr,
                    im: &mut gi,
                    paths,
                    samples,
                    rotate_by: Some((&w_re, &w_im)),
                };
                f(g, &coef, order, &mut out);
                for (i, (got, w)) in out.iter().zip(&want).enumerate() {
                    let err = (c64(*got) - w).norm();
                    assert!(
                        err <= tol,
                        "{name} {paths}x{samples}x{rows} order {order} sample {i}: {err} > {tol}"
                    );
                }
                for i in 0..n {
                    let rotated = Complex64::new(g_re[i] as f64, g_im[i] as f64)
                        * Complex64::new(w_re[i] as f64, w_im[i] as f64);
                    assert!(
                        (Complex64::new(gr[i] as f64, gi[i] as f64) - rotated).norm()
                            < 4.0 * f32::EPSILON as f64
                    );
                }
            }
        }
    }
}

#[test]
fn pair_backends_match_the_f64_reference() {
    let mut rng = Rng(11);
    for &(paths, samples, rows) in &SHAPES {
        let pairs = 3;
        let n = tiled_len(paths, samples);
        let (g_re, g_im) = rng.planes(n);
        let (e_re, e_im) = rng.planes(pairs * n);
        let row_pair: Vec<usize> = (0..rows).map(|r| (r * 2 + 1) % pairs).collect();
        let coef: Vec<Complex32> = (0..paths * rows)
            .map(|_| Complex32::new(rng.uniform(), rng.uniform()))
            .collect();
        let mut want = vec![Complex64::new(0.0, 0.0); rows * samples];
        for r in 0..rows {
            for k in 0..samples {
                for p in 0..paths {
                    let e = get(
                        &e_re[row_pair[r] * n..],
                        &e_im[row_pair[r] * n..],
                        paths,
                        p,
                        k,
                    );
                    want[r * samples + k] +=
                        c64(coef[p * rows + r]) * get(&g_re, &g_im, paths, p, k) * e;
                }
            }
        }
        // |c|, |g|, |e| ≤ √2: each term ≤ 2√2, two products and a sum per term.
        let tol = 16.0 * f32::EPSILON as f64 * (paths as f64 + 1.0);
        let mut kernels: Vec<(&str, PairKernel)> = vec![("scalar", scalar::factored::pairs)];
        kernels.extend(simd_backends!(factored::pairs));
        for (name, f) in kernels {
            let (mut gr, mut gi) = (g_re.clone(), g_im.clone());
            let mut out = vec![Complex32::new(0.0, 0.0); rows * samples];
            let g = Shared {
                re: &mut gr,
                im: &mut gi,
                paths,
                samples,
                rotate_by: None,
            };
            f(
                g,
                PairVectors {
                    re: &e_re,
                    im: &e_im,
                    pairs,
                },
                &row_pair,
                &coef,
                &mut out,
            );
            for (i, (got, w)) in out.iter().zip(&want).enumerate() {
                let err = (c64(*got) - w).norm();
                assert!(
                    err <= tol,
                    "{name} {paths}x{samples}x{rows} sample {i}: {err} > {tol}"
                );
            }
            assert_eq!((gr, gi), (g_re.clone(), g_im.clone()), "no rotation asked");
        }
    }
}

#[test]
fn the_taylor_expansion_reproduces_a_small_frequency_offset_within_its_bound() {
    // One path with g = 1 and coef_q = ε^q: Σ_q basis_q(k)·ε^q ≈ e^{j2πε(k − k₀)}.
    let samples = 256;
    for &eps in &[1e-6, 1e-5, 1e-4] {
        for order in 1..=MAX_ORDER {
            let coef: Vec<Complex32> = (0..order)
                .map(|q| Complex32::new((eps as f32).powi(q as i32), 0.0))
                .collect();
            let n = tiled_len(1, samples);
            let (mut re, mut im) = (vec![1.0_f32; n], vec![0.0_f32; n]);
            let mut out = vec![Complex32::new(0.0, 0.0); samples];
            let g = Shared {
                re: &mut re,
                im: &mut im,
                paths: 1,
                samples,
                rotate_by: None,
            };
            accumulate_taylor(g, &coef, order, &mut out).unwrap();
            let arg = std::f64::consts::PI * eps * (samples as f64 - 1.0);
            let bound = arg.powi(order as i32) / (1..=order).product::<usize>() as f64 + 1e-6;
            for (k, z) in out.iter().enumerate() {
                let want =
                    Complex64::from_polar(1.0, std::f64::consts::TAU * eps * (k as f64 - 127.5));
                let err = (c64(*z) - want).norm();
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
        let (g_re, g_im) = rng.planes(n);
        let (w_re, w_im) = rng.planes(n);
        type RotateKernel = fn(&mut [f32], &mut [f32], &[f32], &[f32]);
        let mut kernels: Vec<(&str, RotateKernel)> = vec![("scalar", scalar::factored::rotate)];
        kernels.extend(simd_backends!(factored::rotate));
        let mut results = Vec::new();
        for (_, f) in &kernels {
            let (mut gr, mut gi) = (g_re.clone(), g_im.clone());
            f(&mut gr, &mut gi, &w_re, &w_im);
            results.push((gr, gi));
        }
        // Every backend computes a·b − c·d without fusing: bit-identical.
        for (r, (name, _)) in results.iter().zip(&kernels) {
            assert_eq!(&results[0], r, "{name}");
        }
        for k in 0..n {
            let want = Complex64::new(g_re[k] as f64, g_im[k] as f64)
                * Complex64::new(w_re[k] as f64, w_im[k] as f64);
            let got = Complex64::new(results[0].0[k] as f64, results[0].1[k] as f64);
            assert!((got - want).norm() < 4.0 * f32::EPSILON as f64);
        }
    }
}

#[test]
fn tiled_vectors_seeded_from_tones_equal_the_tone_kernel() {
    let tones = [
        QuadraticTone::from_turns(0.1, 0.013, 1e-6, Complex32::new(1.0, 0.0)),
        QuadraticTone::from_turns(1.3e5 + 0.25, -0.3, -2e-7, Complex32::new(0.5, -0.5)),
    ];
    let samples = 300; // more than one internal chunk, and a partial last tile
    let n = tiled_len(2, samples);
    let (mut re, mut im) = (vec![9.0; n], vec![9.0; n]);
    tones_to_tiled(&tones, samples, &mut re, &mut im).unwrap();
    for (p, t) in tones.iter().enumerate() {
        let mut want = vec![Complex32::new(0.0, 0.0); samples];
        accumulate_tones(std::slice::from_ref(t), &mut want);
        for (k, w) in want.iter().enumerate() {
            let i = tiled_index(2, p, k);
            assert_eq!((re[i], im[i]), (w.re, w.im));
        }
        // Padding lanes are zero.
        for k in samples..samples.div_ceil(8) * 8 {
            let i = tiled_index(2, p, k);
            assert_eq!((re[i], im[i]), (0.0, 0.0));
        }
    }
}

#[test]
fn bad_lengths_and_orders_are_errors() {
    let (mut re, mut im) = ([0.0_f32; 8], [0.0_f32; 8]);
    let mut out = [Complex32::new(0.0, 0.0); 8];
    let coef = [Complex32::new(0.0, 0.0); 2];
    for order in [0, MAX_ORDER + 1] {
        let g = Shared {
            re: &mut re,
            im: &mut im,
            paths: 1,
            samples: 8,
            rotate_by: None,
        };
        assert!(matches!(
            accumulate_taylor(g, &coef, order, &mut out),
            Err(KernelError::UnsupportedOrder { .. })
        ));
    }
    let g = Shared {
        re: &mut re,
        im: &mut im,
        paths: 2,
        samples: 8,
        rotate_by: None,
    };
    assert!(matches!(
        accumulate_taylor(g, &coef[..1], 1, &mut out),
        Err(KernelError::LengthMismatch { .. })
    ));
    let g = Shared {
        re: &mut re,
        im: &mut im,
        paths: 1,
        samples: 8,
        rotate_by: None,
    };
    assert!(matches!(
        accumulate_taylor(g, &coef, 1, &mut out[..7]),
        Err(KernelError::LengthMismatch { .. })
    ));
    let w = [0.0_f32; 7];
    let g = Shared {
        re: &mut re,
        im: &mut im,
        paths: 1,
        samples: 8,
        rotate_by: Some((&w, &w)),
    };
    assert!(matches!(
        accumulate_taylor(g, &coef[..1], 1, &mut out),
        Err(KernelError::LengthMismatch { .. })
    ));
    let e = [0.0_f32; 8];
    let g = Shared {
        re: &mut re,
        im: &mut im,
        paths: 1,
        samples: 8,
        rotate_by: None,
    };
    let pairs = PairVectors {
        re: &e,
        im: &e,
        pairs: 1,
    };
    assert!(matches!(
        accumulate_pairs(g, pairs, &[1], &coef[..1], &mut out),
        Err(KernelError::LengthMismatch { .. })
    ));
    let (mut a, mut b) = ([0.0_f32; 4], [0.0_f32; 3]);
    assert!(rotate_planes(&mut a, &mut b, &[0.0; 4], &[0.0; 4]).is_err());
    let (mut t_re, mut t_im) = ([0.0_f32; 7], [0.0_f32; 8]);
    assert!(tones_to_tiled(&[], 1, &mut t_re, &mut t_im).is_err());
    assert_eq!(basis(0, 1, 1)[0], Complex32::new(1.0, 0.0));
}
