//! Every fast CFAR path (threshold map, mask, detection list; 1-D and 2-D)
//! against the slow reference of `cfar_common` (every window enumerated cell
//! by cell in `f64`): all kinds, all nine per-axis edge-policy pairs, both
//! input laws, both GO/SO split axes, peak grouping, on edge-case shapes and
//! seeded random maps with clutter edges, zeros, ties and strong targets.

mod cfar_common;

use beatsim_kernels::cfar::{
    AxisWindow, Cfar1d, Cfar2d, CfarKind, Detections, EdgePolicy, InputLaw, MapShape,
};
use cfar_common::{RefCell, RefConfig, SplitMix64, reference, reference_peak, rel_diff};

const POLICIES: [EdgePolicy; 3] = [EdgePolicy::Cyclic, EdgePolicy::Truncated, EdgePolicy::Skip];

/// Thresholds and noise estimates are reported in `f32`: a relative error
/// of at most 2⁻²⁴ after rounding, plus the `f64` summation error (≪ 10⁻¹⁰
/// on these maps).
const LEVEL_TOL: f64 = 1.0e-7;
/// Decisions are compared where the CUT is not within this relative
/// distance of the reference threshold (rounding differences between two
/// correct `f64` summation orders are ≈ 10⁻¹⁵).
const TIE_TOL: f64 = 1.0e-9;

/// A random map: exponential noise whose mean jumps from 1 to 10 halfway
/// along axis 1 (a clutter edge), with 5 % exact zeros, 5 % values from
/// {1, 2, 4} (ties), 3 % targets of 10³ times the local mean.
fn random_map(rng: &mut SplitMix64, shape: MapShape, law: InputLaw) -> Vec<f32> {
    let mut map = Vec::with_capacity(shape.n0 * shape.n1);
    for _ in 0..shape.n0 {
        for i1 in 0..shape.n1 {
            let mean = if 2 * i1 < shape.n1 { 1.0 } else { 10.0 };
            let u = rng.below(100);
            let p = match u {
                0..5 => 0.0,
                5..10 => [1.0, 2.0, 4.0][rng.below(3)],
                10..13 => 1.0e3 * mean * rng.exponential(),
                _ => mean * rng.exponential(),
            };
            map.push(match law {
                InputLaw::SquareLaw => p as f32,
                InputLaw::Linear => p.sqrt() as f32,
            });
        }
    }
    map
}

fn kinds(cells: usize) -> [CfarKind; 6] {
    [
        CfarKind::CellAveraging,
        CfarKind::GreatestOf,
        CfarKind::SmallestOf,
        CfarKind::OrderStatistic {
            rank: (3 * cells).div_ceil(4),
        },
        CfarKind::OrderStatistic { rank: 1 },
        CfarKind::OrderStatistic { rank: cells },
    ]
}

fn detector(cfg: &RefConfig) -> Cfar2d<'static> {
    let mut d = Cfar2d::new(cfg.kind, cfg.windows, cfg.pfa)
        .unwrap()
        .with_input_law(cfg.law)
        .with_split_axis(cfg.split_axis)
        .unwrap();
    if let Some(h) = cfg.peak {
        d = d.with_peak_grouping(h);
    }
    d
}

