//! The kernels' error type.
//!
//! Kernels check the lengths of the slices they are given and return
//! [`KernelError`] instead of panicking; set-up constructors that take floats
//! check them for NaN and infinity.

use core::fmt;

/// What was wrong with the input of a kernel.
///
/// # Examples
/// ```
/// use beatsim_kernels::{KernelError, sincos_turns_slice};
///
/// let x = [0.0_f32; 4];
/// let (mut s, mut c) = ([0.0_f32; 4], [0.0_f32; 3]);
/// let err = sincos_turns_slice(&x, &mut s, &mut c).unwrap_err();
/// assert_eq!(err, KernelError::LengthMismatch { expected: 4, actual: 3 });
/// assert_eq!(err.to_string(), "slice length mismatch: expected 4 elements, got 3");
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelError {
    /// An output (or second input) slice does not have the length the first
    /// input slice prescribes.
    LengthMismatch {
        /// Required length (that of the leading input slice).
        expected: usize,
        /// Length of the offending slice.
        actual: usize,
    },
    /// A set-up parameter is NaN or infinite.
    NotFinite {
        /// Name of the parameter.
        parameter: &'static str,
    },
    /// A correction order outside `1..=max`.
    UnsupportedOrder {
        /// The order asked for.
        order: usize,
        /// The highest order supported.
        max: usize,
    },
}

impl fmt::Display for KernelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KernelError::LengthMismatch { expected, actual } => write!(
                f,
                "slice length mismatch: expected {expected} elements, got {actual}"
            ),
            KernelError::NotFinite { parameter } => {
                write!(f, "parameter `{parameter}` is NaN or infinite")
            }
            KernelError::UnsupportedOrder { order, max } => {
                write!(f, "correction order {order} is not in 1..={max}")
            }
        }
    }
}

impl core::error::Error for KernelError {}

/// `Ok(())` if `actual == expected`, the mismatch error otherwise.
pub(crate) fn check_len(expected: usize, actual: usize) -> Result<(), KernelError> {
    if expected == actual {
        Ok(())
    } else {
        Err(KernelError::LengthMismatch { expected, actual })
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    #[test]
    fn display_names_the_parameter() {
        let e = KernelError::NotFinite {
            parameter: "rate_turns_per_sample",
        };
        assert_eq!(
            e.to_string(),
            "parameter `rate_turns_per_sample` is NaN or infinite"
        );
    }

    #[test]
    fn check_len_reports_both_lengths() {
        assert_eq!(check_len(3, 3), Ok(()));
        assert_eq!(
            check_len(3, 5),
            Err(KernelError::LengthMismatch {
                expected: 3,
                actual: 5
            })
        );
    }
}
