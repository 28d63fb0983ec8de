//! CFAR behaviour beyond false alarms: targets of known SNR and their SNR
//! estimates, linear against square-law inputs, overflow of the detection
//! list, peak grouping, coordinates, and every rejected input.

mod cfar_common;

use beatsim_kernels::KernelError;
use beatsim_kernels::cfar::{
    AxisScale, AxisWindow, Cfar1d, Cfar2d, CfarKind, Detections, EdgePolicy, InputLaw, MapShape,
    TrainingStatistic, mean_noise_ratio, threshold_factor,
};
use cfar_common::{SplitMix64, noise_map};

const POLICIES: [EdgePolicy; 3] = [EdgePolicy::Cyclic, EdgePolicy::Truncated, EdgePolicy::Skip];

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

fn scratch(cfar: &Cfar2d<'_>, shape: MapShape) -> Vec<f64> {
    vec![0.0; cfar.scratch_len(shape)]
}

/// On a constant background of 1 the statistic is exactly 1 for every
/// kind, so a CUT of 101 gives noise `1/E[Z/σ²]`, threshold `T` and (for
/// CA) an SNR of 10·log10(101) = 20.0432 dB, to `f32` rounding.
#[test]
fn constant_background_gives_exact_levels() {
    let shape = MapShape::new(32, 64);
    let w = [
        AxisWindow::new(1, 4, EdgePolicy::Cyclic),
        AxisWindow::new(2, 6, EdgePolicy::Truncated),
    ];
    let cells = 11 * 17 - 3 * 5;
    assert_eq!(
        Cfar2d::new(CfarKind::CellAveraging, w, 0.5)
            .unwrap()
            .training_cells(),
        cells
    );
    let mut map = vec![1.0_f32; 32 * 64];
    map[10 * 64 + 20] = 101.0;
    for kind in kinds(cells) {
        let cfar = Cfar2d::new(kind, w, 1e-4).unwrap();
        let mut hits = Detections::<2, 8>::new();
        cfar.detect(&map, shape, &mut scratch(&cfar, shape), &mut hits)
            .unwrap();
        assert_eq!(hits.len(), 1, "{kind:?}");
        let d = hits[0];
        let statistic = match kind {
            CfarKind::CellAveraging => TrainingStatistic::Mean { cells },
            CfarKind::GreatestOf => TrainingStatistic::GreatestOf {
                before: cells / 2,
                after: cells / 2,
            },
            CfarKind::SmallestOf => TrainingStatistic::SmallestOf {
                before: cells / 2,
                after: cells / 2,
            },
            CfarKind::OrderStatistic { rank } => TrainingStatistic::OrderStatistic { cells, rank },
        };
        let noise = 1.0 / mean_noise_ratio(statistic);
        let t = threshold_factor(statistic, 1e-4).unwrap();
        assert_eq!((d.cell, d.cut_power), ([10, 20], 101.0));
        assert!(
            (d.noise_power as f64 / noise - 1.0).abs() < 1e-7,
            "{kind:?}: {}",
            d.noise_power
        );
        assert!(
            (d.threshold_power as f64 / t - 1.0).abs() < 1e-7,
            "{kind:?}"
        );
        let snr = 10.0 * (101.0 / noise).log10();
        assert!(
            (d.snr_db as f64 - snr).abs() < 1e-5,
            "{kind:?}: {} vs {snr}",
            d.snr_db
        );
        if kind == CfarKind::CellAveraging {
            assert!((d.snr_db - 20.043_21).abs() < 1e-4);
        }
    }
}

