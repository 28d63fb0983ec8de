//! Slow-time oscillator banks: a complex vector per path rotated from one
//! output row to the next by a fixed per-sample phasor, the rows summed over
//! paths.
//!
//! When a path's contribution to a chain of rows (the chirps one Tx–Rx pair
//! is active in) is `z(j)[k] = z(0)[k]·w[k]ʲ` — the phase linear in the
//! step `j` at every sample `k`, with any dependence on `k` — each row costs
//! one complex multiplication and one addition per path and sample, and no
//! sine or cosine. [`advance_sum`] evaluates
//!
//! ```text
//! for j in 0..steps:
//!     sums_j[k] = weight_j · Σ_v z_v[k]
//!     z_v[k] ← z_v[k] · w_v[k]
//! ```
//!
//! (plus an optional base vector in every sum, the paths that do not
//! change) over a bank of `count` vectors `z_v` with their step phasors `w_v`, both
//! in the tiled layout of [`factored`](crate::factored) (real and imaginary
//! planes, 8-sample tiles of all vectors contiguous). The bank is left
//! advanced by `steps`, so a chain may be evaluated in several calls; the
//! caller re-seeds it exactly (from [`tones_to_tiled`](crate::factored::tones_to_tiled))
//! as often as its error budget requires. [`tiled_to_rows`] then writes or
//! adds the sums to a chain of a cube's rows (row `first + j·stride` at step
//! `j`), interleaved and scaled.
//!
//! # Error
//! Each step multiplies by the f32 phasor `w` (its own rounding, at most
//! about 1.2·10⁻⁷ relative for phasors from the tone kernel) and rounds the
//! product (at most `√5·2⁻²⁴` relative); both add up at worst linearly in
//! the steps since the last seed. The sum over paths adds the usual f32
//! summation error.
//!
//! # Backends
//! The SIMD version holds the tiles of up to four vectors in registers
//! across all steps, so per path and 8 samples a step is two loads (the
//! phasor), four multiply(-add)s and two additions; the sums tile is written
//! once per group of four vectors and step. The sums are tiled (step after
//! step for one tile), so that this inner loop walks memory sequentially; a
//! cube's rows, thousands of bytes apart, would cost a cache miss per step.
//! It agrees with the scalar version to f32 rounding (it uses fused
//! multiply-add where the target has it).
//! [`tiled_to_rows`] writes the cube row after row (sequential stores);
//! the SIMD version scales whole tiles and interleaves them with lane
//! shuffles, bit-identical to the scalar one.

use num_complex::Complex32;

use crate::error::KernelError;
use crate::factored::{TILE, tiled_len, tiles};
use crate::simd::active;

/// Unused values after each tile's steps in a plane of sums (one cache
/// line): without them the tiles of one row would lie a power of two apart
/// (`steps·32` bytes) and share a few cache sets, so that reading a row
/// back ([`tiled_to_rows`]) kept evicting the lines it had just read.
pub const SUMS_TILE_PAD: usize = 16;

/// Values in each plane of the sums of `steps` steps of `samples` samples
/// ([`advance_sum`], [`resonator::advance`](crate::resonator::advance)):
/// tile after tile (8 samples), each tile's `steps` step tiles followed by
/// [`SUMS_TILE_PAD`] unused values; 0 without steps.
///
/// # Examples
/// ```
/// use beatsim_kernels::oscillator::{SUMS_TILE_PAD, sums_len};
/// assert_eq!(sums_len(3, 9), 2 * (3 * 8 + SUMS_TILE_PAD));
/// assert_eq!(sums_len(0, 9), 0);
/// ```
pub const fn sums_len(steps: usize, samples: usize) -> usize {
    if steps == 0 {
        0
    } else {
        tiles(samples) * tile_stride(steps)
    }
}

/// Index of step `j`, sample `k` in a plane of [`sums_len`]`(steps, _)`
/// values.
///
/// # Examples
/// ```
/// use beatsim_kernels::oscillator::{SUMS_TILE_PAD, sums_index};
/// assert_eq!(sums_index(3, 1, 2), 8 + 2);
/// assert_eq!(sums_index(3, 0, 8), 3 * 8 + SUMS_TILE_PAD);
/// ```
pub const fn sums_index(steps: usize, j: usize, k: usize) -> usize {
    (k / TILE) * tile_stride(steps) + j * TILE + k % TILE
}

/// Values from one tile's sums to the next.
pub(crate) const fn tile_stride(steps: usize) -> usize {
    steps * TILE + SUMS_TILE_PAD
}

