//! Constant-false-alarm-rate (CFAR) detection on 1-D profiles and 2-D maps.
//!
//! A CFAR detector compares each **cell under test** (CUT) with a threshold
//! `T·Z`, where `Z` is a statistic of the **training** (reference) cells
//! around it, beyond a ring of **guard** cells, and `T` is set from the
//! design false-alarm probability (S2 section 4.2, eqs 4.2–4.5).
//!
//! | [`CfarKind`] | statistic `Z` | cost per cell |
//! |---|---|---|
//! | [`CellAveraging`](CfarKind::CellAveraging) (CA) | mean of the `N` training cells (S2 eq 4.4) | `O(1)`: summed-area table |
//! | [`GreatestOf`](CfarKind::GreatestOf) (GO, CAGO) | the greater of the two half means | `O(1)` |
//! | [`SmallestOf`](CfarKind::SmallestOf) (SO, CASO) | the smaller of the two half means | `O(1)` |
//! | [`OrderStatistic`](CfarKind::OrderStatistic) (OS) | the `k`-th smallest training cell (S3, after Ludloff) | `O(N)` (see below) |
//!
//! # Windows and axes
//! A map is row-major, `map[i0·n1 + i1]` ([`MapShape`]): axis 0 is the slow
//! (outer) index, axis 1 the fast, contiguous one; a 1-D profile is axis 1 of
//! a one-row map. Each axis has its own [`AxisWindow`]: `guard` and `train`
//! cells on **each side** of the CUT, and an [`EdgePolicy`]. The 2-D window
//! is the rectangle of half-widths `guard + train` minus the guard rectangle
//! (which contains the CUT), so
//! `N = (2(g0+t0)+1)(2(g1+t1)+1) − (2g0+1)(2g1+1)`; S2's detector (one guard
//! cell, ten and five training cells) has `N = 23·13 − 3·3 = 290`.
//!
//! GO and SO split the training cells into the half **before** the CUT and
//! the half **after** it, in lexicographic order along the split axis (1 by
//! default; [`Cfar2d::with_split_axis`]): a training cell at offset
//! `(d_s, d_o)` (split axis, other axis) is before if `d_s < 0`, or
//! `d_s = 0` and `d_o < 0`. The window is point-symmetric, so both halves
//! have `N/2` cells; in 1-D these are the leading and lagging windows.
//!
//! # Edge policies
//! - [`EdgePolicy::Cyclic`]: indices wrap (the Doppler axis after an FFT,
//!   as in TI's mmwavelib).
//! - [`EdgePolicy::Truncated`]: the window is clipped to the map; edge cells
//!   have fewer training cells (one-sided at the very edge) and their factor
//!   `T` is solved for the cells they actually have (GO/SO for the actual
//!   half sizes, falling back to the mean of the remaining half when one is
//!   empty; OS with the rank scaled to `round(k·N_edge/N)`, at least 1), so
//!   the design `P_fa` holds at every cell. A truncated axis of reach `r`
//!   has `2r + 1` window shapes; their factors are solved once per run into
//!   the scratch slice, or once for good into a caller-owned table with
//!   [`Cfar2d::with_edge_factors`] (worth it for GO, SO and OS, whose
//!   factors need an `O(N)` Newton solve each). In 2-D a GO/SO half at a
//!   truncated edge can shrink to the few cells of the CUT's own row: `P_fa`
//!   stays exact, but that half's mean, and a noise estimate taken from it,
//!   spreads more.
//! - [`EdgePolicy::Skip`]: cells whose window does not fit are not tested
//!   (no detection; NaN in a threshold map).
//!
//! # Threshold factors and inputs
//! `T` makes `P(CUT > T·Z) = P_fa` exactly when the cells hold square-law
//! samples (powers `|x|²`) of homogeneous complex Gaussian noise, i.e.
//! independent exponentials ([`threshold`] and
//! `docs/MODEL.md`, section 14). A map whose cells are powers summed over
//! `K` independent looks (e.g. a range–Doppler map integrated over `K`
//! virtual channels) has `Γ(K)` noise cells instead: tell the detector with
//! [`Cfar2d::with_looks`] and the factors are solved for that law
//! ([`threshold_factor_with_looks`]); the one-look factor would be
//! 4.2–7.2 dB too high there for 4–16 looks at `P_fa = 10⁻⁶`.
//! [`InputLaw::Linear`] inputs (envelopes `|x|`, or `√Σ|x|²` with several
//! looks) are squared internally (exactly, in `f64`) before anything else,
//! so the same `T` and `P_fa` apply and every reported level is a power;
//! sums of envelopes over looks are a different statistic and not
//! modelled.
//!
//! # Outputs
//! - [`Cfar2d::detect`] fills a fixed-capacity [`Detections`] list (cells in
//!   raster order with CUT power, noise estimate, threshold and SNR in dB;
//!   detections beyond the capacity are counted, not stored).
//! - [`Cfar2d::detect_mask`] writes a `bool` per cell.
//! - [`Cfar2d::threshold_map`] writes the threshold power per cell.
//! - Optional peak grouping ([`Cfar2d::with_peak_grouping`]) keeps only
//!   detections that are local maxima of the input over a neighbourhood.
//! - [`AxisScale`] maps cell indices to physical coordinates (linear axes
//!   and unshifted FFT bins); the core crate builds them from its waveform.
//!
//! The noise estimate is `Z / E[Z/σ²]` ([`mean_noise_ratio`]): the training
//! mean for CA, and for GO, SO and OS the statistic scaled to be unbiased in
//! homogeneous noise, so SNR estimates are comparable across kinds. The SNR
//! estimate is `10·log10(CUT/noise)`, i.e. (signal + noise)/noise.
//!
//! # Cost and numerics
//! CA, GO and SO sum the training cells with a summed-area table of `f64`
//! in the caller's scratch slice ([`Cfar2d::scratch_len`]: one entry per
//! cell of the map padded by the window on cyclic axes, plus one row and
//! column): building it costs two additions per padded cell, and each
//! window sum is a fixed combination of 8 (CA) or 24 (GO, SO) table
//! entries, whatever the window size. The threshold is `(T/N)·Σ` (or the
//! greater/smaller of `(T/n_half)·Σ_half`), so the decision needs no
//! division; the noise estimate is computed for detections only.
//!
//! Each table entry is a sum of up to `P0·P1` non-negative terms (padded
//! lengths `P0`, `P1`), so a window sum has an absolute error below about
//! `4(P0 + P1)·2⁻⁵³·Σ(map)`: relative to S2's 290-cell training sum on a
//! 256 × 128 map of unit noise, about 2·10⁻¹¹, and at most 2·10⁻⁵ with a
//! target 10¹⁰ times the noise power on the map (1·10⁻⁶ measured; a table
//! in `f32` would be off by several hundred percent there). On a Cortex-M4F
//! `f64` is emulated in software, roughly 10–20× slower than `f32`, in
//! exchange for results that do not depend on where a strong target sits.
//! Reported levels are rounded to `f32`.
//!
//! OS decides each cell by counting the training cells `v` with
//! `T·v < CUT` (`O(N)` per cell, a branch-free loop the compiler
//! vectorises; no explicit SIMD), which is equivalent to `CUT > T·v_(k)`
//! because rounding a product with a positive factor is monotone; the
//! `k`-th value itself is selected (`select_nth_unstable`, `O(N)` expected,
//! in the scratch slice) only for detected cells and for threshold maps.
//! Measured figures are in `docs/PERFORMANCE.md`.
//!
//! # NaN and invalid input
//! Inputs must be finite and non-negative (powers or envelopes; `−0.0` is a
//! zero): every kernel scans the map first and returns
//! [`KernelError::InvalidSample`](crate::KernelError::InvalidSample) with
//! the first offending index before writing any output. An all-zero
//! training window gives a zero threshold (any positive CUT is detected,
//! with an SNR of +∞ dB).

