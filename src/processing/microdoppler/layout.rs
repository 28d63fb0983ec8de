//! Frame sequences, range selections, time axes and sliding slow-time
//! windows: the geometry every micro-Doppler product shares.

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

/// Times of the columns (or rows) of a product over a frame sequence:
/// columns come in blocks of `per_frame`, one block per frame `T_F` apart,
/// `step_s` apart within a block,
/// `time(i) = first_s + ⌊i/per_frame⌋·T_F + (i mod per_frame)·step_s`.
/// A product over continuous slow time is one block (`per_frame = len`).
///
/// # Examples
/// ```
/// use beatsim::processing::microdoppler::TimeAxis;
/// // Two rows per frame, 1 ms apart, frames 10 ms apart, centred 0.5 ms in.
/// let t = TimeAxis { first_s: 0.5e-3, step_s: 1e-3, per_frame: 2, frame_period_s: 10e-3, len: 6 };
/// assert_eq!(t.value(3), 0.5e-3 + 10e-3 + 1e-3);
/// assert!(!t.is_uniform());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeAxis {
    /// Time of index 0 after the reference time of frame 0, s.
    pub first_s: f64,
    /// Spacing within a frame's block, s.
    pub step_s: f64,
    /// Indices per frame (at least 1).
    pub per_frame: usize,
    /// Spacing of the blocks, s.
    pub frame_period_s: f64,
    /// Number of indices.
    pub len: usize,
}

impl TimeAxis {
    /// Time of index `index`, s (also past the end).
    pub fn value(&self, index: usize) -> f64 {
        let per = self.per_frame.max(1);
        self.first_s
            + (index / per) as f64 * self.frame_period_s
            + (index % per) as f64 * self.step_s
    }

    /// Whether the times are evenly spaced: one block, or blocks that abut
    /// (`per_frame·step_s = T_F` to [`CONTINUITY_TOLERANCE`]).
    pub fn is_uniform(&self) -> bool {
        self.len <= self.per_frame
            || (self.per_frame as f64 * self.step_s - self.frame_period_s).abs()
                <= CONTINUITY_TOLERANCE * self.frame_period_s
    }

    /// Writes every time into `out`.
    ///
    /// # Errors
    /// [`Error::BufferSize`] unless `out.len() == self.len`.
    pub fn fill(&self, out: &mut [f64]) -> Result<(), Error> {
        buffer_len("time axis", self.len, out.len())?;
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.value(i);
        }
        Ok(())
    }

    /// Every time, as a vector.
    #[cfg(feature = "alloc")]
    pub fn to_vec(&self) -> alloc::vec::Vec<f64> {
        (0..self.len).map(|i| self.value(i)).collect()
    }
}

/// A window sliding over slow time: `len` chirps, advanced by `hop`
/// chirps (overlap `len − hop`).
///
/// # Examples
/// ```
/// use beatsim::processing::microdoppler::SlidingWindow;
/// let w = SlidingWindow::with_overlap(64, 48).unwrap();
/// assert_eq!(w, SlidingWindow { len: 64, hop: 16 });
/// assert!(SlidingWindow::with_overlap(64, 64).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SlidingWindow {
    /// Window length, chirps.
    pub len: usize,
    /// Advance between windows, chirps.
    pub hop: usize,
}

impl SlidingWindow {
    /// The window of `len` chirps overlapping its neighbour by `overlap`.
    ///
    /// # Errors
    /// [`Error::ZeroCount`] for `len = 0`; [`Error::OutOfRange`] unless
    /// `overlap < len`.
    pub fn with_overlap(len: usize, overlap: usize) -> Result<Self, Error> {
        nonzero("window length", len)?;
        if overlap >= len {
            return Err(Error::OutOfRange {
                parameter: "overlap",
                value: overlap as f64,
                min: 0.0,
                max: (len - 1) as f64,
            });
        }
        Ok(SlidingWindow {
            len,
            hop: len - overlap,
        })
    }

