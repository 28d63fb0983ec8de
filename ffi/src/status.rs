//! Status codes, the per-thread last-error message and the guard every
//! exported function runs its body in.
//!
//! Every function of the C ABI returns an `int32_t` status: [`BEATSIM_OK`]
//! (0) on success, [`BEATSIM_END_OF_FRAME`] (1, not an error) when a
//! stream has no chirp left, and a negative `BEATSIM_ERR_*` code on
//! failure. After a failure, [`beatsim_last_error_message`] gives the
//! message of the calling thread's last error (naming the offending
//! parameter); [`beatsim_status_message`] gives a static description of
//! any code.

use core::ffi::c_char;
use std::cell::RefCell;
use std::ffi::CString;
use std::panic::{AssertUnwindSafe, catch_unwind};

use beatsim::Error;
use beatsim_kernels::KernelError;

/// Success.
pub const BEATSIM_OK: i32 = 0;
/// Not an error: the stream has produced every chirp of its frame and wrote
/// nothing.
pub const BEATSIM_END_OF_FRAME: i32 = 1;
/// A required pointer argument is null.
pub const BEATSIM_ERR_NULL_POINTER: i32 = -1;
/// A floating-point argument is NaN or infinite.
pub const BEATSIM_ERR_NOT_FINITE: i32 = -2;
/// A value is outside its admissible range (non-positive where a positive
/// value is needed, negative, not a unit vector, not a power of two, an
/// unknown enumeration value, a probability outside (0, 1), ...).
pub const BEATSIM_ERR_INVALID_VALUE: i32 = -3;
/// A count or a length that must be at least 1 is zero.
pub const BEATSIM_ERR_ZERO_SIZE: i32 = -4;
/// A caller buffer has the wrong length (or is shorter than required).
pub const BEATSIM_ERR_BUFFER_SIZE: i32 = -5;
/// Parameters that are each valid disagree (chirp interval shorter than
/// the chirp, ADC window beyond the ramp, frame period shorter than the
/// chirp train, chirps not a multiple of the transmitters, a CFAR window
/// longer than the map, ...).
pub const BEATSIM_ERR_INCONSISTENT: i32 = -6;
/// More elements than a fixed capacity allows, or a size that overflows.
pub const BEATSIM_ERR_TOO_LARGE: i32 = -7;
/// A path's beat frequency leaves the ADC band `[0, fs)` (and the stream's
/// out-of-band policy is to reject it).
pub const BEATSIM_ERR_OUT_OF_BAND: i32 = -8;
/// A length this build cannot transform (FFT lengths: powers of two from 1
/// to 4096).
pub const BEATSIM_ERR_UNSUPPORTED: i32 = -9;
/// The call is not allowed in the object's current state (e.g. noise
/// enabled on a stream that has already produced chirps).
pub const BEATSIM_ERR_INVALID_STATE: i32 = -10;
/// An internal error (a caught panic): please report it.
pub const BEATSIM_ERR_INTERNAL: i32 = -11;

/// An error of the C ABI: its status code and message.
#[derive(Debug, Clone)]
pub(crate) struct FfiError {
    pub(crate) code: i32,
    pub(crate) message: String,
}

impl FfiError {
    pub(crate) fn new(code: i32, message: impl Into<String>) -> Self {
        FfiError {
            code,
            message: message.into(),
        }
    }

    /// A null `name` pointer.
    pub(crate) fn null(name: &str) -> Self {
        FfiError::new(
            BEATSIM_ERR_NULL_POINTER,
            format!("{name} is a null pointer"),
        )
    }
}

/// The status code of a core error.
fn core_code(e: &Error) -> i32 {
    match e {
        Error::NotFinite { .. } => BEATSIM_ERR_NOT_FINITE,
        Error::NotPositive { .. }
        | Error::Negative { .. }
        | Error::OutOfRange { .. }
        | Error::NotPowerOfTwo { .. }
        | Error::NotUnitVector { .. }
        | Error::NotPositiveDefinite { .. } => BEATSIM_ERR_INVALID_VALUE,
        Error::ZeroCount { .. } => BEATSIM_ERR_ZERO_SIZE,
        Error::TooMany { .. } | Error::SizeOverflow { .. } => BEATSIM_ERR_TOO_LARGE,
        Error::BufferSize { .. } => BEATSIM_ERR_BUFFER_SIZE,
        Error::ChirpIntervalTooShort { .. }
        | Error::AdcWindowBeyondRamp { .. }
        | Error::FramePeriodTooShort { .. }
        | Error::ChirpsNotDivisible { .. }
        | Error::Inconsistent { .. } => BEATSIM_ERR_INCONSISTENT,
        Error::BeatFrequencyOutOfBand { .. } => BEATSIM_ERR_OUT_OF_BAND,
        Error::Kernel(k) => kernel_code(k),
        _ => BEATSIM_ERR_INTERNAL,
    }
}

/// The status code of a kernel error.
fn kernel_code(e: &KernelError) -> i32 {
    match e {
        KernelError::NotFinite { .. } => BEATSIM_ERR_NOT_FINITE,
        KernelError::LengthMismatch { .. }
        | KernelError::TooShort { .. }
        | KernelError::BufferTooSmall { .. } => BEATSIM_ERR_BUFFER_SIZE,
        KernelError::ZeroLength { .. } => BEATSIM_ERR_ZERO_SIZE,
        KernelError::UnsupportedFftLength { .. } | KernelError::UnsupportedOrder { .. } => {
            BEATSIM_ERR_UNSUPPORTED
        }
        KernelError::OutOfDomain { .. }
        | KernelError::OutOfRange { .. }
        | KernelError::InvalidSample { .. } => BEATSIM_ERR_INVALID_VALUE,
        KernelError::WindowLargerThanMap { .. } | KernelError::NoTrainingCells => {
            BEATSIM_ERR_INCONSISTENT
        }
        _ => BEATSIM_ERR_INTERNAL,
    }
}

