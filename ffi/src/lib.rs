//! # beatsim-ffi — the C ABI of beatsim
//!
//! A small, stable C surface over the `beatsim` core and the
//! `beatsim-kernels` kernels, for firmware test harnesses: a radar
//! configuration from a plain struct, monostatic far-field path records,
//! per-chirp streaming synthesis into a caller buffer, windows, FFTs, 1-D
//! and 2-D CFAR into caller arrays and seeded noise. It wraps the Rust
//! APIs and re-implements nothing. The header `include/beatsim.h` is
//! generated from this crate by cbindgen (`tests/header.rs` checks that
//! the checked-in copy is current).
//!
//! # Conventions
//! - Every function that can fail returns an `int32_t` status: 0
//!   (`BEATSIM_OK`) on success, negative `BEATSIM_ERR_*` codes on failure;
//!   [`beatsim_last_error_message`] gives the calling thread's last
//!   message, [`beatsim_status_message`] a static text per code.
//! - No panic crosses the boundary: every body runs under `catch_unwind`
//!   (a caught panic is `BEATSIM_ERR_INTERNAL`).
//! - Null pointers and zero or wrong lengths are errors, never undefined
//!   behaviour; on failure, out-handles are set to `NULL`.
//! - Complex buffers are interleaved floats `re, im, re, im, …`: a length
//!   `len` in complex samples means `2·len` floats.
//! - Units are SI (suffixes `_m`, `_mps`, `_hz`, `_s`, `_v`, `_v2`, `_w`,
//!   `_db`, `_k`, `_ohm`, `_rad`); the radar frame is x boresight, y left,
//!   z up; a range rate is negative for an approaching target.
//! - Handles (`BeatsimConfig`, `BeatsimStream`) are made by `*_new` and
//!   released by `*_free`; one handle must not be used from two threads at
//!   once, different handles may.
//! - NaN inputs are rejected with `BEATSIM_ERR_NOT_FINITE` (CFAR cells with
//!   `BEATSIM_ERR_INVALID_VALUE`, naming the first bad index).

#![deny(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod cfar;
pub mod config;
pub mod dsp;
pub mod path;
mod ptr;
pub mod status;
pub mod stream;

use core::ffi::c_char;

pub use cfar::*;
pub use config::*;
pub use dsp::*;
pub use path::*;
pub use status::*;
pub use stream::*;

/// Major version of this library (semantic versioning: the C ABI changes
/// incompatibly only with it, from 1.0 on).
pub const BEATSIM_VERSION_MAJOR: u32 = 0;
/// Minor version of this library.
pub const BEATSIM_VERSION_MINOR: u32 = 1;
/// Patch version of this library.
pub const BEATSIM_VERSION_PATCH: u32 = 0;

/// The library's version, `"MAJOR.MINOR.PATCH"`, as a static NUL-terminated
/// string (never null). Compare with the header's `BEATSIM_VERSION_*`
/// macros to check that header and library match.
#[unsafe(no_mangle)]
pub extern "C" fn beatsim_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// The library's major version (`BEATSIM_VERSION_MAJOR` of the header it
/// was built with).
#[unsafe(no_mangle)]
pub extern "C" fn beatsim_version_major() -> u32 {
    BEATSIM_VERSION_MAJOR
}

/// The library's minor version.
#[unsafe(no_mangle)]
pub extern "C" fn beatsim_version_minor() -> u32 {
    BEATSIM_VERSION_MINOR
}

/// The library's patch version.
#[unsafe(no_mangle)]
pub extern "C" fn beatsim_version_patch() -> u32 {
    BEATSIM_VERSION_PATCH
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn version_numbers_match_the_package() {
        // SAFETY: a static NUL-terminated string.
        let text = unsafe { core::ffi::CStr::from_ptr(beatsim_version()) };
        assert_eq!(text.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
        let parts = [
            beatsim_version_major(),
            beatsim_version_minor(),
            beatsim_version_patch(),
        ];
        let expected = [
            env!("CARGO_PKG_VERSION_MAJOR"),
            env!("CARGO_PKG_VERSION_MINOR"),
            env!("CARGO_PKG_VERSION_PATCH"),
        ]
        .map(|v| v.parse::<u32>().unwrap());
        assert_eq!(parts, expected);
    }
}
