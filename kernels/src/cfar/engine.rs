//! Per-cell evaluation: the training statistic of one cell under test, its
//! threshold factor (interior factor, or a cached one for truncated edge
//! windows) and the decision.

use super::geometry::{Axis, Span};
use super::summed_area::{SummedArea, power, table_len};
use super::threshold::{TrainingStatistic, mean_ratio, solve_factor};
use super::{CfarKind, InputLaw};

/// Threshold and noise estimate of one cell, in input power units.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Levels {
    /// `T·Z`: the CUT is a detection if its power exceeds this.
    pub threshold: f64,
    /// `Z / E[Z/σ²]`: unbiased noise power estimate in homogeneous noise.
    pub noise: f64,
}

/// A statistic with its threshold factor and mean ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Factor {
    pub statistic: TrainingStatistic,
    pub factor: f64,
    pub bias: f64,
}

impl Factor {
    /// Solves the factor of a checked statistic (set-up cost: closed form for
    /// a mean, bisection otherwise).
    pub fn solve(statistic: TrainingStatistic, probability: f64) -> Self {
        Self {
            statistic,
            factor: solve_factor(statistic, probability),
            bias: mean_ratio(statistic),
        }
    }
}

/// Factors of the clipped window shapes of truncated axes, solved at most
/// once per run: `(factor, mean ratio)` per shape pair `(shape0, shape1)`,
/// NaN until first needed, in the tail of the caller's scratch slice.
struct EdgeFactors<'a> {
    table: &'a mut [f64],
    shapes1: usize,
}

/// Entries of the edge-factor table for these axes (0 without truncated
/// axes).
pub(crate) fn edge_table_len(axes: &[Axis; 2]) -> usize {
    if axes[0].shapes() * axes[1].shapes() == 1 {
        0
    } else {
        2 * axes[0].shapes() * axes[1].shapes()
    }
}

impl EdgeFactors<'_> {
    /// The factor of a clipped window of shape `(shape0, shape1)` whose
    /// training cells form `statistic`.
    fn get(&mut self, shape: (usize, usize), statistic: TrainingStatistic, p: f64) -> Factor {
        let at = 2 * (shape.0 * self.shapes1 + shape.1);
        if self.table[at].is_nan() {
            let f = Factor::solve(statistic, p);
            self.table[at] = f.factor;
            self.table[at + 1] = f.bias;
        }
        Factor {
            statistic,
            factor: self.table[at],
            bias: self.table[at + 1],
        }
    }
}

/// What the engine sums or selects from.
enum Backing<'a> {
    /// CA, GO, SO: the summed-area table.
    Sums(SummedArea<'a>),
    /// OS: room for one window's training values.
    Order(&'a mut [f64]),
}

/// Evaluates cells of one map with one detector configuration.
pub(crate) struct Engine<'a> {
    map: &'a [f32],
    axes: [Axis; 2],
    law: InputLaw,
    kind: CfarKind,
    split_axis: usize,
    probability: f64,
    full: Factor,
    full_cells: usize,
    edges: EdgeFactors<'a>,
    backing: Backing<'a>,
}

/// Parameters of an engine besides the map and scratch.
pub(crate) struct Setup {
    pub axes: [Axis; 2],
    pub law: InputLaw,
    pub kind: CfarKind,
    pub split_axis: usize,
    pub probability: f64,
    pub full: Factor,
}

impl<'a> Engine<'a> {
    /// An engine on a validated map; `scratch` holds at least
    /// [`scratch_len`] values.
    pub fn new(map: &'a [f32], setup: Setup, scratch: &'a mut [f64]) -> Self {
        let (main, edge) = scratch_parts(&setup.axes, setup.kind);
        let (head, tail) = scratch.split_at_mut(main);
        let table = &mut tail[..edge];
        table.fill(f64::NAN);
        let backing = match setup.kind {
            CfarKind::OrderStatistic { .. } => Backing::Order(head),
            _ => Backing::Sums(SummedArea::build(map, &setup.axes, setup.law, head)),
        };
        Self {
            map,
            axes: setup.axes,
            law: setup.law,
            kind: setup.kind,
            split_axis: setup.split_axis,
            probability: setup.probability,
            full_cells: setup.full.statistic.cells(),
            full: setup.full,
            edges: EdgeFactors {
                table,
                shapes1: setup.axes[1].shapes(),
            },
            backing,
        }
    }

