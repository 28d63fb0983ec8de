//! [`Cfar1d`]: the 2-D detector on a one-row map.

use super::detections::{Detection, Detections};
use super::{AxisWindow, Cfar2d, CfarKind, EdgePolicy, InputLaw, MapShape};
use crate::error::KernelError;

/// The axis-0 window of a one-row map: nothing around the CUT.
const NO_WINDOW: AxisWindow = AxisWindow::new(0, 0, EdgePolicy::Truncated);

/// A 1-D CFAR detector on a profile (e.g. one range profile or one Doppler
/// spectrum): the [`Cfar2d`] detector on a one-row map, with the same
/// kinds, edge policies, input laws, outputs and errors. GO and SO compare
/// the leading and lagging windows.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{AxisWindow, Cfar1d, CfarKind, Detections, EdgePolicy};
///
/// let cfar = Cfar1d::new(CfarKind::SmallestOf, AxisWindow::new(2, 12, EdgePolicy::Truncated), 1e-4)?;
/// let mut profile = vec![1.0_f32; 256];
/// profile[0] = 300.0; // at the very edge: a one-sided window
/// profile[128] = 300.0;
/// let mut scratch = vec![0.0; cfar.scratch_len(profile.len())];
/// let mut hits = Detections::<1, 8>::new();
/// cfar.detect(&profile, &mut scratch, &mut hits)?;
/// let cells: Vec<[usize; 1]> = hits.iter().map(|d| d.cell).collect();
/// assert_eq!(cells, [[0], [128]]);
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cfar1d<'t> {
    inner: Cfar2d<'t>,
}

/// A 1-D error with the axis of a one-row map renamed to the profile's.
fn profile_error(e: KernelError) -> KernelError {
    match e {
        KernelError::WindowLargerThanMap { window, len, .. } => KernelError::WindowLargerThanMap {
            axis: 0,
            window,
            len,
        },
        e => e,
    }
}

impl Cfar1d<'static> {
    /// A detector of `kind` with `window`, designed for
    /// `false_alarm_probability` on square-law inputs.
    ///
    /// # Errors
    /// As [`Cfar2d::new`]; [`KernelError::NoTrainingCells`] if
    /// `window.train == 0`.
    pub fn new(
        kind: CfarKind,
        window: AxisWindow,
        false_alarm_probability: f64,
    ) -> Result<Self, KernelError> {
        let inner = Cfar2d::new(kind, [NO_WINDOW, window], false_alarm_probability)?;
        Ok(Self { inner })
    }
}

