//! The configured detectors: [`Cfar2d`] on row-major maps and [`Cfar1d`] on
//! profiles (a one-row map), with their three outputs.

use super::detections::{Detection, Detections, is_local_peak};
use super::engine::{Config, Engine, Levels, scratch_parts};
use super::factors::{Rules, Scales, edge_table_len, solve_edge_table};
use super::geometry::Axis;
use super::threshold::{check_looks, check_probability};
use super::{AxisWindow, CfarKind, EdgePolicy, InputLaw, MapShape};
use crate::error::{KernelError, check_len};

/// A 2-D CFAR detector: kind, window per axis, design false-alarm
/// probability, input law, looks per cell, split axis (GO/SO) and optional
/// peak grouping.
/// Construction solves the interior threshold factor once; `'t` is the
/// lifetime of an optional table of edge-window factors
/// ([`with_edge_factors`](Self::with_edge_factors); `'static` without one).
///
/// See the [module docs](super) for conventions.
///
/// # Examples
/// S2's detector (section 4.2): CA, one guard cell, ten training cells along
/// range and five along Doppler (290 training cells), on a 32 × 256
/// Doppler × range map with a cyclic Doppler axis.
/// ```
/// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, Detections, EdgePolicy, MapShape};
///
/// let cfar = Cfar2d::new(
///     CfarKind::CellAveraging,
///     [AxisWindow::new(1, 5, EdgePolicy::Cyclic), AxisWindow::new(1, 10, EdgePolicy::Skip)],
///     1e-4,
/// )?;
/// assert_eq!(cfar.training_cells(), 290);
///
/// let shape = MapShape::new(32, 256);
/// let mut map = vec![1.0_f32; 32 * 256];
/// map[7 * 256 + 100] = 1e4; // a 40 dB target at Doppler bin 7, range bin 100
/// let mut scratch = vec![0.0_f64; cfar.scratch_len(shape)];
/// let mut hits = Detections::<2, 16>::new();
/// cfar.detect(&map, shape, &mut scratch, &mut hits)?;
/// assert_eq!(hits.len(), 1);
/// assert_eq!(hits[0].cell, [7, 100]);
/// assert!((hits[0].snr_db - 40.0).abs() < 0.01);
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cfar2d<'t> {
    kind: CfarKind,
    windows: [AxisWindow; 2],
    probability: f64,
    law: InputLaw,
    looks: usize,
    split_axis: usize,
    peak: Option<[usize; 2]>,
    cells: usize,
    full: Scales,
    edges: Option<&'t [f64]>,
}

impl Cfar2d<'static> {
    /// A detector of `kind` with `windows[a]` along axis `a`, designed for
    /// `false_alarm_probability` on square-law inputs.
    ///
    /// # Errors
    /// - [`KernelError::NotFinite`] / [`KernelError::OutOfRange`]
    ///   (`false_alarm_probability`) unless the probability is in (0, 1).
    /// - [`KernelError::NoTrainingCells`] if both axes have no training
    ///   cells.
    /// - [`KernelError::OutOfRange`] (`rank`) if an OS rank is 0 or above
    ///   the number of training cells; (`window`) if the window's cell count
    ///   overflows `usize`.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::KernelError;
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, EdgePolicy};
    ///
    /// let w = AxisWindow::new(1, 3, EdgePolicy::Cyclic);
    /// let os = Cfar2d::new(CfarKind::OrderStatistic { rank: 54 }, [w, w], 1e-3)?;
    /// assert_eq!(os.training_cells(), 9 * 9 - 3 * 3);
    /// assert!(os.threshold_factor() > 0.0);
    /// assert_eq!(
    ///     Cfar2d::new(CfarKind::CellAveraging, [w, w], 0.0),
    ///     Err(KernelError::OutOfRange { parameter: "false_alarm_probability" })
    /// );
    /// # Ok::<(), KernelError>(())
    /// ```
    pub fn new(
        kind: CfarKind,
        windows: [AxisWindow; 2],
        false_alarm_probability: f64,
    ) -> Result<Self, KernelError> {
        check_probability(false_alarm_probability)?;
        let too_big = KernelError::OutOfRange {
            parameter: "window",
        };
        let area = |a: usize, b: usize| {
            a.checked_mul(2)?
                .checked_add(1)?
                .checked_mul(b.checked_mul(2)?.checked_add(1)?)
        };
        let outer = area(windows[0].reach(), windows[1].reach()).ok_or(too_big)?;
        let guard = area(windows[0].guard, windows[1].guard).ok_or(too_big)?;
        if windows[0].guard.checked_add(windows[0].train).is_none()
            || windows[1].guard.checked_add(windows[1].train).is_none()
        {
            return Err(too_big);
        }
        let cells = outer - guard;
        if cells == 0 {
            return Err(KernelError::NoTrainingCells);
        }
        if let CfarKind::OrderStatistic { rank } = kind {
            if rank == 0 || rank > cells {
                return Err(KernelError::OutOfRange { parameter: "rank" });
            }
        }
        let rules = Rules {
            kind,
            split_axis: 1,
            cells,
            looks: 1,
        };
        let full = rules.solve_full(false_alarm_probability);
        Ok(Self {
            kind,
            windows,
            probability: false_alarm_probability,
            law: InputLaw::SquareLaw,
            looks: 1,
            split_axis: 1,
            peak: None,
            cells,
            full,
            edges: None,
        })
    }
}

