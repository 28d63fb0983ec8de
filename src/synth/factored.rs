//! The factored method: shared fast-time vectors per path and chirp, rows
//! as small complex matrix products.
//!
//! # Decomposition
//! For path `p`, chirp `l` and pair (Tx `m`, Rx `n`), the row phase is
//! `ψ(k) = p₀ + p₁k + p₂k²` ([`quadratic_phase_turns`]) with
//! - `p₂` the same for every row of the path (the coupling curvature),
//! - `p₁ = p₁ᴳ(l) + ε_mn`: `p₁ᴳ(l)` is the rate at the reference carrier and
//!   zero pair offset, **exactly linear** in the chirp time (range
//!   migration), and `ε_mn = [(f_m − f₀)·2v/c + μ(1 − [rvp]·2v/c)·2δ_b/c]·Ts`
//!   the per-pair offset (FDM carrier, aperture delay), independent of `l`,
//! - `p₀` a per-row constant.
//!
//! So row `(l, n)` receives `Σ_p Σ_m c_pmn · gᵖ_l[k] · e^{j2πε_pmn k}` with
//! the shared vector `gᵖ_l[k] = e^{j2π(p₁ᴳ(l)k + p₂k²)}` and
//! `c = a·w_ml·√G·e^{j2πp₀}`. The kernels' factored product evaluates this
//! with a Taylor expansion of the offset term of order `Q`
//! ([`beatsim_kernels::factored`]).
//!
//! From chirp to chirp `gᵖ_{l+1} = gᵖ_l ⊙ wᵖ` with `wᵖ[k] = e^{j2πΔp₁ᴳ k}`
//! (a rotating phasor per sample); every `R` chirps the vectors are re-seeded
//! exactly from the fixed-point tone kernel, so rounding cannot accumulate.
//!
//! # Error bound (relative to each path's amplitude)
//! - truncation of the offset expansion: `(π·ε_max·(K − 1))^Q / Q!`;
//! - recurrence drift: `(R − 1)·2.5·10⁻⁷` (each rotation: the phasor `w`
//!   from the f32 sin/cos, ≤ 1.13·10⁻⁷, and the f32 complex product,
//!   ≤ √5·2⁻²⁴ = 1.34·10⁻⁷);
//! - f32 evaluation: the seed vectors (≤ 1.2·10⁻⁷), the coefficients
//!   (≤ 2·10⁻⁷) and the summation (paths in chunks of [`PATH_CHUNK`]).
//!
//! [`Settings::for_tolerance`] picks the smallest `Q` and the largest `R`
//! whose bounds fit a tolerance.

use beatsim_kernels::QuadraticTone;
use beatsim_kernels::factored::{MAX_ORDER, accumulate_factored, rotate_planes, tones_to_planes};
use num_complex::{Complex, Complex32};

use super::{frac, quadratic_phase_turns, row_sources};
use crate::config::RadarConfig;
use crate::effects::Effects;
use crate::error::{Error, buffer_len};
use crate::path::Path;
use crate::reference::{SynthesisOptions, SynthesisReport, chirp_times, is_kept, screen_paths};

/// Paths whose shared vectors are held at once.
pub const PATH_CHUNK: usize = 64;

/// Relative error added by one chirp-to-chirp rotation (see module docs).
pub const ROTATION_ERROR: f64 = 2.5e-7;

/// Relative error of the f32 evaluation apart from truncation and drift:
/// seed vector, coefficient and a chunk's summation.
const EVALUATION_ERROR: f64 = 4e-7;

/// Re-seed interval and expansion order of the factored method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Chirps between exact re-seeds of the shared vectors (≥ 1; 1 re-seeds
    /// every chirp and never rotates).
    pub reseed_chirps: usize,
    /// Taylor order of the per-row frequency-offset correction (1 ..= 4;
    /// 1 ignores the offsets' fast-time effect).
    pub order: usize,
}

/// What a frame needs from the factored method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Analysis {
    /// Largest per-pair rate offset `|ε|` over the paths, turns/sample.
    pub max_rate_offset: f64,
    /// True when the shared vectors change from chirp to chirp (range
    /// migration with moving paths).
    pub rotates: bool,
}

