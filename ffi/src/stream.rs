//! The streaming synthesizer: an opaque [`BeatsimStream`] handle over the
//! core's [`ChirpStream`], owning its configuration and paths, producing
//! one chirp per call into a caller buffer of interleaved floats.

use core::ptr::NonNull;

use beatsim::synth::stream::ChirpStream;
use beatsim::{OutOfBand, Path, RadarConfig, SynthesisOptions};

use crate::config::BeatsimConfig;
use crate::path::BeatsimPath;
use crate::ptr::{complex_mut, get, non_null, put, slice};
use crate::status::{
    BEATSIM_END_OF_FRAME, BEATSIM_ERR_INTERNAL, BEATSIM_ERR_INVALID_STATE,
    BEATSIM_ERR_INVALID_VALUE, BEATSIM_OK, FfiError, guard,
};

/// Out-of-band policy: a path whose beat frequency leaves the ADC band
/// `[0, fs)` is an error (`BEATSIM_ERR_OUT_OF_BAND`).
pub const BEATSIM_OUT_OF_BAND_REJECT: i32 = 0;
/// Out-of-band policy: such a path is left out (an ideal anti-aliasing
/// filter); the report counts it.
pub const BEATSIM_OUT_OF_BAND_SKIP: i32 = 1;
/// Out-of-band policy: such a path is synthesized and aliases.
pub const BEATSIM_OUT_OF_BAND_ALIAS: i32 = 2;

/// A frame being synthesized chirp by chirp (opaque). Made by
/// [`beatsim_stream_new`], released by [`beatsim_stream_free`].
pub struct BeatsimStream {
    /// Borrows `*config` and `*paths`; dropped before them.
    stream: Option<ChirpStream<'static>>,
    config: NonNull<RadarConfig>,
    paths: NonNull<[Path]>,
    chirps: usize,
}

impl BeatsimStream {
    fn new(
        config: RadarConfig,
        paths: Vec<Path>,
        options: SynthesisOptions,
    ) -> Result<Self, FfiError> {
        let chirps = config.raw_shape().chirps;
        let config = NonNull::from(Box::leak(Box::new(config)));
        let paths = NonNull::from(Box::leak(paths.into_boxed_slice()));
        let mut handle = BeatsimStream {
            stream: None,
            config,
            paths,
            chirps,
        };
        // SAFETY: both allocations live, unmoved and never mutated, until
        // `Drop` frees them after dropping the stream that borrows them.
        let (c, p) = unsafe { (config.as_ref(), paths.as_ref()) };
        handle.stream = Some(ChirpStream::new(c, p, options)?);
        Ok(handle)
    }

    fn stream(&mut self) -> Result<&mut ChirpStream<'static>, FfiError> {
        self.stream
            .as_mut()
            .ok_or_else(|| FfiError::new(BEATSIM_ERR_INTERNAL, "stream is missing"))
    }
}

impl Drop for BeatsimStream {
    fn drop(&mut self) {
        self.stream = None;
        // SAFETY: made by Box::leak in `new`, freed once, no borrow left.
        unsafe {
            drop(Box::from_raw(self.config.as_ptr()));
            drop(Box::from_raw(self.paths.as_ptr()));
        }
    }
}

/// What the stream's model neglects and leaves out.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeatsimStreamReport {
    /// Bound on the phase error of the effects not modelled, rad (also the
    /// relative error bound per path); 0 here: every effect is modelled.
    pub error_bound_rad: f64,
    /// Paths left out by `BEATSIM_OUT_OF_BAND_SKIP`.
    pub skipped_paths: usize,
}

