//! Frame sequences and range selections: what every micro-Doppler
//! product reads its input and range bins from.

use crate::config::RadarConfig;
use crate::error::{Error, buffer_len, finite, nonzero, positive};
use crate::mimo::CubeShape;
use crate::processing::maps::{LinearAxis, velocity_axis_for};
use crate::waveform::VelocityFigures;

/// Relative tolerance of `frame period = chirps·interval` below which slow
/// time counts as continuous across frames.
pub const CONTINUITY_TOLERANCE: f64 = 1e-9;

/// How a sequence of frames samples slow time: the per-frame cube shape,
/// the interval between a channel's chirps, the frame period, and what the
/// axes need (wavelength, range span).
///
/// Frame `f`, chirp `l` of the sequence starts at `f·T_F + l·T`. Slow time
/// is **continuous** when `T_F = L·T` (to [`CONTINUITY_TOLERANCE`]): the
/// chirps of consecutive frames then form one evenly sampled record.
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Waveform, WaveformSpec};
/// use beatsim::processing::microdoppler::FrameLayout;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let a = AntennaArray::ula(2, 4, w.wavelength_m()).unwrap();
/// let cfg = RadarConfig::new(w, a, MimoScheme::Tdm, FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
/// let layout = FrameLayout::virtual_frames(&cfg);
/// assert_eq!(layout.shape(), cfg.virtual_shape());
/// assert_eq!(layout.chirp_interval_s(), 2.0 * 220e-6); // TDM: M·Tp
/// assert!(layout.is_continuous()); // S2 Table 2.1: frame period = 32·Tp
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameLayout {
    shape: CubeShape,
    chirp_interval_s: f64,
    frame_period_s: f64,
    wavelength_m: f64,
    range_span_m: f64,
}

impl FrameLayout {
    /// Frames of decoded virtual cubes of `config`: the virtual shape, the
    /// virtual chirp interval ([`RadarConfig::virtual_chirp_interval_s`]),
    /// the waveform's frame period and start wavelength.
    pub fn virtual_frames(config: &RadarConfig) -> Self {
        let w = config.waveform();
        FrameLayout {
            shape: config.virtual_shape(),
            chirp_interval_s: config.virtual_chirp_interval_s(),
            frame_period_s: w.frame_period_s(),
            wavelength_m: w.wavelength_m(),
            range_span_m: w.range_resolution_m() * w.samples_per_chirp() as f64,
        }
    }

    /// Frames of raw cubes of `config`: every chirp of every raw channel,
    /// `Tp` apart. Doppler products over raw chirps are meaningful for one
    /// transmitter (or FDM); TDM and CDM need [`virtual_frames`](Self::virtual_frames).
    pub fn raw_frames(config: &RadarConfig) -> Self {
        let w = config.waveform();
        FrameLayout {
            shape: config.raw_shape(),
            chirp_interval_s: w.chirp_interval_s(),
            ..Self::virtual_frames(config)
        }
    }

    /// A layout for data from elsewhere (e.g. a measured recording):
    /// `range_span_m` is the range covered by the range FFT,
    /// `c·fs/(2μ) = Δr·Ns` for complex sampling.
    ///
    /// # Errors
    /// [`Error::ZeroCount`] for an empty shape; [`Error::NotFinite`] /
    /// [`Error::NotPositive`] for a bad interval, period, wavelength or span;
    /// [`Error::FramePeriodTooShort`] when `frame_period_s < chirps·chirp_interval_s`.
    pub fn new(
        shape: CubeShape,
        chirp_interval_s: f64,
        frame_period_s: f64,
        wavelength_m: f64,
        range_span_m: f64,
    ) -> Result<Self, Error> {
        check_shape(shape)?;
        let layout = FrameLayout {
            shape,
            chirp_interval_s: positive("chirp_interval_s", chirp_interval_s)?,
            frame_period_s: positive("frame_period_s", frame_period_s)?,
            wavelength_m: positive("wavelength_m", wavelength_m)?,
            range_span_m: positive("range_span_m", range_span_m)?,
        };
        let train = layout.chirp_train_s();
        if frame_period_s < train * (1.0 - CONTINUITY_TOLERANCE) {
            return Err(Error::FramePeriodTooShort {
                frame_period_s,
                chirp_train_s: train,
            });
        }
        Ok(layout)
    }

