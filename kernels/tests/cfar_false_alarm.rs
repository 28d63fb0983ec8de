//! Measured false-alarm rates on pure complex Gaussian noise (square law:
//! power `|n|²`, exponential with mean 1; Box–Muller from a seeded
//! splitmix64) against the design probability, for every CFAR kind and
//! every edge policy, 2-D and 1-D.
//!
//! # The bound
//! Each tested cell's decision is a Bernoulli variable with exactly the
//! design probability `p` (the CUT is independent of its training cells and
//! the factor is solved for the cells the window actually has), so the
//! alarm count `A` over `n` tested cells has mean `n·p`: the measured rate
//! is unbiased. Decisions of cells whose windows overlap are correlated, so
//! `Var A = VIF·n·p(1 − p)` with a variance inflation factor `VIF ≥ 1` in
//! general. Correlated alarms need two rare events at once, so the inflation
//! is of order `1 + p·Σ_neighbours (joint/independent − 1)`: for CA, two
//! cells sharing `m` training cells have
//! `P(both)/p² = ((1 + a)²/(1 + 2a))^m ≤ e^{m a²}`, `a = T/N`, which with
//! `N = 72` gives `VIF − 1 ≤ 289·p·(e^{T²/N} − 1) ≈ 0.28` at `p = 10⁻³`.
//! (Decisions of neighbours are also *negatively* correlated: an alarm's
//! CUT sits in its neighbours' training cells and raises their thresholds.)
//! [`variance_inflation_experiment`] measures the inflation for every kind
//! and policy, 2-D over 8192 maps and 1-D over 7372 batches of 64 profiles
//! (`cargo test --release --test cfar_false_alarm -- --ignored`): the
//! largest seen is 1.16 (1-D SO at `p = 10⁻²`; 2-D CA and GO are near 0.85
//! there), and at most 1.13 at 10⁻³ (table in `docs/PERFORMANCE.md`). The
//! assertion allows `VIF = 1.5` and four standard deviations:
//! `|A − n·p| ≤ 4·√(1.5·n·p(1 − p))`. For a correct detector a fixed seed
//! passes this with probability ≈ 1 − 6·10⁻⁵ per assertion; a factor off
//! by 5 % moves the count at `p = 10⁻³` by ≈ 30 %, far outside it.

mod cfar_common;

use beatsim_kernels::cfar::{AxisWindow, Cfar1d, Cfar2d, CfarKind, EdgePolicy, MapShape};
use cfar_common::{SplitMix64, noise_map};

const POLICIES: [EdgePolicy; 3] = [EdgePolicy::Cyclic, EdgePolicy::Truncated, EdgePolicy::Skip];
/// Variance inflation allowed for correlated decisions (measured ≤ 1.16).
const VIF_ALLOWED: f64 = 1.5;
/// Standard deviations allowed.
const SIGMAS: f64 = 4.0;

/// 2-D maps: 48 × 48 cells, one guard and three training cells on each side
/// along both axes (`N = 9·9 − 3·3 = 72`); OS at rank `3N/4 = 54`.
const SHAPE: MapShape = MapShape::new(48, 48);
const WINDOW_2D: (usize, usize) = (1, 3);
/// 1-D profiles of 40 cells, one guard and six training cells per side
/// (`N = 12`); OS at rank 9.
const PROFILE: usize = 40;
const WINDOW_1D: (usize, usize) = (1, 6);

fn kinds(cells: usize) -> [CfarKind; 4] {
    [
        CfarKind::CellAveraging,
        CfarKind::GreatestOf,
        CfarKind::SmallestOf,
        CfarKind::OrderStatistic {
            rank: 3 * cells / 4,
        },
    ]
}

/// Alarm counts of one run: all tested cells, and the clipped (edge) cells
/// of truncated axes.
#[derive(Debug, Default, Clone, Copy)]
struct Counts {
    tested: usize,
    alarms: usize,
    edge_tested: usize,
    edge_alarms: usize,
}

impl Counts {
    fn add(&mut self, other: Counts) {
        self.tested += other.tested;
        self.alarms += other.alarms;
        self.edge_tested += other.edge_tested;
        self.edge_alarms += other.edge_alarms;
    }
}

/// Whether cell `i` of an axis of `n` cells with reach `r` has a clipped
/// truncated window.
fn clipped(edge: EdgePolicy, n: usize, r: usize, i: usize) -> bool {
    edge == EdgePolicy::Truncated && (i < r || i + r >= n)
}

