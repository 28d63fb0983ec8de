//! `Cfar1d` / `Cfar2d` on arbitrary maps (≤ 48 × 48 cells, every f32 bit
//! pattern including NaN and ±Inf), windows (small and up to `usize::MAX`),
//! kinds, ranks, false-alarm probabilities, input laws, looks, peak
//! grouping, edge-factor tables and scratch sizes: a typed `KernelError`
//! or detections, never a panic. Checked too: `detect` and `detect_mask`
//! agree on the detection count (when the list did not overflow), and
//! no detection's cut power lies below its threshold.

#![no_main]

use beatsim_kernels::cfar::{
    AxisWindow, Cfar1d, Cfar2d, CfarKind, Detections, EdgePolicy, InputLaw, MapShape,
};
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;

/// Largest scratch or edge table the target allocates, f64 values.
const MAX_SCRATCH: usize = 1 << 20;

fn small(u: &mut Unstructured, max: usize) -> Result<usize> {
    Ok(match u.int_in_range(0u8..=7)? {
        0 => u.arbitrary()?,
        _ => u.int_in_range(0..=max)?,
    })
}

fn window(u: &mut Unstructured) -> Result<AxisWindow> {
    let edge = match u.int_in_range(0u8..=2)? {
        0 => EdgePolicy::Cyclic,
        1 => EdgePolicy::Truncated,
        _ => EdgePolicy::Skip,
    };
    Ok(AxisWindow::new(small(u, 4)?, small(u, 12)?, edge))
}

fn kind(u: &mut Unstructured) -> Result<CfarKind> {
    Ok(match u.int_in_range(0u8..=3)? {
        0 => CfarKind::CellAveraging,
        1 => CfarKind::GreatestOf,
        2 => CfarKind::SmallestOf,
        _ => CfarKind::OrderStatistic {
            rank: small(u, 80)?,
        },
    })
}

fn probability(u: &mut Unstructured) -> Result<f64> {
    Ok(match u.int_in_range(0u8..=3)? {
        0 => f64::from_bits(u.arbitrary()?),
        _ => 10f64.powi(-u.int_in_range(1..=12)?),
    })
}

fn value(u: &mut Unstructured) -> Result<f32> {
    Ok(match u.int_in_range(0u8..=7)? {
        0 => f32::from_bits(u.arbitrary()?),
        1 => 1e4,
        _ => f32::from(u.arbitrary::<u8>()?) / 64.0,
    })
}

fn options(u: &mut Unstructured) -> Result<(InputLaw, usize, usize, bool)> {
    let law = if u.arbitrary()? {
        InputLaw::Linear
    } else {
        InputLaw::SquareLaw
    };
    Ok((law, small(u, 4)?, small(u, 3)?, u.arbitrary()?))
}

fn run_2d(u: &mut Unstructured) -> Result<()> {
    let shape = MapShape::new(u.int_in_range(0..=48)?, u.int_in_range(0..=48)?);
    let cells = shape.cells().expect("small map");
    let map: Vec<f32> = (0..cells).map(|_| value(u)).collect::<Result<_>>()?;
    let (law, looks, half, use_table) = options(u)?;
    let Ok(cfar) = Cfar2d::new(kind(u)?, [window(u)?, window(u)?], probability(u)?) else {
        return Ok(());
    };
    let mut cfar = cfar.with_input_law(law);
    if let Ok(c) = cfar.with_looks(looks) {
        cfar = c;
    }
    if half > 0 {
        cfar = cfar.with_peak_grouping([half, u.int_in_range(0..=3)?]);
    }
    let mut table = Vec::new();
    let cfar = if use_table && cfar.edge_table_len() <= MAX_SCRATCH {
        table.resize(
            cfar.edge_table_len() + usize::from(u.arbitrary::<bool>()?),
            0.0,
        );
        match cfar.with_edge_factors(&mut table) {
            Ok(c) => c,
            Err(_) => return Ok(()),
        }
    } else {
        cfar
    };
    let need = cfar.scratch_len(shape);
    if need > MAX_SCRATCH {
        return Ok(());
    }
    let short = u.arbitrary::<u8>()? == 0 && need > 0;
    let mut scratch = vec![0.0; if short { need - 1 } else { need }];
    let mut hits = Detections::<2, 64>::new();
    let found = cfar.detect(&map, shape, &mut scratch, &mut hits);
    assert!(!short || found.is_err(), "a short scratch was accepted");
    for d in hits.iter() {
        assert!(d.cell[0] < shape.n0 && d.cell[1] < shape.n1);
        assert!(!(d.cut_power < d.threshold_power), "{d:?}");
    }
    let mut mask = vec![false; cells];
    let masked = cfar.detect_mask(&map, shape, &mut scratch, &mut mask);
    if let (Ok(()), Ok(n)) = (found, masked) {
        if hits.is_complete() {
            assert_eq!(n, hits.len());
        }
        assert_eq!(n, mask.iter().filter(|&&m| m).count());
    }
    let mut threshold = vec![0.0; cells];
    let _ = cfar.threshold_map(&map, shape, &mut scratch, &mut threshold);
    Ok(())
}

fn run_1d(u: &mut Unstructured) -> Result<()> {
    let n = u.int_in_range(0..=256)?;
    let profile: Vec<f32> = (0..n).map(|_| value(u)).collect::<Result<_>>()?;
    let (law, looks, half, _) = options(u)?;
    let Ok(cfar) = Cfar1d::new(kind(u)?, window(u)?, probability(u)?) else {
        return Ok(());
    };
    let mut cfar = cfar.with_input_law(law).with_peak_grouping(half);
    if let Ok(c) = cfar.with_looks(looks) {
        cfar = c;
    }
    let need = cfar.scratch_len(n);
    if need > MAX_SCRATCH {
        return Ok(());
    }
    let mut scratch = vec![0.0; need];
    let mut hits = Detections::<1, 64>::new();
    let found = cfar.detect(&profile, &mut scratch, &mut hits);
    for d in hits.iter() {
        assert!(d.cell[0] < n);
        assert!(!(d.cut_power < d.threshold_power), "{d:?}");
    }
    let mut mask = vec![false; n];
    if let (Ok(()), Ok(k)) = (found, cfar.detect_mask(&profile, &mut scratch, &mut mask)) {
        if hits.is_complete() {
            assert_eq!(k, hits.len());
        }
    }
    let mut threshold = vec![0.0; n];
    let _ = cfar.threshold_map(&profile, &mut scratch, &mut threshold);
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let _ = if u.arbitrary::<bool>().unwrap_or(false) {
        run_1d(&mut u)
    } else {
        run_2d(&mut u)
    };
});
