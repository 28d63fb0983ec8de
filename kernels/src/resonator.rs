//! Second-order resonator banks: a complex vector per path carried from one
//! output row to the next by a real three-term recurrence, the rows summed
//! over paths.
//!
//! A sequence `u_m[k] = A[k]·e^{jθ[k]·m}` satisfies
//! `u_{m+1} = c·u_m − u_{m−1}` with `c = 2cos θ` at every sample `k` (both
//! `e^{±jθ}` do), so a path whose phase is linear in the step costs one
//! real multiply-subtract per component and step — half the
//! multiplications of rotating it by a complex phasor
//! ([`oscillator`](crate::oscillator)) — and no sine or cosine.
//! [`advance`] evaluates
//!
//! ```text
//! for m in 0..steps:
//!     sums_m[k] = weight_m · (b[k] + Σ_v u_v[k])
//!     (u_v[k], next_v[k]) ← (next_v[k], step of vector v)
//! ```
//!
//! over a bank of `count` vectors, their successors `next` and
//! coefficients `c`, in the tiled layout of [`factored`](crate::factored).
//!
//! # Stability and the shifted form
//! An error `δ` made at one step of `u_{m+1} = c·u_m − u_{m−1}` reaches
//! later steps as `δ·sin(nθ)/sin θ`: the recurrence amplifies it by up to
//! `1/|sin θ|`, without bound as `θ` nears 0 or π. The tiles (8 samples)
//! of a vector marked in [`ResonatorBank::shifted`] are therefore run in
//! the *shifted* form
//! `u_{m+1} = ±j·c·u_m + u_{m−1}` with `c = 2 sin θ` (`+` forwards, `−` for
//! a bank run backwards in time, whose sequence is `e^{−jθm}`): the
//! recurrence of `u_m·j^{∓m}`, whose step phase is `θ ∓ π/2`, written for
//! `u` itself (the factors `j^m` are exact), so its errors are amplified by
//! `1/|cos θ|`. A caller that runs a tile plainly when `|cos θ| ≤ 1/√2`
//! and shifted otherwise bounds the amplification by `√2` (plus the drift
//! of `θ` across the tile's samples): the form is chosen tile by tile, so
//! that a step phase that moves across a row (range migration) never
//! nears the unstable points of the form it runs in.
//!
//! # Error
//! Per step, the kernel's arithmetic adds at most [`step_rounding`] of the
//! vector's amplitude (one rounding with fused multiply-add, two without);
//! the caller's rounding of `c` by `δc` (≤ 2⁻²⁴ for `|c| < 2`) runs the
//! recurrence at the step phase `θ̂` with `2cos θ̂ = c + δc`, which slips
//! from `θ` by `|δc|/(2|sin θ|)` radians per step (`1/|cos θ|` in the
//! shifted form). Both reach the output amplified as above, and add up at
//! worst linearly in the steps since the state was exact. An error in the
//! starting pair `(u₀, u₁)` is likewise amplified and does not grow.
//!
//! # Backends
//! The SIMD version keeps the tiles of up to three vectors and their
//! successors in registers across all steps (twelve registers), so per
//! vector and 8 samples a step is one load (the coefficients), two fused
//! multiply-adds and two additions. Each group's forms are a compile-time
//! mask, so the step loop has no branches. It agrees with the scalar
//! version to f32 rounding.

use num_complex::Complex32;

use crate::error::KernelError;
use crate::factored::{tiled_len, tiles};
use crate::simd::active;