impl From<Error> for FfiError {
    fn from(e: Error) -> Self {
        FfiError::new(core_code(&e), e.to_string())
    }
}

impl From<KernelError> for FfiError {
    fn from(e: KernelError) -> Self {
        FfiError::new(kernel_code(&e), e.to_string())
    }
}

thread_local! {
    /// The calling thread's last error message (empty: none yet).
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(message: &str) {
    // An interior NUL cannot come from the messages built here; replace it
    // rather than lose the message.
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|m| *m.borrow_mut() = text);
}

/// Runs `body`, catching panics, and turns its result into a status code,
/// recording the message of a failure for [`beatsim_last_error_message`].
pub(crate) fn guard(body: impl FnOnce() -> Result<i32, FfiError>) -> i32 {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(code)) => code,
        Ok(Err(e)) => {
            set_last_error(&e.message);
            e.code
        }
        Err(_) => {
            set_last_error("internal error: a panic was caught at the C boundary");
            BEATSIM_ERR_INTERNAL
        }
    }
}

/// The message of the calling thread's last failed call (naming the
/// offending parameter and its value), or an empty string if no call on
/// this thread has failed yet. Successful calls do not clear it.
///
/// The pointer stays valid until the next failing call on the same thread;
/// copy the string to keep it. Never null. Thread-safe: each thread has its
/// own message.
#[unsafe(no_mangle)]
pub extern "C" fn beatsim_last_error_message() -> *const c_char {
    match catch_unwind(|| LAST_ERROR.with(|m| m.borrow().as_ptr())) {
        Ok(p) => p,
        Err(_) => c"internal error".as_ptr(),
    }
}

/// A static, NUL-terminated description of a status code (e.g.
/// `"null pointer"` for `BEATSIM_ERR_NULL_POINTER`); `"unknown status
/// code"` for a value that is none of the `BEATSIM_*` codes. Never null;
/// the string lives as long as the program.
#[unsafe(no_mangle)]
pub extern "C" fn beatsim_status_message(code: i32) -> *const c_char {
    let text = match code {
        BEATSIM_OK => c"ok",
        BEATSIM_END_OF_FRAME => c"end of frame: every chirp has been produced",
        BEATSIM_ERR_NULL_POINTER => c"null pointer",
        BEATSIM_ERR_NOT_FINITE => c"a value is NaN or infinite",
        BEATSIM_ERR_INVALID_VALUE => c"a value is outside its admissible range",
        BEATSIM_ERR_ZERO_SIZE => c"a count or length is zero",
        BEATSIM_ERR_BUFFER_SIZE => c"a buffer has the wrong length",
        BEATSIM_ERR_INCONSISTENT => c"parameters are inconsistent with each other",
        BEATSIM_ERR_TOO_LARGE => c"a count or size exceeds its capacity",
        BEATSIM_ERR_OUT_OF_BAND => c"a path's beat frequency is outside the ADC band",
        BEATSIM_ERR_UNSUPPORTED => c"a length this build does not support",
        BEATSIM_ERR_INVALID_STATE => c"not allowed in the object's current state",
        BEATSIM_ERR_INTERNAL => c"internal error",
        _ => c"unknown status code",
    };
    text.as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    fn text(p: *const c_char) -> String {
        // SAFETY: both functions return NUL-terminated strings.
        unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_owned()
    }

    #[test]
    fn every_code_has_its_own_message() {
        let codes =
            (BEATSIM_ERR_INTERNAL..=BEATSIM_END_OF_FRAME).map(|c| beatsim_status_message(c));
        let messages: Vec<String> = codes.map(text).collect();
        let mut unique = messages.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), messages.len());
        assert!(!messages.iter().any(|m| m == "unknown status code"));
        assert_eq!(text(beatsim_status_message(-1000)), "unknown status code");
    }

    #[test]
    fn guard_records_the_message_and_catches_panics() {
        let code = guard(|| Err(Error::NotFinite { parameter: "x_m" }.into()));
        assert_eq!(code, BEATSIM_ERR_NOT_FINITE);
        assert_eq!(text(beatsim_last_error_message()), "x_m is NaN or infinite");
        assert_eq!(guard(|| Ok(BEATSIM_OK)), BEATSIM_OK);
        // A success leaves the message.
        assert_eq!(text(beatsim_last_error_message()), "x_m is NaN or infinite");
        let code = guard(|| panic!("boom"));
        assert_eq!(code, BEATSIM_ERR_INTERNAL);
        assert!(text(beatsim_last_error_message()).contains("panic"));
    }

    #[test]
    fn messages_are_per_thread() {
        guard(|| Err(FfiError::null("here")));
        std::thread::spawn(|| {
            assert_eq!(text(beatsim_last_error_message()), "");
            guard(|| Err(FfiError::null("there")));
        })
        .join()
        .unwrap();
        assert_eq!(text(beatsim_last_error_message()), "here is a null pointer");
    }
}
