//! CFAR test helpers: a seeded PRNG with Box–Muller complex Gaussian noise,
//! and a slow, obviously-right reference detector (every window enumerated
//! cell by cell, sums in `f64`).
#![allow(dead_code)]

use beatsim_kernels::cfar::{
    AxisWindow, CfarKind, EdgePolicy, InputLaw, MapShape, TrainingStatistic, mean_noise_ratio,
    threshold_factor,
};

/// splitmix64: tiny, deterministic, good enough for test inputs.
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1): 53 random bits, never 0 (safe for `ln`).
    pub fn open_unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in `0..n`.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// Complex Gaussian sample with `E|z|² = power` (Box–Muller: both
    /// components `N(0, power/2)`).
    pub fn complex_gaussian(&mut self, power: f64) -> (f64, f64) {
        let r = (-power * self.open_unit().ln()).sqrt();
        let phi = std::f64::consts::TAU * self.open_unit();
        (r * phi.cos(), r * phi.sin())
    }

    /// Square-law noise sample `|z|²`, `z` complex Gaussian of unit power
    /// (exponential with mean 1).
    pub fn noise_power(&mut self) -> f32 {
        let (re, im) = self.complex_gaussian(1.0);
        (re * re + im * im) as f32
    }

    /// Standard exponential.
    pub fn exponential(&mut self) -> f64 {
        -self.open_unit().ln()
    }
}

/// A map of unit-power square-law noise.
pub fn noise_map(rng: &mut SplitMix64, len: usize) -> Vec<f32> {
    (0..len).map(|_| rng.noise_power()).collect()
}

/// What the reference needs to know about a detector.
#[derive(Debug, Clone, Copy)]
pub struct RefConfig {
    pub kind: CfarKind,
    pub windows: [AxisWindow; 2],
    pub pfa: f64,
    pub law: InputLaw,
    pub split_axis: usize,
    pub peak: Option<[usize; 2]>,
}

impl RefConfig {
    pub fn new(kind: CfarKind, windows: [AxisWindow; 2], pfa: f64) -> Self {
        Self {
            kind,
            windows,
            pfa,
            law: InputLaw::SquareLaw,
            split_axis: 1,
            peak: None,
        }
    }

    /// Training cells of the full window, counted cell by cell.
    pub fn full_cells(&self) -> usize {
        let [w0, w1] = self.windows;
        let mut n = 0;
        for d0 in -(w0.reach() as isize)..=w0.reach() as isize {
            for d1 in -(w1.reach() as isize)..=w1.reach() as isize {
                if !(d0.unsigned_abs() <= w0.guard && d1.unsigned_abs() <= w1.guard) {
                    n += 1;
                }
            }
        }
        n
    }
}

/// Reference result of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefCell {
    pub cut: f64,
    pub threshold: f64,
    pub noise: f64,
    /// The raw statistic `Z` (mean, half mean or order statistic).
    pub z: f64,
    /// Training cells used.
    pub cells: usize,
    /// Whether the window was clipped (a truncated edge cell).
    pub clipped: bool,
}

impl RefCell {
    pub fn detected(&self) -> bool {
        self.cut > self.threshold
    }
}

pub fn power(law: InputLaw, x: f32) -> f64 {
    match law {
        InputLaw::SquareLaw => x as f64,
        InputLaw::Linear => (x as f64) * (x as f64),
    }
}

/// Map index along an axis of `i + d`, or `None` outside a non-cyclic map.
fn index(w: &AxisWindow, n: usize, i: usize, d: isize) -> Option<usize> {
    let j = i as isize + d;
    match w.edge {
        EdgePolicy::Cyclic => Some(j.rem_euclid(n as isize) as usize),
        _ => (0..n as isize).contains(&j).then_some(j as usize),
    }
}

/// Whether cell `i` of an axis is tested.
fn tested(w: &AxisWindow, n: usize, i: usize) -> bool {
    w.edge != EdgePolicy::Skip || (i >= w.reach() && i + w.reach() < n)
}