/// Counts the alarms of a 2-D detector on one map.
fn count_2d(cfar: &Cfar2d, map: &[f32], scratch: &mut [f64], mask: &mut [bool]) -> Counts {
    let alarms = cfar.detect_mask(map, SHAPE, scratch, mask).unwrap();
    let [w0, w1] = cfar.windows();
    let tested_along = |w: AxisWindow, n: usize| match w.edge {
        EdgePolicy::Skip => n - 2 * w.reach(),
        _ => n,
    };
    let mut c = Counts {
        tested: tested_along(w0, SHAPE.n0) * tested_along(w1, SHAPE.n1),
        alarms,
        ..Counts::default()
    };
    for i0 in 0..SHAPE.n0 {
        for i1 in 0..SHAPE.n1 {
            if clipped(w0.edge, SHAPE.n0, w0.reach(), i0)
                || clipped(w1.edge, SHAPE.n1, w1.reach(), i1)
            {
                c.edge_tested += 1;
                c.edge_alarms += usize::from(mask[i0 * SHAPE.n1 + i1]);
            }
        }
    }
    c
}

/// Counts the alarms of a 1-D detector on one profile.
fn count_1d(cfar: &Cfar1d, profile: &[f32], scratch: &mut [f64], mask: &mut [bool]) -> Counts {
    let w = cfar.window();
    let alarms = cfar.detect_mask(profile, scratch, mask).unwrap();
    let tested = match w.edge {
        EdgePolicy::Skip => profile.len() - 2 * w.reach(),
        _ => profile.len(),
    };
    let mut c = Counts {
        tested,
        alarms,
        ..Counts::default()
    };
    for (i, &m) in mask.iter().enumerate() {
        if clipped(w.edge, profile.len(), w.reach(), i) {
            c.edge_tested += 1;
            c.edge_alarms += usize::from(m);
        }
    }
    c
}

/// Alarm counts of a 2-D detector (edge factors solved beforehand) over
/// every map of `data`.
fn total_2d(plain: Cfar2d<'static>, data: &[f32]) -> Counts {
    let mut table = vec![0.0; plain.edge_table_len()];
    let cfar = plain.with_edge_factors(&mut table).unwrap();
    let mut scratch = vec![0.0; cfar.scratch_len(SHAPE)];
    let mut mask = vec![false; SHAPE.n0 * SHAPE.n1];
    let mut total = Counts::default();
    for map in data.chunks_exact(SHAPE.n0 * SHAPE.n1) {
        total.add(count_2d(&cfar, map, &mut scratch, &mut mask));
    }
    total
}

/// Alarm counts of a 1-D detector (edge factors solved beforehand) over
/// every profile of `data`.
fn total_1d(plain: Cfar1d<'static>, data: &[f32]) -> Counts {
    let mut table = vec![0.0; plain.edge_table_len()];
    let cfar = plain.with_edge_factors(&mut table).unwrap();
    let mut scratch = vec![0.0; cfar.scratch_len(PROFILE)];
    let mut mask = vec![false; PROFILE];
    let mut total = Counts::default();
    for profile in data.chunks_exact(PROFILE) {
        total.add(count_1d(&cfar, profile, &mut scratch, &mut mask));
    }
    total
}

/// `(A − n·p)/√(n·p(1 − p))`.
fn binomial_z(alarms: usize, n: usize, p: f64) -> f64 {
    (alarms as f64 - n as f64 * p) / (n as f64 * p * (1.0 - p)).sqrt()
}

/// Asserts the rate of `alarms` in `n` cells is within the bound of `p`.
fn assert_rate(what: &str, alarms: usize, n: usize, p: f64) {
    let z = binomial_z(alarms, n, p);
    let limit = SIGMAS * VIF_ALLOWED.sqrt();
    println!(
        "{what}: {alarms} alarms in {n} cells, rate {:.4e} (design {p:.0e}), z = {z:+.2}",
        alarms as f64 / n as f64
    );
    assert!(z.abs() <= limit, "{what}: z = {z:.2} beyond ±{limit:.2}");
}

fn window_2d(edge: EdgePolicy) -> [AxisWindow; 2] {
    let w = AxisWindow::new(WINDOW_2D.0, WINDOW_2D.1, edge);
    [w, w]
}