/// The steps of a sums plane of `len` values for `samples ≥ 1` samples.
///
/// # Errors
/// [`KernelError::LengthMismatch`] when `len` is no [`sums_len`].
pub(crate) fn sums_steps(len: usize, samples: usize) -> Result<usize, KernelError> {
    let per_tile = len / tiles(samples).max(1);
    let steps = per_tile.saturating_sub(SUMS_TILE_PAD) / TILE;
    let steps = if len == 0 { 0 } else { steps.max(1) };
    let expected = sums_len(steps, samples);
    if expected == len {
        Ok(steps)
    } else {
        Err(KernelError::LengthMismatch {
            expected,
            actual: len,
        })
    }
}

/// A bank of rotating vectors and their step phasors (tiled planes of
/// [`tiled_len`]`(count, samples)` values each).
#[derive(Debug)]
pub struct Bank<'a> {
    /// Real plane of the vectors `z`.
    pub re: &'a mut [f32],
    /// Imaginary plane of `z`.
    pub im: &'a mut [f32],
    /// Real plane of the step phasors `w`.
    pub step_re: &'a [f32],
    /// Imaginary plane of `w`.
    pub step_im: &'a [f32],
    /// Number of vectors.
    pub count: usize,
    /// Samples per vector (and per output row).
    pub samples: usize,
}

/// `sums_j = weight_j · (b + Σ_v z_v)` for every step `j < steps`, rotating
/// the bank by its phasors after each (see the module docs); `b` is the
/// optional `base`, one vector (planes of [`tiled_len`]`(1, samples)`
/// values) added to every step — the sum of paths that do not change from
/// step to step. The sums are `steps` vectors of [`Bank::samples`]
/// values in planes `sums_re`, `sums_im` of [`sums_len`]`(steps, samples)`
/// values (index [`sums_index`]): tile by tile, so that each step's tile
/// is written next to the previous one;
/// [`tiled_to_rows`] then puts them into the rows of a cube. `weights`,
/// if given, holds one complex weight per step (a MIMO code); without it
/// every weight is 1.
///
/// # Errors
/// [`KernelError::LengthMismatch`] when a bank plane is not
/// [`tiled_len`]`(count, samples)`, a sums plane not
/// [`sums_len`]`(steps, samples)` for some `steps ≥ 1` (or the two planes
/// differ), a base plane not [`tiled_len`]`(1, samples)` or `weights` not
/// `steps` long.
///
/// # Examples
/// ```
/// use beatsim_kernels::oscillator::{Bank, advance_sum, sums_index, sums_len};
/// use num_complex::Complex32;
/// // One vector of one sample, z = 1, rotating by j per step; two steps.
/// let (mut re, mut im) = ([0.0_f32; 8], [0.0_f32; 8]);
/// re[0] = 1.0;
/// let (wr, mut wi) = ([0.0_f32; 8], [0.0_f32; 8]);
/// wi[0] = 1.0;
/// let bank = Bank { re: &mut re, im: &mut im, step_re: &wr, step_im: &wi, count: 1, samples: 1 };
/// let (mut sr, mut si) = ([0.0_f32; sums_len(2, 1)], [0.0_f32; sums_len(2, 1)]);
/// advance_sum(bank, None, None, &mut sr, &mut si).unwrap();
/// let step1 = sums_index(2, 1, 0);
/// assert_eq!((sr[0], si[0]), (1.0, 0.0));
/// assert_eq!((sr[step1], si[step1]), (0.0, 1.0));
/// assert_eq!((re[0], im[0]), (-1.0, 0.0)); // advanced by two steps
/// ```
pub fn advance_sum(
    bank: Bank<'_>,
    base: Option<(&[f32], &[f32])>,
    weights: Option<&[Complex32]>,
    sums_re: &mut [f32],
    sums_im: &mut [f32],
) -> Result<(), KernelError> {
    let n = tiled_len(bank.count, bank.samples);
    for actual in [
        bank.re.len(),
        bank.im.len(),
        bank.step_re.len(),
        bank.step_im.len(),
    ] {
        if actual != n {
            return Err(KernelError::LengthMismatch {
                expected: n,
                actual,
            });
        }
    }
    if bank.samples == 0 {
        return Ok(());
    }
    let steps = sums_steps(sums_re.len(), bank.samples)?;
    sums_steps(sums_im.len(), bank.samples)?;
    if sums_im.len() != sums_re.len() {
        return Err(KernelError::LengthMismatch {
            expected: sums_re.len(),
            actual: sums_im.len(),
        });
    }
    if let Some(w) = weights {
        if w.len() != steps {
            return Err(KernelError::LengthMismatch {
                expected: steps,
                actual: w.len(),
            });
        }
    }
    if let Some((br, bi)) = base {
        let one = tiled_len(1, bank.samples);
        for actual in [br.len(), bi.len()] {
            if actual != one {
                return Err(KernelError::LengthMismatch {
                    expected: one,
                    actual,
                });
            }
        }
    }
    active::oscillator::advance_sum(bank, steps, base, weights, sums_re, sums_im);
    Ok(())
}