/// The reference detector: `None` for untested cells.
pub fn reference(cfg: &RefConfig, map: &[f32], shape: MapShape) -> Vec<Option<RefCell>> {
    let [w0, w1] = cfg.windows;
    let full = cfg.full_cells();
    // (factor, mean ratio) per statistic: the bisections are the slow part.
    let mut factors = std::collections::HashMap::new();
    let mut out = Vec::with_capacity(map.len());
    for i0 in 0..shape.n0 {
        for i1 in 0..shape.n1 {
            if !(tested(&w0, shape.n0, i0) && tested(&w1, shape.n1, i1)) {
                out.push(None);
                continue;
            }
            let (mut all, mut before, mut after) = (Vec::new(), Vec::new(), Vec::new());
            for d0 in -(w0.reach() as isize)..=w0.reach() as isize {
                for d1 in -(w1.reach() as isize)..=w1.reach() as isize {
                    if d0.unsigned_abs() <= w0.guard && d1.unsigned_abs() <= w1.guard {
                        continue;
                    }
                    let (Some(j0), Some(j1)) =
                        (index(&w0, shape.n0, i0, d0), index(&w1, shape.n1, i1, d1))
                    else {
                        continue;
                    };
                    let v = power(cfg.law, map[j0 * shape.n1 + j1]);
                    all.push(v);
                    let (ds, d_other) = if cfg.split_axis == 0 {
                        (d0, d1)
                    } else {
                        (d1, d0)
                    };
                    if ds < 0 || (ds == 0 && d_other < 0) {
                        before.push(v);
                    } else {
                        after.push(v);
                    }
                }
            }
            let n = all.len();
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            let (statistic, z) = match cfg.kind {
                CfarKind::CellAveraging => (TrainingStatistic::Mean { cells: n }, mean(&all)),
                CfarKind::GreatestOf | CfarKind::SmallestOf
                    if before.is_empty() || after.is_empty() =>
                {
                    (TrainingStatistic::Mean { cells: n }, mean(&all))
                }
                CfarKind::GreatestOf => (
                    TrainingStatistic::GreatestOf {
                        before: before.len(),
                        after: after.len(),
                    },
                    mean(&before).max(mean(&after)),
                ),
                CfarKind::SmallestOf => (
                    TrainingStatistic::SmallestOf {
                        before: before.len(),
                        after: after.len(),
                    },
                    mean(&before).min(mean(&after)),
                ),
                CfarKind::OrderStatistic { rank } => {
                    // documented rule: round(k·N_edge/N), halves up, at least 1
                    let rank = if n == full {
                        rank
                    } else {
                        ((rank * n + full / 2) / full).clamp(1, n)
                    };
                    let mut sorted = all.clone();
                    sorted.sort_by(f64::total_cmp);
                    (
                        TrainingStatistic::OrderStatistic { cells: n, rank },
                        sorted[rank - 1],
                    )
                }
            };
            let (t, bias) = *factors.entry(statistic).or_insert_with(|| {
                (
                    threshold_factor(statistic, cfg.pfa).unwrap(),
                    mean_noise_ratio(statistic),
                )
            });
            out.push(Some(RefCell {
                cut: power(cfg.law, map[i0 * shape.n1 + i1]),
                threshold: t * z,
                noise: z / bias,
                z,
                cells: n,
                clipped: n != full,
            }));
        }
    }
    out
}

/// Reference peak test: the maximum over the neighbourhood, ties to the
/// first cell in raster order.
pub fn reference_peak(cfg: &RefConfig, map: &[f32], shape: MapShape, i0: usize, i1: usize) -> bool {
    let Some([h0, h1]) = cfg.peak else {
        return true;
    };
    let here = i0 * shape.n1 + i1;
    for d0 in -(h0 as isize)..=h0 as isize {
        for d1 in -(h1 as isize)..=h1 as isize {
            let (Some(j0), Some(j1)) = (
                index(&cfg.windows[0], shape.n0, i0, d0),
                index(&cfg.windows[1], shape.n1, i1, d1),
            ) else {
                continue;
            };
            let there = j0 * shape.n1 + j1;
            if (there < here && map[there] >= map[here]) || (there > here && map[there] > map[here])
            {
                return false;
            }
        }
    }
    true
}

/// Relative difference `|a − b| / max(|a|, |b|)` (0 for two zeros).
pub fn rel_diff(a: f64, b: f64) -> f64 {
    let m = a.abs().max(b.abs());
    if m == 0.0 { 0.0 } else { (a - b).abs() / m }
}
