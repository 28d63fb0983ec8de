//! CFAR detections in physical coordinates: the cell of a kernel
//! [`Detection`] on a range-Doppler power map becomes a range in metres and
//! a radial velocity in m/s, refined below the bin spacing by parabolic
//! interpolation of the log power of the neighbouring cells.
//!
//! - [`locate`] (no allocation, no `alloc` feature): one kernel detection,
//!   the map and its [`RangeDopplerAxes`] → [`PhysicalDetection`].
//! - [`DetectOptions`]: the CFAR detector for range-Doppler maps (Doppler
//!   axis cyclic, range axis truncated, the looks per cell, peak grouping
//!   over ±1 cell by default).
//! - With `alloc`: `RangeDopplerMap::detect` and `detect_into` run the
//!   CFAR and locate every detection; `RangeDopplerCube::detect` adds the
//!   azimuth from the angle spectrum of each detected cell
//!   (`CubeDetection`).
//!
//! # Sub-bin interpolation
//! Along each axis the power `P₋, P₀, P₊` of the detected cell and its two
//! neighbours gives the vertex of the parabola through `(−1, ln P₋)`,
//! `(0, ln P₀)`, `(1, ln P₊)`:
//!
//! `δ = ½·(ln P₋ − ln P₊) / (ln P₋ − 2 ln P₀ + ln P₊)`,
//!
//! clamped to `[−½, ½]`, and the refined coordinate is `value(bin) + δ·step`.
//! The Doppler neighbours wrap (an fftshifted FFT axis is cyclic: index 0
//! follows index `N_d − 1`), the range neighbours do not. `δ` is 0 where a
//! neighbour is missing (range edge), where a level is zero, negative or
//! not finite, or where the three are not strictly concave (flat).
//!
//! The log-power parabola is exact for a Gaussian main lobe and biased for
//! every other window. For the symmetric Hann window of the default
//! `MapOptions`, unpadded, the interpolated position of a noiseless tone is
//! within **0.0161 bin** of the truth for every offset and length (0.0136
//! bin at 16 points, 0.0158 at 256, 0.0160 in the long-window limit; worst
//! near ±0.29 bin, exact at 0 and ±½ bin), and within **0.0033 bin** with
//! 2× zero padding; a
//! rectangular window, unpadded, is off by up to 0.17 bin (measured in this
//! module's tests). Noise adds a scatter that falls as `1/√SNR`: on
//! synthesized targets in thermal noise (`tests/cfar_detections.rs`, 64 × 64
//! Hann map) the refined position is off by 0.017 bin RMS (0.05 bin worst
//! of 120) at 28 dB map SNR, and by at most 0.0163 bin at 58 dB.

#[cfg(feature = "alloc")]
mod owned;
#[cfg(test)]
mod tests;

pub use beatsim_kernels::cfar::{
    AxisWindow, Cfar2d, CfarKind, Detection, Detections, EdgePolicy, InputLaw, MapShape,
};
#[cfg(feature = "alloc")]
pub use owned::{CubeDetection, MAP_DETECTION_CAPACITY};

use super::maps::{LinearAxis, range_axis, velocity_axis};
use crate::config::RadarConfig;
use crate::error::{Error, buffer_len, finite, nonzero};

/// The axes of a range-Doppler map `[Doppler bin][range bin]`: rows
/// (axis 0) along velocity, columns (axis 1) along range.
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Waveform, WaveformSpec};
/// use beatsim::processing::detect::RangeDopplerAxes;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let cfg = RadarConfig::new(w, AntennaArray::siso(), MimoScheme::Tdm,
///     FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
/// let axes = RangeDopplerAxes::from_config(&cfg, 256, 64).unwrap();
/// assert_eq!((axes.shape().n0, axes.shape().n1), (64, 256));
/// assert!(axes.doppler_cyclic);
/// assert_eq!(axes.velocity.value(32), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeDopplerAxes {
    /// Range of each column, m.
    pub range: LinearAxis,
    /// Radial velocity of each row, m/s (positive receding).
    pub velocity: LinearAxis,
    /// Whether the Doppler neighbours of the first and last rows wrap (true
    /// for the fftshifted Doppler FFT of [`velocity_axis`]).
    pub doppler_cyclic: bool,
}

impl RangeDopplerAxes {
    /// Axes of an FFT map: the velocity axis is cyclic.
    pub const fn new(range: LinearAxis, velocity: LinearAxis) -> Self {
        RangeDopplerAxes {
            range,
            velocity,
            doppler_cyclic: true,
        }
    }

