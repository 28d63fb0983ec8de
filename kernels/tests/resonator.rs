//! The resonator-bank kernel against a slow f64 reference (exact phasor
//! powers), the SIMD backend against the scalar one, and the documented
//! error bound over a long run.
#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use beatsim_kernels::KernelError;
#[cfg(target_arch = "x86_64")]
use beatsim_kernels::backends::avx2;
use beatsim_kernels::backends::{portable, scalar};
use beatsim_kernels::factored::{tiled_index, tiled_len, tiles};
use beatsim_kernels::oscillator::{sums_index, sums_len};
use beatsim_kernels::resonator::{ResonatorBank, Successors, advance, step_rounding};
use num_complex::{Complex32, Complex64};

mod common;

use common::{SplitMix64 as Rng, U};

fn get(re: &[f32], im: &[f32], count: usize, v: usize, k: usize) -> Complex64 {
    let i = tiled_index(count, v, k);
    Complex64::new(re[i] as f64, im[i] as f64)
}

/// Step `j`, sample `k` of a sums plane pair of `steps` steps.
fn get_sum(re: &[f32], im: &[f32], steps: usize, j: usize, k: usize) -> Complex64 {
    let i = sums_index(steps, j, k);
    Complex64::new(re[i] as f64, im[i] as f64)
}

/// (vectors, shifted share, samples, steps): one of each, tails, every
/// group width (3, 2, 1) and, over the tiles, every mix of forms in a
/// group (each tile of each vector is shifted with the given probability),
/// odd and even step counts.
const SHAPES: [(usize, f64, usize, usize); 10] = [
    (1, 0.0, 1, 1),
    (0, 0.0, 9, 3),
    (3, 0.5, 13, 5),
    (16, 0.4, 256, 40),
    (7, 0.7, 31, 17),
    (9, 1.0, 64, 2),
    (2, 0.5, 7, 100),
    (5, 0.3, 8, 1),
    (4, 0.0, 16, 6),
    (11, 0.6, 256, 64),
];

type Kernel = fn(
    ResonatorBank<'_>,
    usize,
    bool,
    Successors<'_>,
    Option<(&[f32], &[f32])>,
    Option<&[Complex32]>,
    &mut [f32],
    &mut [f32],
);

/// A vector's exact sequence `A·e^{j(φ + s·m·θ)}` (`s = −1` backwards):
/// amplitude, start phase and forward step phase (rad); plain vectors have
/// `|sin θ| ≥ sin(π/4)`, shifted ones `|cos θ| ≥ sin(π/4)`.
#[derive(Clone, Copy)]
struct Tone {
    amplitude: f64,
    phase: f64,
    step: f64,
    shifted: bool,
    backwards: bool,
}

impl Tone {
    fn at(self, m: f64) -> Complex64 {
        let s = if self.backwards { -1.0 } else { 1.0 };
        Complex64::from_polar(self.amplitude, self.phase + s * m * self.step)
    }

    fn coefficient(self) -> f64 {
        if self.shifted {
            2.0 * self.step.sin()
        } else {
            2.0 * self.step.cos()
        }
    }
}

fn random_tone(rng: &mut Rng, shifted: bool, backwards: bool) -> Tone {
    let quarter = std::f64::consts::FRAC_PI_4;
    let side = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
    // Plain: θ within π/4 of ±π/2; shifted: within π/4 of 0 or π.
    let step = if shifted {
        rng.range(-quarter, quarter)
            + if rng.unit() < 0.5 {
                0.0
            } else {
                std::f64::consts::PI
            }
    } else {
        side * rng.range(quarter, 3.0 * quarter)
    };
    Tone {
        amplitude: rng.range(0.1, 1.0),
        phase: rng.range(-3.2, 3.2),
        step,
        shifted,
        backwards,
    }
}

