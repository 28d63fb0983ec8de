//! The crate's error type.
//!
//! Every constructor and every function that takes user input returns
//! [`Result<T, Error>`](Result); nothing in the library panics on bad input.

use core::fmt;

/// What went wrong with the input of a constructor or a synthesis call.
///
/// Each variant names the offending parameter (a `&'static str` such as
/// `"sample_rate_hz"`) so that a caller, a CLI or a scenario-file loader can
/// point the user at it.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Error {
    /// A parameter is NaN or infinite.
    NotFinite {
        /// Name of the parameter.
        parameter: &'static str,
    },
    /// A parameter that must be strictly positive is zero or negative.
    NotPositive {
        /// Name of the parameter.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must not be negative is negative.
    Negative {
        /// Name of the parameter.
        parameter: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter lies outside its admissible interval `[min, max]`.
    OutOfRange {
        /// Name of the parameter.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// Smallest admissible value.
        min: f64,
        /// Largest admissible value.
        max: f64,
    },
    /// A count (samples, chirps, antennas) is zero.
    ZeroCount {
        /// Name of the parameter.
        parameter: &'static str,
    },
    /// More elements than the fixed capacity allows.
    TooMany {
        /// Name of the parameter.
        parameter: &'static str,
        /// The count given.
        count: usize,
        /// The capacity.
        max: usize,
    },
    /// The chirp repetition interval is shorter than the chirp itself.
    ChirpIntervalTooShort {
        /// Chirp (ramp) duration Tc in seconds.
        chirp_duration_s: f64,
        /// Chirp repetition interval Tp in seconds.
        chirp_interval_s: f64,
    },
    /// The ADC window (start delay plus `Ns` samples) runs past the end of the ramp.
    AdcWindowBeyondRamp {
        /// Time of the last ADC sample after ramp start, in seconds.
        last_sample_s: f64,
        /// Chirp (ramp) duration Tc in seconds.
        chirp_duration_s: f64,
    },
    /// The frame period is shorter than the chirp train it must hold.
    FramePeriodTooShort {
        /// Frame period in seconds.
        frame_period_s: f64,
        /// Duration of the chirp train `L·Tp` in seconds.
        chirp_train_s: f64,
    },
    /// The chirp count is not a multiple of the number of transmitters, as
    /// TDM and CDM need.
    ChirpsNotDivisible {
        /// Chirps per frame.
        chirps: usize,
        /// Number of transmitters.
        transmitters: usize,
    },
    /// A count that must be a power of two is not (BPM needs a Hadamard order).
    NotPowerOfTwo {
        /// Name of the parameter.
        parameter: &'static str,
        /// The value given.
        value: usize,
    },
    /// A direction vector is not of unit length (within 1e-6).
    NotUnitVector {
        /// Name of the parameter.
        parameter: &'static str,
        /// Its Euclidean norm.
        norm: f64,
    },
    /// A buffer passed by the caller has the wrong length.
    BufferSize {
        /// Name of the buffer.
        parameter: &'static str,
        /// Required length in elements.
        expected: usize,
        /// Length given.
        actual: usize,
    },
    /// A path's beat frequency leaves the band the ADC samples without
    /// aliasing, `[0, fs)` for complex (I/Q) sampling (S2 eq 2.14).
    BeatFrequencyOutOfBand {
        /// Index of the path in the list given.
        path: usize,
        /// Extreme beat frequency of the path over the frame, in hertz.
        beat_frequency_hz: f64,
        /// ADC sample rate in hertz.
        sample_rate_hz: f64,
    },
    /// A size formed from the input (a product of counts, e.g. `n·n`
    /// matrix entries or `chirps·channels·samples` cube elements) exceeds
    /// `usize::MAX`.
    SizeOverflow {
        /// What the size is of.
        parameter: &'static str,
    },
    /// Two inputs disagree in a way no single parameter explains.
    Inconsistent {
        /// What is inconsistent.
        what: &'static str,
    },
    /// A Hermitian matrix that must be positive definite (a covariance
    /// to be factorised) is singular or indefinite.
    NotPositiveDefinite {
        /// Name of the matrix.
        parameter: &'static str,
        /// Index of the first pivot that was not positive.
        pivot: usize,
    },
    /// An iterative numerical method did not reach its tolerance.
    NotConverged {
        /// Which method.
        what: &'static str,
        /// Iterations (or sweeps) performed.
        iterations: usize,
    },
    /// A numeric kernel (window, FFT) rejected its input.
    Kernel(beatsim_kernels::KernelError),
}

impl From<beatsim_kernels::KernelError> for Error {
    fn from(e: beatsim_kernels::KernelError) -> Self {
        Error::Kernel(e)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::NotFinite { parameter } => write!(f, "{parameter} is NaN or infinite"),
            Error::NotPositive { parameter, value } => {
                write!(f, "{parameter} must be > 0, got {value}")
            }
            Error::Negative { parameter, value } => {
                write!(f, "{parameter} must be >= 0, got {value}")
            }
            Error::OutOfRange {
                parameter,
                value,
                min,
                max,
            } => write!(f, "{parameter} = {value} is outside [{min}, {max}]"),
            Error::ZeroCount { parameter } => write!(f, "{parameter} must be at least 1"),
            Error::TooMany {
                parameter,
                count,
                max,
            } => write!(f, "{parameter}: {count} given, at most {max} supported"),
            Error::ChirpIntervalTooShort {
                chirp_duration_s,
                chirp_interval_s,
            } => write!(
                f,
                "chirp repetition interval {chirp_interval_s} s is shorter than the chirp duration {chirp_duration_s} s"
            ),
            Error::AdcWindowBeyondRamp {
                last_sample_s,
                chirp_duration_s,
            } => write!(
                f,
                "the last ADC sample at {last_sample_s} s after ramp start lies beyond the ramp end at {chirp_duration_s} s"
            ),
            Error::FramePeriodTooShort {
                frame_period_s,
                chirp_train_s,
            } => write!(
                f,
                "frame period {frame_period_s} s is shorter than the chirp train {chirp_train_s} s"
            ),
            Error::ChirpsNotDivisible {
                chirps,
                transmitters,
            } => write!(
                f,
                "{chirps} chirps per frame is not a multiple of the {transmitters} transmitters"
            ),
            Error::NotPowerOfTwo { parameter, value } => {
                write!(f, "{parameter} = {value} must be a power of two")
            }
            Error::NotUnitVector { parameter, norm } => {
                write!(f, "{parameter} must be a unit vector, its norm is {norm}")
            }
            Error::BufferSize {
                parameter,
                expected,
                actual,
            } => write!(
                f,
                "{parameter} holds {actual} elements, {expected} are required"
            ),
            Error::BeatFrequencyOutOfBand {
                path,
                beat_frequency_hz,
                sample_rate_hz,
            } => write!(
                f,
                "path {path} has a beat frequency of {beat_frequency_hz} Hz, outside the ADC band [0, {sample_rate_hz}) Hz"
            ),
            Error::SizeOverflow { parameter } => {
                write!(f, "the size of the {parameter} overflows usize")
            }
            Error::Inconsistent { what } => write!(f, "inconsistent input: {what}"),
            Error::NotPositiveDefinite { parameter, pivot } => write!(
                f,
                "{parameter} is not positive definite (pivot {pivot}); add diagonal loading"
            ),
            Error::NotConverged { what, iterations } => {
                write!(f, "{what} did not converge in {iterations} iterations")
            }
            Error::Kernel(e) => write!(f, "kernel: {e}"),
        }
    }
}