    /// Where the window goes over `frames` frames of `layout`.
    ///
    /// **Gap rule.** With continuous slow time
    /// ([`FrameLayout::is_continuous`]) the window slides over the whole
    /// record of `F·L` chirps, across frame boundaries. When frames are
    /// separated by idle time a window never spans a gap (the phase history
    /// is not sampled there): it slides within each frame's chirp train,
    /// restarting at every frame, so it must fit in one frame.
    ///
    /// # Errors
    /// [`Error::ZeroCount`] for a zero length, hop or frame count;
    /// [`Error::OutOfRange`] when the window is longer than the record
    /// (continuous) or than one frame's chirps (with gaps).
    ///
    /// # Examples
    /// ```
    /// use beatsim::CubeShape;
    /// use beatsim::processing::microdoppler::{FrameLayout, SlidingWindow};
    /// let shape = CubeShape { chirps: 64, channels: 1, samples: 8 };
    /// // Continuous: 4 frames of 64 chirps = 256 chirps, windows of 32 every 16.
    /// let cont = FrameLayout::new(shape, 1e-4, 64e-4, 4e-3, 10.0).unwrap();
    /// let w = SlidingWindow { len: 32, hop: 16 };
    /// assert_eq!(w.place(&cont, 4).unwrap().columns(), (256 - 32) / 16 + 1);
    /// // With gaps: 3 windows inside each frame's 64 chirps.
    /// let gaps = FrameLayout::new(shape, 1e-4, 20e-3, 4e-3, 10.0).unwrap();
    /// let p = w.place(&gaps, 4).unwrap();
    /// assert_eq!(p.columns(), 4 * 3);
    /// assert_eq!(p.start_chirp(4), 64 + 16);
    /// assert!(SlidingWindow { len: 65, hop: 1 }.place(&gaps, 4).is_err());
    /// ```
    pub fn place(&self, layout: &FrameLayout, frames: usize) -> Result<Placement, Error> {
        nonzero("window length", self.len)?;
        nonzero("hop", self.hop)?;
        nonzero("frames", frames)?;
        let chirps = layout.shape.chirps;
        let continuous = layout.is_continuous();
        let record = if continuous { frames * chirps } else { chirps };
        if self.len > record {
            return Err(Error::OutOfRange {
                parameter: if continuous {
                    "window length (chirps in the record)"
                } else {
                    "window length (chirps per frame: slow time has gaps)"
                },
                value: self.len as f64,
                min: 1.0,
                max: record as f64,
            });
        }
        let per_block = (record - self.len) / self.hop + 1;
        let columns = if continuous {
            per_block
        } else {
            per_block * frames
        };
        let t = layout.chirp_interval_s;
        Ok(Placement {
            window: *self,
            per_block,
            block_stride: chirps,
            time: TimeAxis {
                first_s: 0.5 * (self.len - 1) as f64 * t,
                step_s: self.hop as f64 * t,
                per_frame: per_block,
                frame_period_s: layout.frame_period_s,
                len: columns,
            },
        })
    }
}

/// The positions of a [`SlidingWindow`] over a frame sequence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    window: SlidingWindow,
    per_block: usize,
    block_stride: usize,
    time: TimeAxis,
}

impl Placement {
    /// Number of window positions.
    pub fn columns(&self) -> usize {
        self.time.len
    }

    /// The window.
    pub fn window(&self) -> SlidingWindow {
        self.window
    }

    /// First chirp of position `column`, counted over the whole record
    /// (frame `f`, chirp `l` is `f·L + l`).
    pub fn start_chirp(&self, column: usize) -> usize {
        (column / self.per_block) * self.block_stride + (column % self.per_block) * self.window.hop
    }

    /// Time of each position's centre, `start + (len − 1)·T/2`.
    pub fn time_axis(&self) -> TimeAxis {
        self.time
    }
}