impl Analysis {
    /// Scans the (valid) paths.
    pub fn new(config: &RadarConfig, effects: Effects, paths: &[Path]) -> Self {
        let array = config.array();
        let (start, block) = chirp_times(config, 0);
        let mut max_rate_offset: f64 = 0.0;
        let mut rotates = false;
        for p in paths {
            let (_, p1g, _) = quadratic_phase_turns(config, effects, p, 0, 0.0, start, block);
            for e in array.virtual_elements() {
                let delta = p.half_path_offset_m(array, e.tx, e.rx);
                let (_, p1, _) =
                    quadratic_phase_turns(config, effects, p, e.tx, delta, start, block);
                max_rate_offset = max_rate_offset.max(libm::fabs(p1 - p1g));
            }
            rotates |= effects.range_migration && p.range_rate_mps != 0.0;
        }
        Analysis {
            max_rate_offset,
            rotates,
        }
    }

    /// Truncation bound of an order-`order` expansion for rows of `samples`.
    pub fn truncation_bound(&self, samples: usize, order: usize) -> f64 {
        let arg = core::f64::consts::PI * self.max_rate_offset * (samples as f64 - 1.0).max(0.0);
        let mut term = 1.0;
        for q in 1..=order {
            term *= arg / q as f64;
        }
        term
    }
}

impl Settings {
    /// The cheapest settings whose error bound fits `tolerance` for this
    /// frame, with that bound; `None` when no order up to
    /// [`MAX_ORDER`] reaches it.
    pub fn for_tolerance(
        analysis: &Analysis,
        samples: usize,
        chirps: usize,
        tolerance: f64,
    ) -> Option<(Self, f64)> {
        let budget = tolerance - EVALUATION_ERROR;
        if budget <= 0.0 {
            return None;
        }
        // Give the truncation at most half the budget; the drift the rest.
        let order =
            (1..=MAX_ORDER).find(|&q| analysis.truncation_bound(samples, q) <= 0.5 * budget)?;
        let truncation = analysis.truncation_bound(samples, order);
        let reseed_chirps = if analysis.rotates {
            // (R − 1)·ROTATION_ERROR ≤ budget − truncation.
            let r = ((budget - truncation) / ROTATION_ERROR) as usize + 1;
            r.clamp(1, chirps.max(1))
        } else {
            chirps.max(1)
        };
        let settings = Settings {
            reseed_chirps,
            order,
        };
        Some((settings, settings.error_bound(analysis, samples)))
    }

    /// The relative error bound per path of these settings.
    pub fn error_bound(&self, analysis: &Analysis, samples: usize) -> f64 {
        let drift = if analysis.rotates {
            (self.reseed_chirps.saturating_sub(1)) as f64 * ROTATION_ERROR
        } else {
            0.0
        };
        analysis.truncation_bound(samples, self.order) + drift + EVALUATION_ERROR
    }
}

/// The phase of one path through one pair as exact polynomials in the
/// effective chirp time `t` (derived from [`PairDelays`](crate::reference)):
/// row constant `p₀(t) = frac(c₀ + c₁t) + r₀ + r₁t + r₂t²`, rate offset
/// `ε` from the shared vector's rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct PairPhase {
    carrier0: f64,
    carrier1: f64,
    rest0: f64,
    rest1: f64,
    rest2: f64,
    rate_offset: f64,
}

/// Floats per [`PairPhase`] in the f64 scratch.
const PAIR_PHASE_LEN: usize = 6;