    /// [`range_axis`] and [`velocity_axis`] of `config` for FFTs of
    /// `range_fft_len` and `doppler_fft_len` points.
    ///
    /// # Errors
    /// [`Error::ZeroCount`] for a zero length.
    pub fn from_config(
        config: &RadarConfig,
        range_fft_len: usize,
        doppler_fft_len: usize,
    ) -> Result<Self, Error> {
        Ok(Self::new(
            range_axis(config, range_fft_len)?,
            velocity_axis(config, doppler_fft_len)?,
        ))
    }

    /// The map shape: `n0` Doppler rows of `n1` range cells.
    ///
    /// # Examples
    /// ```
    /// use beatsim::processing::detect::RangeDopplerAxes;
    /// use beatsim::processing::maps::LinearAxis;
    /// let r = LinearAxis { first: 0.0, step: 0.1, len: 32 };
    /// let v = LinearAxis { first: -1.6, step: 0.2, len: 16 };
    /// let shape = RangeDopplerAxes::new(r, v).shape();
    /// assert_eq!(shape.cells(), Some(512));
    /// ```
    pub const fn shape(&self) -> MapShape {
        MapShape::new(self.velocity.len, self.range.len)
    }

    fn check(&self) -> Result<MapShape, Error> {
        for (name, axis) in [("range axis", self.range), ("velocity axis", self.velocity)] {
            nonzero(name, axis.len)?;
            finite(name, axis.first)?;
            finite(name, axis.step)?;
        }
        Ok(self.shape())
    }
}

/// A CFAR detection with its physical coordinates.
///
/// Velocities follow the crate's convention (negative approaching) and,
/// like the Doppler FFT, are known only modulo the unambiguous interval
/// `N_d·step`: a refined velocity stays within half a bin of its cell.
///
/// # Examples
/// ```
/// use beatsim::processing::detect::{Detection, RangeDopplerAxes, locate};
/// use beatsim::processing::maps::LinearAxis;
/// // A 4 × 8 map: a peak at Doppler row 1, range column 5, with a stronger
/// // right (range) neighbour and equal Doppler neighbours.
/// let mut power = [1.0_f32; 32];
/// power[8 + 5] = 100.0;
/// power[8 + 4] = 10.0;
/// power[8 + 6] = 40.0;
/// let axes = RangeDopplerAxes::new(
///     LinearAxis { first: 0.0, step: 0.5, len: 8 },
///     LinearAxis { first: -2.0, step: 1.0, len: 4 },
/// );
/// let hit = Detection { cell: [1, 5], cut_power: 100.0, noise_power: 1.0, threshold_power: 20.0, snr_db: 20.0 };
/// let p = locate(&hit, &power, &axes).unwrap();
/// assert_eq!((p.range_m, p.radial_velocity_mps), (2.5, -1.0));
/// assert!(p.range_offset_bins > 0.0 && p.range_offset_bins < 0.5);
/// assert_eq!(p.doppler_offset_bins, 0.0);
/// assert_eq!(p.refined_range_m, 2.5 + 0.5 * p.range_offset_bins);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysicalDetection {
    /// Doppler bin (row of the map).
    pub doppler_bin: usize,
    /// Range bin (column of the map).
    pub range_bin: usize,
    /// Range of the bin, m.
    pub range_m: f64,
    /// Radial velocity of the bin, m/s (negative approaching).
    pub radial_velocity_mps: f64,
    /// Interpolated range, `range_m + range_offset_bins·Δr`, m.
    pub refined_range_m: f64,
    /// Interpolated radial velocity,
    /// `radial_velocity_mps + doppler_offset_bins·Δv`, m/s.
    pub refined_radial_velocity_mps: f64,
    /// Fractional range offset from the bin, in `[−½, ½]` bins.
    pub range_offset_bins: f64,
    /// Fractional Doppler offset from the bin, in `[−½, ½]` bins.
    pub doppler_offset_bins: f64,
    /// Power of the detected cell (the CFAR's cell-under-test power).
    pub power: f32,
    /// The CFAR's noise power estimate.
    pub noise_power: f32,
    /// `10·log10(power/noise_power)`, dB: (signal + noise)/noise.
    pub snr_db: f32,
}

