//! File formats, written by hand: numpy `.npy` (complex64), the TI DCA1000
//! capture layout (`adc.bin`), CSV and JSON.

pub mod adc;
pub mod csv;
pub mod npy;
pub mod staged;

use std::path::Path;

use crate::error::CliError;

/// Writes `bytes` to `path`, mapping failures to [`CliError::Io`].
///
/// # Errors
/// [`CliError::Io`] when the file cannot be written.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    std::fs::write(path, bytes).map_err(|e| CliError::io(path, e))
}

/// Pretty JSON with a trailing newline.
///
/// # Errors
/// [`CliError::Run`] if serialization fails (not expected).
pub fn json_bytes<T: serde::Serialize>(value: &T) -> Result<Vec<u8>, CliError> {
    let mut v = serde_json::to_vec_pretty(value).map_err(|e| CliError::run("JSON", e))?;
    v.push(b'\n');
    Ok(v)
}