/// Rate polynomial `p₁(t) = q₀ + q₁t` and curvature `p₂` of a pair.
fn rate_terms(
    config: &RadarConfig,
    effects: Effects,
    path: &Path,
    tx: usize,
    delta: f64,
) -> (f64, f64, f64, PairPhase) {
    let w = config.waveform();
    let c = w.wave_speed_mps();
    let mu = w.slope_hz_per_s();
    let f = w.start_frequency_hz() + config.mimo().carrier_offset_hz(tx);
    let v = path.range_rate_mps;
    let (ta, ts) = (w.adc_start_delay_s(), w.sample_interval_s());
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let (rvp, mig) = (
        flag(effects.residual_video_phase),
        flag(effects.range_migration),
    );
    let g = flag(effects.range_doppler_coupling) * 2.0 * v / c;
    let delta_beat = flag(effects.aperture_delay) * delta;
    let b0 = 2.0 * (path.range_m + delta_beat) / c;
    let b1 = mig * 2.0 * v / c;
    let a2 = mu * g - rvp * 0.5 * mu * g * g;
    let slope = mu * (1.0 - rvp * g);
    let q0 = (f * g + slope * b0 + 2.0 * a2 * ta) * ts;
    let q1 = slope * b1 * ts;
    let phase = PairPhase {
        carrier0: 2.0 * f * (path.range_m + delta) / c,
        carrier1: 2.0 * f * v / c,
        rest0: -rvp * 0.5 * mu * b0 * b0 + (f * g + slope * b0) * ta + a2 * ta * ta,
        rest1: -rvp * mu * b0 * b1 + slope * b1 * ta,
        rest2: -rvp * 0.5 * mu * b1 * b1,
        rate_offset: 0.0,
    };
    (q0, q1, a2 * ts * ts, phase)
}

impl PairPhase {
    fn store(&self, out: &mut [f64]) {
        out[..PAIR_PHASE_LEN].copy_from_slice(&[
            self.carrier0,
            self.carrier1,
            self.rest0,
            self.rest1,
            self.rest2,
            self.rate_offset,
        ]);
    }

    fn load(s: &[f64]) -> Self {
        PairPhase {
            carrier0: s[0],
            carrier1: s[1],
            rest0: s[2],
            rest1: s[3],
            rest2: s[4],
            rate_offset: s[5],
        }
    }

    /// The row constant `p₀` at effective chirp time `t`, turns in about `[−1, 1]`.
    fn constant_turns(&self, t: f64) -> f64 {
        frac(self.carrier0 + self.carrier1 * t) + self.rest0 + t * (self.rest1 + t * self.rest2)
    }
}

/// `f32` scratch needed by [`synthesize_with_scratch`]: shared vectors and
/// rotation phasors for [`PATH_CHUNK`] paths.
pub fn scratch_len(config: &RadarConfig) -> usize {
    4 * PATH_CHUNK * config.raw_shape().samples
}

/// `f64` scratch needed by [`synthesize_with_scratch`]: the pair phase
/// polynomials of [`PATH_CHUNK`] paths.
pub fn phase_scratch_len(config: &RadarConfig) -> usize {
    PATH_CHUNK * config.array().virtual_channels() * PAIR_PHASE_LEN
}

/// Complex scratch needed for the coefficients: paths × rows × order.
pub fn coefficient_scratch_len(config: &RadarConfig, order: usize) -> usize {
    PATH_CHUNK * config.raw_shape().channels * order
}

/// Caller-provided scratch of the factored method.
#[derive(Debug)]
pub struct Scratch<'a> {
    /// [`scratch_len`] floats.
    pub vectors: &'a mut [f32],
    /// [`phase_scratch_len`] doubles.
    pub phases: &'a mut [f64],
    /// [`coefficient_scratch_len`] complex values.
    pub coefficients: &'a mut [Complex32],
}