/// A non-fluctuating target 20 dB above unit complex Gaussian noise, with a
/// random phase, at a random cell of a 32 × 32 map whose window is not
/// clipped (400 trials per kind, P_fa = 10⁻⁴, N = 112; at a truncated edge
/// a GO/SO half can shrink to a few cells, whose noise estimate spreads
/// far more): always detected (a miss needs a noise excursion
/// of ≈ 9σ), and the SNR estimate, whose expectation is
/// 10·log10(1 + 100) = 20.04 dB up to Jensen terms below 0.05 dB, has a
/// mean within 0.25 dB of it (≈ 5 standard errors of the 0.75 dB per-trial
/// spread over 400 trials, plus the bias) and every trial within 4 dB
/// (> 5 per-trial standard deviations).
#[test]
fn known_snr_targets_are_detected_with_their_snr() {
    let shape = MapShape::new(32, 32);
    let w = [
        AxisWindow::new(1, 4, EdgePolicy::Cyclic),
        AxisWindow::new(1, 4, EdgePolicy::Truncated),
    ];
    let want = 10.0 * 101.0_f64.log10();
    let mut rng = SplitMix64(0xdead_5a12);
    for kind in kinds(112) {
        let cfar = Cfar2d::new(kind, w, 1e-4).unwrap();
        let mut s = scratch(&cfar, shape);
        let mut estimates = Vec::new();
        for _ in 0..400 {
            let mut map = noise_map(&mut rng, 32 * 32);
            let (i0, i1) = (rng.below(32), 5 + rng.below(32 - 10));
            let (nr, ni) = rng.complex_gaussian(1.0);
            let phase = std::f64::consts::TAU * rng.open_unit();
            let (re, im) = (10.0 * phase.cos() + nr, 10.0 * phase.sin() + ni);
            map[i0 * 32 + i1] = (re * re + im * im) as f32;
            let mut hits = Detections::<2, 16>::new();
            cfar.detect(&map, shape, &mut s, &mut hits).unwrap();
            let hit = hits.iter().find(|d| d.cell == [i0, i1]);
            let hit = hit.unwrap_or_else(|| panic!("{kind:?}: target at ({i0}, {i1}) missed"));
            assert!(
                (hit.snr_db as f64 - want).abs() < 4.0,
                "{kind:?}: {}",
                hit.snr_db
            );
            estimates.push(hit.snr_db as f64);
        }
        let mean = estimates.iter().sum::<f64>() / estimates.len() as f64;
        println!("{kind:?}: mean SNR estimate {mean:.3} dB (expected {want:.3} dB)");
        assert!(
            (mean - want).abs() < 0.25,
            "{kind:?}: mean SNR estimate {mean}"
        );
    }
}

/// Envelopes `x` through [`InputLaw::Linear`] against `x²` through
/// [`InputLaw::SquareLaw`]: bit-identical outputs when the squares are exact
/// in `f32` (12-bit mantissas), and the same decisions away from ties
/// (relative 10⁻⁶) with thresholds within 2⁻²³ otherwise.
#[test]
fn linear_inputs_decide_like_squared_inputs() {
    let shape = MapShape::new(24, 40);
    let mut rng = SplitMix64(0x11_4ea2);
    let power = noise_map(&mut rng, 24 * 40);
    let mut envelope: Vec<f32> = power.iter().map(|p| p.sqrt()).collect();
    envelope[100] = 30.0;
    envelope[555] = 12.0;
    let exact: Vec<f32> = envelope
        .iter()
        .map(|&x| f32::from_bits(x.to_bits() & !0xfff)) // 12 significant bits
        .collect();
    for (p0, p1) in
        POLICIES
            .into_iter()
            .zip([EdgePolicy::Truncated, EdgePolicy::Skip, EdgePolicy::Cyclic])
    {
        let w = [AxisWindow::new(1, 3, p0), AxisWindow::new(0, 5, p1)];
        let cells = 9 * 11 - 3;
        for kind in kinds(cells) {
            let square = Cfar2d::new(kind, w, 1e-2).unwrap();
            let linear = square.with_input_law(InputLaw::Linear);
            let mut s = scratch(&square, shape);
            let run = |cfar: &Cfar2d<'_>, map: &[f32], s: &mut Vec<f64>| {
                let mut thr = vec![0.0_f32; map.len()];
                let mut mask = vec![false; map.len()];
                cfar.threshold_map(map, shape, s, &mut thr).unwrap();
                cfar.detect_mask(map, shape, s, &mut mask).unwrap();
                (thr, mask)
            };
            let squared = |v: &[f32]| v.iter().map(|x| x * x).collect::<Vec<f32>>();
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();

            let (t_lin, m_lin) = run(&linear, &exact, &mut s);
            let (t_sq, m_sq) = run(&square, &squared(&exact), &mut s);
            assert_eq!(
                bits(&t_lin),
                bits(&t_sq),
                "{kind:?} {p0:?}/{p1:?}: exact squares"
            );
            assert_eq!(m_lin, m_sq, "{kind:?} {p0:?}/{p1:?}: exact squares");
            assert!(m_lin.iter().any(|&m| m));

            let sq = squared(&envelope);
            let (t_lin, m_lin) = run(&linear, &envelope, &mut s);
            let (t_sq, m_sq) = run(&square, &sq, &mut s);
            for i in 0..sq.len() {
                let (a, b) = (t_lin[i] as f64, t_sq[i] as f64);
                if a.is_nan() {
                    assert!(b.is_nan());
                    continue;
                }
                assert!(
                    (a - b).abs() <= 2.0_f64.powi(-23) * a.abs().max(b.abs()),
                    "{kind:?} cell {i}"
                );
                if (sq[i] as f64 - b).abs() > 1e-6 * b {
                    assert_eq!(m_lin[i], m_sq[i], "{kind:?} {p0:?}/{p1:?} cell {i}");
                }
            }
        }
    }
}