/// Vertex offset `δ ∈ [−½, ½]` of the parabola through the log levels
/// `(−1, ln left)`, `(0, ln centre)`, `(1, ln right)`; 0 when a level is
/// zero, negative or not finite, or the three are not strictly concave.
/// The levels may be powers or magnitudes (the logarithm differs by a
/// factor of 2, the offset does not).
///
/// # Examples
/// ```
/// use beatsim::processing::detect::log_parabolic_offset;
/// // A Gaussian lobe exp(−(x − 0.3)²) sampled at −1, 0, 1: exact.
/// let g = |x: f32| (-(x - 0.3) * (x - 0.3)).exp();
/// assert!((log_parabolic_offset(g(-1.0), g(0.0), g(1.0)) - 0.3).abs() < 1e-6);
/// assert_eq!(log_parabolic_offset(1.0, 1.0, 1.0), 0.0); // flat
/// assert_eq!(log_parabolic_offset(f32::NAN, 1.0, 0.5), 0.0);
/// assert_eq!(log_parabolic_offset(0.1, 1.0, 2.0), 0.5); // clamped
/// ```
pub fn log_parabolic_offset(left: f32, centre: f32, right: f32) -> f64 {
    let ln = |x: f32| {
        let x = f64::from(x);
        (x > 0.0 && x.is_finite()).then(|| libm::log(x))
    };
    let (Some(a), Some(b), Some(c)) = (ln(left), ln(centre), ln(right)) else {
        return 0.0;
    };
    // Finite: the logs of positive finite f32 values lie within ±104.
    let curvature = a - 2.0 * b + c;
    if curvature >= 0.0 {
        return 0.0;
    }
    let delta = 0.5 * (a - c) / curvature;
    if delta.is_finite() {
        delta.clamp(-0.5, 0.5)
    } else {
        0.0
    }
}

/// Offset of index `i` on an axis of `n` cells from its neighbours in
/// `level` (0 where a neighbour is missing on a non-cyclic axis).
pub(crate) fn axis_offset(i: usize, n: usize, cyclic: bool, level: impl Fn(usize) -> f32) -> f64 {
    let (lo, hi) = if cyclic {
        (Some((i + n - 1) % n), Some((i + 1) % n))
    } else {
        (i.checked_sub(1), (i + 1 < n).then_some(i + 1))
    };
    match (lo, hi) {
        (Some(lo), Some(hi)) => log_parabolic_offset(level(lo), level(i), level(hi)),
        _ => 0.0,
    }
}

/// The physical coordinates of `detection` (cell `[doppler_bin,
/// range_bin]`) on `power`, a map `[Doppler bin][range bin]` with `axes`:
/// bin values, sub-bin offsets from the log-power parabola (see the
/// [module docs](self) for the formula and its bias) and refined values.
/// Allocation-free; `O(1)` (the map is not scanned).
///
/// # Errors
/// [`Error::ZeroCount`] / [`Error::NotFinite`] for an empty or non-finite
/// axis; [`Error::BufferSize`] unless `power.len()` is the axes' cell count;
/// [`Error::OutOfRange`] (`doppler_bin`, `range_bin`) for a cell outside the
/// map.
///
/// # Examples
/// The no-alloc chain: the kernels' CFAR into a fixed-capacity list, then
/// each detection located.
/// ```
/// use beatsim::processing::detect::{DetectOptions, Detections, RangeDopplerAxes, locate};
/// use beatsim::processing::maps::LinearAxis;
/// let axes = RangeDopplerAxes::new(
///     LinearAxis { first: 0.0, step: 0.25, len: 64 },
///     LinearAxis { first: -8.0, step: 0.5, len: 32 },
/// );
/// let mut power = [1.0_f32; 32 * 64];
/// power[20 * 64 + 40] = 1e4; // 10 m, +2 m/s
/// let cfar = DetectOptions::default().cfar().unwrap();
/// let mut scratch = [0.0_f64; 4096];
/// assert!(cfar.scratch_len(axes.shape()) <= scratch.len());
/// let mut hits = Detections::<2, 8>::new();
/// cfar.detect(&power, axes.shape(), &mut scratch, &mut hits).unwrap();
/// assert_eq!(hits.len(), 1);
/// let p = locate(&hits[0], &power, &axes).unwrap();
/// assert_eq!((p.range_m, p.radial_velocity_mps), (10.0, 2.0));
/// assert_eq!((p.range_offset_bins, p.doppler_offset_bins), (0.0, 0.0));
/// ```
pub fn locate(
    detection: &Detection<2>,
    power: &[f32],
    axes: &RangeDopplerAxes,
) -> Result<PhysicalDetection, Error> {
    let shape = axes.check()?;
    let (nd, nr) = (shape.n0, shape.n1);
    let cells = shape.cells().ok_or(Error::Inconsistent {
        what: "the map's cell count overflows usize",
    })?;
    buffer_len("power map", cells, power.len())?;
    let [d, r] = detection.cell;
    for (parameter, value, len) in [("doppler_bin", d, nd), ("range_bin", r, nr)] {
        if value >= len {
            return Err(Error::OutOfRange {
                parameter,
                value: value as f64,
                min: 0.0,
                max: (len - 1) as f64,
            });
        }
    }
    let row = &power[d * nr..(d + 1) * nr];
    let range_offset_bins = axis_offset(r, nr, false, |j| row[j]);
    let doppler_offset_bins = axis_offset(d, nd, axes.doppler_cyclic, |i| power[i * nr + r]);
    let range_m = axes.range.value(r);
    let radial_velocity_mps = axes.velocity.value(d);
    Ok(PhysicalDetection {
        doppler_bin: d,
        range_bin: r,
        range_m,
        radial_velocity_mps,
        refined_range_m: range_m + range_offset_bins * axes.range.step,
        refined_radial_velocity_mps: radial_velocity_mps + doppler_offset_bins * axes.velocity.step,
        range_offset_bins,
        doppler_offset_bins,
        power: detection.cut_power,
        noise_power: detection.noise_power,
        snr_db: detection.snr_db,
    })
}

