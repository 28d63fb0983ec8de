//! 2-D CA-CFAR throughput on a 256 × 128 map (axis 0 cyclic, axis 1
//! truncated, one guard cell per side, `t × t` training cells per side for
//! t = 2, 4, 8, 16), the summed-area kernel against a naive nested-loop
//! reference (direct `f64` sums over each window) in the same run, in
//! tested cells per second. Prints the median-based figures and ratios at
//! the end, and the medians of GO, SO and OS (rank ⌈3N/4⌉) on the same map
//! and windows: OS costs `O(N)` per cell.
//!
//! `cargo bench -p beatsim-kernels --bench cfar`

use std::hint::black_box;
use std::time::{Duration, Instant};

use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, EdgePolicy, MapShape};
use criterion::{BenchmarkId, Criterion, Throughput};

const SHAPE: MapShape = MapShape::new(256, 128);
const CELLS: usize = 256 * 128;
const TRAINING: [usize; 4] = [2, 4, 8, 16];
const GUARD: usize = 1;
const PFA: f64 = 1e-4;

fn windows(train: usize) -> [AxisWindow; 2] {
    [
        AxisWindow::new(GUARD, train, EdgePolicy::Cyclic),
        AxisWindow::new(GUARD, train, EdgePolicy::Truncated),
    ]
}

/// Exponential noise (splitmix64 + inverse CDF) with a few targets.
fn map() -> Vec<f32> {
    let mut state = 0x5eed_cfa5_u64;
    let mut next = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut m: Vec<f32> = (0..CELLS).map(|_| (-(1.0 - next()).ln()) as f32).collect();
    for k in 0..16 {
        m[(k * 16 + 3) * 128 + 7 * k + 5] = 1.0e3;
    }
    m
}

/// The naive reference: for every cell, sum the window cell by cell
/// (wrapping axis 0, clipping axis 1) in `f64`, α from the cells present.
fn naive(map: &[f32], train: usize, mask: &mut [bool]) -> usize {
    let (n0, n1) = (SHAPE.n0 as isize, SHAPE.n1 as isize);
    let (g, r) = (GUARD as isize, (GUARD + train) as isize);
    let mut count = 0;
    for i0 in 0..n0 {
        for i1 in 0..n1 {
            let (mut sum, mut cells) = (0.0_f64, 0_usize);
            for d0 in -r..=r {
                let j0 = (i0 + d0).rem_euclid(n0);
                for d1 in -r..=r {
                    let j1 = i1 + d1;
                    if (d0.abs() <= g && d1.abs() <= g) || !(0..n1).contains(&j1) {
                        continue;
                    }
                    sum += map[(j0 * n1 + j1) as usize] as f64;
                    cells += 1;
                }
            }
            let n = cells as f64;
            let alpha = n * (PFA.powf(-1.0 / n) - 1.0);
            let hit = map[(i0 * n1 + i1) as usize] as f64 > alpha * sum / n;
            mask[(i0 * n1 + i1) as usize] = hit;
            count += usize::from(hit);
        }
    }
    count
}

