//! Window sums from the summed-area table: CA annuli and GO/SO halves for
//! one cell, the threshold `scale·Σ` of [`Scales`], and the row runs of CA
//! (unclipped cells on table rows sliced once, clipped cells with their
//! shape's scales).

use core::ops::Range;

use super::CfarKind;
use super::factors::{Rules, Scales, edge_index, load};
use super::geometry::{Axis, Span};
use super::summed_area::SummedArea;

/// CA cells of one row whose axis-1 window is clipped: their sums from
/// the four table rows of the row's span, and their scales from the edge
/// table (every shape of the row solved beforehand).
pub(crate) struct EdgeRun<'e> {
    table: &'e [f64],
    /// Table rows `outer.1`, `outer.0`, `guard.1`, `guard.0` of the row's
    /// axis-0 span.
    rows: [&'e [f64]; 4],
    ax1: Axis,
    shape0: usize,
    rules: Rules,
    s0: Span,
}

impl<'e> EdgeRun<'e> {
    pub fn new(
        sat: &'e SummedArea<'_>,
        rules: &Rules,
        table: &'e [f64],
        axes: &[Axis; 2],
        s0: &Span,
        shape0: usize,
    ) -> Self {
        Self {
            table,
            rows: [s0.outer.1, s0.outer.0, s0.guard.1, s0.guard.0].map(|r| sat.row(r)),
            ax1: axes[1],
            shape0,
            rules: *rules,
            s0: *s0,
        }
    }

    /// `(sum, scales, cells)` of clipped cell `i1`: the operations of
    /// [`annulus_sum`] in the same order.
    #[inline(always)]
    pub fn cell(&self, i1: usize) -> (f64, Scales, usize) {
        let s1 = self.ax1.span(i1);
        let [ob, ot, gb, gt] = self.rows;
        let outer = (ob[s1.outer.1] - ot[s1.outer.1]) - (ob[s1.outer.0] - ot[s1.outer.0]);
        let guard = (gb[s1.guard.1] - gt[s1.guard.1]) - (gb[s1.guard.0] - gt[s1.guard.0]);
        let sum = (outer - guard).max(0.0);
        let at = edge_index(self.ax1.shapes(), self.shape0, self.ax1.shape(i1));
        (
            sum,
            load(self.table, at),
            self.rules.counts(&self.s0, &s1).all,
        )
    }
}

/// [`annulus_sum`] and `scale·sum` for the cells `run` of one row whose
/// axis-1 window is unclipped: the same operations in the same order, on
/// table rows sliced once, so the loop has no per-cell span logic or bounds
/// checks. Calls `f(j, sum, threshold)` for cell `run.start + j`.
#[inline(always)]
pub(crate) fn annulus_run(
    sat: &SummedArea<'_>,
    s0: &Span,
    ax1: &Axis,
    run: Range<usize>,
    scale: f64,
    mut f: impl FnMut(usize, f64, f64),
) {
    let n = run.len();
    // padded column of cell i1 is q = i1 + pad; outer (q − r, q + r + 1),
    // guard (q − g, q + g + 1)
    let q = run.start + ax1.pad;
    let (r, g) = (ax1.reach, ax1.guard);
    fn cols(row: &[f64], from: usize, n: usize) -> &[f64] {
        &row[from..][..n]
    }
    let (ob, ot) = (sat.row(s0.outer.1), sat.row(s0.outer.0));
    let (gb, gt) = (sat.row(s0.guard.1), sat.row(s0.guard.0));
    let (ob1, ot1) = (cols(ob, q + r + 1, n), cols(ot, q + r + 1, n));
    let (ob0, ot0) = (cols(ob, q - r, n), cols(ot, q - r, n));
    let (gb1, gt1) = (cols(gb, q + g + 1, n), cols(gt, q + g + 1, n));
    let (gb0, gt0) = (cols(gb, q - g, n), cols(gt, q - g, n));
    for j in 0..n {
        let outer = (ob1[j] - ot1[j]) - (ob0[j] - ot0[j]);
        let guard = (gb1[j] - gt1[j]) - (gb0[j] - gt0[j]);
        let sum = (outer - guard).max(0.0);
        f(j, sum, scale * sum);
    }
}

/// Sum over the training cells of a window: outer rectangle minus guard
/// rectangle, clamped at 0 (rounding can leave −10⁻¹⁶-sized residues
/// where a window is all zeros).
#[inline(always)]
pub(crate) fn annulus_sum(sat: &SummedArea<'_>, s0: &Span, s1: &Span) -> f64 {
    (sat.rect(s0.outer, s1.outer) - sat.rect(s0.guard, s1.guard)).max(0.0)
}

/// Sums over the halves before and after the CUT in lexicographic order
/// along the split axis `s` (other axis `o`): before = rows of `s` before
/// the CUT (minus their guard part) plus the CUT's row of `s` before the
/// guard along `o`; after symmetric. Clamped at 0.
#[inline(always)]
pub(crate) fn half_sums(
    sat: &SummedArea<'_>,
    split_axis: usize,
    s0: &Span,
    s1: &Span,
) -> (f64, f64) {
    let (before, after) = if split_axis == 0 {
        let k = s0.cut;
        (
            sat.rect((s0.outer.0, k), s1.outer) - sat.rect((s0.guard.0, k), s1.guard)
                + sat.rect((k, k + 1), (s1.outer.0, s1.guard.0)),
            sat.rect((k + 1, s0.outer.1), s1.outer) - sat.rect((k + 1, s0.guard.1), s1.guard)
                + sat.rect((k, k + 1), (s1.guard.1, s1.outer.1)),
        )
    } else {
        let k = s1.cut;
        (
            sat.rect(s0.outer, (s1.outer.0, k)) - sat.rect(s0.guard, (s1.guard.0, k))
                + sat.rect((s0.outer.0, s0.guard.0), (k, k + 1)),
            sat.rect(s0.outer, (k + 1, s1.outer.1)) - sat.rect(s0.guard, (k + 1, s1.guard.1))
                + sat.rect((s0.guard.1, s0.outer.1), (k, k + 1)),
        )
    };
    (before.max(0.0), after.max(0.0))
}

/// Threshold of a CA, GO or SO window (see [`Scales`]).
#[inline(always)]
pub(crate) fn sums_threshold(
    sat: &SummedArea<'_>,
    rules: &Rules,
    scales: &Scales,
    s0: &Span,
    s1: &Span,
) -> f64 {
    match rules.kind {
        CfarKind::GreatestOf => {
            let (b, a) = half_sums(sat, rules.split_axis, s0, s1);
            (scales.before * b).max(scales.after * a)
        }
        CfarKind::SmallestOf => {
            let (b, a) = half_sums(sat, rules.split_axis, s0, s1);
            (scales.before * b).min(scales.after * a)
        }
        _ => scales.before * annulus_sum(sat, s0, s1),
    }
}