/// Runs the three 2-D outputs (and, for one-row maps, the 1-D detector) and
/// checks them against the reference; returns (compared decisions,
/// near-ties skipped, detections).
fn check(cfg: &RefConfig, map: &[f32], shape: MapShape) -> (usize, usize, usize) {
    let want = reference(cfg, map, shape);
    let cfar = detector(cfg);
    let mut scratch = vec![f64::NAN; cfar.scratch_len(shape)];
    let mut thr = vec![0.0_f32; map.len()];
    let tested = cfar
        .threshold_map(map, shape, &mut scratch, &mut thr)
        .unwrap();
    assert_eq!(tested, want.iter().flatten().count(), "{cfg:?}");
    for (i, (w, &t)) in want.iter().zip(&thr).enumerate() {
        match w {
            None => assert!(t.is_nan(), "{cfg:?} cell {i}: untested but {t}"),
            Some(w) => assert!(
                rel_diff(t as f64, w.threshold) <= LEVEL_TOL,
                "{cfg:?} cell {i}: threshold {t} vs {}",
                w.threshold
            ),
        }
    }

    // Edge factors solved beforehand give the same bits as solved per run.
    let mut table = vec![0.0; cfar.edge_table_len()];
    let solved = cfar.with_edge_factors(&mut table).unwrap();
    let mut thr_solved = vec![0.0_f32; map.len()];
    let mut small = vec![0.0; solved.scratch_len(shape)];
    solved
        .threshold_map(map, shape, &mut small, &mut thr_solved)
        .unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(
        bits(&thr_solved),
        bits(&thr),
        "{cfg:?}: solved edge factors differ"
    );

    let mut mask = vec![true; map.len()];
    let count = cfar
        .detect_mask(map, shape, &mut scratch, &mut mask)
        .unwrap();
    assert_eq!(count, mask.iter().filter(|&&m| m).count());
    let (mut compared, mut ties) = (0, 0);
    for (i, (w, &m)) in want.iter().zip(&mask).enumerate() {
        let Some(w) = w else {
            assert!(!m, "{cfg:?} cell {i}: untested but detected");
            continue;
        };
        let gap = (w.cut - w.threshold).abs();
        if gap > 0.0 && gap <= TIE_TOL * w.threshold {
            ties += 1;
            continue;
        }
        compared += 1;
        let peak = reference_peak(cfg, map, shape, i / shape.n1, i % shape.n1);
        assert_eq!(m, w.detected() && peak, "{cfg:?} cell {i}: {w:?}");
    }

    let mut hits = Detections::<2, 4096>::new();
    cfar.detect(map, shape, &mut scratch, &mut hits).unwrap();
    assert!(hits.is_complete());
    let cells: Vec<usize> = hits
        .iter()
        .map(|d| d.cell[0] * shape.n1 + d.cell[1])
        .collect();
    let masked: Vec<usize> = (0..map.len()).filter(|&i| mask[i]).collect();
    assert_eq!(cells, masked, "{cfg:?}: list and mask disagree");
    for d in &hits {
        let w: RefCell = want[d.cell[0] * shape.n1 + d.cell[1]].unwrap();
        assert_eq!(d.cut_power, w.cut as f32);
        assert!(rel_diff(d.threshold_power as f64, w.threshold) <= LEVEL_TOL);
        assert!(rel_diff(d.noise_power as f64, w.noise) <= LEVEL_TOL);
        let snr = 10.0 * (w.cut / w.noise).log10();
        assert!(
            (d.snr_db as f64 - snr).abs() <= 1e-4 || (snr.is_infinite() && d.snr_db as f64 == snr),
            "{cfg:?}: snr {} vs {snr}",
            d.snr_db
        );
    }

    if shape.n0 == 1 && cfg.windows[0] == AxisWindow::new(0, 0, EdgePolicy::Truncated) {
        check_profile(cfg, &cfar, map, &thr, &mask, &hits);
    }
    (compared, ties, hits.len())
}

