//! The false-alarm expressions for cells that integrate `L` looks (each
//! cell, the CUT included, a sum of `L` unit exponentials, `Γ(L, 1)`),
//! checked independently of the detectors:
//!
//! - 1 look reproduces the exponential expressions bit for bit;
//! - CA, SO, GO and OS against Monte Carlo on `Γ(L)` training cells: for a
//!   `Γ(L)` CUT independent of `Z`, `P(CUT > T·Z) = E[Q(L, T·Z)]` with
//!   `Q(L, x) = e^{−x} Σ_{m<L} x^m/m!`, whose sample mean has a much
//!   smaller variance than the 0/1 indicator (5 standard errors);
//! - SO and GO against the exact double sum for small halves;
//! - the figures of issue 15 item 2: what the one-look factor gives on
//!   `L`-look cells, and how many dB too high it is.

mod cfar_common;

use beatsim_kernels::KernelError;
use beatsim_kernels::cfar::{
    AxisWindow, Cfar1d, Cfar2d, CfarKind, EdgePolicy, MapShape, TrainingStatistic,
    false_alarm_probability, false_alarm_probability_with_looks, mean_noise_ratio,
    mean_noise_ratio_with_looks, threshold_factor, threshold_factor_with_looks,
};
use cfar_common::SplitMix64;

/// `Q(L, x) = e^{−x} Σ_{m<L} x^m/m!`, directly.
fn poisson_survival(looks: usize, x: f64) -> f64 {
    let (mut term, mut sum) = ((-x).exp(), 0.0);
    for m in 0..looks {
        if m > 0 {
            term *= x / m as f64;
        }
        sum += term;
    }
    sum
}

/// Sample mean and standard error.
fn mean_and_error(samples: &[f64]) -> (f64, f64) {
    let m = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / m;
    let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1.0);
    (mean, (var / m).sqrt())
}

fn assert_close(what: &str, exact: f64, (mean, se): (f64, f64)) {
    let z = (exact - mean) / se;
    println!("{what}: exact {exact:.6e}, Monte Carlo {mean:.6e} ± {se:.1e} (z = {z:+.2})");
    assert!(z.abs() <= 5.0, "{what}: {exact} vs {mean} ± {se}");
}

/// A cell of `looks` looks: the sum of `looks` unit exponentials.
fn cell(rng: &mut SplitMix64, looks: usize) -> f64 {
    (0..looks).map(|_| rng.exponential()).sum()
}

fn statistics() -> Vec<TrainingStatistic> {
    vec![
        TrainingStatistic::Mean { cells: 12 },
        TrainingStatistic::Mean { cells: 290 },
        TrainingStatistic::SmallestOf {
            before: 3,
            after: 9,
        },
        TrainingStatistic::SmallestOf {
            before: 36,
            after: 36,
        },
        TrainingStatistic::GreatestOf {
            before: 1,
            after: 5,
        },
        TrainingStatistic::GreatestOf {
            before: 16,
            after: 16,
        },
        TrainingStatistic::OrderStatistic { cells: 12, rank: 9 },
        TrainingStatistic::OrderStatistic {
            cells: 72,
            rank: 54,
        },
    ]
}

#[test]
fn one_look_is_the_exponential_model_bit_for_bit() {
    for s in statistics() {
        for p in [0.5, 1e-3, 1e-6, 1e-12] {
            assert_eq!(
                threshold_factor_with_looks(s, 1, p).unwrap().to_bits(),
                threshold_factor(s, p).unwrap().to_bits(),
                "{s:?} {p}"
            );
        }
        for t in [0.0, 0.7, 5.0, 40.0] {
            assert_eq!(
                false_alarm_probability_with_looks(s, 1, t).to_bits(),
                false_alarm_probability(s, t).to_bits()
            );
        }
        assert_eq!(
            mean_noise_ratio_with_looks(s, 1).to_bits(),
            mean_noise_ratio(s).to_bits()
        );
    }
}

#[test]
fn factors_invert_the_probability_for_every_statistic() {
    for s in statistics() {
        for looks in [2, 4, 8, 16] {
            for p in [0.3, 1e-2, 1e-4, 1e-6, 1e-10] {
                let t = threshold_factor_with_looks(s, looks, p).unwrap();
                let back = false_alarm_probability_with_looks(s, looks, t);
                assert!(
                    (back / p - 1.0).abs() < 1e-11,
                    "{s:?} L = {looks} p = {p}: T = {t}, P_fa(T) = {back}"
                );
                // more looks, less spread: a lower factor than one look's
                // (below P ≈ 0.3, where the CUT's tail dominates)
                if p <= 1e-2 {
                    assert!(t < threshold_factor(s, p).unwrap(), "{s:?} {looks} {p}");
                }
            }
        }
    }
}

