//! Window geometry along one axis: which cells are tested, and for a tested
//! cell the half-open extents of its window and guard block, in the
//! coordinates of the summed-area table (a cyclic axis is padded by the
//! window's reach on both sides, so its windows never wrap there).

use core::ops::Range;

use super::{AxisWindow, EdgePolicy};

/// One axis of a map together with its window. Built only for windows that
/// fit (`2·reach + 1 ≤ n`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axis {
    /// Cells along the axis.
    pub n: usize,
    /// Guard cells on each side.
    pub guard: usize,
    /// `guard + train`.
    pub reach: usize,
    /// Edge policy.
    pub edge: EdgePolicy,
    /// Padding on each side in table coordinates: `reach` if cyclic, else 0.
    pub pad: usize,
}

/// Extents of one CUT's window along one axis, half-open, in padded
/// coordinates: `outer.0 ≤ guard.0 ≤ cut < guard.1 ≤ outer.1`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span {
    pub outer: (usize, usize),
    pub guard: (usize, usize),
    pub cut: usize,
}

impl Span {
    /// Cells in the outer extent.
    #[inline]
    pub fn outer_len(&self) -> usize {
        self.outer.1 - self.outer.0
    }

    /// Cells in the guard extent (including the CUT).
    #[inline]
    pub fn guard_len(&self) -> usize {
        self.guard.1 - self.guard.0
    }
}

impl Axis {
    /// The axis of `n` cells with `window`; the caller has checked that the
    /// window fits.
    pub fn new(window: AxisWindow, n: usize) -> Self {
        let reach = window.reach();
        Self {
            n,
            guard: window.guard,
            reach,
            edge: window.edge,
            pad: if window.edge == EdgePolicy::Cyclic {
                reach
            } else {
                0
            },
        }
    }

    /// Length in table coordinates, `n + 2·pad`.
    pub fn padded_len(&self) -> usize {
        self.n + 2 * self.pad
    }

    /// The indices that are tested.
    #[inline]
    pub fn tested(&self) -> Range<usize> {
        match self.edge {
            EdgePolicy::Skip => self.reach..self.n - self.reach,
            EdgePolicy::Cyclic | EdgePolicy::Truncated => 0..self.n,
        }
    }

    /// The tested indices whose window is not clipped (all of them on a
    /// cyclic axis).
    #[inline]
    pub fn unclipped(&self) -> Range<usize> {
        match self.edge {
            EdgePolicy::Cyclic => 0..self.n,
            EdgePolicy::Truncated | EdgePolicy::Skip => self.reach..self.n - self.reach,
        }
    }

    /// Window extents of cell `i` (clipped to the map unless cyclic).
    #[inline]
    pub fn span(&self, i: usize) -> Span {
        if self.edge == EdgePolicy::Cyclic {
            let p = i + self.pad;
            Span {
                outer: (p - self.reach, p + self.reach + 1),
                guard: (p - self.guard, p + self.guard + 1),
                cut: p,
            }
        } else {
            Span {
                outer: (
                    i.saturating_sub(self.reach),
                    (i + self.reach + 1).min(self.n),
                ),
                guard: (
                    i.saturating_sub(self.guard),
                    (i + self.guard + 1).min(self.n),
                ),
                cut: i,
            }
        }
    }

    /// Number of distinct window shapes along the axis: `2·reach + 1` for a
    /// truncated axis (unclipped, clipped by 1..=reach at the low end, at
    /// the high end), 1 otherwise.
    #[inline]
    pub fn shapes(&self) -> usize {
        if self.edge == EdgePolicy::Truncated {
            2 * self.reach + 1
        } else {
            1
        }
    }

    /// Window shape of cell `i`, in `0..shapes()`: 0 unclipped, `c` clipped
    /// by `c` cells at the low end, `reach + c` at the high end (never both:
    /// the window fits).
    #[inline]
    pub fn shape(&self, i: usize) -> usize {
        if self.edge != EdgePolicy::Truncated {
            0
        } else if i < self.reach {
            self.reach - i
        } else if i + self.reach >= self.n {
            self.reach + (i + self.reach + 1 - self.n)
        } else {
            0
        }
    }

    /// Map index of padded coordinate `p < padded_len()`.
    #[inline]
    pub fn unpad(&self, p: usize) -> usize {
        if p < self.pad {
            p + self.n - self.pad
        } else if p - self.pad >= self.n {
            p - self.pad - self.n
        } else {
            p - self.pad
        }
    }

    /// The map-index ranges covered by the padded range `lo..hi` (length at
    /// most `n`): one range, or two where a cyclic range wraps.
    #[inline]
    pub fn pieces(&self, lo: usize, hi: usize) -> [Range<usize>; 2] {
        if lo >= hi {
            return [0..0, 0..0];
        }
        let (a, b) = (self.unpad(lo), self.unpad(hi - 1) + 1);
        if a < b {
            [a..b, 0..0]
        } else {
            [a..self.n, 0..b]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    extern crate std;
    use std::vec;
    use std::vec::Vec;

    #[test]
    fn cyclic_spans_and_pieces_wrap() {
        let ax = Axis::new(AxisWindow::new(1, 2, EdgePolicy::Cyclic), 8);
        assert_eq!(ax.padded_len(), 14);
        let s = ax.span(0);
        assert_eq!((s.outer, s.guard, s.cut), ((0, 7), (2, 5), 3));
        assert_eq!(ax.pieces(s.outer.0, s.outer.1), [5..8, 0..4]);
        let s = ax.span(7);
        assert_eq!(ax.pieces(s.outer.0, s.outer.1), [4..8, 0..3]);
        assert_eq!(ax.pieces(s.guard.0, s.guard.1), [6..8, 0..1]);
        let s = ax.span(4);
        assert_eq!(ax.pieces(s.outer.0, s.outer.1), [1..8, 0..0]);
        assert_eq!(ax.tested(), 0..8);
    }

    #[test]
    fn truncated_spans_clip_and_skip_tests_inner_cells() {
        let ax = Axis::new(AxisWindow::new(1, 2, EdgePolicy::Truncated), 8);
        let s = ax.span(1);
        assert_eq!((s.outer, s.guard, s.cut), ((0, 5), (0, 3), 1));
        let s = ax.span(7);
        assert_eq!((s.outer, s.guard, s.cut), ((4, 8), (6, 8), 7));
        assert_eq!(ax.pieces(4, 8), [4..8, 0..0]);
        let shapes: Vec<usize> = (0..8).map(|i| ax.shape(i)).collect();
        assert_eq!((ax.shapes(), shapes), (7, vec![3, 2, 1, 0, 0, 4, 5, 6]));
        let skip = Axis::new(AxisWindow::new(1, 2, EdgePolicy::Skip), 8);
        assert_eq!(skip.tested(), 3..5);
        assert_eq!((skip.shapes(), skip.shape(0)), (1, 0));
    }
}