/// 2-D: ≥ 1.07·10⁶ tested cells per run (Skip tests 40·40 of each 48·48
/// map), every kind, every policy, at 10⁻², 10⁻³ and 10⁻⁴; the clipped
/// cells of truncated maps (31 % of them, 0.46·10⁶) on their own too.
#[test]
fn two_d_false_alarm_rates_match_the_design() {
    let maps = 672;
    let mut rng = SplitMix64(0x000f_a15e_a1a2);
    let data = noise_map(&mut rng, maps * SHAPE.n0 * SHAPE.n1);
    for edge in POLICIES {
        let cells = Cfar2d::new(CfarKind::CellAveraging, window_2d(edge), 0.5)
            .unwrap()
            .training_cells();
        for kind in kinds(cells) {
            for p in [1e-2, 1e-3, 1e-4] {
                let total = total_2d(Cfar2d::new(kind, window_2d(edge), p).unwrap(), &data);
                assert!(total.tested >= 1_000_000);
                let what = format!("2-D {kind:?} {edge:?}");
                assert_rate(&what, total.alarms, total.tested, p);
                if edge == EdgePolicy::Truncated {
                    assert!(total.edge_tested >= 400_000);
                    let what = format!("{what} clipped cells");
                    assert_rate(&what, total.edge_alarms, total.edge_tested, p);
                }
            }
        }
    }
}

/// 1-D: ≥ 10⁶ tested cells per run (profiles of 40, Skip tests 26), every
/// kind, every policy, at 10⁻², 10⁻³ and 10⁻⁴; the clipped cells of
/// truncated profiles (35 % of them) on their own.
#[test]
fn one_d_false_alarm_rates_match_the_design() {
    let profiles = 38_500;
    let mut rng = SplitMix64(0x000f_a15e_a1a1);
    let data = noise_map(&mut rng, profiles * PROFILE);
    for edge in POLICIES {
        let window = AxisWindow::new(WINDOW_1D.0, WINDOW_1D.1, edge);
        for kind in kinds(2 * WINDOW_1D.1) {
            for p in [1e-2, 1e-3, 1e-4] {
                let total = total_1d(Cfar1d::new(kind, window, p).unwrap(), &data);
                assert!(total.tested >= 1_000_000);
                let what = format!("1-D {kind:?} {edge:?}");
                assert_rate(&what, total.alarms, total.tested, p);
                if edge == EdgePolicy::Truncated {
                    let what = format!("{what} clipped cells");
                    assert_rate(&what, total.edge_alarms, total.edge_tested, p);
                }
            }
        }
    }
}

/// A map of noise cells that each integrate `looks` looks: the sum of
/// `looks` independent unit-power square-law samples `|z|²` (`Γ(looks)`,
/// as in a power map summed over `looks` channels).
fn integrated_noise_map(rng: &mut SplitMix64, looks: usize, len: usize) -> Vec<f32> {
    (0..len)
        .map(|_| {
            (0..looks)
                .map(|_| f64::from(rng.noise_power()))
                .sum::<f64>() as f32
        })
        .collect()
}

/// Cells of 1, 4 and 8 looks: ≥ 1.07·10⁶ tested cells per run, every kind,
/// cyclic and truncated axes (the clipped cells on their own too), at 10⁻²
/// and 10⁻³, raw decisions (no peak grouping), with the detector told the
/// number of looks. The one-look factor would give 1.2·10⁻⁵ at a design
/// 10⁻² on 4-look CA cells, hundreds of standard deviations away.
#[test]
fn integrated_cells_false_alarm_rates_match_the_design() {
    let maps = 672;
    for looks in [1, 4, 8] {
        let mut rng = SplitMix64(0x000f_a15e_a1a3 + looks as u64);
        let data = integrated_noise_map(&mut rng, looks, maps * SHAPE.n0 * SHAPE.n1);
        for edge in [EdgePolicy::Cyclic, EdgePolicy::Truncated] {
            for kind in kinds(72) {
                for p in [1e-2, 1e-3] {
                    let plain = Cfar2d::new(kind, window_2d(edge), p).unwrap();
                    let total = total_2d(plain.with_looks(looks).unwrap(), &data);
                    assert!(total.tested >= 1_000_000);
                    let what = format!("2-D {kind:?} {edge:?}, {looks} looks");
                    assert_rate(&what, total.alarms, total.tested, p);
                    if edge == EdgePolicy::Truncated {
                        let what = format!("{what} clipped cells");
                        assert_rate(&what, total.edge_alarms, total.edge_tested, p);
                    }
                }
            }
        }
        // 1-D, truncated: every kind
        let window = AxisWindow::new(WINDOW_1D.0, WINDOW_1D.1, EdgePolicy::Truncated);
        for kind in kinds(2 * WINDOW_1D.1) {
            let p = 1e-2;
            let plain = Cfar1d::new(kind, window, p).unwrap();
            let total = total_1d(plain.with_looks(looks).unwrap(), &data);
            let what = format!("1-D {kind:?} Truncated, {looks} looks");
            assert_rate(&what, total.alarms, total.tested, p);
        }
    }
}