#[test]
fn expressions_match_monte_carlo() {
    let mut rng = SplitMix64(0x100c_5eed);
    for looks in [2_usize, 4, 8] {
        for s in statistics() {
            let cells = s.cells();
            let draws = 400_000 / cells.max(8);
            let t = threshold_factor_with_looks(s, looks, 1e-3).unwrap();
            let mut buf = vec![0.0; cells];
            let (mut p, mut z) = (Vec::with_capacity(draws), Vec::with_capacity(draws));
            for _ in 0..draws {
                for c in buf.iter_mut() {
                    *c = cell(&mut rng, looks);
                }
                let stat = match s {
                    TrainingStatistic::Mean { cells } => buf.iter().sum::<f64>() / cells as f64,
                    TrainingStatistic::SmallestOf { before, .. }
                    | TrainingStatistic::GreatestOf { before, .. } => {
                        let x = buf[..before].iter().sum::<f64>() / before as f64;
                        let y = buf[before..].iter().sum::<f64>() / (cells - before) as f64;
                        if matches!(s, TrainingStatistic::SmallestOf { .. }) {
                            x.min(y)
                        } else {
                            x.max(y)
                        }
                    }
                    TrainingStatistic::OrderStatistic { rank, .. } => {
                        buf.sort_by(f64::total_cmp);
                        buf[rank - 1]
                    }
                };
                p.push(poisson_survival(looks, t * stat));
                z.push(stat / looks as f64);
            }
            let what = format!("{s:?} L = {looks}");
            assert_close(
                &format!("P_fa {what}"),
                false_alarm_probability_with_looks(s, looks, t),
                mean_and_error(&p),
            );
            assert_close(
                &format!("E[Z]/L {what}"),
                mean_noise_ratio_with_looks(s, looks),
                mean_and_error(&z),
            );
        }
    }
}

/// `E[Q(L, T·X/a)·1{Y/b > X/a}]` for `X ~ Γ(aL)`, `Y ~ Γ(bL)`: the double
/// sum `Σ_{j<bL} Σ_{m<L} (aL−1+m+j)!/((aL−1)! m! j!) (T/a)^m (b/a)^j u^{−(aL+m+j)}`,
/// `u = 1 + T/a + b/a`, term by term in logs (slow, obviously right).
fn smallest_of_part(a: usize, b: usize, looks: usize, t: f64) -> f64 {
    let (af, bf) = (a as f64, b as f64);
    let big_a = (a * looks) as f64;
    let u = 1.0 + t / af + bf / af;
    let ln_fact = |n: f64| libm::lgamma(n + 1.0);
    let mut sum = 0.0;
    for j in 0..b * looks {
        for m in 0..looks {
            let (jf, mf) = (j as f64, m as f64);
            let ln_term =
                ln_fact(big_a - 1.0 + mf + jf) - ln_fact(big_a - 1.0) - ln_fact(mf) - ln_fact(jf)
                    + mf * (t / af).ln()
                    + jf * (bf / af).ln()
                    - (big_a + mf + jf) * u.ln();
            sum += ln_term.exp();
        }
    }
    sum
}

#[test]
fn halves_match_the_exact_double_sum() {
    for (a, b) in [(1, 1), (2, 5), (4, 4), (3, 9)] {
        for looks in [2, 4, 8] {
            for t in [0.5, 2.0, 6.0] {
                let so = TrainingStatistic::SmallestOf {
                    before: a,
                    after: b,
                };
                let go = TrainingStatistic::GreatestOf {
                    before: a,
                    after: b,
                };
                let exact_so = smallest_of_part(a, b, looks, t) + smallest_of_part(b, a, looks, t);
                let mean = |cells| {
                    false_alarm_probability_with_looks(TrainingStatistic::Mean { cells }, looks, t)
                };
                let exact_go = mean(a) + mean(b) - exact_so;
                let got_so = false_alarm_probability_with_looks(so, looks, t);
                let got_go = false_alarm_probability_with_looks(go, looks, t);
                // the reference's lgamma sums carry ≈ 10⁻¹³ per term
                assert!(
                    (got_so / exact_so - 1.0).abs() < 1e-9,
                    "SO({a}, {b}) L = {looks} T = {t}: {got_so} vs {exact_so}"
                );
                assert!(
                    (got_go / exact_go - 1.0).abs() < 1e-9,
                    "GO({a}, {b}) L = {looks} T = {t}: {got_go} vs {exact_go}"
                );
            }
        }
    }
}