    /// Shape of one frame, `[chirp][channel][sample]`.
    pub fn shape(&self) -> CubeShape {
        self.shape
    }

    /// Complex values per frame.
    pub fn frame_len(&self) -> usize {
        self.shape.len()
    }

    /// Interval between the chirps of one channel (slow-time sampling), s.
    pub fn chirp_interval_s(&self) -> f64 {
        self.chirp_interval_s
    }

    /// Frame period, s.
    pub fn frame_period_s(&self) -> f64 {
        self.frame_period_s
    }

    /// Duration of a frame's chirps, `L·T`, s.
    pub fn chirp_train_s(&self) -> f64 {
        self.shape.chirps as f64 * self.chirp_interval_s
    }

    /// Whether the frame period equals the chirp train (no gap between
    /// frames), to [`CONTINUITY_TOLERANCE`].
    pub fn is_continuous(&self) -> bool {
        let train = self.chirp_train_s();
        (self.frame_period_s - train).abs() <= CONTINUITY_TOLERANCE * train
    }

    /// Start of chirp `chirp` of frame `frame`, `f·T_F + l·T`, s.
    pub fn chirp_time_s(&self, frame: usize, chirp: usize) -> f64 {
        frame as f64 * self.frame_period_s + chirp as f64 * self.chirp_interval_s
    }

    /// Slow-time figures of one frame (λ, `T`, `L`).
    pub fn velocity(&self) -> VelocityFigures {
        VelocityFigures::new(self.wavelength_m, self.chirp_interval_s, self.shape.chirps)
    }

    /// Range axis of a range FFT of `fft_len` points: `k·span/N`, m (the
    /// same values as [`maps::range_axis`](crate::processing::maps::range_axis)).
    ///
    /// # Errors
    /// [`Error::ZeroCount`] for `fft_len = 0`.
    pub fn range_axis(&self, fft_len: usize) -> Result<LinearAxis, Error> {
        nonzero("fft_len", fft_len)?;
        Ok(LinearAxis {
            first: 0.0,
            step: self.range_span_m / fft_len as f64,
            len: fft_len,
        })
    }

    /// Velocity axis of an fftshifted `fft_len`-point transform over
    /// chirps `T` apart: index `i` at `(i − ⌊N/2⌋)·λ/(2·N·T)`, m/s (as
    /// [`maps::velocity_axis_for`](crate::processing::maps::velocity_axis_for)).
    ///
    /// # Errors
    /// [`Error::ZeroCount`] for `fft_len = 0`.
    pub fn velocity_axis(&self, fft_len: usize) -> Result<LinearAxis, Error> {
        velocity_axis_for(&self.velocity(), fft_len)
    }

    /// Number of frames in a buffer of `values` complex values
    /// (`[frame][chirp][channel][sample]`).
    ///
    /// # Errors
    /// [`Error::ZeroCount`] for an empty buffer; [`Error::BufferSize`] when
    /// `values` is not a multiple of [`frame_len`](Self::frame_len).
    pub fn frame_count(&self, values: usize) -> Result<usize, Error> {
        nonzero("frames", values)?;
        let n = self.frame_len();
        buffer_len("frames", values.div_ceil(n) * n, values)?;
        Ok(values / n)
    }
}

pub(super) fn check_shape(shape: CubeShape) -> Result<(), Error> {
    nonzero("chirps", shape.chirps)?;
    nonzero("channels", shape.channels)?;
    nonzero("samples", shape.samples).map(|_| ())
}

