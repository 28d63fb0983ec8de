//! Which statistic a window's training cells form, and the threshold
//! scales of every window shape: the full window's, and those of the
//! clipped shapes of truncated axes (solved beforehand into a borrowed
//! table, or per run into scratch).

use super::geometry::{Axis, Span};
use super::threshold::{TrainingStatistic, mean_ratio_with_looks, solve_factor_with_looks};
use super::{AxisWindow, CfarKind};

/// Entries of [`Scales`] in a table.
pub(crate) const SCALE_ENTRIES: usize = 4;

/// The threshold scales of one window shape.
///
/// A CA threshold is `(T/N)·Σ`; a GO (SO) threshold the greater (smaller)
/// of `(T/n_before)·Σ_before` and `(T/n_after)·Σ_after`, so the decision
/// needs no division. Where a truncated window has lost a whole half, that
/// half's scale is NaN (its sum is an exact 0 and `0·NaN = NaN`), and
/// `f64::max`/`f64::min`, which return the other operand when one is NaN,
/// give the mean of the remaining half, `(T/N)·Σ`. For OS both scales are
/// `T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scales {
    /// The threshold factor `T` (for the statistic `Z`).
    pub factor: f64,
    /// `E[Z]/σ²`: noise estimate = `Z / bias`.
    pub bias: f64,
    /// Scale of the sum before the CUT (of all cells for CA).
    pub before: f64,
    /// Scale of the sum after the CUT (of all cells for CA).
    pub after: f64,
}

/// Training cells of a window: all of them, and the half before the CUT
/// along the split axis.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Counts {
    pub all: usize,
    pub before: usize,
}

impl Counts {
    pub fn after(&self) -> usize {
        self.all - self.before
    }
}

/// What decides the statistic of a window and its factor: kind, split
/// axis, full window, looks per cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rules {
    pub kind: CfarKind,
    pub split_axis: usize,
    /// Training cells of the full window.
    pub cells: usize,
    /// Looks integrated in every cell (1: exponential cells).
    pub looks: usize,
}

impl Rules {
    /// The training cells of the window with spans `s0`, `s1`.
    pub fn counts(&self, s0: &Span, s1: &Span) -> Counts {
        let all = s0.outer_len() * s1.outer_len() - s0.guard_len() * s1.guard_len();
        let (s, o) = if self.split_axis == 0 {
            (s0, s1)
        } else {
            (s1, s0)
        };
        let c = s.cut;
        let before = (c - s.outer.0) * o.outer_len() - (c - s.guard.0) * o.guard_len()
            + (o.guard.0 - o.outer.0);
        Counts { all, before }
    }

    /// The statistic of a window with these counts: GO/SO halves ordered
    /// (the expressions are symmetric), an empty half falls back to the
    /// mean, the OS rank scaled to the cells present.
    pub fn statistic(&self, c: Counts) -> TrainingStatistic {
        let (lo, hi) = (c.before.min(c.after()), c.before.max(c.after()));
        match self.kind {
            CfarKind::CellAveraging => TrainingStatistic::Mean { cells: c.all },
            CfarKind::GreatestOf | CfarKind::SmallestOf if lo == 0 => {
                TrainingStatistic::Mean { cells: c.all }
            }
            CfarKind::GreatestOf => TrainingStatistic::GreatestOf {
                before: lo,
                after: hi,
            },
            CfarKind::SmallestOf => TrainingStatistic::SmallestOf {
                before: lo,
                after: hi,
            },
            CfarKind::OrderStatistic { rank } => TrainingStatistic::OrderStatistic {
                cells: c.all,
                rank: self.rank(c.all, rank),
            },
        }
    }

    /// OS rank for `cells` training cells: the full rank, or
    /// `round(rank·cells/N)` (halves up), at least 1.
    fn rank(&self, cells: usize, rank: usize) -> usize {
        if cells == self.cells {
            rank
        } else {
            // in u128: rank·cells can exceed usize for absurd windows
            let scaled =
                (rank as u128 * cells as u128 + self.cells as u128 / 2) / self.cells as u128;
            (scaled as usize).clamp(1, cells)
        }
    }

