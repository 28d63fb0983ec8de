//! Summed-area table of the input powers in `f64`, over the map padded
//! cyclically on its cyclic axes: `S[a][b] = Σ_{v0 < a, v1 < b} P(v0, v1)`
//! with `(P0 + 1) × (P1 + 1)` entries (padded lengths `P0`, `P1`), so any
//! rectangle of the padded map sums with four look-ups.

use super::InputLaw;
use super::geometry::Axis;

/// A built table borrowed from the caller's scratch slice.
pub(crate) struct SummedArea<'a> {
    table: &'a [f64],
    width: usize,
}

/// Entries the table of a map with these axes needs.
pub(crate) fn table_len(axes: &[Axis; 2]) -> usize {
    (axes[0].padded_len() + 1).saturating_mul(axes[1].padded_len() + 1)
}

/// Power of one input sample, exactly (a product of two `f32` is exact in
/// `f64`).
#[inline(always)]
pub(crate) fn power(law: InputLaw, x: f32) -> f64 {
    let x = f64::from(x);
    match law {
        InputLaw::SquareLaw => x,
        InputLaw::Linear => x * x,
    }
}

impl<'a> SummedArea<'a> {
    /// Builds the table of `map` (row-major, `axes[0].n × axes[1].n`) in the
    /// first [`table_len`] entries of `scratch` (checked by the caller).
    pub fn build(map: &[f32], axes: &[Axis; 2], law: InputLaw, scratch: &'a mut [f64]) -> Self {
        let n1 = axes[1].n;
        let pad1 = axes[1].pad;
        let width = axes[1].padded_len() + 1;
        let table = &mut scratch[..table_len(axes)];
        table[..width].fill(0.0);
        for v0 in 0..axes[0].padded_len() {
            let row = &map[axes[0].unpad(v0) * n1..][..n1];
            let (done, rest) = table.split_at_mut((v0 + 1) * width);
            let above = &done[v0 * width..];
            let out = &mut rest[..width];
            out[0] = 0.0;
            let padded = row[n1 - pad1..].iter().chain(row).chain(&row[..pad1]);
            let mut running = 0.0_f64;
            for ((o, &a), &x) in out[1..].iter_mut().zip(&above[1..]).zip(padded) {
                running += power(law, x);
                *o = a + running;
            }
        }
        Self {
            table: &scratch[..table_len(axes)],
            width,
        }
    }

    /// Row `r` of the table (`P1 + 1` entries).
    #[inline(always)]
    pub fn row(&self, r: usize) -> &[f64] {
        &self.table[r * self.width..][..self.width]
    }

    /// Sum over padded rows `r.0..r.1` and columns `c.0..c.1` (0 if either
    /// range is empty).
    #[inline(always)]
    pub fn rect(&self, r: (usize, usize), c: (usize, usize)) -> f64 {
        if r.0 >= r.1 || c.0 >= c.1 {
            return 0.0;
        }
        let t = self.table;
        let (top, bottom) = (r.0 * self.width, r.1 * self.width);
        (t[bottom + c.1] - t[top + c.1]) - (t[bottom + c.0] - t[top + c.0])
    }
}