    /// Power of cell `(i0, i1)`.
    #[inline(always)]
    pub fn cut(&self, i0: usize, i1: usize) -> f64 {
        power(self.law, self.map[i0 * self.axes[1].n + i1])
    }

    /// The factor of cell `(i0, i1)` whose training cells form `statistic`:
    /// the interior one, or that of its clipped shape.
    #[inline(always)]
    fn factor(&mut self, i0: usize, i1: usize, statistic: TrainingStatistic) -> Factor {
        if statistic == self.full.statistic {
            self.full
        } else {
            let shape = (self.axes[0].shape(i0), self.axes[1].shape(i1));
            self.edges.get(shape, statistic, self.probability)
        }
    }

    /// Threshold and noise estimate of cell `(i0, i1)` (a tested cell).
    pub fn levels(&mut self, i0: usize, i1: usize) -> Levels {
        let s0 = self.axes[0].span(i0);
        let s1 = self.axes[1].span(i1);
        let (cells, rank) = self.order_shape(&s0, &s1);
        let (statistic, z) = match &mut self.backing {
            Backing::Sums(sat) => sums_statistic(sat, self.kind, self.split_axis, &s0, &s1),
            Backing::Order(buf) => {
                let n = gather(self.map, &self.axes, self.law, &s0, &s1, buf);
                debug_assert_eq!(n, cells);
                let (_, z, _) = buf[..n].select_nth_unstable_by(rank - 1, f64::total_cmp);
                (TrainingStatistic::OrderStatistic { cells, rank }, *z)
            }
        };
        let f = self.factor(i0, i1, statistic);
        Levels {
            threshold: f.factor * z,
            noise: z / f.bias,
        }
    }

    /// `Some(levels)` if cell `(i0, i1)` (a tested cell) is a detection.
    pub fn classify(&mut self, i0: usize, i1: usize) -> Option<Levels> {
        let cut = self.cut(i0, i1);
        if let Backing::Order(_) = self.backing {
            // Decide by counting; select the k-th value only for detections.
            let s0 = self.axes[0].span(i0);
            let s1 = self.axes[1].span(i1);
            let (cells, rank) = self.order_shape(&s0, &s1);
            let statistic = TrainingStatistic::OrderStatistic { cells, rank };
            let f = self.factor(i0, i1, statistic);
            let mut below = 0;
            for_each_segment(self.map, &self.axes, &s0, &s1, |seg| {
                below += count_below(seg, self.law, f.factor, cut);
            });
            if below < rank {
                return None;
            }
        }
        let levels = self.levels(i0, i1);
        (cut > levels.threshold).then_some(levels)
    }

    /// Training cells and (scaled) rank of an OS window.
    fn order_shape(&self, s0: &Span, s1: &Span) -> (usize, usize) {
        let cells = s0.outer_len() * s1.outer_len() - s0.guard_len() * s1.guard_len();
        let CfarKind::OrderStatistic { rank } = self.kind else {
            return (cells, 1);
        };
        if cells == self.full_cells {
            return (cells, rank);
        }
        let scaled = (rank * cells + self.full_cells / 2) / self.full_cells;
        (cells, scaled.clamp(1, cells))
    }
}

/// `(main, edge)` scratch entries: the summed-area table (CA, GO, SO) or
/// room for `N` values (OS), then the edge-factor table.
pub(crate) fn scratch_parts(axes: &[Axis; 2], kind: CfarKind) -> (usize, usize) {
    let main = match kind {
        CfarKind::OrderStatistic { .. } => {
            let area = |a: &Axis| 2 * a.reach + 1;
            let guard = |a: &Axis| 2 * a.guard + 1;
            area(&axes[0]) * area(&axes[1]) - guard(&axes[0]) * guard(&axes[1])
        }
        _ => table_len(axes),
    };
    (main, edge_table_len(axes))
}

/// Entries of scratch an engine needs.
pub(crate) fn scratch_len(axes: &[Axis; 2], kind: CfarKind) -> usize {
    let (main, edge) = scratch_parts(axes, kind);
    main.saturating_add(edge)
}