/// Synthesizes the raw f32 cube with the factored method, using
/// caller-provided scratch. The report's `error_bound_rad` is the model's
/// (effects switched off); [`Settings::error_bound`] gives the method's.
///
/// # Errors
/// [`Error::BufferSize`] for a wrong `out` or scratch length;
/// [`Error::OutOfRange`] / [`Error::ZeroCount`] for settings outside their
/// ranges; as [`reference::synthesize_raw`](crate::reference::synthesize_raw).
pub fn synthesize_with_scratch(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
    settings: Settings,
    out: &mut [Complex32],
    scratch: Scratch<'_>,
) -> Result<SynthesisReport, Error> {
    let shape = config.raw_shape();
    buffer_len("raw cube", shape.len(), out.len())?;
    if settings.order == 0 || settings.order > MAX_ORDER {
        return Err(Error::OutOfRange {
            parameter: "order",
            value: settings.order as f64,
            min: 1.0,
            max: MAX_ORDER as f64,
        });
    }
    if settings.reseed_chirps == 0 {
        return Err(Error::ZeroCount {
            parameter: "reseed_chirps",
        });
    }
    buffer_len(
        "factored vector scratch",
        scratch_len(config),
        scratch.vectors.len(),
    )?;
    buffer_len(
        "factored phase scratch",
        phase_scratch_len(config),
        scratch.phases.len(),
    )?;
    buffer_len(
        "factored coefficient scratch",
        coefficient_scratch_len(config, settings.order),
        scratch.coefficients.len(),
    )?;
    let (effects, error_bound_rad) = options.fidelity.resolve(config, paths)?;
    screen_paths(config, paths, options.out_of_band)?;
    out.fill(Complex32::new(0.0, 0.0));
    let mut frame = Frame {
        config,
        effects,
        settings,
        scratch,
    };
    let mut chunk = [EMPTY_PATH; PATH_CHUNK];
    let mut count = 0;
    let mut skipped_paths = 0;
    for path in paths {
        if !is_kept(config, path, options.out_of_band) {
            skipped_paths += 1;
            continue;
        }
        chunk[count] = *path;
        count += 1;
        if count == PATH_CHUNK {
            frame.add_chunk(&chunk, out);
            count = 0;
        }
    }
    frame.add_chunk(&chunk[..count], out);
    Ok(SynthesisReport {
        effects,
        error_bound_rad,
        skipped_paths,
    })
}

/// The factored method with its scratch allocated internally.
///
/// # Errors
/// As [`synthesize_with_scratch`].
#[cfg(feature = "alloc")]
pub fn synthesize(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
    settings: Settings,
    out: &mut [Complex32],
) -> Result<SynthesisReport, Error> {
    let mut vectors = alloc::vec![0.0_f32; scratch_len(config)];
    let mut phases = alloc::vec![0.0_f64; phase_scratch_len(config)];
    let order = settings.order.clamp(1, MAX_ORDER);
    let mut coefficients =
        alloc::vec![Complex32::new(0.0, 0.0); coefficient_scratch_len(config, order)];
    let scratch = Scratch {
        vectors: &mut vectors,
        phases: &mut phases,
        coefficients: &mut coefficients,
    };
    synthesize_with_scratch(config, paths, options, settings, out, scratch)
}

const EMPTY_PATH: Path = Path {
    range_m: 0.0,
    range_rate_mps: 0.0,
    amplitude_v: Complex::new(0.0, 0.0),
    direction: crate::geometry::Vec3::X,
    geometry: crate::path::PathGeometry::FarField,
};

/// One frame's state while chunks of paths are added.
struct Frame<'a> {
    config: &'a RadarConfig,
    effects: Effects,
    settings: Settings,
    scratch: Scratch<'a>,
}

