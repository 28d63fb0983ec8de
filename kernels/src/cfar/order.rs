//! OS helpers: the contiguous runs of a window's training cells in the map,
//! the branch-free count behind the decisions, and the copy for selection.

use core::ops::Range;

use super::InputLaw;
use super::geometry::{Axis, Span};
use super::summed_area::power;

/// Calls `f` with every contiguous run of training cells of a window
/// (rows of the window outside the guard rows whole, guard rows without the
/// guard columns; cyclic runs split where they wrap).
#[inline(always)]
pub(crate) fn for_each_segment(
    map: &[f32],
    axes: &[Axis; 2],
    s0: &Span,
    s1: &Span,
    mut f: impl FnMut(&[f32]),
) {
    let n1 = axes[1].n;
    // Column runs: whole window width, and left and right of the guard.
    let whole = axes[1].pieces(s1.outer.0, s1.outer.1);
    let [l0, l1] = axes[1].pieces(s1.outer.0, s1.guard.0);
    let [r0, r1] = axes[1].pieces(s1.guard.1, s1.outer.1);
    let sides = [l0, l1, r0, r1];
    for v0 in s0.outer.0..s0.outer.1 {
        let row = &map[axes[0].unpad(v0) * n1..][..n1];
        let runs: &[Range<usize>] = if (s0.guard.0..s0.guard.1).contains(&v0) {
            &sides
        } else {
            &whole
        };
        for r in runs {
            f(&row[r.clone()]);
        }
    }
}

/// Number of cells of `seg` with `factor·power < cut`: branch-free, and
/// with a wrapping sum (it cannot overflow) so that it vectorises even with
/// overflow checks on.
#[inline(always)]
pub(crate) fn count_below(seg: &[f32], law: InputLaw, factor: f64, cut: f64) -> usize {
    match law {
        InputLaw::SquareLaw => seg.iter().fold(0_usize, |n, &x| {
            n.wrapping_add(usize::from(factor * f64::from(x) < cut))
        }),
        InputLaw::Linear => seg.iter().fold(0_usize, |n, &x| {
            let x = f64::from(x);
            n.wrapping_add(usize::from(factor * (x * x) < cut))
        }),
    }
}

/// Copies the window's training powers into `buf`; returns their number.
pub(crate) fn gather(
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