/// The statistic and its raw value `Z` of a CA, GO or SO window.
#[inline(always)]
fn sums_statistic(
    sat: &SummedArea<'_>,
    kind: CfarKind,
    split_axis: usize,
    s0: &Span,
    s1: &Span,
) -> (TrainingStatistic, f64) {
    if kind == CfarKind::CellAveraging {
        let sum = sat.rect(s0.outer, s1.outer) - sat.rect(s0.guard, s1.guard);
        let cells = s0.outer_len() * s1.outer_len() - s0.guard_len() * s1.guard_len();
        return (
            TrainingStatistic::Mean { cells },
            sum.max(0.0) / cells as f64,
        );
    }
    // Lexicographic halves along the split axis `s` (other axis `o`).
    let (s, o) = if split_axis == 0 { (s0, s1) } else { (s1, s0) };
    let rect = |a: (usize, usize), b: (usize, usize)| {
        if split_axis == 0 {
            sat.rect(a, b)
        } else {
            sat.rect(b, a)
        }
    };
    let c = s.cut;
    let before = rect((s.outer.0, c), o.outer) - rect((s.guard.0, c), o.guard)
        + rect((c, c + 1), (o.outer.0, o.guard.0));
    let after = rect((c + 1, s.outer.1), o.outer) - rect((c + 1, s.guard.1), o.guard)
        + rect((c, c + 1), (o.guard.1, o.outer.1));
    let n_before =
        (c - s.outer.0) * o.outer_len() - (c - s.guard.0) * o.guard_len() + (o.guard.0 - o.outer.0);
    let n_after = (s.outer.1 - c - 1) * o.outer_len() - (s.guard.1 - c - 1) * o.guard_len()
        + (o.outer.1 - o.guard.1);
    let (before, after) = (before.max(0.0), after.max(0.0));
    if n_before == 0 || n_after == 0 {
        let cells = n_before + n_after;
        return (
            TrainingStatistic::Mean { cells },
            (before + after) / cells as f64,
        );
    }
    let (mb, ma) = (before / n_before as f64, after / n_after as f64);
    let (lo, hi) = (n_before.min(n_after), n_before.max(n_after));
    if kind == CfarKind::GreatestOf {
        (
            TrainingStatistic::GreatestOf {
                before: lo,
                after: hi,
            },
            mb.max(ma),
        )
    } else {
        (
            TrainingStatistic::SmallestOf {
                before: lo,
                after: hi,
            },
            mb.min(ma),
        )
    }
}

/// Calls `f` with every contiguous run of training cells of a window
/// (rows of the window outside the guard rows whole, guard rows without the
/// guard columns; cyclic runs split where they wrap).
#[inline(always)]
fn for_each_segment(
    map: &[f32],
    axes: &[Axis; 2],
    s0: &Span,
    s1: &Span,
    mut f: impl FnMut(&[f32]),
) {
    let n1 = axes[1].n;
    for v0 in s0.outer.0..s0.outer.1 {
        let row = &map[axes[0].unpad(v0) * n1..][..n1];
        if (s0.guard.0..s0.guard.1).contains(&v0) {
            for r in axes[1].pieces(s1.outer.0, s1.guard.0) {
                f(&row[r]);
            }
            for r in axes[1].pieces(s1.guard.1, s1.outer.1) {
                f(&row[r]);
            }
        } else {
            for r in axes[1].pieces(s1.outer.0, s1.outer.1) {
                f(&row[r]);
            }
        }
    }
}

/// Number of cells of `seg` with `factor·power < cut` (branch-free, so the
/// compiler vectorises it).
#[inline(always)]
fn count_below(seg: &[f32], law: InputLaw, factor: f64, cut: f64) -> usize {
    match law {
        InputLaw::SquareLaw => seg
            .iter()
            .map(|&x| usize::from(factor * f64::from(x) < cut))
            .sum(),
        InputLaw::Linear => seg
            .iter()
            .map(|&x| {
                let x = f64::from(x);
                usize::from(factor * (x * x) < cut)
            })
            .sum(),
    }
}

/// Copies the window's training powers into `buf`; returns their number.
fn gather(
    map: &[f32],
    axes: &[Axis; 2],
    law: InputLaw,
    s0: &Span,
    s1: &Span,
    buf: &mut [f64],
) -> usize {
    let mut n = 0;
    for_each_segment(map, axes, s0, s1, |seg| {
        for (b, &x) in buf[n..n + seg.len()].iter_mut().zip(seg) {
            *b = power(law, x);
        }
        n += seg.len();
    });
    n
}