impl<'t> Cfar2d<'t> {
    /// Entries of the edge-factor table of
    /// [`with_edge_factors`](Self::with_edge_factors): `4·s0·s1` with
    /// `s = 2(guard + train) + 1` on truncated axes and 1 otherwise; 0
    /// without truncated axes.
    pub fn edge_table_len(&self) -> usize {
        edge_table_len(&self.windows)
    }

    /// The same detector with the threshold factors of every clipped window
    /// shape of its truncated axes solved now, into `table`, and borrowed
    /// from there by every later run.
    ///
    /// Without a table, each run solves the shapes it meets into its
    /// scratch slice: a closed form per shape for CA, but `O(N)` Newton
    /// iterations for GO, SO and OS, which on small maps can cost more than
    /// the detection itself. Call this last: [`with_split_axis`](Self::with_split_axis)
    /// and [`with_looks`](Self::with_looks) drop the table (the input law
    /// and peak grouping keep it).
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] if `table` is shorter than
    /// [`edge_table_len`](Self::edge_table_len).
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, EdgePolicy, MapShape};
    ///
    /// let w = [AxisWindow::new(1, 5, EdgePolicy::Truncated), AxisWindow::new(1, 10, EdgePolicy::Truncated)];
    /// let plain = Cfar2d::new(CfarKind::SmallestOf, w, 1e-4)?;
    /// let mut table = vec![0.0; plain.edge_table_len()];
    /// assert_eq!(table.len(), 4 * 13 * 23);
    /// let cfar = plain.with_edge_factors(&mut table)?;
    /// let shape = MapShape::new(32, 64);
    /// assert_eq!(cfar.scratch_len(shape), plain.scratch_len(shape) - 4 * 13 * 23);
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn with_edge_factors<'u>(self, table: &'u mut [f64]) -> Result<Cfar2d<'u>, KernelError> {
        let len = self.edge_table_len();
        if table.len() < len {
            return Err(KernelError::BufferTooSmall {
                required: len,
                actual: table.len(),
            });
        }
        let table = &mut table[..len];
        solve_edge_table(
            &self.windows,
            &self.rules(),
            &self.full,
            self.probability,
            table,
        );
        Ok(Cfar2d {
            kind: self.kind,
            windows: self.windows,
            probability: self.probability,
            law: self.law,
            looks: self.looks,
            split_axis: self.split_axis,
            peak: self.peak,
            cells: self.cells,
            full: self.full,
            edges: Some(table),
        })
    }

    fn rules(&self) -> Rules {
        Rules {
            kind: self.kind,
            split_axis: self.split_axis,
            cells: self.cells,
            looks: self.looks,
        }
    }

    /// The same detector for inputs of `law` (thresholds stay designed for
    /// the same `P_fa`; linear inputs are squared internally).
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, EdgePolicy, InputLaw, MapShape};
    ///
    /// let w = AxisWindow::new(1, 2, EdgePolicy::Cyclic);
    /// let square = Cfar2d::new(CfarKind::CellAveraging, [w, w], 1e-3)?;
    /// let linear = square.with_input_law(InputLaw::Linear);
    /// let shape = MapShape::new(8, 8);
    /// let envelope = [2.0_f32; 64];
    /// let (mut a, mut b) = ([0.0_f32; 64], [0.0_f32; 64]);
    /// let mut scratch = vec![0.0; square.scratch_len(shape)];
    /// linear.threshold_map(&envelope, shape, &mut scratch, &mut a)?;
    /// square.threshold_map(&[4.0; 64], shape, &mut scratch, &mut b)?;
    /// assert_eq!(a, b); // thresholds are powers either way
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn with_input_law(mut self, law: InputLaw) -> Self {
        self.law = law;
        self
    }

    /// The same detector for cells that each integrate `looks` looks:
    /// powers summed over `looks` independent channels (or pulses) of the
    /// same noise power, so that homogeneous noise cells are `Γ(looks)`
    /// rather than exponential (a range–Doppler map summed over `K`
    /// virtual channels has `K` looks). The factors are solved again for
    /// the same `P_fa` ([`threshold_factor_with_looks`](super::threshold_factor_with_looks));
    /// noise estimates are a cell's mean noise power (`looks` times the
    /// per-look power). 1 look (the default) is the exponential model.
    /// Drops an edge-factor table. With [`InputLaw::Linear`] the inputs
    /// are the square roots of such sums (squared back internally); sums
    /// of envelopes are a different statistic and not modelled.
    ///
    /// # Errors
    /// [`KernelError::OutOfRange`] (`looks`) for 0 looks or more than
    /// [`MAX_LOOKS`](super::MAX_LOOKS).
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, EdgePolicy};
    ///
    /// let w = [AxisWindow::new(1, 5, EdgePolicy::Cyclic), AxisWindow::new(1, 10, EdgePolicy::Truncated)];
    /// let one = Cfar2d::new(CfarKind::CellAveraging, w, 1e-6)?;
    /// let eight = one.with_looks(8)?;
    /// // 10·log10 of the factor ratio: the one-look threshold is 5.87 dB too high
    /// let db = 10.0 * (one.threshold_factor() / eight.threshold_factor()).log10();
    /// assert!((db - 5.87).abs() < 0.005, "{db}");
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn with_looks(mut self, looks: usize) -> Result<Self, KernelError> {
        check_looks(looks)?;
        self.looks = looks;
        self.full = self.rules().solve_full(self.probability);
        self.edges = None;
        Ok(self)
    }

    /// Looks integrated in every cell (1 by default).
    pub fn looks(&self) -> usize {
        self.looks
    }

    /// The same detector with GO/SO halves split along `axis` (0 or 1; 1 by
    /// default). No effect on CA and OS. Drops an edge-factor table.
    ///
    /// # Errors
    /// [`KernelError::OutOfRange`] (`split_axis`) for an axis other than 0
    /// or 1.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, EdgePolicy, MapShape};
    ///
    /// // A clutter edge along axis 0: rows 0..8 at power 1, rows 8..16 at 100.
    /// let shape = MapShape::new(16, 16);
    /// let map: Vec<f32> = (0..256).map(|i| if i / 16 < 8 { 1.0 } else { 100.0 }).collect();
    /// let w = AxisWindow::new(1, 3, EdgePolicy::Truncated);
    /// let go = Cfar2d::new(CfarKind::GreatestOf, [w, w], 1e-3)?.with_split_axis(0)?;
    /// let mut scratch = vec![0.0; go.scratch_len(shape)];
    /// let mut mask = [false; 256];
    /// // GO takes the clutter side's mean: no false alarms along the edge.
    /// assert_eq!(go.detect_mask(&map, shape, &mut scratch, &mut mask)?, 0);
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn with_split_axis(mut self, axis: usize) -> Result<Self, KernelError> {
        if axis > 1 {
            return Err(KernelError::OutOfRange {
                parameter: "split_axis",
            });
        }
        self.split_axis = axis;
        self.edges = None;
        Ok(self)
    }

    /// The same detector keeping only detections that are the maximum of the
    /// input over `±half[a]` cells along axis `a` (ties to the first cell in
    /// raster order; the neighbourhood wraps on cyclic axes and is clipped
    /// otherwise). `[0, 0]` turns grouping off.
    pub fn with_peak_grouping(mut self, half: [usize; 2]) -> Self {
        self.peak = (half != [0, 0]).then_some(half);
        self
    }

    /// The detector kind.
    pub fn kind(&self) -> CfarKind {
        self.kind
    }

    /// The windows, per axis.
    pub fn windows(&self) -> [AxisWindow; 2] {
        self.windows
    }

    /// The input law.
    pub fn input_law(&self) -> InputLaw {
        self.law
    }

    /// The design false-alarm probability.
    pub fn false_alarm_probability(&self) -> f64 {
        self.probability
    }

    /// Training cells of the full (interior) window, `N`.
    pub fn training_cells(&self) -> usize {
        self.cells
    }

    /// Threshold factor `T` of the full window (threshold = `T·Z`).
    pub fn threshold_factor(&self) -> f64 {
        self.full.factor
    }

    /// Length of the `f64` scratch slice the kernels need for a map of
    /// `shape`: the summed-area table for CA, GO and SO,
    /// `(n0 + 2p0 + 1)(n1 + 2p1 + 1)` with `p = guard + train` on cyclic
    /// axes and 0 otherwise, or `N` for OS; plus, if an axis is truncated,
    /// [`edge_table_len`](Self::edge_table_len) for the factors of the
    /// clipped window shapes unless [`with_edge_factors`](Self::with_edge_factors)
    /// solved them beforehand. Saturates at `usize::MAX`.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, EdgePolicy, MapShape};
    ///
    /// let w = [AxisWindow::new(1, 5, EdgePolicy::Cyclic), AxisWindow::new(1, 10, EdgePolicy::Skip)];
    /// let ca = Cfar2d::new(CfarKind::CellAveraging, w, 1e-4)?;
    /// assert_eq!(ca.scratch_len(MapShape::new(32, 256)), (32 + 12 + 1) * (256 + 1));
    /// let os = Cfar2d::new(CfarKind::OrderStatistic { rank: 218 }, w, 1e-4)?;
    /// assert_eq!(os.scratch_len(MapShape::new(32, 256)), 290);
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn scratch_len(&self, shape: MapShape) -> usize {
        let main = match self.kind {
            CfarKind::OrderStatistic { .. } => self.training_cells(),
            _ => {
                let len = |w: AxisWindow, n: usize| {
                    let pad = if w.edge == EdgePolicy::Cyclic {
                        w.reach()
                    } else {
                        0
                    };
                    n.saturating_add(pad.saturating_mul(2)).saturating_add(1)
                };
                len(self.windows[0], shape.n0).saturating_mul(len(self.windows[1], shape.n1))
            }
        };
        let edge = if self.edges.is_some() {
            0
        } else {
            self.edge_table_len()
        };
        main.saturating_add(edge)
    }

    /// Validates the inputs and builds the engine.
    pub(super) fn engine<'a>(
        &self,
        map: &'a [f32],
        shape: MapShape,
        scratch: &'a mut [f64],
    ) -> Result<(Engine<'a>, [Axis; 2]), KernelError>
    where
        't: 'a,
    {
        check_len(shape.cells().unwrap_or(usize::MAX), map.len())?;
        let lens = [shape.n0, shape.n1];
        for a in 0..2 {
            let windows = [
                Some(self.windows[a].span()),
                self.peak.map(|h| h[a].saturating_mul(2).saturating_add(1)),
            ];
            for window in windows.into_iter().flatten() {
                if window > lens[a] {
                    return Err(KernelError::WindowLargerThanMap {
                        axis: a,
                        window,
                        len: lens[a],
                    });
                }
            }
        }
        let axes = [
            Axis::new(self.windows[0], shape.n0),
            Axis::new(self.windows[1], shape.n1),
        ];
        let lazy = if self.edges.is_some() {
            0
        } else {
            self.edge_table_len()
        };
        let (main, edge) = scratch_parts(&axes, &self.rules(), lazy);
        let required = main.saturating_add(edge);
        if scratch.len() < required {
            return Err(KernelError::BufferTooSmall {
                required,
                actual: scratch.len(),
            });
        }
        if let Some(index) = first_invalid(map) {
            return Err(KernelError::InvalidSample { index });
        }
        let config = Config {
            law: self.law,
            rules: self.rules(),
            full: self.full,
            probability: self.probability,
            solved: self.edges,
            edge_len: self.edge_table_len(),
        };
        Ok((Engine::new(map, axes, config, scratch), axes))
    }

    /// Scans the tested cells of a validated map and calls
    /// `found(i0, i1, cut, levels)` for every detection (after peak
    /// grouping), in raster order.
    pub(super) fn scan(
        &self,
        map: &[f32],
        (mut engine, axes): (Engine<'_>, [Axis; 2]),
        mut found: impl FnMut(usize, usize, f64, Levels),
    ) {
        for i0 in axes[0].tested() {
            engine.scan_row(i0, |i1, cut, levels| {
                let peak = match self.peak {
                    Some(half) => is_local_peak(map, &axes, half, i0, i1),
                    None => true,
                };
                if peak {
                    found(i0, i1, cut, levels);
                }
            });
        }
    }

    /// Detects on `map` (row-major, [`MapShape`]) into `out` (cleared first;
    /// raster order; overflow counted in [`Detections::dropped`]).
    ///
    /// # Errors
    /// - [`KernelError::LengthMismatch`] if `map.len() ≠ n0·n1`.
    /// - [`KernelError::WindowLargerThanMap`] if the window (or the peak
    ///   neighbourhood) is longer than the map along an axis.
    /// - [`KernelError::BufferTooSmall`] if `scratch` is shorter than
    ///   [`scratch_len`](Self::scratch_len).
    /// - [`KernelError::InvalidSample`] for a NaN, infinite or negative
    ///   sample (checked before any work).
    ///
    /// On error `out` is left empty.
    ///
    /// # Panics
    /// Never on user input.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, Detections, EdgePolicy, MapShape};
    ///
    /// let w = AxisWindow::new(1, 4, EdgePolicy::Truncated);
    /// let cfar = Cfar2d::new(CfarKind::SmallestOf, [w, w], 1e-4)?;
    /// let shape = MapShape::new(24, 24);
    /// let mut map = vec![1.0_f32; 24 * 24];
    /// map[3 * 24 + 4] = 500.0;
    /// map[20 * 24 + 11] = 80.0;
    /// let mut scratch = vec![0.0; cfar.scratch_len(shape)];
    /// let mut hits = Detections::<2, 4>::new();
    /// cfar.detect(&map, shape, &mut scratch, &mut hits)?;
    /// let cells: Vec<[usize; 2]> = hits.iter().map(|d| d.cell).collect();
    /// assert_eq!(cells, [[3, 4], [20, 11]]);
    /// assert!(hits.iter().all(|d| d.cut_power > d.threshold_power));
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn detect<const N: usize>(
        &self,
        map: &[f32],
        shape: MapShape,
        scratch: &mut [f64],
        out: &mut Detections<2, N>,
    ) -> Result<(), KernelError> {
        out.clear();
        let engine = self.engine(map, shape, scratch)?;
        self.scan(map, engine, |i0, i1, cut, levels| {
            out.push(Detection::new([i0, i1], cut, levels));
        });
        Ok(())
    }

    /// Writes `true` into `mask` at every detection (after peak grouping),
    /// `false` elsewhere; returns the number of detections.
    ///
    /// # Errors
    /// As [`detect`](Self::detect), and [`KernelError::LengthMismatch`] if
    /// `mask.len() ≠ map.len()`. On error `mask` is unchanged.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, EdgePolicy, MapShape};
    ///
    /// let w = AxisWindow::new(1, 2, EdgePolicy::Truncated);
    /// let cfar = Cfar2d::new(CfarKind::GreatestOf, [w, w], 1e-3)?.with_peak_grouping([1, 1]);
    /// let shape = MapShape::new(16, 16);
    /// let mut map = [1.0_f32; 256];
    /// map[5 * 16 + 5] = 1e4;
    /// map[5 * 16 + 6] = 5e3; // a weaker neighbour, grouped away
    /// let mut scratch = vec![0.0; cfar.scratch_len(shape)];
    /// let mut mask = [false; 256];
    /// assert_eq!(cfar.detect_mask(&map, shape, &mut scratch, &mut mask)?, 1);
    /// assert!(mask[5 * 16 + 5]);
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn detect_mask(
        &self,
        map: &[f32],
        shape: MapShape,
        scratch: &mut [f64],
        mask: &mut [bool],
    ) -> Result<usize, KernelError> {
        check_len(map.len(), mask.len())?;
        let engine = self.engine(map, shape, scratch)?;
        mask.fill(false);
        let mut count = 0;
        self.scan(map, engine, |i0, i1, _, _| {
            mask[i0 * shape.n1 + i1] = true;
            count += 1;
        });
        Ok(count)
    }

    /// Writes the threshold power `T·Z` of every tested cell into
    /// `threshold` (NaN for cells a [`EdgePolicy::Skip`] axis does not
    /// test); returns the number of tested cells. A cell is a detection
    /// (before peak grouping) exactly where its power exceeds this value
    /// before its rounding to `f32`.
    ///
    /// OS selects the `k`-th value at every cell here (`O(N)` expected per
    /// cell, unlike the counting decisions of [`detect`](Self::detect)).
    ///
    /// # Errors
    /// As [`detect_mask`](Self::detect_mask). On error `threshold` is
    /// unchanged.
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::cfar::{AxisWindow, Cfar1d, CfarKind, EdgePolicy};
    ///
    /// let cfar = Cfar1d::new(CfarKind::CellAveraging, AxisWindow::new(0, 2, EdgePolicy::Skip), 0.5)?;
    /// let mut scratch = [0.0_f64; 16];
    /// assert!(cfar.scratch_len(6) <= scratch.len());
    /// let mut thr = [0.0_f32; 6];
    /// assert_eq!(cfar.threshold_map(&[1.0; 6], &mut scratch, &mut thr)?, 2);
    /// assert!(thr[0].is_nan() && thr[5].is_nan());
    /// // α = 4(0.5^(−1/4) − 1) on a mean of 1
    /// assert!((thr[2] - 4.0 * (0.5_f32.powf(-0.25) - 1.0)).abs() < 1e-6);
    /// # Ok::<(), beatsim_kernels::KernelError>(())
    /// ```
    pub fn threshold_map(
        &self,
        map: &[f32],
        shape: MapShape,
        scratch: &mut [f64],
        threshold: &mut [f32],
    ) -> Result<usize, KernelError> {
        check_len(map.len(), threshold.len())?;
        let (mut engine, axes) = self.engine(map, shape, scratch)?;
        threshold.fill(f32::NAN);
        let mut tested = 0;
        for i0 in axes[0].tested() {
            engine.threshold_row(i0, |i1, t| {
                threshold[i0 * shape.n1 + i1] = t as f32;
                tested += 1;
            });
        }
        Ok(tested)
    }
}

/// Index of the first sample that is NaN, infinite or negative. Chunks are
/// checked without branches (so the compiler vectorises the scan); only a
/// failing chunk is searched.
fn first_invalid(map: &[f32]) -> Option<usize> {
    const CHUNK: usize = 256;
    let valid = |x: f32| (0.0..=f32::MAX).contains(&x); // false for NaN
    map.chunks(CHUNK).enumerate().find_map(|(c, chunk)| {
        let ok = chunk.iter().fold(true, |ok, &x| ok & valid(x));
        (!ok).then(|| c * CHUNK + chunk.iter().position(|&x| !valid(x)).unwrap_or(0))
    })
}