/// The 1-D detector gives exactly what the 2-D one gives on a one-row map.
fn check_profile(
    cfg: &RefConfig,
    two_d: &Cfar2d<'_>,
    map: &[f32],
    thr: &[f32],
    mask: &[bool],
    hits: &Detections<2, 4096>,
) {
    let mut cfar = Cfar1d::new(cfg.kind, cfg.windows[1], cfg.pfa)
        .unwrap()
        .with_input_law(cfg.law);
    if let Some([_, h]) = cfg.peak {
        cfar = cfar.with_peak_grouping(h);
    }
    assert_eq!(cfar.threshold_factor(), two_d.threshold_factor());
    let mut scratch = vec![0.0; cfar.scratch_len(map.len())];
    let mut thr1 = vec![0.0_f32; map.len()];
    cfar.threshold_map(map, &mut scratch, &mut thr1).unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&thr1), bits(thr));
    let mut table = vec![0.0; cfar.edge_table_len()];
    let solved = cfar.with_edge_factors(&mut table).unwrap();
    solved.threshold_map(map, &mut scratch, &mut thr1).unwrap();
    assert_eq!(bits(&thr1), bits(thr));
    let mut mask1 = vec![false; map.len()];
    cfar.detect_mask(map, &mut scratch, &mut mask1).unwrap();
    assert_eq!(mask1, mask);
    let mut hits1 = Detections::<1, 4096>::new();
    cfar.detect(map, &mut scratch, &mut hits1).unwrap();
    assert_eq!(hits1.len(), hits.len());
    for (a, b) in hits1.iter().zip(hits) {
        assert_eq!(a.cell, [b.cell[1]]);
        assert_eq!((a.cut_power, a.noise_power), (b.cut_power, b.noise_power));
        assert_eq!((a.threshold_power, a.snr_db), (b.threshold_power, b.snr_db));
    }
}

/// Shapes and windows: a generic map, a one-row map (1-D), a window exactly
/// as long as the map, no training along axis 0, no guard cells, a
/// one-column map.
fn cases(p0: EdgePolicy, p1: EdgePolicy) -> Vec<(MapShape, [AxisWindow; 2])> {
    vec![
        (
            MapShape::new(12, 17),
            [AxisWindow::new(1, 2, p0), AxisWindow::new(0, 3, p1)],
        ),
        (
            MapShape::new(1, 40),
            [
                AxisWindow::new(0, 0, EdgePolicy::Truncated),
                AxisWindow::new(2, 5, p1),
            ],
        ),
        (
            MapShape::new(9, 9),
            [AxisWindow::new(1, 3, p0), AxisWindow::new(1, 3, p1)],
        ),
        (
            MapShape::new(10, 12),
            [AxisWindow::new(1, 0, p0), AxisWindow::new(1, 2, p1)],
        ),
        (
            MapShape::new(7, 11),
            [AxisWindow::new(0, 1, p0), AxisWindow::new(0, 2, p1)],
        ),
        (
            MapShape::new(30, 1),
            [AxisWindow::new(2, 4, p0), AxisWindow::new(0, 0, p1)],
        ),
    ]
}

#[test]
fn every_kind_policy_law_and_split_matches_the_reference() {
    let mut rng = SplitMix64(0xcfa5_0001);
    let (mut compared, mut ties, mut detections, mut configs) = (0, 0, 0, 0);
    for p0 in POLICIES {
        for p1 in POLICIES {
            for (case, (shape, windows)) in cases(p0, p1).into_iter().enumerate() {
                let cells = RefConfig::new(CfarKind::CellAveraging, windows, 0.1).full_cells();
                for kind in kinds(cells) {
                    for law in [InputLaw::SquareLaw, InputLaw::Linear] {
                        let splits: &[usize] = match kind {
                            CfarKind::GreatestOf | CfarKind::SmallestOf => &[0, 1],
                            _ => &[1],
                        };
                        for &split_axis in splits {
                            let mut cfg = RefConfig::new(kind, windows, 1e-2);
                            cfg.law = law;
                            cfg.split_axis = split_axis;
                            if case % 2 == 0 {
                                cfg.peak = Some([1, (case % 3).min(shape.n1 / 2)]);
                            }
                            let map = random_map(&mut rng, shape, law);
                            let (c, t, d) = check(&cfg, &map, shape);
                            compared += c;
                            ties += t;
                            detections += d;
                            configs += 1;
                        }
                    }
                }
            }
        }
    }
    println!(
        "{configs} configurations, {compared} decisions, {ties} near-ties, {detections} detections"
    );
    assert!(
        ties * 1000 <= compared,
        "too many near-ties: {ties} of {compared}"
    );
    assert!(detections > 1000, "the maps must produce detections");
}