    /// The OS rank of a window with `cells` training cells (1 for other
    /// kinds).
    pub fn order_rank(&self, cells: usize) -> usize {
        match self.kind {
            CfarKind::OrderStatistic { rank } => self.rank(cells, rank),
            _ => 1,
        }
    }

    /// Solves the scales of the full (interior) window.
    pub fn solve_full(&self, probability: f64) -> Scales {
        let counts = Counts {
            all: self.cells,
            before: self.cells / 2,
        };
        self.solve(counts, probability)
    }

    /// Solves the scales of a window with these counts.
    pub fn solve(&self, c: Counts, probability: f64) -> Scales {
        let statistic = self.statistic(c);
        let factor = solve_factor_with_looks(statistic, self.looks, probability);
        let bias = mean_ratio_with_looks(statistic, self.looks);
        let per_cell = |n: usize| if n == 0 { f64::NAN } else { factor / n as f64 };
        let (before, after) = match self.kind {
            CfarKind::CellAveraging => (factor / c.all as f64, factor / c.all as f64),
            CfarKind::GreatestOf | CfarKind::SmallestOf => {
                (per_cell(c.before), per_cell(c.after()))
            }
            CfarKind::OrderStatistic { .. } => (factor, factor),
        };
        Scales {
            factor,
            bias,
            before,
            after,
        }
    }
}

/// Entries of an edge-scale table: [`SCALE_ENTRIES`] per pair of window
/// shapes, 0 without truncated axes.
pub(crate) fn edge_table_len(windows: &[AxisWindow; 2]) -> usize {
    let shapes = windows.map(|w| Axis::new(w, w.span()).shapes());
    match shapes[0] * shapes[1] {
        1 => 0,
        s => s.saturating_mul(SCALE_ENTRIES),
    }
}

/// Index of shape pair `(shape0, shape1)` in an edge table.
#[inline(always)]
pub(crate) fn edge_index(shapes1: usize, shape0: usize, shape1: usize) -> usize {
    SCALE_ENTRIES * (shape0 * shapes1 + shape1)
}

/// Writes `scales` at `at`.
pub(crate) fn store(table: &mut [f64], at: usize, s: Scales) {
    table[at..at + SCALE_ENTRIES].copy_from_slice(&[s.factor, s.bias, s.before, s.after]);
}

/// Reads the scales at `at`.
#[inline(always)]
pub(crate) fn load(table: &[f64], at: usize) -> Scales {
    let t = &table[at..at + SCALE_ENTRIES];
    Scales {
        factor: t[0],
        bias: t[1],
        before: t[2],
        after: t[3],
    }
}

/// Solves the scales of every window shape into `table` (of
/// [`edge_table_len`] entries), on a virtual map with one cell per shape:
/// for an axis of reach `r`, cell `r` is unclipped, cells `r − c` and
/// `r + c` are clipped by `c` at the low and the high end.
pub(crate) fn solve_edge_table(
    windows: &[AxisWindow; 2],
    rules: &Rules,
    full: &Scales,
    probability: f64,
    table: &mut [f64],
) {
    if table.is_empty() {
        return; // no truncated axis: every window has the full shape
    }
    let axes = windows.map(|w| Axis::new(w, w.span()));
    let cell_of = |ax: &Axis, shape: usize| match shape {
        0 => ax.reach,
        s if s <= ax.reach => ax.reach - s,
        s => s,
    };
    let shapes1 = axes[1].shapes();
    for shape0 in 0..axes[0].shapes() {
        for shape1 in 0..shapes1 {
            let s0 = axes[0].span(cell_of(&axes[0], shape0));
            let s1 = axes[1].span(cell_of(&axes[1], shape1));
            let counts = rules.counts(&s0, &s1);
            let scales = if counts.all == rules.cells && counts.before == rules.cells / 2 {
                *full
            } else {
                rules.solve(counts, probability)
            };
            store(table, edge_index(shapes1, shape0, shape1), scales);
        }
    }
}