/// Which range bins a product looks at.
///
/// # Examples
/// ```
/// use beatsim::processing::maps::LinearAxis;
/// use beatsim::processing::microdoppler::{RangeBins, RangeSelection};
/// let axis = LinearAxis { first: 0.0, step: 0.5, len: 20 };
/// let gate = RangeSelection::Gate { min_m: 1.2, max_m: 3.0 };
/// assert_eq!(gate.resolve(&axis).unwrap(), RangeBins { first: 3, last: 6 });
/// let one = RangeSelection::Nearest { range_m: 2.3 };
/// assert_eq!(one.resolve(&axis).unwrap(), RangeBins { first: 5, last: 5 });
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum RangeSelection {
    /// Every range bin.
    #[default]
    All,
    /// The bin nearest `range_m`.
    Nearest {
        /// Range, m.
        range_m: f64,
    },
    /// Every bin whose range lies in `[min_m, max_m]`.
    Gate {
        /// Lower edge, m.
        min_m: f64,
        /// Upper edge, m.
        max_m: f64,
    },
    /// Bins `first..=last` by index.
    Bins {
        /// First bin.
        first: usize,
        /// Last bin (inclusive).
        last: usize,
    },
}

/// An inclusive run of range bins, `first..=last`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RangeBins {
    /// First bin.
    pub first: usize,
    /// Last bin (inclusive).
    pub last: usize,
}

impl RangeBins {
    /// Number of bins, `last − first + 1`.
    pub fn len(&self) -> usize {
        self.last + 1 - self.first
    }

    /// Always `false`: a resolved run holds at least one bin.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Whether `bin` lies in the run.
    pub fn contains(&self, bin: usize) -> bool {
        (self.first..=self.last).contains(&bin)
    }
}

impl RangeSelection {
    /// The bins of `axis` this selection covers.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN or infinite range; [`Error::OutOfRange`]
    /// when the nearest bin is more than half a bin off the axis, when no
    /// bin lies in the gate, or for bins past the axis;
    /// [`Error::Inconsistent`] when `min_m > max_m` or `first > last`.
    pub fn resolve(&self, axis: &LinearAxis) -> Result<RangeBins, Error> {
        nonzero("range bins", axis.len)?;
        let last_bin = axis.len - 1;
        let span = |parameter, value: f64| Error::OutOfRange {
            parameter,
            value,
            min: axis.first,
            max: axis.value(last_bin),
        };
        match *self {
            RangeSelection::All => Ok(RangeBins {
                first: 0,
                last: last_bin,
            }),
            RangeSelection::Nearest { range_m } => {
                let bin = axis
                    .nearest_index(finite("range_m", range_m)?)
                    .ok_or(span("range_m", range_m))?;
                Ok(RangeBins {
                    first: bin,
                    last: bin,
                })
            }
            RangeSelection::Gate { min_m, max_m } => {
                finite("min_m", min_m)?;
                finite("max_m", max_m)?;
                if min_m > max_m {
                    return Err(Error::Inconsistent {
                        what: "range gate: min_m exceeds max_m",
                    });
                }
                // A gate edge on a bin (to rounding) includes that bin.
                let lo = libm::ceil(axis.position(min_m) - 1e-9).max(0.0);
                let hi = libm::floor(axis.position(max_m) + 1e-9);
                if hi < lo || hi < 0.0 || lo > last_bin as f64 {
                    return Err(span("range gate", min_m));
                }
                Ok(RangeBins {
                    first: lo as usize,
                    last: (hi as usize).min(last_bin),
                })
            }
            RangeSelection::Bins { first, last } => {
                if first > last {
                    return Err(Error::Inconsistent {
                        what: "range bins: first exceeds last",
                    });
                }
                if last > last_bin {
                    return Err(Error::OutOfRange {
                        parameter: "last range bin",
                        value: last as f64,
                        min: 0.0,
                        max: last_bin as f64,
                    });
                }
                Ok(RangeBins { first, last })
            }
        }
    }
}