/// The CFAR detector for range-Doppler maps: kind, window per axis, design
/// false-alarm probability, looks per cell and peak grouping.
///
/// The default is cell averaging with S2's window (one guard cell, five
/// training cells along Doppler with a cyclic edge, ten along range with a
/// truncated edge: 290 training cells), `P_fa = 10⁻⁶`, one look and peak
/// grouping over ±1 cell on both axes.
///
/// A map summed over `K` virtual channels has `Γ(K)` noise cells: set
/// `looks` to `K` (as [`RangeDopplerCube::detect`](crate::processing::maps::RangeDopplerCube::detect)
/// does) for the design `P_fa` to hold; with one look such a map's
/// threshold is 4–7 dB too high (see [`Cfar2d::with_looks`]).
///
/// # Examples
/// ```
/// use beatsim::processing::detect::{DetectOptions, EdgePolicy};
/// let options = DetectOptions::default();
/// assert_eq!(options.doppler_window.edge, EdgePolicy::Cyclic);
/// assert_eq!(options.range_window.edge, EdgePolicy::Truncated);
/// assert_eq!(options.cfar().unwrap().training_cells(), 290);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DetectOptions {
    /// Training statistic (default cell averaging).
    pub kind: CfarKind,
    /// Window along Doppler, map axis 0 (default 1 guard, 5 training, cyclic).
    pub doppler_window: AxisWindow,
    /// Window along range, map axis 1 (default 1 guard, 10 training,
    /// truncated).
    pub range_window: AxisWindow,
    /// Design false-alarm probability per cell (default 10⁻⁶).
    pub false_alarm_probability: f64,
    /// Looks integrated in every cell: the number of channels the power
    /// map sums (default 1; at least 1).
    pub looks: usize,
    /// Peak grouping half-widths `[Doppler, range]` in cells (default
    /// `[1, 1]`; `[0, 0]` keeps every detected cell).
    pub peak_grouping: [usize; 2],
}

impl Default for DetectOptions {
    fn default() -> Self {
        DetectOptions {
            kind: CfarKind::CellAveraging,
            doppler_window: AxisWindow::new(1, 5, EdgePolicy::Cyclic),
            range_window: AxisWindow::new(1, 10, EdgePolicy::Truncated),
            false_alarm_probability: 1e-6,
            looks: 1,
            peak_grouping: [1, 1],
        }
    }
}

impl DetectOptions {
    /// The kernels' detector for these options (square-law inputs).
    ///
    /// # Errors
    /// [`Error::Kernel`] for a probability outside (0, 1), windows without
    /// training cells, a bad order-statistic rank (see [`Cfar2d::new`]) or
    /// 0 looks.
    ///
    /// # Examples
    /// ```
    /// use beatsim::Error;
    /// use beatsim::processing::detect::DetectOptions;
    /// let bad = DetectOptions { false_alarm_probability: 1.5, ..DetectOptions::default() };
    /// assert!(matches!(bad.cfar(), Err(Error::Kernel(_))));
    /// ```
    pub fn cfar(&self) -> Result<Cfar2d<'static>, Error> {
        Ok(Cfar2d::new(
            self.kind,
            [self.doppler_window, self.range_window],
            self.false_alarm_probability,
        )?
        .with_looks(self.looks)?
        .with_peak_grouping(self.peak_grouping))
    }
}