mod detections;
mod detector;
mod engine;
mod factors;
mod gamma;
mod geometry;
mod integrated;
mod order;
mod profile;
mod summed_area;
mod sums;
pub mod threshold;

pub use detections::{AxisScale, Detection, Detections};
pub use detector::Cfar2d;
pub use profile::Cfar1d;
pub use threshold::{
    MAX_LOOKS, TrainingStatistic, false_alarm_probability, false_alarm_probability_with_looks,
    mean_noise_ratio, mean_noise_ratio_with_looks, threshold_factor, threshold_factor_with_looks,
};

/// How the training cells become the noise statistic `Z`.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{AxisWindow, Cfar1d, CfarKind, EdgePolicy};
///
/// // OS-CFAR with 16 training cells per side, k = 3N/4 = 24.
/// let w = AxisWindow::new(2, 16, EdgePolicy::Truncated);
/// let os = Cfar1d::new(CfarKind::OrderStatistic { rank: 24 }, w, 1e-4)?;
/// assert_eq!(os.training_cells(), 32);
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CfarKind {
    /// Cell averaging (CA): the mean of all training cells.
    CellAveraging,
    /// Greatest-of (GO, CAGO): the greater of the two half means; robust at
    /// clutter edges.
    GreatestOf,
    /// Smallest-of (SO, CASO): the smaller of the two half means; resolves
    /// closely spaced targets.
    SmallestOf,
    /// Order statistic (OS): the `rank`-th smallest training cell (1-based,
    /// `1..=N` for the full window; typically about `3N/4`); robust to
    /// interfering targets in the window.
    OrderStatistic {
        /// 1-based rank in the full window.
        rank: usize,
    },
}