impl<'t> Cfar1d<'t> {
    /// Entries of the edge-factor table: `4(2(guard + train) + 1)` for a
    /// truncated window (four factors per clipped window shape), else 0.
    ///
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar1d, CfarKind, EdgePolicy};
    ///
    /// let w = AxisWindow::new(2, 8, EdgePolicy::Truncated);
    /// let cfar = Cfar1d::new(CfarKind::CellAveraging, w, 1e-4)?;
    /// assert_eq!(cfar.edge_table_len(), 4 * (2 * (2 + 8) + 1));
    /// let cyclic = Cfar1d::new(CfarKind::CellAveraging, AxisWindow::new(2, 8, EdgePolicy::Cyclic), 1e-4)?;
    /// assert_eq!(cyclic.edge_table_len(), 0);
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn edge_table_len(&self) -> usize {
        self.inner.edge_table_len()
    }

    /// The same detector with the factors of every clipped window shape
    /// solved now into `table` and borrowed by later runs (see
    /// [`Cfar2d::with_edge_factors`]).
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] if `table` is shorter than
    /// [`edge_table_len`](Self::edge_table_len).
    pub fn with_edge_factors<'u>(self, table: &'u mut [f64]) -> Result<Cfar1d<'u>, KernelError> {
        Ok(Cfar1d {
            inner: self.inner.with_edge_factors(table)?,
        })
    }

    /// The same detector for inputs of `law`.
    pub fn with_input_law(self, law: InputLaw) -> Self {
        Self {
            inner: self.inner.with_input_law(law),
        }
    }

    /// The same detector for cells of `looks` looks each (see
    /// [`Cfar2d::with_looks`]). Drops an edge-factor table.
    ///
    /// # Errors
    /// [`KernelError::OutOfRange`] (`looks`) for 0 looks or more than
    /// [`MAX_LOOKS`](super::MAX_LOOKS).
    pub fn with_looks(self, looks: usize) -> Result<Self, KernelError> {
        Ok(Self {
            inner: self.inner.with_looks(looks)?,
        })
    }

    /// Looks integrated in every cell.
    pub fn looks(&self) -> usize {
        self.inner.looks()
    }

    /// The same detector keeping only detections that are the maximum of the
    /// input over `±half` cells (ties to the first cell); 0 turns grouping
    /// off.
    pub fn with_peak_grouping(self, half: usize) -> Self {
        Self {
            inner: self.inner.with_peak_grouping([0, half]),
        }
    }

    /// The detector kind.
    pub fn kind(&self) -> CfarKind {
        self.inner.kind()
    }

    /// The window.
    pub fn window(&self) -> AxisWindow {
        self.inner.windows()[1]
    }

    /// The input law.
    pub fn input_law(&self) -> InputLaw {
        self.inner.input_law()
    }

    /// The design false-alarm probability.
    pub fn false_alarm_probability(&self) -> f64 {
        self.inner.false_alarm_probability()
    }

    /// Training cells of the full window, `2·train`.
    pub fn training_cells(&self) -> usize {
        self.inner.training_cells()
    }

    /// Threshold factor `T` of the full window.
    pub fn threshold_factor(&self) -> f64 {
        self.inner.threshold_factor()
    }

    /// Length of the `f64` scratch slice for a profile of `len` cells:
    /// `2(len + 2p + 1)` (`p = guard + train` if cyclic, else 0) for CA, GO
    /// and SO, `N` for OS, plus [`edge_table_len`](Self::edge_table_len)
    /// unless the edge factors were solved beforehand.
    pub fn scratch_len(&self, len: usize) -> usize {
        self.inner.scratch_len(MapShape::new(1, len))
    }

    /// Detects on `profile` into `out` (cleared first; in index order).
    ///
    /// # Errors
    /// As [`Cfar2d::detect`] (the window's axis is reported as 0).
    pub fn detect<const N: usize>(
        &self,
        profile: &[f32],
        scratch: &mut [f64],
        out: &mut Detections<1, N>,
    ) -> Result<(), KernelError> {
        out.clear();
        let shape = MapShape::new(1, profile.len());
        let engine = self
            .inner
            .engine(profile, shape, scratch)
            .map_err(profile_error)?;
        self.inner.scan(profile, engine, |_, i, cut, levels| {
            out.push(Detection::new([i], cut, levels));
        });
        Ok(())
    }

    /// Writes `true` at every detection into `mask`; returns their number.
    ///
    /// # Errors
    /// As [`Cfar2d::detect_mask`].
    pub fn detect_mask(
        &self,
        profile: &[f32],
        scratch: &mut [f64],
        mask: &mut [bool],
    ) -> Result<usize, KernelError> {
        let shape = MapShape::new(1, profile.len());
        self.inner
            .detect_mask(profile, shape, scratch, mask)
            .map_err(profile_error)
    }

    /// Writes the threshold power of every tested cell into `threshold` (NaN
    /// where [`EdgePolicy::Skip`] does not test); returns the number of
    /// tested cells.
    ///
    /// # Errors
    /// As [`Cfar2d::threshold_map`].
    pub fn threshold_map(
        &self,
        profile: &[f32],
        scratch: &mut [f64],
        threshold: &mut [f32],
    ) -> Result<usize, KernelError> {
        let shape = MapShape::new(1, profile.len());
        self.inner
            .threshold_map(profile, shape, scratch, threshold)
            .map_err(profile_error)
    }
}