impl Frame<'_> {
    /// Adds the contribution of up to [`PATH_CHUNK`] paths to every row.
    fn add_chunk(&mut self, chunk: &[Path], out: &mut [Complex32]) {
        let paths = chunk.len();
        if paths == 0 {
            return;
        }
        let config = self.config;
        let effects = self.effects;
        let array = config.array();
        let shape = config.raw_shape();
        let (k_len, rows, order) = (shape.samples, shape.channels, self.settings.order);
        let pairs = array.virtual_channels();
        let num_tx = array.num_tx();
        let scheme = config.mimo();
        let gain = config.front_end().rx_voltage_gain() as f32;
        let k0 = 0.5 * (k_len as f64 - 1.0);
        let n = paths * k_len;
        let (g, w) = self.scratch.vectors.split_at_mut(2 * PATH_CHUNK * k_len);
        let (g_re, g_im) = g.split_at_mut(PATH_CHUNK * k_len);
        let (w_re, w_im) = w.split_at_mut(PATH_CHUNK * k_len);
        let (g_re, g_im, w_re, w_im) = (
            &mut g_re[..n],
            &mut g_im[..n],
            &mut w_re[..n],
            &mut w_im[..n],
        );
        let phases = &mut self.scratch.phases[..paths * pairs * PAIR_PHASE_LEN];
        let coef = &mut self.scratch.coefficients[..paths * rows * order];

        // Per path: the shared vector's rate q0 + q1·t and curvature; per
        // pair: its phase polynomials and rate offset.
        let mut shared = [(0.0_f64, 0.0_f64, 0.0_f64); PATH_CHUNK];
        for (pi, p) in chunk.iter().enumerate() {
            let (q0, q1, p2, _) = rate_terms(config, effects, p, 0, 0.0);
            shared[pi] = (q0, q1, p2);
            for e in array.virtual_elements() {
                let delta = p.half_path_offset_m(array, e.tx, e.rx);
                let (q0e, _, _, mut phase) = rate_terms(config, effects, p, e.tx, delta);
                phase.rate_offset = q0e - q0;
                phase.store(&mut phases[(pi * pairs + e.channel) * PAIR_PHASE_LEN..]);
            }
        }
        let t_eff = |l: usize| {
            let (start, block) = chirp_times(config, l);
            if effects.tdm_slot_timing {
                start
            } else {
                block
            }
        };
        let seed = |g_re: &mut [f32], g_im: &mut [f32], t: f64| {
            let mut tones =
                [QuadraticTone::from_turns(0.0, 0.0, 0.0, Complex32::new(1.0, 0.0)); PATH_CHUNK];
            for (tone, &(q0, q1, p2)) in tones.iter_mut().zip(&shared[..paths]) {
                *tone = QuadraticTone::from_turns(0.0, q0 + q1 * t, p2, Complex32::new(1.0, 0.0));
            }
            // Lengths match by construction.
            let _ = tones_to_planes(&tones[..paths], k_len, g_re, g_im);
        };
        // The rotation phasor for one step of the effective chirp time.
        let step = (1..shape.chirps)
            .map(t_eff)
            .find(|&t| t != t_eff(0))
            .map(|t| t - t_eff(0));
        let rotates = effects.range_migration && chunk.iter().any(|p| p.range_rate_mps != 0.0);
        if let (true, Some(dt)) = (rotates, step) {
            let mut tones =
                [QuadraticTone::from_turns(0.0, 0.0, 0.0, Complex32::new(1.0, 0.0)); PATH_CHUNK];
            for (tone, &(_, q1, _)) in tones.iter_mut().zip(&shared[..paths]) {
                *tone = QuadraticTone::from_turns(0.0, q1 * dt, 0.0, Complex32::new(1.0, 0.0));
            }
            let _ = tones_to_planes(&tones[..paths], k_len, w_re, w_im);
        }
        let mut rotations = 0;
        let mut last_t = f64::NAN;
        for l in 0..shape.chirps {
            let t = t_eff(l);
            if l == 0 || (t != last_t && rotates) {
                if l == 0 || rotations + 1 >= self.settings.reseed_chirps {
                    seed(g_re, g_im, t);
                    rotations = 0;
                } else {
                    let _ = rotate_planes(g_re, g_im, w_re, w_im);
                    rotations += 1;
                }
            }
            last_t = t;
            coef.fill(Complex32::new(0.0, 0.0));
            for (pi, p) in chunk.iter().enumerate() {
                let a = p.amplitude_v;
                let amplitude = Complex32::new(a.re as f32, a.im as f32) * gain;
                for r in 0..rows {
                    let (txs, rx) = row_sources(config, r);
                    for m in txs {
                        let code = scheme.code(m, l, num_tx);
                        if code == Complex::new(0.0, 0.0) {
                            continue;
                        }
                        let pair = m * array.num_rx() + rx;
                        let phase =
                            PairPhase::load(&phases[(pi * pairs + pair) * PAIR_PHASE_LEN..]);
                        let eps = phase.rate_offset;
                        let turns = frac(phase.constant_turns(t) + eps * k0);
                        let (s, c) = beatsim_kernels::sincos_turns(turns as f32);
                        let code = Complex32::new(code.re as f32, code.im as f32);
                        let c0 = amplitude * code * Complex32::new(c, s);
                        let mut e = 1.0_f64;
                        for q in 0..order {
                            coef[(pi * rows + r) * order + q] += c0 * e as f32;
                            e *= eps;
                        }
                    }
                }
            }
            let rows_out = &mut out[l * rows * k_len..(l + 1) * rows * k_len];
            // Lengths match by construction.
            let _ = accumulate_factored(g_re, g_im, paths, k_len, coef, order, rows_out);
        }
    }
}