/// What happens where the window runs off the map.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{AxisWindow, EdgePolicy};
/// let doppler = AxisWindow::new(1, 5, EdgePolicy::Cyclic);
/// assert_eq!(doppler.reach(), 6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EdgePolicy {
    /// Indices wrap around (periodic axis, e.g. Doppler after an FFT).
    Cyclic,
    /// The window is clipped to the map; the threshold factor is recomputed
    /// for the training cells that remain.
    Truncated,
    /// Cells whose window does not fit are not tested.
    Skip,
}

/// What the input samples are.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{AxisWindow, Cfar1d, CfarKind, EdgePolicy, InputLaw};
/// let w = AxisWindow::new(1, 8, EdgePolicy::Skip);
/// let cfar = Cfar1d::new(CfarKind::CellAveraging, w, 1e-3)?.with_input_law(InputLaw::Linear);
/// assert_eq!(cfar.input_law(), InputLaw::Linear);
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum InputLaw {
    /// Powers `|x|²` (square-law detector output), the default.
    #[default]
    SquareLaw,
    /// Envelopes `|x|` (linear detector output): squared internally, so
    /// thresholds, noise estimates and CUT values are reported as powers.
    Linear,
}

/// The window along one axis: `guard` and `train` cells on **each side** of
/// the cell under test, and the edge policy.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{AxisWindow, EdgePolicy};
/// let range = AxisWindow::new(1, 10, EdgePolicy::Skip);
/// assert_eq!(range.span(), 23); // 10 + 1 + CUT + 1 + 10
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct AxisWindow {
    /// Guard cells on each side.
    pub guard: usize,
    /// Training cells on each side (beyond the guard cells).
    pub train: usize,
    /// What happens at the ends of this axis.
    pub edge: EdgePolicy,
}

impl AxisWindow {
    /// A window of `guard` and `train` cells on each side.
    pub const fn new(guard: usize, train: usize, edge: EdgePolicy) -> Self {
        Self { guard, train, edge }
    }

    /// Cells from the CUT to the far end of the window on one side,
    /// `guard + train` (saturating).
    #[inline]
    pub const fn reach(&self) -> usize {
        self.guard.saturating_add(self.train)
    }

    /// Length of the whole window along the axis, `2·reach + 1`
    /// (saturating).
    #[inline]
    pub const fn span(&self) -> usize {
        self.reach().saturating_mul(2).saturating_add(1)
    }
}

/// Shape of a row-major map: `n0` rows (axis 0, slow) of `n1` cells (axis 1,
/// contiguous); cell `(i0, i1)` is `map[i0·n1 + i1]`.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::MapShape;
/// let rd = MapShape::new(128, 256); // 128 Doppler rows of 256 range cells
/// assert_eq!(rd.cells(), Some(32768));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MapShape {
    /// Number of rows (length of axis 0).
    pub n0: usize,
    /// Number of cells per row (length of axis 1).
    pub n1: usize,
}

impl MapShape {
    /// A map of `n0` rows of `n1` cells.
    pub const fn new(n0: usize, n1: usize) -> Self {
        Self { n0, n1 }
    }

    /// Number of cells, `None` if `n0·n1` overflows.
    pub const fn cells(&self) -> Option<usize> {
        self.n0.checked_mul(self.n1)
    }
}
