//! The per-row scans: thresholds of CA, GO and SO windows from the
//! summed-area table (no division on the decision path), OS decisions by
//! counting, and the full levels (with the noise estimate) of detections.

use core::ops::Range;

use super::factors::{Rules, Scales, edge_index, load, store};
use super::geometry::{Axis, Span};
use super::order::{count_below, for_each_segment, gather};
use super::summed_area::{SummedArea, power, table_len};
use super::sums::{EdgeRun, annulus_run, annulus_sum, half_sums, sums_threshold};
use super::{CfarKind, InputLaw};

/// Threshold and noise estimate of one cell, in input power units.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Levels {
    /// The CUT is a detection if its power exceeds this.
    pub threshold: f64,
    /// `Z / E[Z/σ²]`: unbiased noise power estimate in homogeneous noise.
    pub noise: f64,
}

/// Scales of the clipped window shapes of truncated axes.
enum EdgeScales<'a> {
    /// Solved beforehand (borrowed from the detector).
    Solved(&'a [f64]),
    /// Solved when first needed, in the tail of the scratch slice (NaN
    /// until then).
    Lazy(&'a mut [f64]),
}

impl EdgeScales<'_> {
    /// The table (entries of unsolved shapes of a lazy table are NaN).
    fn table(&self) -> &[f64] {
        match self {
            EdgeScales::Solved(t) => t,
            EdgeScales::Lazy(t) => t,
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

/// `(main, edge)` scratch entries: the summed-area table (CA, GO, SO) or
/// room for `N` values (OS), then the edge table unless it was solved
/// beforehand.
pub(crate) fn scratch_parts(axes: &[Axis; 2], rules: &Rules, edge: usize) -> (usize, usize) {
    let main = match rules.kind {
        CfarKind::OrderStatistic { .. } => rules.cells,
        _ => table_len(axes),
    };
    (main, edge)
}

/// Evaluates the cells of one map with one detector configuration.
pub(crate) struct Engine<'a> {
    map: &'a [f32],
    axes: [Axis; 2],
    law: InputLaw,
    rules: Rules,
    full: Scales,
    probability: f64,
    edges: EdgeScales<'a>,
    backing: Backing<'a>,
}

/// The parts of a detector an engine needs.
pub(crate) struct Config<'t> {
    pub law: InputLaw,
    pub rules: Rules,
    pub full: Scales,
    pub probability: f64,
    /// The edge table solved beforehand, if any.
    pub solved: Option<&'t [f64]>,
    /// Entries of the edge table.
    pub edge_len: usize,
}

impl<'a> Engine<'a> {
    /// An engine on a validated map; `scratch` holds at least the
    /// [`scratch_parts`] entries.
    pub fn new(
        map: &'a [f32],
        axes: [Axis; 2],
        config: Config<'a>,
        scratch: &'a mut [f64],
    ) -> Self {
        let lazy = if config.solved.is_some() {
            0
        } else {
            config.edge_len
        };
        let (main, edge) = scratch_parts(&axes, &config.rules, lazy);
        let (head, tail) = scratch.split_at_mut(main);
        let edges = match config.solved {
            Some(table) => EdgeScales::Solved(table),
            None => {
                let table = &mut tail[..edge];
                table.fill(f64::NAN);
                EdgeScales::Lazy(table)
            }
        };
        let backing = match config.rules.kind {
            CfarKind::OrderStatistic { .. } => Backing::Order(head),
            _ => Backing::Sums(SummedArea::build(map, &axes, config.law, head)),
        };
        Self {
            map,
            axes,
            law: config.law,
            rules: config.rules,
            full: config.full,
            probability: config.probability,
            edges,
            backing,
        }
    }

    /// Power of cell `(i0, i1)`.
    #[inline(always)]
    pub fn cut(&self, i0: usize, i1: usize) -> f64 {
        power(self.law, self.map[i0 * self.axes[1].n + i1])
    }

    /// The scales of a clipped window shape (not the full one).
    #[inline(never)]
    fn edge_scales(&mut self, shape0: usize, shape1: usize, s0: &Span, s1: &Span) -> Scales {
        let at = edge_index(self.axes[1].shapes(), shape0, shape1);
        match &mut self.edges {
            EdgeScales::Solved(table) => load(table, at),
            EdgeScales::Lazy(table) => {
                if table[at].is_nan() {
                    let counts = self.rules.counts(s0, s1);
                    let scales = if counts.all == self.rules.cells {
                        self.full
                    } else {
                        self.rules.solve(counts, self.probability)
                    };
                    store(table, at, scales);
                }
                load(table, at)
            }
        }
    }

    /// The scales of cell `(i0, i1)`'s window.
    #[inline(always)]
    fn scales(&mut self, shape0: usize, i1: usize, s0: &Span, s1: &Span) -> Scales {
        let shape1 = self.axes[1].shape(i1);
        if shape0 == 0 && shape1 == 0 {
            self.full
        } else {
            self.edge_scales(shape0, shape1, s0, s1)
        }
    }

    /// Calls `found(i1, cut, levels)` for every detection in row `i0`, in
    /// index order.
    pub fn scan_row(&mut self, i0: usize, mut found: impl FnMut(usize, f64, Levels)) {
        let s0 = self.axes[0].span(i0);
        let shape0 = self.axes[0].shape(i0);
        let tested = self.axes[1].tested();
        let Some((run, scales, cells)) = self.cell_averaging_run(&s0, shape0) else {
            self.scan_cells(i0, &s0, shape0, tested, &mut found);
            return;
        };
        self.prepare_edge_shapes(&s0, shape0);
        if let Backing::Sums(sat) = &self.backing {
            let cuts = &self.map[i0 * self.axes[1].n..];
            let mut hit = |i1: usize, sum: f64, threshold: f64, scales: &Scales, cells: usize| {
                let cut = power(self.law, cuts[i1]);
                if cut > threshold {
                    let noise = sum / cells as f64 / scales.bias;
                    found(i1, cut, Levels { threshold, noise });
                }
            };
            let edge = EdgeRun::new(
                sat,
                &self.rules,
                self.edges.table(),
                &self.axes,
                &s0,
                shape0,
            );
            for i1 in tested.start..run.start {
                let (sum, sc, n) = edge.cell(i1);
                hit(i1, sum, sc.before * sum, &sc, n);
            }
            annulus_run(
                sat,
                &s0,
                &self.axes[1],
                run.clone(),
                scales.before,
                |j, sum, threshold| {
                    hit(run.start + j, sum, threshold, &scales, cells);
                },
            );
            for i1 in run.end..tested.end {
                let (sum, sc, n) = edge.cell(i1);
                hit(i1, sum, sc.before * sum, &sc, n);
            }
        }
    }

    /// [`scan_row`](Self::scan_row) for the cells `range` of row `i0`, one
    /// by one.
    fn scan_cells(
        &mut self,
        i0: usize,
        s0: &Span,
        shape0: usize,
        range: Range<usize>,
        found: &mut impl FnMut(usize, f64, Levels),
    ) {
        for i1 in range {
            let s1 = self.axes[1].span(i1);
            let scales = self.scales(shape0, i1, s0, &s1);
            let cut = self.cut(i0, i1);
            let hit = match &self.backing {
                Backing::Sums(sat) => cut > sums_threshold(sat, &self.rules, &scales, s0, &s1),
                Backing::Order(_) => {
                    // `T·v_(k) < CUT` ⟺ at least k cells with `T·v < CUT`
                    // (rounding a product with T > 0 is monotone).
                    let rank = self.rules.order_rank(self.rules.counts(s0, &s1).all);
                    let mut below = 0;
                    for_each_segment(self.map, &self.axes, s0, &s1, |seg| {
                        below += count_below(seg, self.law, scales.factor, cut);
                    });
                    below >= rank
                }
            };
            if hit {
                found(i1, cut, self.levels(s0, &s1, &scales));
            }
        }
    }

    /// Calls `out(i1, threshold)` for every tested cell of row `i0`, in
    /// index order.
    pub fn threshold_row(&mut self, i0: usize, mut out: impl FnMut(usize, f64)) {
        let s0 = self.axes[0].span(i0);
        let shape0 = self.axes[0].shape(i0);
        let tested = self.axes[1].tested();
        let Some((run, scales, _)) = self.cell_averaging_run(&s0, shape0) else {
            self.threshold_cells(&s0, shape0, tested, &mut out);
            return;
        };
        self.prepare_edge_shapes(&s0, shape0);
        if let Backing::Sums(sat) = &self.backing {
            let edge = EdgeRun::new(
                sat,
                &self.rules,
                self.edges.table(),
                &self.axes,
                &s0,
                shape0,
            );
            for i1 in tested.start..run.start {
                let (sum, sc, _) = edge.cell(i1);
                out(i1, sc.before * sum);
            }
            annulus_run(
                sat,
                &s0,
                &self.axes[1],
                run.clone(),
                scales.before,
                |j, _, threshold| out(run.start + j, threshold),
            );
            for i1 in run.end..tested.end {
                let (sum, sc, _) = edge.cell(i1);
                out(i1, sc.before * sum);
            }
        }
    }

    /// [`threshold_row`](Self::threshold_row) for the cells `range`, one by
    /// one.
    fn threshold_cells(
        &mut self,
        s0: &Span,
        shape0: usize,
        range: Range<usize>,
        out: &mut impl FnMut(usize, f64),
    ) {
        for i1 in range {
            let s1 = self.axes[1].span(i1);
            let scales = self.scales(shape0, i1, s0, &s1);
            let threshold = match &self.backing {
                Backing::Sums(sat) => sums_threshold(sat, &self.rules, &scales, s0, &s1),
                Backing::Order(_) => self.levels(s0, &s1, &scales).threshold,
            };
            out(i1, threshold);
        }
    }

    /// Makes sure the scales of every clipped shape of this row are in the
    /// edge table (solving the missing ones of a lazy table).
    fn prepare_edge_shapes(&mut self, s0: &Span, shape0: usize) {
        if let EdgeScales::Lazy(_) = self.edges {
            let (tested, unclipped) = (self.axes[1].tested(), self.axes[1].unclipped());
            for i1 in tested.start..unclipped.start {
                let s1 = self.axes[1].span(i1);
                self.scales(shape0, i1, s0, &s1);
            }
            for i1 in unclipped.end..tested.end {
                let s1 = self.axes[1].span(i1);
                self.scales(shape0, i1, s0, &s1);
            }
        }
    }

    /// For CA, the cells of the row with axis-0 span `s0` whose axis-1
    /// window is unclipped, with their common scales and training-cell
    /// count.
    fn cell_averaging_run(
        &mut self,
        s0: &Span,
        shape0: usize,
    ) -> Option<(Range<usize>, Scales, usize)> {
        if self.rules.kind != CfarKind::CellAveraging {
            return None;
        }
        let run = self.axes[1].unclipped();
        let s1 = self.axes[1].span(run.start);
        let scales = self.scales(shape0, run.start, s0, &s1);
        Some((run, scales, self.rules.counts(s0, &s1).all))
    }

    /// Threshold and noise estimate of a window (the threshold exactly as
    /// the scans compute it).
    fn levels(&mut self, s0: &Span, s1: &Span, scales: &Scales) -> Levels {
        let counts = self.rules.counts(s0, s1);
        let (threshold, z) = match &mut self.backing {
            Backing::Sums(sat) => {
                let threshold = sums_threshold(sat, &self.rules, scales, s0, s1);
                let z = match self.rules.kind {
                    CfarKind::CellAveraging => annulus_sum(sat, s0, s1) / counts.all as f64,
                    _ => {
                        let (b, a) = half_sums(sat, self.rules.split_axis, s0, s1);
                        let (nb, na) = (counts.before as f64, counts.after() as f64);
                        if counts.before == 0 || counts.after() == 0 {
                            (b + a) / counts.all as f64
                        } else if self.rules.kind == CfarKind::GreatestOf {
                            (b / nb).max(a / na)
                        } else {
                            (b / nb).min(a / na)
                        }
                    }
                };
                (threshold, z)
            }
            Backing::Order(buf) => {
                let n = gather(self.map, &self.axes, self.law, s0, s1, buf);
                let rank = self.rules.order_rank(n);
                let (_, z, _) = buf[..n].select_nth_unstable_by(rank - 1, f64::total_cmp);
                (scales.factor * *z, *z)
            }
        };
        Levels {
            threshold,
            noise: z / scales.bias,
        }
    }
}