/// Validates `num_paths` paths and makes a stream of one frame of `config`
/// in `*out` (`NULL` on failure). Every effect the core models is on (the
/// exact model); `out_of_band` is one of the `BEATSIM_OUT_OF_BAND_*`
/// policies. The stream copies the configuration and the paths: both may
/// be released right after the call. Release the stream with
/// `beatsim_stream_free`.
///
/// A streamed frame is bit-identical to the core's frame synthesizer
/// (`beatsim::synth::synthesize_raw_f32`) on the same input.
///
/// `paths` may be `NULL` when `num_paths` is 0 (a frame of noise only).
///
/// Returns `BEATSIM_OK`; `BEATSIM_ERR_NULL_POINTER`;
/// `BEATSIM_ERR_NOT_FINITE` or `BEATSIM_ERR_INVALID_VALUE` for a bad path
/// field (negative range, ...) or policy; `BEATSIM_ERR_OUT_OF_BAND` for a
/// path outside the ADC band under `BEATSIM_OUT_OF_BAND_REJECT`.
///
/// # Safety
/// A non-null `config` must be a live handle; a non-null `paths` must point
/// to `num_paths` initialised records; a non-null `out` must be valid for
/// writing one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_stream_new(
    config: *const BeatsimConfig,
    paths: *const BeatsimPath,
    num_paths: usize,
    out_of_band: i32,
    out: *mut *mut BeatsimStream,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, core::ptr::null_mut()) };
        // SAFETY: the caller's contract.
        let config = unsafe { get("config", config) }?;
        let records: &[BeatsimPath] = if num_paths == 0 {
            &[]
        } else {
            // SAFETY: the caller's contract.
            unsafe { slice("paths", paths, num_paths) }?
        };
        let policy = match out_of_band {
            BEATSIM_OUT_OF_BAND_REJECT => OutOfBand::Reject,
            BEATSIM_OUT_OF_BAND_SKIP => OutOfBand::Skip,
            BEATSIM_OUT_OF_BAND_ALIAS => OutOfBand::Alias,
            other => {
                return Err(FfiError::new(
                    BEATSIM_ERR_INVALID_VALUE,
                    format!("out_of_band = {other} is none of the BEATSIM_OUT_OF_BAND_* policies"),
                ));
            }
        };
        let paths = records
            .iter()
            .enumerate()
            .map(|(i, p)| p.to_path(i))
            .collect::<Result<Vec<Path>, FfiError>>()?;
        let options = SynthesisOptions::default().with_out_of_band(policy);
        let handle = BeatsimStream::new(config.config.clone(), paths, options)?;
        // SAFETY: as above.
        unsafe { put(out, Box::into_raw(Box::new(handle))) };
        Ok(BEATSIM_OK)
    })
}

/// Releases a stream made by `beatsim_stream_new`; `NULL` is a no-op.
///
/// # Safety
/// `stream` must be `NULL` or a live handle from `beatsim_stream_new`; it
/// must not be used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_stream_free(stream: *mut BeatsimStream) {
    if !stream.is_null() {
        // SAFETY: the caller's contract: a live handle from Box::into_raw.
        let handle = unsafe { Box::from_raw(stream) };
        let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| drop(handle)));
    }
}

/// Adds the front end's thermal noise, `CN(0, noise_variance_v2)` per
/// sample (see `BeatsimFigures`), to every chirp from now on, drawn from
/// the core's generator for `seed` and frame index `frame`: the same
/// samples as the core's frame noise for that seed and frame, whatever the
/// chirp split. Call it before the first chirp.
///
/// Returns `BEATSIM_OK`, `BEATSIM_ERR_NULL_POINTER`, or
/// `BEATSIM_ERR_INVALID_STATE` once a chirp has been produced.
///
/// # Safety
/// A non-null `stream` must be a live handle not used concurrently.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_stream_enable_noise(
    stream: *mut BeatsimStream,
    seed: u64,
    frame: u64,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract.
        let handle = unsafe { stream.as_mut() }.ok_or_else(|| FfiError::null("stream"))?;
        let chirps = handle.chirps;
        if handle.stream()?.remaining() != chirps {
            return Err(FfiError::new(
                BEATSIM_ERR_INVALID_STATE,
                "noise must be enabled before the first chirp",
            ));
        }
        let inner = handle.stream.take();
        handle.stream = inner.map(|s| s.with_noise(seed, frame));
        Ok(BEATSIM_OK)
    })
}

/// Writes the number of complex samples of one chirp, raw channels ×
/// samples per chirp, into `*out` (the `chirp_len` of `BeatsimFigures`).
///
/// Returns `BEATSIM_OK` or `BEATSIM_ERR_NULL_POINTER`.
///
/// # Safety
/// A non-null `stream` must be a live handle; a non-null `out` must be
/// valid for writing one `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_stream_chirp_len(
    stream: *const BeatsimStream,
    out: *mut usize,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: the caller's contract.
        let handle = unsafe { get("stream", stream) }?;
        let len = handle.stream.as_ref().map_or(0, |s| s.chirp_len());
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, len) };
        Ok(BEATSIM_OK)
    })
}

