//! The false-alarm expressions behind the threshold factors, checked
//! independently of the detectors:
//!
//! - CA against S2 eq 4.5 written out;
//! - SO, GO (equal and unequal halves), OS and the mean ratios `E[Z]/σ²`
//!   against Monte Carlo on exponential training cells. For a CUT that is
//!   exponential with unit mean and independent of `Z`,
//!   `P(CUT > T·Z) = E[exp(−T·Z)]`, so the sample mean of `exp(−T·Z)` is an
//!   unbiased estimate of `P_fa(T)` with a much smaller variance than the
//!   0/1 indicator; each estimate is compared within 5 standard errors;
//! - GO's difference form against a positive series without cancellation;
//! - the ordering of the factors of the kinds.

mod cfar_common;

use beatsim_kernels::cfar::{
    TrainingStatistic, false_alarm_probability, mean_noise_ratio, threshold_factor,
};
use cfar_common::SplitMix64;

/// Sample mean and standard error.
fn mean_and_error(samples: &[f64]) -> (f64, f64) {
    let m = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / m;
    let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1.0);
    (mean, (var / m).sqrt())
}

/// `Γ(n, 1)` as a sum of `n` standard exponentials.
fn gamma(rng: &mut SplitMix64, n: usize) -> f64 {
    (0..n).map(|_| rng.exponential()).sum()
}

fn assert_close(what: &str, exact: f64, (mean, se): (f64, f64)) {
    let z = (exact - mean) / se;
    println!("{what}: exact {exact:.6e}, Monte Carlo {mean:.6e} ± {se:.1e} (z = {z:+.2})");
    assert!(z.abs() <= 5.0, "{what}: {exact} vs {mean} ± {se}");
}

#[test]
fn cell_averaging_factor_is_s2_eq_4_5() {
    for cells in [1, 2, 8, 72, 290, 1216] {
        for p in [0.5_f64, 1e-2, 1e-4, 1e-6, 1e-12] {
            let n = cells as f64;
            let alpha = n * (p.powf(-1.0 / n) - 1.0);
            let t = threshold_factor(TrainingStatistic::Mean { cells }, p).unwrap();
            assert!(
                (t / alpha - 1.0).abs() < 1e-12,
                "N = {cells}, p = {p}: {t} vs {alpha}"
            );
            let back = false_alarm_probability(TrainingStatistic::Mean { cells }, t);
            assert!((back / p - 1.0).abs() < 1e-12);
        }
    }

    // N = 290 (S2's window), P_fa = 1e-4: α = 290(10^(4/290) − 1) = 9.3581603908…
    let t = threshold_factor(TrainingStatistic::Mean { cells: 290 }, 1e-4).unwrap();
    assert!((t - 9.358_160_390_8).abs() < 1e-9, "{t}");
}

#[test]
fn halves_expressions_match_monte_carlo() {
    let mut rng = SplitMix64(0x7e57_5060);
    // (cells before, after, T): equal and unequal halves, one-cell halves
    for (a, b, t, draws) in [
        (4, 4, 3.0, 200_000),
        (3, 7, 2.5, 200_000),
        (1, 5, 4.0, 200_000),
        (1, 1, 2.0, 200_000),
        (36, 36, 12.0, 40_000),
    ] {
        let (mut so, mut go, mut zmin, mut zmax) = (vec![], vec![], vec![], vec![]);
        for _ in 0..draws {
            let x = gamma(&mut rng, a) / a as f64;
            let y = gamma(&mut rng, b) / b as f64;
            so.push((-t * x.min(y)).exp());
            go.push((-t * x.max(y)).exp());
            zmin.push(x.min(y));
            zmax.push(x.max(y));
        }
        let s = TrainingStatistic::SmallestOf {
            before: a,
            after: b,
        };
        let g = TrainingStatistic::GreatestOf {
            before: a,
            after: b,
        };
        assert_close(
            &format!("P_SO({a}, {b}, {t})"),
            false_alarm_probability(s, t),
            mean_and_error(&so),
        );
        assert_close(
            &format!("P_GO({a}, {b}, {t})"),
            false_alarm_probability(g, t),
            mean_and_error(&go),
        );
        assert_close(
            &format!("E[Z_SO]({a}, {b})"),
            mean_noise_ratio(s),
            mean_and_error(&zmin),
        );
        assert_close(
            &format!("E[Z_GO]({a}, {b})"),
            mean_noise_ratio(g),
            mean_and_error(&zmax),
        );
    }
}