/// Planes (u₀, u₁, c, w = e^{jθ}) of the tones, each value rounded once.
fn planes(tones: &[Tone], count: usize, samples: usize) -> [Vec<f32>; 7] {
    let n = tiled_len(count, samples);
    let mut out = [0; 7].map(|_| vec![0.0_f32; n]);
    for v in 0..count {
        for k in 0..samples {
            let t = tones[v * samples + k];
            let i = tiled_index(count, v, k);
            let (y0, y1) = (t.at(0.0), t.at(1.0));
            out[0][i] = y0.re as f32;
            out[1][i] = y0.im as f32;
            out[2][i] = y1.re as f32;
            out[3][i] = y1.im as f32;
            out[4][i] = t.coefficient() as f32;
            out[5][i] = t.step.cos() as f32;
            out[6][i] = t.step.sin() as f32;
        }
    }
    out
}

#[test]
fn advance_backends_match_the_f64_reference() {
    let mut rng = Rng(23);
    // Every backend, with whether its multiply-subtracts are fused.
    #[allow(unused_mut)]
    let mut kernels: Vec<(&str, Kernel, bool)> = vec![
        (
            "scalar",
            scalar::resonator::advance,
            scalar::resonator::FUSED,
        ),
        ("portable", portable::resonator::advance, portable::FUSED),
    ];
    #[cfg(target_arch = "x86_64")]
    if avx2::supported() {
        kernels.push(("avx2", avx2::resonator::advance, avx2::FUSED));
    }
    for &(count, share, samples, steps) in &SHAPES {
        for case in 0..4 {
            let (use_base, use_weights, backwards) = (case != 1, case >= 2, case % 2 == 1);
            let shifted: Vec<bool> = (0..count * tiles(samples))
                .map(|_| rng.unit() < share)
                .collect();
            let tones: Vec<Tone> = (0..count * samples)
                .map(|i| {
                    let (v, k) = (i / samples, i % samples);
                    random_tone(&mut rng, shifted[(k / 8) * count + v], backwards)
                })
                .collect();
            let inputs = planes(&tones, count, samples);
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
            for &(name, kernel, fused) in &kernels {
                let [mut re, mut im, mut nr, mut ni, c, wr, wi] = inputs.clone();
                // Half the cases start from the phasors (the successors
                // left as garbage), half from the exact successors.
                let successors = if case % 3 == 0 {
                    nr.fill(f32::NAN);
                    ni.fill(f32::NAN);
                    Successors::Phasors { re: &wr, im: &wi }
                } else {
                    Successors::Held
                };
                let m = sums_len(steps, samples);
                let (mut sr, mut si) = (vec![f32::NAN; m], vec![f32::NAN; m]);
                let bank = ResonatorBank {
                    re: &mut re,
                    im: &mut im,
                    next_re: &mut nr,
                    next_im: &mut ni,
                    coefficient: &c,
                    count,
                    samples,
                    shifted: &shifted,
                };
                let b = use_base.then_some((&base.0[..], &base.1[..]));
                let w = use_weights.then_some(&weights[..]);
                kernel(bank, steps, backwards, successors, b, w, &mut sr, &mut si);
                // Documented bound per vector: the start pair (2u, amplified
                // by ≤ √2 with |sin θ| or |cos θ| ≥ 1/√2 by form), then per
                // step the coefficient's phase slip (δc/2 ≤ u/2) plus the
                // backend's rounding (|c| ≤ √2; see `step_rounding`),
                // amplified alike.
                let rounding = if fused {
                    U
                } else {
                    (1.0 + std::f64::consts::SQRT_2) * U
                };
                let per_step = U / 2.0 + rounding;
                let vector_bound =
                    |j: usize| std::f64::consts::SQRT_2 * (4.0 * U + j as f64 * per_step);
                let mut worst: f64 = 0.0;
                let mut worst_bound: f64 = f64::INFINITY;
                for k in 0..samples {
                    for j in 0..steps {
                        let mut want = if use_base {
                            Complex64::new(0.3, -0.2)
                        } else {
                            Complex64::new(0.0, 0.0)
                        };
                        let mut amplitude = want.norm();
                        for v in 0..count {
                            let y = tones[v * samples + k].at(j as f64);
                            amplitude += y.norm();
                            want += y;
                        }
                        if use_weights {
                            let c = weights[j];
                            want *= Complex64::new(c.re as f64, c.im as f64);
                        }
                        let got = get_sum(&sr, &si, steps, j, k);
                        // Vector errors plus an f32 sum of ≤ count + 1 terms
                        // and the weight's product.
                        let bound =
                            count as f64 * vector_bound(j) + (count as f64 + 4.0) * U * amplitude;
                        let err = (got - want).norm();
                        if err / bound > worst / worst_bound {
                            (worst, worst_bound) = (err, bound);
                        }
                    }
                    // The bank is left advanced by `steps`: y_steps, y_{steps+1}.
                    for v in 0..count {
                        let t = tones[v * samples + k];
                        for (plane, j) in [((&re, &im), steps), ((&nr, &ni), steps + 1)] {
                            let got = get(plane.0, plane.1, count, v, k);
                            let want = t.at(j as f64);
                            assert!(
                                (got - want).norm() <= vector_bound(j),
                                "{name} {count}×{samples}×{steps}: state {got} vs {want}"
                            );
                        }
                    }
                }
                assert!(
                    worst <= worst_bound,
                    "{name} {count}/{share}×{samples}×{steps} backwards {backwards}: {worst:e} > {worst_bound:e}"
                );
                results.push((sr, si));
            }
            // Padding lanes aside, the backends agree to f32 rounding.
            for (other, (name, _, _)) in results.iter().zip(&kernels).skip(1) {
                for k in 0..samples {
                    for j in 0..steps {
                        let a = get_sum(&results[0].0, &results[0].1, steps, j, k);
                        let b = get_sum(&other.0, &other.1, steps, j, k);
                        let tol = (count as f64 + 1.0) * (3.0 * U * j as f64 + 8.0 * U);
                        assert!(
                            (a - b).norm() <= tol,
                            "{name} {count}×{samples}×{steps}: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_shifted_bank_reproduces_a_near_dc_tone_without_amplification() {
    // x_m = e^{jθm} with θ = 0.001 rad: run plain, the recurrence would
    // amplify its rounding by 1/sin θ = 1000; run shifted (c = 2 sin θ), it
    // stays within the bound amplified by 1/cos θ ≈ 1.
    let theta = 0.001_f64;
    let steps = 4096;
    let x = |j: f64| Complex64::from_polar(1.0, theta * j);
    let y1 = x(1.0);
    let (mut re, mut im) = ([0.0_f32; 8], [0.0_f32; 8]);
    let (mut nr, mut ni) = ([0.0_f32; 8], [0.0_f32; 8]);
    (re[0], nr[0], ni[0]) = (1.0, y1.re as f32, y1.im as f32);
    let coefficient = [(2.0 * theta.sin()) as f32; 8];
    let bank = ResonatorBank {
        re: &mut re,
        im: &mut im,
        next_re: &mut nr,
        next_im: &mut ni,
        coefficient: &coefficient,
        count: 1,
        samples: 1,
        shifted: &[true],
    };
    let m = sums_len(steps, 1);
    let (mut sr, mut si) = (vec![0.0; m], vec![0.0; m]);
    advance(bank, false, Successors::Held, None, None, &mut sr, &mut si).unwrap();
    let per_step = U / 2.0 + step_rounding(2.0);
    for j in 0..steps {
        let got = get_sum(&sr, &si, steps, j, 0);
        let bound = (4.0 * U + j as f64 * per_step) / theta.cos() + U;
        let err = (got - x(j as f64)).norm();
        assert!(err <= bound, "step {j}: {err:e} > {bound:e}");
    }
}

#[test]
fn a_million_steps_stay_within_the_documented_bound() {
    // The hard case "long accumulation": 10⁶ steps of one resonator at a
    // step phase of 1 rad (|sin θ| = 0.84), bound (start + j·per step)/|sin θ|.
    let theta = 1.0_f64;
    let steps = 1_000_000;
    let x = |j: f64| Complex64::from_polar(1.0, theta * j);
    let mut state = [1.0_f32, 0.0, x(1.0).re as f32, x(1.0).im as f32];
    let c = (2.0 * theta.cos()) as f32;
    let coefficient = [c; 8];
    let chunk = 1000;
    let mut worst_ratio: f64 = 0.0;
    let per_step = U / 2.0 + step_rounding(2.0 * theta.cos());
    for block in 0..steps / chunk {
        let (mut re, mut im, mut nr, mut ni) =
            ([0.0_f32; 8], [0.0_f32; 8], [0.0_f32; 8], [0.0_f32; 8]);
        (re[0], im[0], nr[0], ni[0]) = (state[0], state[1], state[2], state[3]);
        let bank = ResonatorBank {
            re: &mut re,
            im: &mut im,
            next_re: &mut nr,
            next_im: &mut ni,
            coefficient: &coefficient,
            count: 1,
            samples: 1,
            shifted: &[false],
        };
        let m = sums_len(chunk, 1);
        let (mut sr, mut si) = (vec![0.0; m], vec![0.0; m]);
        advance(bank, false, Successors::Held, None, None, &mut sr, &mut si).unwrap();
        state = [re[0], im[0], nr[0], ni[0]];
        for i in (0..chunk).step_by(97) {
            let j = block * chunk + i;
            let got = get_sum(&sr, &si, chunk, i, 0);
            let bound = (4.0 * U + j as f64 * per_step) / theta.sin();
            worst_ratio = worst_ratio.max((got - x(j as f64)).norm() / bound);
        }
    }
    assert!(worst_ratio <= 1.0, "error / bound = {worst_ratio}");
}

#[test]
fn mismatched_lengths_are_typed_errors() {
    let (mut re, mut im, mut nr, mut ni) = ([0.0_f32; 8], [0.0_f32; 8], [0.0_f32; 8], [0.0_f32; 8]);
    let c = [0.0_f32; 7];
    let bank = ResonatorBank {
        re: &mut re,
        im: &mut im,
        next_re: &mut nr,
        next_im: &mut ni,
        coefficient: &c,
        count: 1,
        samples: 1,
        shifted: &[false],
    };
    // Sums of one step of one sample.
    let (mut sr, mut si) = ([0.0_f32; 24], [0.0_f32; 24]);
    assert_eq!(
        advance(bank, false, Successors::Held, None, None, &mut sr, &mut si),
        Err(KernelError::LengthMismatch {
            expected: 8,
            actual: 7
        })
    );
    let c = [0.0_f32; 8];
    let (mut re, mut im, mut nr, mut ni) = ([0.0_f32; 8], [0.0_f32; 8], [0.0_f32; 8], [0.0_f32; 8]);
    let bank = ResonatorBank {
        re: &mut re,
        im: &mut im,
        next_re: &mut nr,
        next_im: &mut ni,
        coefficient: &c,
        count: 1,
        samples: 1,
        shifted: &[false],
    };
    let w = [Complex32::new(1.0, 0.0); 2];
    assert_eq!(
        advance(
            bank,
            false,
            Successors::Held,
            None,
            Some(&w),
            &mut sr,
            &mut si
        ),
        Err(KernelError::LengthMismatch {
            expected: 1,
            actual: 2
        })
    );
    let bank = ResonatorBank {
        re: &mut re,
        im: &mut im,
        next_re: &mut nr,
        next_im: &mut ni,
        coefficient: &c,
        count: 1,
        samples: 1,
        shifted: &[false],
    };
    assert_eq!(
        advance(
            bank,
            false,
            Successors::Held,
            None,
            None,
            &mut sr[..20],
            &mut si[..20]
        ),
        Err(KernelError::LengthMismatch {
            expected: 24,
            actual: 20
        })
    );
    // One form per tile and vector.
    for shifted in [&[false, true][..], &[][..]] {
        let bank = ResonatorBank {
            re: &mut re,
            im: &mut im,
            next_re: &mut nr,
            next_im: &mut ni,
            coefficient: &c,
            count: 1,
            samples: 1,
            shifted,
        };
        assert_eq!(
            advance(bank, false, Successors::Held, None, None, &mut sr, &mut si),
            Err(KernelError::LengthMismatch {
                expected: 1,
                actual: shifted.len()
            })
        );
    }
}