/// A bank of resonators: vectors `y`, their successors and coefficients
/// (tiled planes of [`tiled_len`]`(count, samples)` values each).
#[derive(Debug)]
pub struct ResonatorBank<'a> {
    /// Real plane of the current vectors `y_j`.
    pub re: &'a mut [f32],
    /// Imaginary plane of `y_j`.
    pub im: &'a mut [f32],
    /// Real plane of the successors `y_{j+1}`.
    pub next_re: &'a mut [f32],
    /// Imaginary plane of `y_{j+1}`.
    pub next_im: &'a mut [f32],
    /// The coefficients: `2cos θ` for plain vectors, `2 sin θ` for shifted
    /// ones (real, one per vector and sample; `θ` the forward step phase).
    pub coefficient: &'a [f32],
    /// Number of vectors.
    pub count: usize,
    /// Samples per vector (and per output row).
    pub samples: usize,
    /// The form of every tile of every vector, `shifted[t·count + v]` for
    /// tile `t` (samples `8t..8t + 8`) of vector `v`: `true` runs it in the
    /// shifted form (see the module docs; its coefficients are `2 sin θ`),
    /// `false` plainly (`2cos θ`). [`tiles`]`(samples)·count` values.
    pub shifted: &'a [bool],
}

/// Relative error the active backend's arithmetic adds to a vector per
/// step, for coefficients of magnitude at most `max_coefficient`: `2⁻²⁴`
/// with a fused multiply-subtract (one rounding of the result), else
/// `(1 + |c|)·2⁻²⁴` (the product is rounded too).
///
/// # Examples
/// ```
/// let e = beatsim_kernels::resonator::step_rounding(1.5);
/// assert!(e >= 5.9e-8 && e <= 2.5 * 5.97e-8);
/// ```
pub fn step_rounding(max_coefficient: f64) -> f64 {
    const UNIT_ROUNDOFF: f64 = 5.960_464_477_539_063e-8;
    if active::resonator_fused() {
        UNIT_ROUNDOFF
    } else {
        (1.0 + libm::fabs(max_coefficient)) * UNIT_ROUNDOFF
    }
}

/// Roundings a vector's value passes through in the active backend's sum
/// over a bank of `count` vectors in [`advance`]: `count` for the scalar
/// backend, which adds vector after vector; twice the number of groups for
/// the SIMD one, which sums each group of up to three vectors and the
/// partial sum as a tree of depth two. Both add the base last, so that it
/// passes through at most [`BASE_SUM_DEPTH`] roundings. A sum whose terms
/// pass through at most `d` roundings is wrong by at most
/// `d·2⁻²⁴·Σ|term|`.
///
/// # Examples
/// ```
/// let d = beatsim_kernels::resonator::sum_depth(11);
/// assert!(d == 11 || d == 8); // scalar, or SIMD groups of 3 + 3 + 3 + 2
/// assert_eq!(beatsim_kernels::resonator::sum_depth(0), 0);
/// ```
pub fn sum_depth(count: usize) -> usize {
    active::resonator_sum_depth(count)
}

/// Roundings the base passes through in [`advance`]'s sums (see
/// [`sum_depth`]).
pub const BASE_SUM_DEPTH: usize = 2;

/// Where the successors `next` of a call to [`advance`] come from.
#[derive(Clone, Copy, Debug)]
pub enum Successors<'a> {
    /// As the bank holds them (a bank continued from an earlier call).
    Held,
    /// `next = u·w`, or `u·w̄` for a bank run backwards, from the step
    /// phasors `w` (tiled planes like the bank's): a bank just seeded. One
    /// complex product per value, multiply then add (the same bits on every
    /// backend).
    Phasors {
        /// Real plane of `w`.
        re: &'a [f32],
        /// Imaginary plane of `w`.
        im: &'a [f32],
    },
}

impl ResonatorBank<'_> {
    fn check(&self) -> Result<(), KernelError> {
        let n = tiled_len(self.count, self.samples);
        for actual in [
            self.re.len(),
            self.im.len(),
            self.next_re.len(),
            self.next_im.len(),
            self.coefficient.len(),
        ] {
            check_len(n, actual)?;
        }
        check_len(self.count * tiles(self.samples), self.shifted.len())
    }
}

fn check_len(expected: usize, actual: usize) -> Result<(), KernelError> {
    if actual == expected {
        Ok(())
    } else {
        Err(KernelError::LengthMismatch { expected, actual })
    }
}

