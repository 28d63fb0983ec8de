//! The f32 synthesizer: the same beat-signal model as
//! [`reference`](crate::reference), evaluated through the
//! `beatsim-kernels` quadratic-phase tone kernel.
//!
//! Along one chirp's fast-time samples `k` the exact phase of a path through
//! one Tx–Rx pair is a quadratic polynomial, `ψ(k) = p₀ + p₁k + p₂k²`
//! (turns): the delay is linear in time, so every term of
//! `f τ + μ t̃ τ − ½ μ τ²` is at most quadratic in `t̃ = t_adc + k/fs`. The
//! coefficients are formed in f64 per row and path (set-up work, outside the
//! inner loop), reduced modulo one turn into 64-bit fixed point, and the
//! kernel runs an exact integer phase recurrence with an f32 sin/cos. So the
//! synthesizer keeps every effect of the exact model, and its error against
//! the f64 reference is that of the kernel: f32 rounding of the output, not
//! of the phase (a 77 GHz carrier over 250 m is ~1.3·10⁵ turns, which f32
//! could not hold to better than 0.01 turn).
//!
//! Work is done row by row (one chirp, one raw channel) with the paths in
//! fixed-size chunks on the stack: no allocation.

use beatsim_kernels::{QuadraticTone, accumulate_tones};
use num_complex::{Complex, Complex32};

use crate::config::RadarConfig;
use crate::effects::Effects;
use crate::error::{Error, buffer_len};
use crate::mimo::MimoScheme;
use crate::path::Path;
use crate::reference::{
    PairDelays, SynthesisOptions, SynthesisReport, chirp_times, is_kept, screen_paths,
};

/// Paths processed together (kept on the stack).
const PATH_CHUNK: usize = 16;
/// Tones handed to the kernel per call.
const TONE_CHUNK: usize = 32;

/// Quadratic phase coefficients `(p₀, p₁, p₂)` in turns, per sample and per
/// sample², of one path through Tx `tx` with pair offset
/// `half_path_offset_m`, for a chirp starting at `chirp_start_s` (block start
/// `block_start_s`, used when TDM slot timing is off). Equal, sample for
/// sample, to [`beat_phase_turns`](crate::reference::beat_phase_turns) up to
/// f64 rounding.
#[allow(clippy::too_many_arguments)]
pub fn quadratic_phase_turns(
    config: &RadarConfig,
    effects: Effects,
    path: &Path,
    tx: usize,
    half_path_offset_m: f64,
    chirp_start_s: f64,
    block_start_s: f64,
) -> (f64, f64, f64) {
    let d = PairDelays::new(
        config,
        effects,
        path,
        tx,
        half_path_offset_m,
        chirp_start_s,
        block_start_s,
    );
    let w = config.waveform();
    let mu = w.slope_hz_per_s();
    let (f, tau0, beta0, g) = (d.carrier_hz, d.tau_carrier_s, d.tau_beat_s, d.delay_rate);
    let rvp = if d.residual_video_phase { 1.0 } else { 0.0 };
    // ψ(t̃) = A0 + A1 t̃ + A2 t̃².
    let a0 = f * tau0 - rvp * 0.5 * mu * beta0 * beta0;
    let a1 = f * g + mu * beta0 - rvp * mu * beta0 * g;
    let a2 = mu * g - rvp * 0.5 * mu * g * g;
    let (ta, ts) = (w.adc_start_delay_s(), w.sample_interval_s());
    // The carrier part f·τ₀ is ~10⁵ turns; reduce it before adding the rest.
    let carrier = f * tau0;
    let p0 = (carrier - libm::round(carrier)) + (a0 - carrier) + a1 * ta + a2 * ta * ta;
    let p1 = (a1 + 2.0 * a2 * ta) * ts;
    let p2 = a2 * ts * ts;
    (p0, p1, p2)
}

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
            add_paths(config, effects, &chunk, out);
            count = 0;
        }
    }
    add_paths(config, effects, &chunk[..count], out);
    Ok(SynthesisReport {
        effects,
        error_bound_rad,
        skipped_paths,
    })
}

/// Adds the contribution of `paths` (all kept) to every row of the raw cube.
fn add_paths(config: &RadarConfig, effects: Effects, paths: &[Path], out: &mut [Complex32]) {
    if paths.is_empty() {
        return;
    }
    let shape = config.raw_shape();
    let array = config.array();
    let (num_tx, num_rx) = (array.num_tx(), array.num_rx());
    let scheme = config.mimo();
    let gain = config.front_end().rx_voltage_gain();
    let mut tones =
        [QuadraticTone::from_turns(0.0, 0.0, 0.0, Complex32::new(0.0, 0.0)); TONE_CHUNK];
    for (chirp, chirp_data) in out
        .chunks_exact_mut(shape.channels * shape.samples)
        .enumerate()
    {
        let (start, block) = chirp_times(config, chirp);
        for (channel, row) in chirp_data.chunks_exact_mut(shape.samples).enumerate() {
            // The transmitters feeding this row and the receiver it belongs to.
            let (txs, rx) = match scheme {
                MimoScheme::Fdm { .. } => {
                    (channel / num_rx..channel / num_rx + 1, channel % num_rx)
                }
                _ => (0..num_tx, channel),
            };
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
                    tones[count] = QuadraticTone::from_turns(
                        p0,
                        p1,
                        p2,
                        Complex32::new(a.re as f32, a.im as f32),
                    );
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::beat_phase_turns;

    #[test]
    fn quadratic_coefficients_reproduce_the_reference_phase() {
        let w = crate::Waveform::new(crate::WaveformSpec::s2_table_2_1()).unwrap();
        let a = crate::AntennaArray::ula(2, 2, w.wavelength_m()).unwrap();
        let fe = crate::FrontEnd::new(crate::FrontEndSpec::default()).unwrap();
        let cfg = RadarConfig::new(w, a, MimoScheme::Tdm, fe).unwrap();
        let u = crate::Vec3::from_az_el(0.4, 0.1);
        let p = Path::far_field(17.3, -4.2, Complex::new(1.0, 0.0), u).unwrap();
        for effects in [Effects::ALL, Effects::NONE] {
            let delta = p.half_path_offset_m(cfg.array(), 1, 1);
            let (start, block) = chirp_times(&cfg, 31);
            let (p0, p1, p2) = quadratic_phase_turns(&cfg, effects, &p, 1, delta, start, block);
            for k in [0usize, 1, 100, 255] {
                let poly = p0 + p1 * k as f64 + p2 * (k * k) as f64;
                let direct = beat_phase_turns(
                    &cfg,
                    effects,
                    &p,
                    1,
                    delta,
                    start,
                    block,
                    w.sample_time_s(k),
                );
                let d = poly - direct;
                // Same phase modulo whole turns, to f64 rounding of ~10⁵-turn terms.
                assert!((d - libm::round(d)).abs() < 1e-9, "{effects:?} k={k}: {d}");
            }
        }
    }
}