/// The output rows of a chain of steps: row `first + j·stride` for step
/// `j < steps`, or `first − j·stride` when `descending` (a bank run
/// backwards in time from a seed).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Chain {
    /// Row of step 0.
    pub first: usize,
    /// Rows from one step to the next (≥ 1 when `steps > 1`).
    pub stride: usize,
    /// Number of steps.
    pub steps: usize,
    /// Rows run from `first` downwards.
    pub descending: bool,
}

/// How [`tiled_to_rows`] updates the rows it reaches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowUpdate {
    /// `row = scale·v` (the first contribution to a row; nothing is read).
    Write,
    /// `row += scale·v`.
    Add,
}

/// `out[first + j·stride][k] = / += scale·v_j[k]` ([`RowUpdate`]) for the
/// sums `v` of `chain.steps` vectors of `samples` values (planes of
/// [`sums_len`]`(chain.steps, samples)` values, as [`advance_sum`] writes
/// them); `out` holds rows of `samples` interleaved complex values.
///
/// # Errors
/// [`KernelError::LengthMismatch`] when a plane is not
/// [`sums_len`]`(steps, samples)`, `out` is not a whole number of rows, or
/// the chain's last row lies beyond `out` (reported as the length `out`
/// would need); [`KernelError::OutOfDomain`] for a zero stride with more
/// than one step or a descending chain that would pass below row 0.
///
/// # Examples
/// ```
/// use beatsim_kernels::oscillator::{Chain, RowUpdate, tiled_to_rows};
/// use num_complex::Complex32;
/// use beatsim_kernels::oscillator::sums_len;
/// let (mut re, im) = ([0.0_f32; sums_len(2, 1)], [0.0_f32; sums_len(2, 1)]);
/// re[0] = 1.0; // step 0, sample 0
/// re[8] = 2.0; // step 1, sample 0
/// let mut out = [Complex32::new(5.0, 0.0); 3];
/// let chain = Chain { first: 0, stride: 2, steps: 2, descending: false };
/// tiled_to_rows(&re, &im, 1, chain, RowUpdate::Add, 0.5, &mut out).unwrap();
/// assert_eq!((out[0].re, out[1].re, out[2].re), (5.5, 5.0, 6.0));
/// ```
pub fn tiled_to_rows(
    re: &[f32],
    im: &[f32],
    samples: usize,
    chain: Chain,
    update: RowUpdate,
    scale: f32,
    out: &mut [Complex32],
) -> Result<(), KernelError> {
    let n = sums_len(chain.steps, samples);
    for actual in [re.len(), im.len()] {
        if actual != n {
            return Err(KernelError::LengthMismatch {
                expected: n,
                actual,
            });
        }
    }
    if chain.steps == 0 || samples == 0 {
        return Ok(());
    }
    if chain.stride == 0 && chain.steps > 1 {
        return Err(KernelError::OutOfDomain {
            parameter: "chain stride",
            requirement: "at least 1 for more than one step",
        });
    }
    if out.len() % samples != 0 {
        return Err(KernelError::LengthMismatch {
            expected: (out.len() / samples + 1) * samples,
            actual: out.len(),
        });
    }
    let span = (chain.steps - 1).checked_mul(chain.stride);
    if chain.descending && span.is_none_or(|span| span > chain.first) {
        return Err(KernelError::OutOfDomain {
            parameter: "chain",
            requirement: "a descending chain's last row at or above row 0",
        });
    }
    let last = if chain.descending {
        chain.first
    } else {
        span.and_then(|r| r.checked_add(chain.first))
            .unwrap_or(usize::MAX)
    };
    if last >= out.len() / samples {
        return Err(KernelError::LengthMismatch {
            expected: last.saturating_add(1).saturating_mul(samples),
            actual: out.len(),
        });
    }
    // Row after row: each row is written sequentially (rows of one chain
    // lie a power of two apart in a cube, so visiting them tile by tile
    // would keep evicting each other from the caches); the row's tiles are
    // read from the L1/L2-resident sums.
    for j in 0..chain.steps {
        let row = if chain.descending {
            chain.first - j * chain.stride
        } else {
            chain.first + j * chain.stride
        } * samples;
        active::oscillator::tiles_to_row(
            re,
            im,
            chain.steps,
            j,
            update,
            scale,
            &mut out[row..row + samples],
        );
    }
    Ok(())
}
