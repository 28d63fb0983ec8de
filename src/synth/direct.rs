//! The direct method: every path of every row through the kernels'
//! quadratic-phase tone recurrence (exact 64-bit fixed-point phase, f32
//! sin/cos and multiply-add). It keeps every effect of the exact model; its
//! error against the f64 reference is the kernel's f32 rounding, not the
//! phase's (a 77 GHz carrier over 250 m is ~1.3·10⁵ turns, which f32 could
//! not hold to better than 0.01 turn).
//!
//! Work is done row by row (one chirp, one raw channel) with the paths in
//! fixed-size chunks on the stack: no allocation.

use beatsim_kernels::{QuadraticTone, accumulate_tones};
use num_complex::{Complex, Complex32};

use super::{quadratic_phase_turns, rescale, row_sources, scaled_gain};
use crate::config::RadarConfig;
use crate::effects::Effects;
use crate::error::{Error, buffer_len};
use crate::path::Path;
use crate::reference::{SynthesisOptions, SynthesisReport, chirp_times, is_kept, screen_paths};

/// Paths processed together (kept on the stack).
pub(crate) const PATH_CHUNK: usize = 16;
/// Tones handed to the kernel per call.
const TONE_CHUNK: usize = 32;

/// Synthesizes the raw cube `[chirp][raw channel][sample]` in f32,
/// overwriting `out`; same model, options and report as
/// [`reference::synthesize_raw`](crate::reference::synthesize_raw).
///
/// # Errors
/// [`Error::BufferSize`] when `out` does not match the raw shape; as
/// [`Path::validate`]; [`Error::BeatFrequencyOutOfBand`] under
/// [`OutOfBand::Reject`](crate::reference::OutOfBand::Reject); as
/// [`Fidelity::resolve`](crate::effects::Fidelity::resolve).
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, Complex, FrontEnd, FrontEndSpec, MimoScheme, Path, RadarConfig, Vec3, Waveform, WaveformSpec};
/// use beatsim::reference::SynthesisOptions;
/// use beatsim::synth::synthesize_raw_f32;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let cfg = RadarConfig::new(w, AntennaArray::siso(), MimoScheme::Tdm,
///     FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
/// let p = Path::far_field(3.0, 0.5, Complex::new(1e-3, 0.0), Vec3::X).unwrap();
/// let mut cube = vec![num_complex::Complex32::new(0.0, 0.0); cfg.raw_shape().len()];
/// synthesize_raw_f32(&cfg, &[p], SynthesisOptions::default(), &mut cube).unwrap();
/// assert!((cube[0].norm() - 1e-3).abs() < 1e-9);
/// ```
pub fn synthesize_raw_f32(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
    out: &mut [Complex32],
) -> Result<SynthesisReport, Error> {
    let shape = config.raw_shape();
    buffer_len("raw cube", shape.len(), out.len())?;
    let (effects, error_bound_rad) = options.fidelity.resolve(config, paths)?;
    screen_paths(config, paths, options.out_of_band)?;
    let policy = options.out_of_band;
    let (gain, multiplier) = scaled_gain(config, paths);
    out.fill(Complex32::new(0.0, 0.0));
    // Paths are taken in chunks; each chunk is added to every row.
    let mut chunk = [Path {
        range_m: 0.0,
        range_rate_mps: 0.0,
        amplitude_v: Complex::new(0.0, 0.0),
        direction: crate::geometry::Vec3::X,
        geometry: crate::path::PathGeometry::FarField,
    }; PATH_CHUNK];
    let mut count = 0;
    let mut skipped_paths = 0;
    for path in paths {
        if !is_kept(config, path, policy) {
            skipped_paths += 1;
            continue;
        }
        chunk[count] = *path;
        count += 1;
        if count == PATH_CHUNK {
            add_paths(config, effects, gain, &chunk, out);
            count = 0;
        }
    }
    add_paths(config, effects, gain, &chunk[..count], out);
    rescale(out, multiplier);
    Ok(SynthesisReport {
        effects,
        error_bound_rad,
        skipped_paths,
    })
}

/// Adds the contribution of `paths` (all kept) to every row of the raw cube.
fn add_paths(
    config: &RadarConfig,
    effects: Effects,
    gain: f64,
    paths: &[Path],
    out: &mut [Complex32],
) {
    if paths.is_empty() {
        return;
    }
    let shape = config.raw_shape();
    for (chirp, chirp_data) in out
        .chunks_exact_mut(shape.channels * shape.samples)
        .enumerate()
    {
        add_chirp(config, effects, gain, paths, chirp, chirp_data);
    }
}

/// Adds the contribution of `paths` (all kept) to the rows of one chirp,
/// `out` = raw channels × samples. Shared by the frame and streaming APIs,
/// so both add the same terms in the same order.
pub(crate) fn add_chirp(
    config: &RadarConfig,
    effects: Effects,
    gain: f64,
    paths: &[Path],
    chirp: usize,
    out: &mut [Complex32],
) {
    let shape = config.raw_shape();
    let array = config.array();
    let num_tx = array.num_tx();
    let scheme = config.mimo();
    let mut tones =
        [QuadraticTone::from_turns(0.0, 0.0, 0.0, Complex32::new(0.0, 0.0)); TONE_CHUNK];
    let (start, block) = chirp_times(config, chirp);
    for (channel, row) in out.chunks_exact_mut(shape.samples).enumerate() {
        // The transmitters feeding this row and the receiver it belongs to.
        let (txs, rx) = row_sources(config, channel);
        let mut count = 0;
        for path in paths {
            for m in txs.clone() {
                let code = scheme.code(m, chirp, num_tx);
                if code == Complex::new(0.0, 0.0) {
                    continue;
                }
                let delta = path.half_path_offset_m(array, m, rx);
                let (p0, p1, p2) =
                    quadratic_phase_turns(config, effects, path, m, delta, start, block);
                let a = path.amplitude_v * code * gain;
                tones[count] =
                    QuadraticTone::from_turns(p0, p1, p2, Complex32::new(a.re as f32, a.im as f32));
                count += 1;
                if count == TONE_CHUNK {
                    accumulate_tones(&tones, row);
                    count = 0;
                }
            }
        }
        accumulate_tones(&tones[..count], row);
    }
}