/// Writes the number of chirps not yet produced into `*out`.
///
/// Returns `BEATSIM_OK` or `BEATSIM_ERR_NULL_POINTER`.
///
/// # Safety
/// As `beatsim_stream_chirp_len`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_stream_remaining(
    stream: *const BeatsimStream,
    out: *mut usize,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: the caller's contract.
        let handle = unsafe { get("stream", stream) }?;
        let left = handle.stream.as_ref().map_or(0, |s| s.remaining());
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, left) };
        Ok(BEATSIM_OK)
    })
}

/// Writes the stream's report (model error bound, skipped paths) into
/// `*out`.
///
/// Returns `BEATSIM_OK` or `BEATSIM_ERR_NULL_POINTER`.
///
/// # Safety
/// A non-null `stream` must be a live handle; a non-null `out` must be
/// valid for writing one `BeatsimStreamReport`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_stream_report(
    stream: *const BeatsimStream,
    out: *mut BeatsimStreamReport,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: the caller's contract.
        let handle = unsafe { get("stream", stream) }?;
        let report = handle
            .stream
            .as_ref()
            .ok_or_else(|| FfiError::new(BEATSIM_ERR_INTERNAL, "stream is missing"))?
            .report();
        // SAFETY: checked non-null; the caller's contract.
        unsafe {
            put(
                out,
                BeatsimStreamReport {
                    error_bound_rad: report.error_bound_rad,
                    skipped_paths: report.skipped_paths,
                },
            )
        };
        Ok(BEATSIM_OK)
    })
}

