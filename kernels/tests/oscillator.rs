//! The oscillator-bank kernels against slow f64 references, and the SIMD
//! backend against the scalar one.
#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use beatsim_kernels::backends::scalar;
use beatsim_kernels::factored::{tiled_index, tiled_len, tones_to_tiled};
use beatsim_kernels::oscillator::{
    Bank, Chain, RowUpdate, advance_sum, sums_index, sums_len, tiled_to_rows,
};
use beatsim_kernels::{KernelError, QuadraticTone};
use num_complex::{Complex32, Complex64};

mod common;

use common::SplitMix64 as Rng;

fn get(re: &[f32], im: &[f32], count: usize, v: usize, k: usize) -> Complex64 {
    let i = tiled_index(count, v, k);
    Complex64::new(re[i] as f64, im[i] as f64)
}

/// Step `j`, sample `k` of a sums plane pair of `steps` steps.
fn get_sum(re: &[f32], im: &[f32], steps: usize, j: usize, k: usize) -> Complex64 {
    let i = sums_index(steps, j, k);
    Complex64::new(re[i] as f64, im[i] as f64)
}

/// (vectors, samples, steps): one of each, tails (samples not a multiple
/// of 8), every group width (4, 2, 1 and their remainders), long chains.
const SHAPES: [(usize, usize, usize); 8] = [
    (1, 1, 1),
    (0, 9, 3),
    (3, 13, 5),
    (16, 256, 40),
    (7, 31, 17),
    (9, 64, 2),
    (2, 7, 100),
    (5, 8, 1),
];