#[test]
fn order_statistic_expression_matches_monte_carlo() {
    let mut rng = SplitMix64(0x7e57_0505);
    for (cells, rank, t, draws) in [
        (12, 9, 3.0, 100_000),
        (12, 1, 10.0, 100_000),
        (12, 12, 1.0, 100_000),
        (72, 54, 8.0, 20_000),
    ] {
        let (mut p, mut z) = (vec![], vec![]);
        let mut cells_buf = vec![0.0; cells];
        for _ in 0..draws {
            for c in cells_buf.iter_mut() {
                *c = rng.exponential();
            }
            cells_buf.sort_by(f64::total_cmp);
            let v = cells_buf[rank - 1];
            p.push((-t * v).exp());
            z.push(v);
        }
        let os = TrainingStatistic::OrderStatistic { cells, rank };
        assert_close(
            &format!("P_OS({cells}, {rank}, {t})"),
            false_alarm_probability(os, t),
            mean_and_error(&p),
        );
        assert_close(
            &format!("E[Z_OS]({cells}, {rank})"),
            mean_noise_ratio(os),
            mean_and_error(&z),
        );
    }
}

/// `P_GO` as a sum of positive terms: `E[e^{−T·X/a} 1{X/a ≥ Y/b}] =
/// Σ_{j≥b} C(a−1+j, j) r^j (1 + T/a + r)^(−(a+j))`, `r = b/a` (from
/// `P(Y ≤ y) = e^{−y} Σ_{j≥b} y^j/j!`), plus the same with `a ↔ b`.
fn greatest_of_series(a: usize, b: usize, t: f64) -> f64 {
    let part = |a: usize, b: usize| {
        let (af, bf) = (a as f64, b as f64);
        let total = af + bf + t;
        // term_j = C(a−1+j, j) b^j a^a / total^(a+j): the log of the j = b
        // term, then the ratio (a−1+j)/j · b/total
        let ln_binom: f64 = (1..=b).map(|i| ((a - 1 + i) as f64 / i as f64).ln()).sum();
        let mut l = ln_binom + bf * bf.ln() + af * af.ln() - (af + bf) * total.ln();
        let mut sum = 0.0;
        let mut j = b;
        loop {
            let term = l.exp();
            sum += term;
            if term < 1e-18 * sum && j > b + 10 {
                break sum;
            }
            j += 1;
            l += ((a - 1 + j) as f64 / j as f64).ln() + (bf / total).ln();
        }
    };
    part(a, b) + part(b, a)
}

#[test]
fn greatest_of_difference_form_agrees_with_the_positive_series() {
    for (half, p) in [
        (1, 1e-2),
        (4, 1e-3),
        (16, 1e-6),
        (16, 1e-12),
        (145, 1e-12),
        (608, 1e-12),
    ] {
        let go = TrainingStatistic::GreatestOf {
            before: half,
            after: half,
        };
        let t = threshold_factor(go, p).unwrap();
        let series = greatest_of_series(half, half, t);
        let rel = (series / p - 1.0).abs();
        println!(
            "GO {half}+{half} cells at {p:.0e}: T = {t:.6}, series P_fa = {series:.6e} (rel {rel:.1e})"
        );
        assert!(rel < 1e-10, "{half} cells, p = {p}: series gives {series}");
    }
    // small and unequal halves at tiny probabilities, where P_a + P_b − P_SO
    // would cancel by up to five digits (the kernels switch to the series)
    for (a, b, p) in [
        (3, 9, 1e-10),
        (1, 20, 1e-12),
        (2, 2, 1e-12),
        (5, 60, 1e-8),
        (1, 1, 1e-9),
    ] {
        let go = TrainingStatistic::GreatestOf {
            before: a,
            after: b,
        };
        let t = threshold_factor(go, p).unwrap();
        let series = greatest_of_series(a, b, t);
        assert!(
            (series / p - 1.0).abs() < 1e-10,
            "{a}+{b} cells, p = {p}: series gives {series}"
        );
    }
    // unequal halves
    let go = TrainingStatistic::GreatestOf {
        before: 3,
        after: 11,
    };
    for t in [0.5, 5.0, 40.0] {
        let (d, s) = (false_alarm_probability(go, t), greatest_of_series(3, 11, t));
        assert!((d / s - 1.0).abs() < 1e-11, "T = {t}: {d} vs {s}");
    }
}

#[test]
fn factors_are_ordered_by_how_large_the_statistic_is() {
    // For the same cells and P_fa: Z_SO ≤ Z_CA ≤ Z_GO, so T_SO > T_CA > T_GO;
    // a higher OS rank is a larger Z, so a smaller T.
    for (half, p) in [(4, 1e-3), (36, 1e-4), (145, 1e-6)] {
        let n = 2 * half;
        let t = |s| threshold_factor(s, p).unwrap();
        let so = t(TrainingStatistic::SmallestOf {
            before: half,
            after: half,
        });
        let ca = t(TrainingStatistic::Mean { cells: n });
        let go = t(TrainingStatistic::GreatestOf {
            before: half,
            after: half,
        });
        assert!(so > ca && ca > go, "{half}: SO {so}, CA {ca}, GO {go}");
        let os: Vec<f64> = (1..=n)
            .map(|k| t(TrainingStatistic::OrderStatistic { cells: n, rank: k }))
            .collect();
        assert!(
            os.windows(2).all(|w| w[0] > w[1]),
            "{half}: OS factors not decreasing"
        );
    }
}