impl core::error::Error for Error {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Error::Kernel(e) => Some(e),
            _ => None,
        }
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(parameter: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NotFinite { parameter })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(parameter: &'static str, value: f64) -> Result<f64, Error> {
    finite(parameter, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NotPositive { parameter, value })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(parameter: &'static str, value: f64) -> Result<f64, Error> {
    finite(parameter, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::Negative { parameter, value })
    }
}

/// Checks that a count is at least one.
pub(crate) fn nonzero(parameter: &'static str, value: usize) -> Result<usize, Error> {
    if value == 0 {
        Err(Error::ZeroCount { parameter })
    } else {
        Ok(value)
    }
}

/// The product of `factors`, or [`Error::SizeOverflow`] (`parameter`) if
/// it exceeds `usize::MAX`.
pub(crate) fn checked_size(parameter: &'static str, factors: &[usize]) -> Result<usize, Error> {
    factors
        .iter()
        .try_fold(1_usize, |acc, &f| acc.checked_mul(f))
        .ok_or(Error::SizeOverflow { parameter })
}

/// Checks that a buffer has the required length.
// Not yet called on this branch (the synthesizer lands separately).
pub(crate) fn buffer_len(
    parameter: &'static str,
    expected: usize,
    actual: usize,
) -> Result<(), Error> {
    if expected == actual {
        Ok(())
    } else {
        Err(Error::BufferSize {
            parameter,
            expected,
            actual,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers_reject_each_bad_class() {
        assert_eq!(
            finite("x", f64::NAN),
            Err(Error::NotFinite { parameter: "x" })
        );
        assert_eq!(
            finite("x", f64::INFINITY),
            Err(Error::NotFinite { parameter: "x" })
        );
        assert_eq!(
            positive("x", 0.0),
            Err(Error::NotPositive {
                parameter: "x",
                value: 0.0
            })
        );
        assert_eq!(
            non_negative("x", -1.0),
            Err(Error::Negative {
                parameter: "x",
                value: -1.0
            })
        );
        assert_eq!(nonzero("n", 0), Err(Error::ZeroCount { parameter: "n" }));
        assert!(buffer_len("b", 3, 4).is_err());
        assert_eq!(positive("x", 2.0), Ok(2.0));
    }

    #[cfg(feature = "std")]
    #[test]
    fn display_names_the_parameter() {
        extern crate std;
        use std::string::ToString;
        let e = Error::NotPositive {
            parameter: "sample_rate_hz",
            value: -1.0,
        };
        assert!(e.to_string().contains("sample_rate_hz"));
    }
}
