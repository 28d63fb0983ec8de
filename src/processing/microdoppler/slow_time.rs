//! Time axes and windows sliding over slow time, with the rule for gaps
//! between frames.

use super::layout::{CONTINUITY_TOLERANCE, FrameLayout};
use crate::error::{Error, buffer_len, nonzero};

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
        let chirps = layout.shape().chirps;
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
        let t = layout.chirp_interval_s();
        Ok(Placement {
            window: *self,
            per_block,
            block_stride: chirps,
            time: TimeAxis {
                first_s: 0.5 * (self.len - 1) as f64 * t,
                step_s: self.hop as f64 * t,
                per_frame: per_block,
                frame_period_s: layout.frame_period_s(),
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