#[test]
fn overflow_is_counted_and_the_first_detections_kept() {
    let shape = MapShape::new(40, 40);
    let mut map = vec![1.0_f32; 1600];
    for k in 0..50 {
        map[(k % 10) * 4 * 40 + (k / 10) * 8 + 1] = 1e4;
    }
    let w = AxisWindow::new(0, 1, EdgePolicy::Truncated);
    let cfar = Cfar2d::new(CfarKind::CellAveraging, [w, w], 1e-3).unwrap();
    let mut s = scratch(&cfar, shape);
    let mut all = Detections::<2, 64>::new();
    cfar.detect(&map, shape, &mut s, &mut all).unwrap();
    assert_eq!((all.len(), all.dropped()), (50, 0));
    let mut few = Detections::<2, 8>::new();
    cfar.detect(&map, shape, &mut s, &mut few).unwrap();
    assert_eq!(
        (few.len(), few.dropped(), few.is_complete()),
        (8, 42, false)
    );
    assert_eq!(few.as_slice(), &all[..8]);
    // the list is cleared by every run
    cfar.detect(&vec![1.0; 1600], shape, &mut s, &mut few)
        .unwrap();
    assert_eq!((few.len(), few.dropped()), (0, 0));
    let mut none = Detections::<2, 0>::new();
    cfar.detect(&map, shape, &mut s, &mut none).unwrap();
    assert_eq!((none.len(), none.dropped()), (0, 50));
}

#[test]
fn peak_grouping_keeps_one_cell_per_local_maximum() {
    let shape = MapShape::new(20, 20);
    let mut map = vec![1.0_f32; 400];
    // a 3 × 3 blob peaking at (8, 8), a plateau of two equal cells at
    // (4, 14) and (4, 15), and a cell at column 0 whose bigger neighbour
    // sits across the edge at column 19
    for d0 in 0..3 {
        for d1 in 0..3 {
            map[(7 + d0) * 20 + 7 + d1] = 400.0;
        }
    }
    map[8 * 20 + 8] = 1000.0;
    map[4 * 20 + 14] = 500.0;
    map[4 * 20 + 15] = 500.0;
    map[15 * 20] = 300.0;
    map[15 * 20 + 19] = 600.0;
    for edge in [EdgePolicy::Cyclic, EdgePolicy::Truncated] {
        let w = [
            AxisWindow::new(2, 3, EdgePolicy::Cyclic),
            AxisWindow::new(2, 3, edge),
        ];
        let cfar = Cfar2d::new(CfarKind::OrderStatistic { rank: 40 }, w, 1e-3).unwrap();
        let mut s = scratch(&cfar, shape);
        let mut hits = Detections::<2, 32>::new();
        cfar.detect(&map, shape, &mut s, &mut hits).unwrap();
        assert!(hits.len() >= 12, "{edge:?}: ungrouped {}", hits.len());
        let grouped = cfar.with_peak_grouping([1, 1]);
        grouped.detect(&map, shape, &mut s, &mut hits).unwrap();
        let cells: Vec<[usize; 2]> = hits.iter().map(|d| d.cell).collect();
        let want: &[[usize; 2]] = match edge {
            EdgePolicy::Cyclic => &[[4, 14], [8, 8], [15, 19]],
            _ => &[[4, 14], [8, 8], [15, 0], [15, 19]],
        };
        assert_eq!(cells, want, "{edge:?}");
        let mut mask = vec![false; 400];
        assert_eq!(
            grouped.detect_mask(&map, shape, &mut s, &mut mask),
            Ok(want.len())
        );
    }
}