/// Synthesizes the next chirp into `out`: `out_len` complex samples as
/// `2·out_len` interleaved floats (re, im), V (after receiver gain), raw
/// channel-major: sample `s` of raw channel `c` at complex index
/// `c·samples_per_chirp + s` (floats `2i`, `2i + 1`). The buffer is
/// overwritten, not added to. Writes the chirp's index (0-based) into
/// `*chirp` unless `chirp` is `NULL`.
///
/// Returns `BEATSIM_OK`; `BEATSIM_END_OF_FRAME` (1) after the last chirp,
/// writing nothing; `BEATSIM_ERR_NULL_POINTER`; `BEATSIM_ERR_ZERO_SIZE`
/// or `BEATSIM_ERR_BUFFER_SIZE` unless `out_len` is the stream's chirp
/// length (`beatsim_stream_chirp_len`).
///
/// # Safety
/// A non-null `stream` must be a live handle not used concurrently; a
/// non-null `out` must be valid for writing `2·out_len` floats; a non-null
/// `chirp` for writing one `uint32_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_stream_next_chirp(
    stream: *mut BeatsimStream,
    out: *mut f32,
    out_len: usize,
    chirp: *mut u32,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract.
        let handle = unsafe { stream.as_mut() }.ok_or_else(|| FfiError::null("stream"))?;
        // SAFETY: the caller's contract.
        let buffer = unsafe { complex_mut("out", out, out_len) }?;
        match handle.stream()?.next_chirp(buffer)? {
            Some(index) => {
                if !chirp.is_null() {
                    // SAFETY: non-null; the caller's contract. Chirp counts
                    // come from a u32 field of the spec.
                    unsafe { put(chirp, index as u32) };
                }
                Ok(BEATSIM_OK)
            }
            None => Ok(BEATSIM_END_OF_FRAME),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::BeatsimRadarSpec;
    use crate::status::{
        BEATSIM_ERR_BUFFER_SIZE, BEATSIM_ERR_NULL_POINTER, BEATSIM_ERR_OUT_OF_BAND,
    };
    use beatsim::Complex32;

    fn config() -> BeatsimConfig {
        BeatsimConfig {
            config: BeatsimRadarSpec::s2_table_2_1().to_config().unwrap(),
        }
    }

    fn path(range_m: f64) -> BeatsimPath {
        BeatsimPath {
            range_m,
            range_rate_mps: 0.3,
            amplitude_re_v: 1e-3,
            amplitude_im_v: -2e-4,
            azimuth_rad: 0.2,
            elevation_rad: 0.0,
        }
    }

    fn new_stream(cfg: &BeatsimConfig, paths: &[BeatsimPath]) -> (i32, *mut BeatsimStream) {
        let mut s = core::ptr::null_mut();
        // SAFETY: valid pointers.
        let code = unsafe {
            beatsim_stream_new(
                cfg,
                paths.as_ptr(),
                paths.len(),
                BEATSIM_OUT_OF_BAND_REJECT,
                &mut s,
            )
        };
        (code, s)
    }

    #[test]
    fn streamed_frame_equals_the_core_stream_with_noise() {
        let cfg = config();
        let paths = [path(1.5), path(4.2)];
        let (code, s) = new_stream(&cfg, &paths);
        assert_eq!(code, BEATSIM_OK);
        // SAFETY: a live handle.
        assert_eq!(unsafe { beatsim_stream_enable_noise(s, 7, 3) }, BEATSIM_OK);
        let core_paths: Vec<Path> = paths.iter().map(|p| p.to_path(0).unwrap()).collect();
        let mut reference = ChirpStream::new(&cfg.config, &core_paths, SynthesisOptions::default())
            .unwrap()
            .with_noise(7, 3);
        let mut ours = vec![0.0_f32; 512];
        let mut theirs = vec![Complex32::new(0.0, 0.0); 256];
        for expected in 0..32 {
            let mut index = u32::MAX;
            // SAFETY: a live handle and buffers of the stated lengths.
            let code = unsafe { beatsim_stream_next_chirp(s, ours.as_mut_ptr(), 256, &mut index) };
            assert_eq!((code, index), (BEATSIM_OK, expected));
            reference.next_chirp(&mut theirs).unwrap();
            for (i, z) in theirs.iter().enumerate() {
                assert_eq!((ours[2 * i], ours[2 * i + 1]), (z.re, z.im));
            }
            if expected == 0 {
                // SAFETY: a live handle.
                assert_eq!(
                    unsafe { beatsim_stream_enable_noise(s, 1, 1) },
                    BEATSIM_ERR_INVALID_STATE
                );
            }
        }
        // SAFETY: as above.
        let code =
            unsafe { beatsim_stream_next_chirp(s, ours.as_mut_ptr(), 256, core::ptr::null_mut()) };
        assert_eq!(code, BEATSIM_END_OF_FRAME);
        // SAFETY: freed once.
        unsafe { beatsim_stream_free(s) };
    }

    #[test]
    fn bad_buffers_and_paths_are_errors() {
        let cfg = config();
        let (code, s) = new_stream(&cfg, &[path(1.0)]);
        assert_eq!(code, BEATSIM_OK);
        let mut buf = vec![0.0_f32; 512];
        // SAFETY: the lengths passed are at most the buffer's.
        unsafe {
            assert_eq!(
                beatsim_stream_next_chirp(s, buf.as_mut_ptr(), 255, core::ptr::null_mut()),
                BEATSIM_ERR_BUFFER_SIZE
            );
            assert_eq!(
                beatsim_stream_next_chirp(s, core::ptr::null_mut(), 256, core::ptr::null_mut()),
                BEATSIM_ERR_NULL_POINTER
            );
            assert_eq!(
                beatsim_stream_next_chirp(
                    core::ptr::null_mut(),
                    buf.as_mut_ptr(),
                    256,
                    core::ptr::null_mut()
                ),
                BEATSIM_ERR_NULL_POINTER
            );
            beatsim_stream_free(s);
        }
        // 19.2 m is the edge of the band: 30 m is out of it.
        let (code, s) = new_stream(&cfg, &[path(1.0), path(30.0)]);
        assert_eq!((code, s.is_null()), (BEATSIM_ERR_OUT_OF_BAND, true));
        let mut s = core::ptr::null_mut();
        // SAFETY: valid pointers; a null path array with zero paths.
        let code = unsafe {
            beatsim_stream_new(&cfg, core::ptr::null(), 0, BEATSIM_OUT_OF_BAND_SKIP, &mut s)
        };
        assert_eq!(code, BEATSIM_OK);
        // SAFETY: freed once.
        unsafe { beatsim_stream_free(s) };
        // SAFETY: a null path array with a non-zero count is checked.
        let code = unsafe {
            beatsim_stream_new(&cfg, core::ptr::null(), 2, BEATSIM_OUT_OF_BAND_SKIP, &mut s)
        };
        assert_eq!(code, BEATSIM_ERR_NULL_POINTER);
    }
}