/// Median of `runs` timings of `f`, in seconds.
fn median_seconds(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    let map = map();
    let mut mask = vec![false; CELLS];
    let detectors: Vec<Cfar2d<'static>> = TRAINING
        .iter()
        .map(|&t| Cfar2d::new(CfarKind::CellAveraging, windows(t), PFA).unwrap())
        .collect();
    let mut tables: Vec<Vec<f64>> = detectors
        .iter()
        .map(|d| vec![0.0; d.edge_table_len()])
        .collect();
    let detectors: Vec<Cfar2d<'_>> = detectors
        .iter()
        .zip(tables.iter_mut())
        .map(|(d, t)| d.with_edge_factors(t).unwrap())
        .collect();
    let mut scratch = vec![0.0_f64; detectors.last().unwrap().scratch_len(SHAPE)];

    // Same decisions from both (no near-ties on this map).
    for (d, &t) in detectors.iter().zip(&TRAINING) {
        let fast = d.detect_mask(&map, SHAPE, &mut scratch, &mut mask).unwrap();
        let mut naive_mask = vec![false; CELLS];
        assert_eq!(naive(&map, t, &mut naive_mask), fast, "t = {t}");
        assert_eq!(naive_mask, mask, "t = {t}");
    }

    {
        let mut group = c.benchmark_group("cfar_ca_2d_256x128");
        group.throughput(Throughput::Elements(CELLS as u64));
        for (d, &t) in detectors.iter().zip(&TRAINING) {
            group.bench_function(BenchmarkId::new("summed_area", t), |b| {
                b.iter(|| {
                    d.detect_mask(black_box(&map), SHAPE, &mut scratch, black_box(&mut mask))
                        .unwrap()
                })
            });
            group.bench_function(BenchmarkId::new("naive", t), |b| {
                b.iter(|| naive(black_box(&map), t, black_box(&mut mask)))
            });
        }
        group.finish();
    }

    {
        let mut group = c.benchmark_group("cfar_os_2d_256x128");
        group.throughput(Throughput::Elements(CELLS as u64));
        for &t in &TRAINING[..3] {
            let d = other_kind(CfarKind::OrderStatistic { rank: 0 }, t);
            let mut table = vec![0.0; d.edge_table_len()];
            let d = d.with_edge_factors(&mut table).unwrap();
            let mut s = vec![0.0; d.scratch_len(SHAPE)];
            group.bench_function(BenchmarkId::new("count", t), |b| {
                b.iter(|| {
                    d.detect_mask(black_box(&map), SHAPE, &mut s, black_box(&mut mask))
                        .unwrap()
                })
            });
        }
        group.finish();
    }
    c.final_summary();

    println!("2-D CA-CFAR, 256 x 128 cells, guard 1, axis 0 cyclic, axis 1 truncated (medians):");
    println!("training  summed-area          naive                naive/summed-area");
    for (d, &t) in detectors.iter().zip(&TRAINING) {
        let fast = median_seconds(51, || {
            d.detect_mask(black_box(&map), SHAPE, &mut scratch, black_box(&mut mask))
                .unwrap();
        });
        let slow = median_seconds(5, || {
            naive(black_box(&map), t, black_box(&mut mask));
        });
        println!(
            "{t:2} x {t:<2}  {:8.3} ms {:6.1} Mcells/s  {:8.2} ms {:6.2} Mcells/s  {:6.1}x",
            fast * 1e3,
            CELLS as f64 / fast / 1e6,
            slow * 1e3,
            CELLS as f64 / slow / 1e6,
            slow / fast
        );
    }
    println!(
        "GO, SO and OS (rank ceil(3N/4)), same map and windows, edge factors solved beforehand:"
    );
    println!("training  GO                   SO                   OS");
    for &t in &TRAINING {
        let mut line = format!("{t:2} x {t:<2}");
        for kind in [
            CfarKind::GreatestOf,
            CfarKind::SmallestOf,
            CfarKind::OrderStatistic { rank: 0 },
        ] {
            let d = other_kind(kind, t);
            let mut table = vec![0.0; d.edge_table_len()];
            let d = d.with_edge_factors(&mut table).unwrap();
            let mut s = vec![0.0; d.scratch_len(SHAPE)];
            let runs = if matches!(kind, CfarKind::OrderStatistic { .. }) {
                5
            } else {
                51
            };
            let sec = median_seconds(runs, || {
                d.detect_mask(black_box(&map), SHAPE, &mut s, black_box(&mut mask))
                    .unwrap();
            });
            line += &format!(
                "  {:8.3} ms {:6.1} Mc/s",
                sec * 1e3,
                CELLS as f64 / sec / 1e6
            );
        }
        println!("{line}");
    }
    println!("S2's window (guard 1; 5 Doppler, 10 range training cells), both axes truncated:");
    println!("kind  edge factors per run   solved beforehand");
    let s2 = [
        AxisWindow::new(1, 5, EdgePolicy::Truncated),
        AxisWindow::new(1, 10, EdgePolicy::Truncated),
    ];
    for (name, kind) in [
        ("CA", CfarKind::CellAveraging),
        ("SO", CfarKind::SmallestOf),
        ("OS", CfarKind::OrderStatistic { rank: 218 }),
    ] {
        let lazy = Cfar2d::new(kind, s2, PFA).unwrap();
        let mut table = vec![0.0; lazy.edge_table_len()];
        let solved = lazy.with_edge_factors(&mut table).unwrap();
        let mut s = vec![0.0; lazy.scratch_len(SHAPE)];
        let mut time = |d: &Cfar2d<'_>| {
            median_seconds(9, || {
                d.detect_mask(black_box(&map), SHAPE, &mut s, black_box(&mut mask))
                    .unwrap();
            })
        };
        let (t_lazy, t_solved) = (time(&lazy), time(&solved));
        println!(
            "{name}    {:8.3} ms            {:8.3} ms",
            t_lazy * 1e3,
            t_solved * 1e3
        );
    }
}

/// A GO, SO or OS detector with the benchmark's windows (an OS rank of 0
/// stands for ⌈3N/4⌉).
fn other_kind(kind: CfarKind, train: usize) -> Cfar2d<'static> {
    let cells = Cfar2d::new(CfarKind::CellAveraging, windows(train), PFA)
        .unwrap()
        .training_cells();
    let kind = match kind {
        CfarKind::OrderStatistic { .. } => CfarKind::OrderStatistic {
            rank: (3 * cells).div_ceil(4),
        },
        k => k,
    };
    Cfar2d::new(kind, windows(train), PFA).unwrap()
}