#[test]
fn zero_noise_windows_detect_any_positive_cut_at_infinite_snr() {
    let mut profile = [0.0_f32; 16];
    profile[8] = 1e-30;
    let cfar = Cfar1d::new(
        CfarKind::SmallestOf,
        AxisWindow::new(1, 3, EdgePolicy::Cyclic),
        1e-6,
    )
    .unwrap();
    let mut s = vec![0.0; cfar.scratch_len(16)];
    let mut hits = Detections::<1, 4>::new();
    cfar.detect(&profile, &mut s, &mut hits).unwrap();
    assert_eq!(hits.len(), 1);
    assert_eq!(
        (hits[0].cell, hits[0].noise_power, hits[0].snr_db),
        ([8], 0.0, f32::INFINITY)
    );
}

#[test]
fn coordinates_follow_the_axis_scales() {
    let mut map = vec![1.0_f32; 8 * 64];
    map[6 * 64 + 40] = 1e4;
    let w = [
        AxisWindow::new(1, 2, EdgePolicy::Cyclic),
        AxisWindow::new(1, 8, EdgePolicy::Skip),
    ];
    let cfar = Cfar2d::new(CfarKind::CellAveraging, w, 1e-4).unwrap();
    let shape = MapShape::new(8, 64);
    let mut hits = Detections::<2, 4>::new();
    cfar.detect(&map, shape, &mut scratch(&cfar, shape), &mut hits)
        .unwrap();
    // Doppler: unshifted 8-point FFT, 0.355 m/s bins; range: 7.5 cm bins
    let scales = [AxisScale::fft_bins(8, 0.355), AxisScale::linear(0.0, 0.075)];
    let [v, r] = hits[0].coordinates(&scales);
    assert!(
        (v + 2.0 * 0.355).abs() < 1e-12 && (r - 3.0).abs() < 1e-12,
        "{v} {r}"
    );
    let odd = AxisScale::fft_bins(5, 1.0);
    assert_eq!(
        (0..5).map(|i| odd.at(i)).collect::<Vec<_>>(),
        [0.0, 1.0, 2.0, -2.0, -1.0]
    );
}

#[test]
fn construction_rejects_bad_parameters() {
    let w = AxisWindow::new(1, 2, EdgePolicy::Skip);
    for p in [0.0, 1.0, -1e-3, 1.5] {
        assert_eq!(
            Cfar2d::new(CfarKind::CellAveraging, [w, w], p),
            Err(KernelError::OutOfRange {
                parameter: "false_alarm_probability"
            })
        );
    }
    for p in [f64::NAN, f64::INFINITY] {
        assert_eq!(
            Cfar1d::new(CfarKind::GreatestOf, w, p),
            Err(KernelError::NotFinite {
                parameter: "false_alarm_probability"
            })
        );
    }
    let none = AxisWindow::new(3, 0, EdgePolicy::Cyclic);
    assert_eq!(
        Cfar2d::new(CfarKind::SmallestOf, [none, none], 1e-3),
        Err(KernelError::NoTrainingCells)
    );
    assert_eq!(
        Cfar1d::new(CfarKind::CellAveraging, none, 1e-3),
        Err(KernelError::NoTrainingCells)
    );
    for rank in [0, 7 * 7 - 9 + 1] {
        assert_eq!(
            Cfar2d::new(CfarKind::OrderStatistic { rank }, [w, w], 1e-3),
            Err(KernelError::OutOfRange { parameter: "rank" })
        );
    }
    let huge = AxisWindow::new(usize::MAX / 2, 1, EdgePolicy::Skip);
    assert_eq!(
        Cfar2d::new(CfarKind::CellAveraging, [huge, w], 1e-3),
        Err(KernelError::OutOfRange {
            parameter: "window"
        })
    );
    let cfar = Cfar2d::new(CfarKind::CellAveraging, [w, w], 1e-3).unwrap();
    assert_eq!(
        cfar.with_split_axis(2),
        Err(KernelError::OutOfRange {
            parameter: "split_axis"
        })
    );
    let t = [AxisWindow::new(1, 2, EdgePolicy::Truncated); 2];
    let cfar = Cfar2d::new(CfarKind::CellAveraging, t, 1e-3).unwrap();
    assert_eq!(
        cfar.with_edge_factors(&mut [0.0; 3]),
        Err(KernelError::BufferTooSmall {
            required: 4 * 7 * 7,
            actual: 3
        })
    );
}

