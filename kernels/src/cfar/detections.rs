//! Detection records, the fixed-capacity detection list, peak grouping and
//! the index → physical coordinate hook.

use super::EdgePolicy;
use super::engine::Levels;
use super::geometry::Axis;

/// One detected cell. Levels are powers (inputs squared for
/// [`InputLaw::Linear`](super::InputLaw::Linear)), rounded to `f32`.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{AxisScale, AxisWindow, Cfar1d, CfarKind, Detections, EdgePolicy};
///
/// let mut profile = [1.0_f32; 64];
/// profile[20] = 1000.0;
/// let cfar = Cfar1d::new(CfarKind::CellAveraging, AxisWindow::new(1, 8, EdgePolicy::Truncated), 1e-3)?;
/// let mut scratch = vec![0.0_f64; cfar.scratch_len(profile.len())];
/// let mut hits = Detections::<1, 8>::new();
/// cfar.detect(&profile, &mut scratch, &mut hits)?;
/// let d = hits[0];
/// assert_eq!(d.cell, [20]);
/// assert_eq!((d.cut_power, d.noise_power), (1000.0, 1.0));
/// assert!((d.snr_db - 30.0).abs() < 1e-5);
/// // 7.5 cm range cells: the detection is at 1.5 m.
/// let [r] = d.coordinates(&[AxisScale::linear(0.0, 0.075)]);
/// assert!((r - 1.5).abs() < 1e-12);
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection<const D: usize> {
    /// Cell indices, one per axis (`[i0, i1]` for a map, `[i]` for a
    /// profile).
    pub cell: [usize; D],
    /// Power of the cell under test.
    pub cut_power: f32,
    /// Noise power estimate (unbiased in homogeneous noise; the training
    /// mean for CA).
    pub noise_power: f32,
    /// Threshold the CUT exceeded, `T·Z`.
    pub threshold_power: f32,
    /// `10·log10(cut_power / noise_power)`: (signal + noise)/noise in dB;
    /// +∞ for a zero noise estimate.
    pub snr_db: f32,
}

impl<const D: usize> Detection<D> {
    pub(crate) fn new(cell: [usize; D], cut: f64, levels: Levels) -> Self {
        Self {
            cell,
            cut_power: cut as f32,
            noise_power: levels.noise as f32,
            threshold_power: levels.threshold as f32,
            snr_db: (10.0 * libm::log10(cut / levels.noise)) as f32,
        }
    }

    /// The cell's physical coordinates, one [`AxisScale`] per axis.
    pub fn coordinates(&self, scales: &[AxisScale; D]) -> [f64; D] {
        core::array::from_fn(|a| scales[a].at(self.cell[a]))
    }
}

/// Maps a cell index along one axis to a physical coordinate: the core crate
/// builds these from its waveform (metres per range bin, m/s per Doppler
/// bin, …).
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::AxisScale;
///
/// // An unshifted 8-point Doppler FFT with 0.355 m/s bins: bins 4..8 are negative.
/// let v = AxisScale::fft_bins(8, 0.355);
/// assert_eq!(v.at(3), 3.0 * 0.355);
/// assert_eq!(v.at(4), -4.0 * 0.355);
/// assert_eq!(v.at(7), -0.355);
/// // The same axis after an FFT shift: bin 0 is −4 bins.
/// let shifted = AxisScale::linear(-4.0 * 0.355, 0.355);
/// assert_eq!(shifted.at(4), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisScale {
    /// Coordinate of index 0.
    pub origin: f64,
    /// Coordinate step per index.
    pub step: f64,
    /// If non-zero, the axis holds the bins of an unshifted FFT of this
    /// length: index `i ≥ ⌈len/2⌉` stands for bin `i − len`.
    pub fft_len: usize,
}

impl AxisScale {
    /// `origin + step·i`.
    pub const fn linear(origin: f64, step: f64) -> Self {
        Self {
            origin,
            step,
            fft_len: 0,
        }
    }

    /// Signed FFT bins of an unshifted length-`len` FFT times `step`
    /// (numpy's `fftfreq` order: `0, 1, …, ⌈len/2⌉ − 1, −⌊len/2⌋, …, −1`).
    pub const fn fft_bins(len: usize, step: f64) -> Self {
        Self {
            origin: 0.0,
            step,
            fft_len: len,
        }
    }