/// Sample variance of `counts` over its binomial variance for `cells`
/// tested cells per count, with its approximate standard error.
fn inflation(counts: &[usize], cells: usize, p: f64) -> (f64, f64) {
    let m = counts.len() as f64;
    let mean = counts.iter().sum::<usize>() as f64 / m;
    let var = counts
        .iter()
        .map(|&c| (c as f64 - mean).powi(2))
        .sum::<f64>()
        / (m - 1.0);
    let vif = var / (cells as f64 * p * (1.0 - p));
    // relative standard error of a variance estimate ≈ √(2/m)
    (vif, vif * (2.0 / m).sqrt())
}

/// The variance inflation of the alarm count, measured over 8192
/// independent 48 × 48 maps (2-D) and 7372 batches of 64 independent
/// profiles (1-D) for every kind and policy at 10⁻² and 10⁻³ (justifies
/// [`VIF_ALLOWED`]; ≈ 40 s in release).
#[test]
#[ignore = "slow experiment: cargo test --release --test cfar_false_alarm -- --ignored"]
fn variance_inflation_experiment() {
    let batches = 8192;
    let mut rng = SplitMix64(0x5eed_0f1f);
    let data = noise_map(&mut rng, batches * SHAPE.n0 * SHAPE.n1);
    let mut worst = 0.0_f64;
    for p in [1e-2, 1e-3] {
        for edge in POLICIES {
            for kind in kinds(72) {
                let plain = Cfar2d::new(kind, window_2d(edge), p).unwrap();
                let mut table = vec![0.0; plain.edge_table_len()];
                let cfar = plain.with_edge_factors(&mut table).unwrap();
                let mut scratch = vec![0.0; cfar.scratch_len(SHAPE)];
                let mut mask = vec![false; SHAPE.n0 * SHAPE.n1];
                let mut tested = 0;
                let counts: Vec<usize> = data
                    .chunks_exact(SHAPE.n0 * SHAPE.n1)
                    .map(|map| {
                        let c = count_2d(&cfar, map, &mut scratch, &mut mask);
                        tested = c.tested;
                        c.alarms
                    })
                    .collect();
                let (vif, se) = inflation(&counts, tested, p);
                println!("2-D p = {p:.0e} {kind:?} {edge:?}: VIF = {vif:.3} (± {se:.3})");
                worst = worst.max(vif);
            }
            let window = AxisWindow::new(WINDOW_1D.0, WINDOW_1D.1, edge);
            for kind in kinds(2 * WINDOW_1D.1) {
                let plain = Cfar1d::new(kind, window, p).unwrap();
                let mut table = vec![0.0; plain.edge_table_len()];
                let cfar = plain.with_edge_factors(&mut table).unwrap();
                let mut scratch = vec![0.0; cfar.scratch_len(PROFILE)];
                let mut mask = vec![false; PROFILE];
                let mut tested = 0;
                let counts: Vec<usize> = data
                    .chunks_exact(64 * PROFILE)
                    .map(|batch| {
                        let mut c = Counts::default();
                        for profile in batch.chunks_exact(PROFILE) {
                            c.add(count_1d(&cfar, profile, &mut scratch, &mut mask));
                        }
                        tested = c.tested;
                        c.alarms
                    })
                    .collect();
                let (vif, se) = inflation(&counts, tested, p);
                println!("1-D p = {p:.0e} {kind:?} {edge:?}: VIF = {vif:.3} (± {se:.3})");
                worst = worst.max(vif);
            }
        }
    }
    println!("largest VIF {worst:.3}");
    assert!(
        worst < VIF_ALLOWED,
        "variance inflation {worst} above {VIF_ALLOWED}"
    );
}