#[test]
fn zero_maps_give_zero_thresholds_and_no_detections() {
    for kind in kinds(24) {
        let w = [
            AxisWindow::new(1, 1, EdgePolicy::Truncated),
            AxisWindow::new(1, 2, EdgePolicy::Cyclic),
        ];
        let cfar = Cfar2d::new(kind, w, 1e-3).unwrap();
        let shape = MapShape::new(6, 8);
        let map = [0.0_f32; 48];
        let mut scratch = vec![0.0; cfar.scratch_len(shape)];
        let mut thr = [1.0_f32; 48];
        assert_eq!(
            cfar.threshold_map(&map, shape, &mut scratch, &mut thr),
            Ok(48)
        );
        assert!(thr.iter().all(|&t| t == 0.0));
        let mut mask = [true; 48];
        assert_eq!(
            cfar.detect_mask(&map, shape, &mut scratch, &mut mask),
            Ok(0)
        );
        assert!(mask.iter().all(|&m| !m));
    }
}

/// Targets 10¹⁰ and 3·10⁹ times the noise power on a 256 × 128 map: every
/// threshold is within `f32` rounding (2⁻²⁴) plus the documented bound of
/// the `f64` summed-area table, `4(P0 + P1)·2⁻⁵³·Σmap` absolute on the sum
/// behind `Z` (all `N` cells for CA, the chosen half for GO and SO), of the
/// direct sums. (A table in `f32` would be off by ≈ 1.3·10¹⁰·2⁻²⁴ ≈ 800
/// on sums of ≈ 145.)
#[test]
fn strong_targets_do_not_disturb_far_thresholds() {
    let mut rng = SplitMix64(0xcfa5_0002);
    let shape = MapShape::new(256, 128);
    let mut map = cfar_common::noise_map(&mut rng, 256 * 128);
    map[3 * 128 + 5] = 1.0e10;
    map[200 * 128 + 100] = 3.0e9;
    let total: f64 = map.iter().map(|&x| x as f64).sum();
    let windows = [
        AxisWindow::new(1, 10, EdgePolicy::Cyclic),
        AxisWindow::new(1, 5, EdgePolicy::Truncated),
    ];
    let padded = (256 + 2 * 11 + 128) as f64;
    let table_error = 4.0 * padded * f64::EPSILON / 2.0 * total;
    for kind in [
        CfarKind::CellAveraging,
        CfarKind::GreatestOf,
        CfarKind::SmallestOf,
    ] {
        let cfg = RefConfig::new(kind, windows, 1e-4);
        let want = reference(&cfg, &map, shape);
        let cfar = detector(&cfg);
        let mut scratch = vec![0.0; cfar.scratch_len(shape)];
        let mut thr = vec![0.0_f32; map.len()];
        cfar.threshold_map(&map, shape, &mut scratch, &mut thr)
            .unwrap();
        let (mut worst, mut worst_of_bound) = (0.0_f64, 0.0_f64);
        for (w, &t) in want.iter().zip(&thr) {
            let w = w.unwrap();
            let cells = if kind == CfarKind::CellAveraging {
                w.cells
            } else {
                w.cells / 2
            };
            let bound = 5.97e-8 + table_error / (w.z * cells as f64);
            let err = rel_diff(t as f64, w.threshold);
            assert!(err <= bound, "{kind:?}: relative error {err} above {bound}");
            worst = worst.max(err);
            worst_of_bound = worst_of_bound.max(err / bound);
        }
        println!(
            "{kind:?}: worst relative threshold error {worst:.3e} ({worst_of_bound:.2} of its bound)"
        );
    }
}