    /// Coordinate of index `i`.
    pub fn at(&self, i: usize) -> f64 {
        let bin = if self.fft_len > 0 && i >= self.fft_len.div_ceil(2) {
            i as f64 - self.fft_len as f64
        } else {
            i as f64
        };
        self.origin + self.step * bin
    }
}

/// A fixed-capacity list of at most `N` detections in raster order, with the
/// number of detections that did not fit.
///
/// The detectors clear it before filling it; when more than `N` cells are
/// detected the first `N` in raster order are kept and
/// [`dropped`](Self::dropped) counts the rest.
///
/// # Examples
/// ```
/// use beatsim_kernels::cfar::{AxisWindow, Cfar1d, CfarKind, Detections, EdgePolicy};
///
/// let mut profile = [1.0_f32; 64];
/// for i in [10, 30, 50] {
///     profile[i] = 500.0;
/// }
/// let cfar = Cfar1d::new(CfarKind::CellAveraging, AxisWindow::new(1, 4, EdgePolicy::Cyclic), 1e-3)?;
/// let mut scratch = vec![0.0_f64; cfar.scratch_len(profile.len())];
/// let mut two = Detections::<1, 2>::new();
/// cfar.detect(&profile, &mut scratch, &mut two)?;
/// assert_eq!(two.len(), 2);
/// assert_eq!(two.dropped(), 1);
/// assert!(!two.is_complete());
/// # Ok::<(), beatsim_kernels::KernelError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Detections<const D: usize, const N: usize> {
    list: heapless::Vec<Detection<D>, N>,
    dropped: usize,
}

impl<const D: usize, const N: usize> Default for Detections<D, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize, const N: usize> Detections<D, N> {
    /// An empty list.
    pub const fn new() -> Self {
        Self {
            list: heapless::Vec::new(),
            dropped: 0,
        }
    }

    /// The stored detections.
    pub fn as_slice(&self) -> &[Detection<D>] {
        &self.list
    }

    /// Detections that did not fit.
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// Whether every detection was stored.
    pub fn is_complete(&self) -> bool {
        self.dropped == 0
    }

    /// Removes every detection and resets the dropped count.
    pub fn clear(&mut self) {
        self.list.clear();
        self.dropped = 0;
    }

    /// Appends, or counts as dropped when full.
    pub(crate) fn push(&mut self, d: Detection<D>) {
        if self.list.push(d).is_err() {
            self.dropped += 1;
        }
    }
}

impl<const D: usize, const N: usize> core::ops::Deref for Detections<D, N> {
    type Target = [Detection<D>];
    fn deref(&self) -> &[Detection<D>] {
        &self.list
    }
}

impl<'a, const D: usize, const N: usize> IntoIterator for &'a Detections<D, N> {
    type Item = &'a Detection<D>;
    type IntoIter = core::slice::Iter<'a, Detection<D>>;
    fn into_iter(self) -> Self::IntoIter {
        self.list.iter()
    }
}

/// Whether cell `(i0, i1)` is the maximum of the input over the
/// neighbourhood of half-widths `half` (wrapping on cyclic axes, clipped
/// otherwise). Ties go to the first cell in raster order, so a plateau keeps
/// exactly one cell.
pub(crate) fn is_local_peak(
    map: &[f32],
    axes: &[Axis; 2],
    half: [usize; 2],
    i0: usize,
    i1: usize,
) -> bool {
    let n1 = axes[1].n;
    let here = i0 * n1 + i1;
    let v = map[here];
    let neighbours = |ax: &Axis, i: usize, h: usize| {
        let n = ax.n;
        let cyclic = ax.edge == EdgePolicy::Cyclic;
        (0..=2 * h).filter_map(move |k| {
            let j = i + k + n - h; // i + (k − h), shifted by n to stay unsigned
            if cyclic {
                Some(j % n)
            } else {
                (n..2 * n).contains(&j).then(|| j - n)
            }
        })
    };
    for j0 in neighbours(&axes[0], i0, half[0]) {
        for j1 in neighbours(&axes[1], i1, half[1]) {
            let there = j0 * n1 + j1;
            let w = map[there];
            if (there < here && w >= v) || (there > here && w > v) {
                return false;
            }
        }
    }
    true
}