type RowKernel = fn(&[f32], &[f32], usize, usize, RowUpdate, f32, &mut [Complex32]);
type TiledKernel = fn(&[QuadraticTone], usize, &mut [f32], &mut [f32]);
type AdvanceKernel =
    fn(Bank<'_>, usize, Option<(&[f32], &[f32])>, Option<&[Complex32]>, &mut [f32], &mut [f32]);

/// Random unit phasors and vectors of magnitude ≤ 1 (tiled).
fn bank_inputs(rng: &mut Rng, count: usize, samples: usize) -> [Vec<f32>; 4] {
    let n = tiled_len(count, samples);
    let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    for v in 0..count {
        for k in 0..samples {
            let i = tiled_index(count, v, k);
            let (a, ph, w) = (rng.unit(), rng.unit(), rng.unit() - 0.5);
            let z = Complex64::from_polar(a, std::f64::consts::TAU * ph);
            let s = Complex64::from_polar(1.0, std::f64::consts::TAU * w);
            out[0][i] = z.re as f32;
            out[1][i] = z.im as f32;
            out[2][i] = s.re as f32;
            out[3][i] = s.im as f32;
        }
    }
    out
}

#[test]
fn advance_sum_backends_match_the_f64_reference() {
    let mut rng = Rng(11);
    let mut kernels: Vec<(&str, AdvanceKernel)> = vec![("scalar", scalar::oscillator::advance_sum)];
    kernels.extend(simd_backends!(oscillator::advance_sum));
    for &(count, samples, steps) in &SHAPES {
        for (use_base, use_weights) in [(false, false), (true, false), (true, true), (false, true)]
        {
            let inputs = bank_inputs(&mut rng, count, samples);
            let one = tiled_len(1, samples);
            let base: (Vec<f32>, Vec<f32>) = (
                (0..one)
                    .map(|k| if k < samples { 0.3 } else { 0.0 })
                    .collect(),
                (0..one)
                    .map(|k| if k < samples { -0.2 } else { 0.0 })
                    .collect(),
            );
            let weights: Vec<Complex32> = (0..steps)
                .map(|j| Complex32::from_polar(1.0, j as f32 * 0.7))
                .collect();
            let mut results = Vec::new();
            for &(name, kernel) in &kernels {
                let (mut re, mut im) = (inputs[0].clone(), inputs[1].clone());
                let m = sums_len(steps, samples);
                let (mut sr, mut si) = (vec![f32::NAN; m], vec![f32::NAN; m]);
                let bank = Bank {
                    re: &mut re,
                    im: &mut im,
                    step_re: &inputs[2],
                    step_im: &inputs[3],
                    count,
                    samples,
                };
                let b = use_base.then_some((&base.0[..], &base.1[..]));
                let w = use_weights.then_some(&weights[..]);
                kernel(bank, steps, b, w, &mut sr, &mut si);
                // f64 reference: z_v·w_v^j summed, plus base, times weight.
                let mut worst: f64 = 0.0;
                for k in 0..samples {
                    for j in 0..steps {
                        let mut want = if use_base {
                            Complex64::new(0.3, -0.2)
                        } else {
                            Complex64::new(0.0, 0.0)
                        };
                        for v in 0..count {
                            let z = get(&inputs[0], &inputs[1], count, v, k);
                            let s = get(&inputs[2], &inputs[3], count, v, k);
                            want += z * s.powu(j as u32);
                        }
                        if use_weights {
                            let c = weights[j];
                            want *= Complex64::new(c.re as f64, c.im as f64);
                        }
                        let got = get_sum(&sr, &si, steps, j, k);
                        worst = worst.max((got - want).norm());
                    }
                    // The bank is left advanced by `steps`.
                    for v in 0..count {
                        let z = get(&inputs[0], &inputs[1], count, v, k);
                        let s = get(&inputs[2], &inputs[3], count, v, k);
                        let want = z * s.powu(steps as u32);
                        let got = get(&re, &im, count, v, k);
                        assert!(
                            (got - want).norm() <= 2.5e-7 * steps as f64 + 1e-7,
                            "{name} {count}×{samples}×{steps}: bank {got} vs {want}"
                        );
                    }
                }
                // Drift ≤ 2.5e-7 per step and vector, plus f32 sums of ≤ 17 terms.
                let bound = (count as f64 + 1.0) * (2.5e-7 * steps as f64 + 1.2e-6);
                assert!(
                    worst <= bound,
                    "{name} {count}×{samples}×{steps} base {use_base} weights {use_weights}: {worst:e} > {bound:e}"
                );
                results.push((sr, si));
            }
            // Padding lanes aside, the backends agree to f32 rounding.
            for (other, (name, _)) in results.iter().zip(&kernels).skip(1) {
                for k in 0..samples {
                    for j in 0..steps {
                        let a = get_sum(&results[0].0, &results[0].1, steps, j, k);
                        let b = get_sum(&other.0, &other.1, steps, j, k);
                        let tol = (count as f64 + 1.0) * 3e-7 * steps as f64 + 1e-6;
                        assert!((a - b).norm() <= tol, "{name}: {a} vs {b}");
                    }
                }
            }
        }
    }
}

#[test]
fn rows_are_written_or_added_scaled_at_the_chain_positions() {
    for (samples, steps, stride, first) in
        [(1, 1, 1, 0), (13, 4, 3, 2), (256, 10, 8, 5), (7, 3, 1, 0)]
    {
        let n = sums_len(steps, samples);
        let re: Vec<f32> = (0..n).map(|i| i as f32).collect();
        let im: Vec<f32> = (0..n).map(|i| -(i as f32) * 0.5).collect();
        let rows = first + (steps - 1) * stride + 2;
        for (update, descending) in [
            (RowUpdate::Write, false),
            (RowUpdate::Add, false),
            (RowUpdate::Write, true),
            (RowUpdate::Add, true),
        ] {
            let mut out = vec![Complex32::new(1.0, 2.0); rows * samples];
            // Descending chains start from the last row of the ascending one.
            let top = first + (steps - 1) * stride;
            let chain = Chain {
                first: if descending { top } else { first },
                stride,
                steps,
                descending,
            };
            tiled_to_rows(&re, &im, samples, chain, update, 0.25, &mut out).unwrap();
            for row in 0..rows {
                for k in 0..samples {
                    let got = out[row * samples + k];
                    let on_chain = row >= first
                        && (row - first) % stride == 0
                        && (row - first) / stride < steps;
                    let want = if on_chain {
                        let up = (row - first) / stride;
                        let j = if descending { steps - 1 - up } else { up };
                        let i = sums_index(steps, j, k);
                        let v = Complex32::new(0.25 * re[i], 0.25 * im[i]);
                        match update {
                            RowUpdate::Write => v,
                            RowUpdate::Add => Complex32::new(1.0, 2.0) + v,
                        }
                    } else {
                        Complex32::new(1.0, 2.0)
                    };
                    assert_eq!(got, want, "row {row} sample {k} {update:?}");
                }
            }
        }
    }
}

#[test]
fn row_writes_are_bit_identical_across_backends() {
    let mut rng = Rng(11);
    for (samples, steps) in [(1, 1), (7, 3), (8, 2), (13, 5), (256, 64), (300, 9)] {
        let n = sums_len(steps, samples);
        let re: Vec<f32> = (0..n).map(|_| (rng.unit() - 0.5) as f32 * 1e3).collect();
        let im: Vec<f32> = (0..n).map(|_| (rng.unit() - 0.5) as f32 * 1e-3).collect();
        let start: Vec<Complex32> = (0..samples)
            .map(|_| Complex32::new(rng.unit() as f32, -(rng.unit() as f32)))
            .collect();
        let scale = 0.3_f32 + rng.unit() as f32;
        for update in [RowUpdate::Write, RowUpdate::Add] {
            for j in [0, steps / 2, steps - 1] {
                let mut a = start.clone();
                scalar::oscillator::tiles_to_row(&re, &im, steps, j, update, scale, &mut a);
                let bits = |v: &[Complex32]| {
                    v.iter()
                        .map(|z| (z.re.to_bits(), z.im.to_bits()))
                        .collect::<Vec<_>>()
                };
                let kernels: Vec<(_, RowKernel)> = simd_backends!(oscillator::tiles_to_row);
                for (name, kernel) in kernels {
                    let mut b = start.clone();
                    kernel(&re, &im, steps, j, update, scale, &mut b);
                    assert_eq!(
                        bits(&a),
                        bits(&b),
                        "{name} {samples} × {steps}, step {j}, {update:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn tiled_tones_are_bit_identical_across_backends() {
    let mut rng = Rng(5);
    for count in [1, 2, 3, 5] {
        for samples in [1, 7, 8, 300] {
            let tones: Vec<QuadraticTone> = (0..count)
                .map(|_| {
                    QuadraticTone::from_turns(
                        1e5 * rng.unit(),
                        rng.unit() - 0.5,
                        1e-6 * (rng.unit() - 0.5),
                        Complex32::new(rng.unit() as f32, -(rng.unit() as f32)),
                    )
                })
                .collect();
            let n = tiled_len(count, samples);
            let mut planes = [
                vec![0.0_f32; n],
                vec![0.0_f32; n],
                vec![0.0_f32; n],
                vec![0.0_f32; n],
            ];
            let [a, b, c, d] = &mut planes;
            scalar::tones_to_tiled(&tones, samples, a, b);
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let kernels: Vec<(_, TiledKernel)> = simd_backends!(tones_to_tiled);
            for (name, kernel) in kernels {
                c.fill(f32::NAN);
                d.fill(f32::NAN);
                kernel(&tones, samples, c, d);
                assert_eq!(bits(a), bits(c), "{name} {count} tones × {samples}");
                assert_eq!(bits(b), bits(d), "{name} {count} tones × {samples}");
            }
        }
    }
}

#[test]
fn bad_lengths_and_chains_are_errors() {
    let (mut re, mut im) = ([0.0_f32; 8], [0.0_f32; 8]);
    let w = [0.0_f32; 8];
    // Sums of two steps of one sample.
    let (mut sr, mut si) = ([0.0_f32; 32], [0.0_f32; 32]);
    assert_eq!(sums_len(2, 1), 32);
    let b = Bank {
        re: &mut re,
        im: &mut im,
        step_re: &w,
        step_im: &w[..7],
        count: 1,
        samples: 1,
    };
    assert_eq!(
        advance_sum(b, None, None, &mut sr, &mut si),
        Err(KernelError::LengthMismatch {
            expected: 8,
            actual: 7
        })
    );
    let b = Bank {
        re: &mut re,
        im: &mut im,
        step_re: &w,
        step_im: &w,
        count: 1,
        samples: 1,
    };
    assert_eq!(
        advance_sum(b, None, Some(&[Complex32::new(1.0, 0.0)]), &mut sr, &mut si),
        Err(KernelError::LengthMismatch {
            expected: 2,
            actual: 1
        })
    );
    let b = Bank {
        re: &mut re,
        im: &mut im,
        step_re: &w,
        step_im: &w,
        count: 1,
        samples: 1,
    };
    assert_eq!(
        advance_sum(b, Some((&w[..4], &w[..4])), None, &mut sr, &mut si),
        Err(KernelError::LengthMismatch {
            expected: 8,
            actual: 4
        })
    );
    let b = Bank {
        re: &mut re,
        im: &mut im,
        step_re: &w,
        step_im: &w,
        count: 1,
        samples: 1,
    };
    assert_eq!(
        advance_sum(b, None, None, &mut sr[..20], &mut si[..20]),
        Err(KernelError::LengthMismatch {
            expected: 24,
            actual: 20
        })
    );
    let mut out = [Complex32::new(0.0, 0.0); 3];
    let chain = |first, stride, steps| Chain {
        first,
        stride,
        steps,
        descending: false,
    };
    // A descending chain may not pass below row 0.
    let down = Chain {
        first: 1,
        stride: 1,
        steps: 3,
        descending: true,
    };
    let (dr, di) = ([0.0_f32; 40], [0.0_f32; 40]);
    assert!(matches!(
        tiled_to_rows(&dr, &di, 1, down, RowUpdate::Add, 1.0, &mut out),
        Err(KernelError::OutOfDomain { .. })
    ));
    assert_eq!(
        tiled_to_rows(
            &sr,
            &si,
            1,
            chain(0, 2, 2),
            RowUpdate::Add,
            1.0,
            &mut out[..2]
        ),
        Err(KernelError::LengthMismatch {
            expected: 3,
            actual: 2
        })
    );
    assert!(matches!(
        tiled_to_rows(&sr, &si, 1, chain(0, 0, 2), RowUpdate::Add, 1.0, &mut out),
        Err(KernelError::OutOfDomain { .. })
    ));
    assert_eq!(
        tiled_to_rows(
            &sr[..8],
            &si,
            1,
            chain(0, 1, 2),
            RowUpdate::Add,
            1.0,
            &mut out
        ),
        Err(KernelError::LengthMismatch {
            expected: 32,
            actual: 8
        })
    );
    assert_eq!(
        tiled_to_rows(&sr, &si, 2, chain(0, 1, 1), RowUpdate::Add, 1.0, &mut out),
        Err(KernelError::LengthMismatch {
            expected: 24,
            actual: 32
        })
    );
    // A usize overflow in the chain's last row is an error, not a panic.
    assert!(
        tiled_to_rows(
            &sr,
            &si,
            1,
            chain(usize::MAX, 1, 2),
            RowUpdate::Add,
            1.0,
            &mut out
        )
        .is_err()
    );
    // Tiles through the public seeding function keep their padding at zero.
    let t = [QuadraticTone::from_turns(0.1, 0.2, 0.0, Complex32::new(1.0, 0.0)); 3];
    let (mut a, mut b) = (vec![5.0; tiled_len(3, 3)], vec![5.0; tiled_len(3, 3)]);
    tones_to_tiled(&t, 3, &mut a, &mut b).unwrap();
    for v in 0..3 {
        for k in 3..8 {
            assert_eq!(a[tiled_index(3, v, k)], 0.0);
        }
    }
}