/// Every run-time rejection, each before any output is written.
#[test]
fn runs_reject_bad_inputs_without_touching_outputs() {
    let w = [
        AxisWindow::new(1, 2, EdgePolicy::Cyclic),
        AxisWindow::new(1, 3, EdgePolicy::Truncated),
    ];
    let shape = MapShape::new(8, 10);
    for kind in kinds(7 * 9 - 9) {
        let cfar = Cfar2d::new(kind, w, 1e-3).unwrap();
        let good = vec![1.0_f32; 80];
        let mut s = scratch(&cfar, shape);
        let need = s.len();
        let check = |map: &[f32], shape: MapShape, s: &mut [f64], want: KernelError| {
            let mut mask = vec![true; map.len()];
            let mut thr = vec![7.0_f32; map.len()];
            let mut hits = Detections::<2, 4>::new();
            assert_eq!(
                cfar.detect_mask(map, shape, s, &mut mask),
                Err(want),
                "{kind:?}"
            );
            assert_eq!(cfar.threshold_map(map, shape, s, &mut thr), Err(want));
            assert_eq!(cfar.detect(map, shape, s, &mut hits), Err(want));
            assert!(mask.iter().all(|&m| m) && thr.iter().all(|&t| t == 7.0) && hits.is_empty());
        };
        check(
            &good[..79],
            shape,
            &mut s,
            KernelError::LengthMismatch {
                expected: 80,
                actual: 79,
            },
        );
        let small = MapShape::new(4, 20);
        check(
            &good,
            small,
            &mut s,
            KernelError::WindowLargerThanMap {
                axis: 0,
                window: 7,
                len: 4,
            },
        );
        let narrow = MapShape::new(10, 8);
        check(
            &good,
            narrow,
            &mut s,
            KernelError::WindowLargerThanMap {
                axis: 1,
                window: 9,
                len: 8,
            },
        );
        check(
            &good,
            shape,
            &mut s[..need - 1],
            KernelError::BufferTooSmall {
                required: need,
                actual: need - 1,
            },
        );
        for (index, bad) in [
            (5, f32::NAN),
            (0, -1.0),
            (79, f32::INFINITY),
            (3, f32::NEG_INFINITY),
        ] {
            let mut map = good.clone();
            map[index] = bad;
            check(&map, shape, &mut s, KernelError::InvalidSample { index });
        }
        let mut map = good.clone();
        map[2] = -0.0; // a negative zero is a valid zero power
        assert!(
            cfar.detect_mask(&map, shape, &mut s, &mut [false; 80])
                .is_ok()
        );
        assert_eq!(
            cfar.detect_mask(&good, shape, &mut s, &mut [false; 79]),
            Err(KernelError::LengthMismatch {
                expected: 80,
                actual: 79
            })
        );
        assert_eq!(
            cfar.threshold_map(&good, shape, &mut s, &mut [0.0; 81]),
            Err(KernelError::LengthMismatch {
                expected: 80,
                actual: 81
            })
        );
        let wide = cfar.with_peak_grouping([4, 1]);
        assert_eq!(
            wide.detect_mask(&good, shape, &mut s, &mut [false; 80]),
            Err(KernelError::WindowLargerThanMap {
                axis: 0,
                window: 9,
                len: 8
            })
        );
    }
    // 1-D: the profile is axis 0
    let cfar = Cfar1d::new(
        CfarKind::CellAveraging,
        AxisWindow::new(2, 4, EdgePolicy::Skip),
        1e-3,
    )
    .unwrap();
    let mut s = vec![0.0; cfar.scratch_len(12)];
    assert_eq!(
        cfar.detect_mask(&[1.0; 12], &mut s, &mut [false; 12]),
        Err(KernelError::WindowLargerThanMap {
            axis: 0,
            window: 13,
            len: 12
        })
    );
    let mut hits = Detections::<1, 2>::new();
    assert_eq!(
        cfar.detect(&[1.0; 13], &mut s, &mut hits),
        Err(KernelError::BufferTooSmall {
            required: cfar.scratch_len(13),
            actual: s.len()
        })
    );
}