/// `sums_m = weight_m · (b + Σ_v u_v)` for every step `m < steps`,
/// advancing the bank by its recurrences after each (see the module docs;
/// `backwards` selects the sign of the shifted form), the successors first
/// set as `successors` says; `b` is the optional
/// `base`, one vector (planes of [`tiled_len`]`(1, samples)` values) added
/// to every step. The sums are `steps` vectors in planes `sums_re`,
/// `sums_im` of [`sums_len`](crate::oscillator::sums_len)`(steps, samples)`
/// values, as for [`tiled_to_rows`](crate::oscillator::tiled_to_rows);
/// `weights`, if
/// given, holds one complex weight per step (a MIMO code), otherwise every
/// weight is 1. The bank is left advanced by `steps`.
///
/// # Errors
/// [`KernelError::LengthMismatch`] when a bank plane is not
/// [`tiled_len`]`(count, samples)`, a sums plane not
/// [`sums_len`](crate::oscillator::sums_len)`(steps, samples)` for some
/// `steps ≥ 1` (or the planes differ), a base plane not
/// [`tiled_len`]`(1, samples)`, `weights` not `steps` long, or a phasor
/// plane not [`tiled_len`]`(count, samples)`.
///
/// # Examples
/// ```
/// use beatsim_kernels::oscillator::{sums_index, sums_len};
/// use beatsim_kernels::resonator::{ResonatorBank, Successors, advance};
/// // u_m = j^m (θ = π/2), plain (c = 0) and shifted (c = 2): both give
/// // 1, j, −1, …
/// let (mut re, mut im) = ([0.0_f32; 16], [0.0_f32; 16]);
/// let (mut nr, mut ni) = ([0.0_f32; 16], [0.0_f32; 16]);
/// re[0] = 1.0;
/// re[8] = 1.0; // vector 1's first sample
/// let (wr, wi) = ([0.0_f32; 16], [1.0_f32; 16]); // w = j: next = j
/// let mut coefficient = [0.0_f32; 16];
/// coefficient[8] = 2.0;
/// let bank = ResonatorBank {
///     re: &mut re, im: &mut im, next_re: &mut nr, next_im: &mut ni,
///     coefficient: &coefficient, count: 2, samples: 1, shifted: &[false, true],
/// };
/// let (mut sr, mut si) = ([0.0_f32; sums_len(3, 1)], [0.0_f32; sums_len(3, 1)]);
/// let successors = Successors::Phasors { re: &wr, im: &wi };
/// advance(bank, false, successors, None, None, &mut sr, &mut si).unwrap();
/// let at = |m| sums_index(3, m, 0);
/// assert_eq!((sr[at(1)], si[at(1)]), (0.0, 2.0));
/// assert_eq!((sr[at(2)], si[at(2)]), (-2.0, 0.0));
/// assert_eq!((re[0], im[0], re[8], im[8]), (0.0, -1.0, 0.0, -1.0)); // u₃
/// ```
pub fn advance(
    bank: ResonatorBank<'_>,
    backwards: bool,
    successors: Successors<'_>,
    base: Option<(&[f32], &[f32])>,
    weights: Option<&[Complex32]>,
    sums_re: &mut [f32],
    sums_im: &mut [f32],
) -> Result<(), KernelError> {
    bank.check()?;
    if let Successors::Phasors { re, im } = successors {
        check_len(bank.re.len(), re.len())?;
        check_len(bank.re.len(), im.len())?;
    }
    if bank.samples == 0 {
        return Ok(());
    }
    let steps = crate::oscillator::sums_steps(sums_re.len(), bank.samples)?;
    check_len(sums_re.len(), sums_im.len())?;
    if let Some(w) = weights {
        check_len(steps, w.len())?;
    }
    if let Some((br, bi)) = base {
        let one = tiled_len(1, bank.samples);
        check_len(one, br.len())?;
        check_len(one, bi.len())?;
    }
    active::resonator::advance(
        bank, steps, backwards, successors, base, weights, sums_re, sums_im,
    );
    Ok(())
}