/// Issue 15 item 2's figures, S2's 290-cell CA window: the one-look
/// factor at a design 10⁻² gives 1.21·10⁻⁵ on 4-look cells and
/// 2.14·10⁻⁹ on 8-look cells; at 10⁻⁶ it is 4.20, 5.87 and 7.24 dB above
/// the `L`-look factor for 4, 8 and 16 looks (the 4.2 / 5.9 / 7.3,
/// measured).
#[test]
fn the_one_look_factor_is_far_too_high_on_integrated_cells() {
    let ca = TrainingStatistic::Mean { cells: 290 };
    let t1 = threshold_factor(ca, 1e-2).unwrap();
    let p4 = false_alarm_probability_with_looks(ca, 4, t1);
    let p8 = false_alarm_probability_with_looks(ca, 8, t1);
    println!("one-look factor at 1e-2: P_fa = {p4:.3e} (4 looks), {p8:.3e} (8 looks)");
    assert!((p4 / 1.206e-5 - 1.0).abs() < 0.01, "{p4}");
    assert!((p8 / 2.14e-9 - 1.0).abs() < 0.01, "{p8}");
    let t1 = threshold_factor(ca, 1e-6).unwrap();
    for (looks, db) in [(4, 4.20), (8, 5.87), (16, 7.24)] {
        let tl = threshold_factor_with_looks(ca, looks, 1e-6).unwrap();
        let excess = 10.0 * (t1 / tl).log10();
        println!("1e-6, {looks} looks: one-look factor {excess:.3} dB too high");
        assert!((excess - db).abs() < 0.005, "{looks}: {excess} dB");
    }
}

#[test]
fn zero_looks_are_rejected() {
    let ca = TrainingStatistic::Mean { cells: 8 };
    assert_eq!(
        threshold_factor_with_looks(ca, 0, 1e-3),
        Err(KernelError::OutOfRange { parameter: "looks" })
    );
    assert!(false_alarm_probability_with_looks(ca, 0, 1.0).is_nan());
    assert!(mean_noise_ratio_with_looks(ca, 0).is_nan());
}

/// The detectors take the looks into every window shape: on a map of
/// ones a CA threshold is the factor itself (to `f32` rounding), `T(N_cell, L)`, in the
/// interior and at a clipped corner (21 of the 72 cells), whether the
/// edge factors are solved beforehand or per run; GO's per-run and
/// beforehand thresholds agree bit for bit. `with_looks` re-solves the
/// interior factor and drops an edge table; 0 looks are rejected.
#[test]
fn detectors_solve_every_window_shape_for_the_looks() {
    let p = 1e-3;
    let w = AxisWindow::new(1, 3, EdgePolicy::Truncated);
    let shape = MapShape::new(16, 16);
    let ones = [1.0_f32; 256];
    for looks in [1, 4] {
        let ca = Cfar2d::new(CfarKind::CellAveraging, [w, w], p)
            .unwrap()
            .with_looks(looks)
            .unwrap();
        assert_eq!(ca.looks(), looks);
        let interior = threshold_factor_with_looks(TrainingStatistic::Mean { cells: 72 }, looks, p);
        assert_eq!(ca.threshold_factor(), interior.unwrap());
        let mut scratch = vec![0.0; ca.scratch_len(shape)];
        let mut lazy = [0.0_f32; 256];
        ca.threshold_map(&ones, shape, &mut scratch, &mut lazy)
            .unwrap();
        let corner = threshold_factor_with_looks(TrainingStatistic::Mean { cells: 21 }, looks, p);
        // (T/N)·Σ of N ones, rounded to f32
        let close = |got: f32, want: f64| (f64::from(got) / want - 1.0).abs() < 1e-7;
        assert!(
            close(lazy[0], corner.unwrap()),
            "{looks} looks: {}",
            lazy[0]
        );
        assert!(close(lazy[8 * 16 + 8], interior.unwrap()));

        let go = Cfar2d::new(CfarKind::GreatestOf, [w, w], p)
            .unwrap()
            .with_looks(looks)
            .unwrap();
        let mut table = vec![0.0; go.edge_table_len()];
        let solved = go.with_edge_factors(&mut table).unwrap();
        let (mut a, mut b) = ([0.0_f32; 256], [0.0_f32; 256]);
        let map: Vec<f32> = (0..256).map(|i| 1.0 + (i % 7) as f32).collect();
        let mut scratch = vec![0.0; go.scratch_len(shape)];
        go.threshold_map(&map, shape, &mut scratch, &mut a).unwrap();
        solved
            .threshold_map(&map, shape, &mut scratch, &mut b)
            .unwrap();
        assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits));
        // with_looks drops the solved table: the scratch grows back
        let again = solved.with_looks(looks).unwrap();
        assert_eq!(again.scratch_len(shape), go.scratch_len(shape));
    }
    let one = Cfar1d::new(CfarKind::SmallestOf, w, p).unwrap();
    let eight = one.with_looks(8).unwrap();
    assert_eq!(eight.looks(), 8);
    let so = TrainingStatistic::SmallestOf {
        before: 3,
        after: 3,
    };
    assert_eq!(
        eight.threshold_factor(),
        threshold_factor_with_looks(so, 8, p).unwrap()
    );
    assert_eq!(
        one.with_looks(0),
        Err(KernelError::OutOfRange { parameter: "looks" })
    );
}
