//! The planner: given the configuration, the paths and a tolerance, pick
//! the fastest method whose error bound meets the tolerance, and report the
//! choice and its bound.
//!
//! # Tolerance
//! `tolerance` bounds the relative error of the result against the exact
//! model. It is split: the model may drop effects worth up to half of it
//! ([`Fidelity::Auto`]), and the method gets the rest (`tolerance` minus the
//! model's bound).
//!
//! # Cost model
//! Deterministic (the same inputs always choose the same method, so outputs
//! are bit-identical from run to run): per-operation costs measured once on
//! the development machine (AMD EPYC, AVX2 + FMA, one core; see
//! docs/PERFORMANCE.md) and kept as constants. Only their ratios matter;
//! they were last refitted on 2026-12-13 from one report run, normalised to
//! the direct method's 1.9 ns per path-sample.

use crate::config::RadarConfig;
use crate::effects::{Effects, Fidelity};
use crate::error::Error;
use crate::path::Path;
#[cfg(feature = "alloc")]
use crate::reference::{OutOfBand, SynthesisOptions};

use super::factored::{self, Analysis, Variant};
use super::oscillator;

/// Seconds per path-sample of the direct method (tone kernel).
const DIRECT_PER_PATH_SAMPLE: f64 = 1.9e-9;
/// Seconds per path-sample of the factored method's pair variant.
const PAIRS_PER_PATH_SAMPLE: f64 = 0.42e-9;
/// Seconds per path-sample and Taylor term of the factored method.
const TAYLOR_PER_PATH_SAMPLE_TERM: f64 = 0.19e-9;
/// Seconds per (path, row, chirp) coefficient of the factored method.
const FACTORED_PER_COEFFICIENT: f64 = 19e-9;
/// Seconds per output sample of the factored method (clearing, row
/// accumulation and rescaling of the cube; measured at P = 1).
const FACTORED_PER_OUTPUT: f64 = 1.7e-9;
/// Seconds per seeded fast-time sample (tone kernel and tiling) of the
/// factored method.
const FACTORED_PER_SEED_SAMPLE: f64 = 3.9e-9;
/// Seconds per moving path-sample of the oscillator method.
const OSCILLATOR_PER_PATH_SAMPLE: f64 = 0.19e-9;
/// Seconds per seeded sample (vector or phasor) of the oscillator method.
const OSCILLATOR_PER_SEED_SAMPLE: f64 = 5.0e-9;
/// Seconds per output sample (sums into rows) of the oscillator method.
const OSCILLATOR_PER_OUTPUT: f64 = 0.45e-9;
/// Seconds per spread cell (kernel width² × channels × terms) of the NUFFT.
#[cfg(feature = "std")]
const NUFFT_PER_SPREAD_CELL: f64 = 0.5e-9;
/// Seconds per grid point and FFT stage (log₂ n) of the NUFFT.
#[cfg(feature = "std")]
const NUFFT_PER_FFT_POINT_LOG: f64 = 0.7e-9;
/// Seconds per output sample (deconvolution, placement) of the NUFFT, and
/// of adding a hybrid's two cubes.
#[cfg(feature = "std")]
const NUFFT_PER_OUTPUT: f64 = 0.5e-9;
/// Seconds per output sample and Taylor term of the NUFFT's per-run set-up
/// (the plan itself is kept per thread: see `with_nufft_plan`; measured
/// hybrid minus oscillator on the 16-path S1 subset, 0.27 ms).
#[cfg(feature = "std")]
const NUFFT_SETUP_PER_OUTPUT_TERM: f64 = 0.1e-9;

/// A synthesis method with its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Every path and row through the tone kernel ([`direct`](super::direct)).
    Direct,
    /// Shared fast-time vectors and matrix products ([`factored`]).
    Factored(factored::Settings),
    /// Per-pair vectors rotated from chirp to chirp ([`oscillator`]).
    Oscillator(oscillator::Settings),
    /// Batched 2-D non-uniform FFT ([`nufft`](super::nufft), `std` only).
    #[cfg(feature = "std")]
    Nufft {
        /// Spreading kernel.
        kernel: super::nufft::Kernel,
        /// Taylor terms of the per-channel offsets.
        terms: usize,
    },
    /// The static paths through the NUFFT, the moving ones through the
    /// factored method (`std` only).
    #[cfg(feature = "std")]
    Hybrid {
        /// NUFFT spreading kernel.
        kernel: super::nufft::Kernel,
        /// NUFFT Taylor terms.
        terms: usize,
        /// Factored settings for the moving paths.
        settings: factored::Settings,
    },
    /// The static paths through the NUFFT, the moving ones through the
    /// oscillator method (`std` only).
    #[cfg(feature = "std")]
    HybridOscillator {
        /// NUFFT spreading kernel.
        kernel: super::nufft::Kernel,
        /// NUFFT Taylor terms.
        terms: usize,
        /// Oscillator settings for the moving paths.
        settings: oscillator::Settings,
    },
}

impl Method {
    /// A short name for reports: `direct`, `factored-pairs`,
    /// `factored-taylor`, `oscillator`, `nufft`, `hybrid`,
    /// `hybrid-oscillator`.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Direct => "direct",
            Method::Factored(s) => match s.variant {
                Variant::Pairs => "factored-pairs",
                Variant::Taylor { .. } => "factored-taylor",
            },
            Method::Oscillator(_) => "oscillator",
            #[cfg(feature = "std")]
            Method::Nufft { .. } => "nufft",
            #[cfg(feature = "std")]
            Method::Hybrid { .. } => "hybrid",
            #[cfg(feature = "std")]
            Method::HybridOscillator { .. } => "hybrid-oscillator",
        }
    }
}

/// One candidate: a method, its error bound and its predicted cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// The method.
    pub method: Method,
    /// Its relative error bound (excluding the model's).
    pub error_bound: f64,
    /// Predicted run time, s (only ratios are meaningful).
    pub predicted_s: f64,
}

/// Direct method: error of the f32 tone kernel and summation.
pub const DIRECT_ERROR: f64 = 6e-7;

/// The candidates for `paths` under `effects`, each with its bound and
/// predicted cost, whether or not it meets a tolerance; `method_tolerance`
/// sets the parameters (re-seed interval, orders, kernel width). Only the
/// direct method when `effects` keep the range acceleration, the pair range
/// rates or the carrier amplitudes on and a path needs them (the other
/// methods do not model them).
pub fn candidates(
    config: &RadarConfig,
    effects: Effects,
    paths: &[Path],
    method_tolerance: f64,
) -> heapless::Vec<Candidate, 7> {
    let shape = config.raw_shape();
    let cdm = if config.mimo().is_cdm() {
        config.array().num_tx() as f64
    } else {
        1.0
    };
    let mut out = heapless::Vec::new();
    let _ = out.push(Candidate {
        method: Method::Direct,
        error_bound: DIRECT_ERROR * cdm,
        predicted_s: DIRECT_PER_PATH_SAMPLE * (paths.len() * shape.len()) as f64 * cdm,
    });
    if super::needs_direct_method(config, effects, paths) {
        // Only the direct method models the range acceleration, the pair
        // range rates and the carrier amplitudes.
        return out;
    }
    let analysis = Analysis::new(config, effects, paths);
    if let Some(c) = factored_candidate(config, &analysis, paths.len(), method_tolerance) {
        let _ = out.push(c);
    }
    if let Some(c) = oscillator_candidate(config, effects, paths, method_tolerance) {
        let _ = out.push(c);
    }
    #[cfg(feature = "std")]
    {
        if super::nufft::is_eligible(effects, paths) {
            let static_only = paths.iter().all(|p| p.range_rate_mps == 0.0);
            if let Some(c) = nufft_candidate(
                config,
                &analysis,
                paths.len(),
                static_only,
                method_tolerance,
            ) {
                let _ = out.push(c);
            }
        } else {
            // Static paths through the NUFFT, moving ones through the
            // factored or the oscillator method.
            let (fixed, moving): (std::vec::Vec<Path>, std::vec::Vec<Path>) =
                paths.iter().partition(|p| p.range_rate_mps == 0.0);
            if !fixed.is_empty() {
                let a_fixed = Analysis::new(config, effects, &fixed);
                let a_moving = Analysis::new(config, effects, &moving);
                if let Some(n) =
                    nufft_candidate(config, &a_fixed, fixed.len(), true, method_tolerance)
                {
                    let moving_parts = [
                        oscillator_candidate(config, effects, &moving, method_tolerance),
                        factored_candidate(config, &a_moving, moving.len(), method_tolerance),
                    ];
                    for m in moving_parts.into_iter().flatten() {
                        if let Some(c) = hybrid(n, m, shape.len()) {
                            let _ = out.push(c);
                        }
                    }
                }
            }
        }
    }
    out
}

/// The hybrid of a static-path NUFFT candidate `n` and a moving-path
/// candidate `m` (factored or oscillator) on a cube of `outputs` samples:
/// the larger bound, both costs, plus adding the two cubes for the factored
/// method (the oscillator adds onto the NUFFT's cube as it writes).
#[cfg(feature = "std")]
fn hybrid(n: Candidate, m: Candidate, outputs: usize) -> Option<Candidate> {
    let Method::Nufft { kernel, terms } = n.method else {
        return None;
    };
    let (method, second_cube) = match m.method {
        Method::Factored(settings) => (
            Method::Hybrid {
                kernel,
                terms,
                settings,
            },
            NUFFT_PER_OUTPUT * outputs as f64,
        ),
        Method::Oscillator(settings) => (
            Method::HybridOscillator {
                kernel,
                terms,
                settings,
            },
            0.0,
        ),
        _ => return None,
    };
    Some(Candidate {
        method,
        error_bound: n.error_bound.max(m.error_bound),
        predicted_s: n.predicted_s + m.predicted_s + second_cube,
    })
}

/// The factored method for `count` paths with this analysis.
fn factored_candidate(
    config: &RadarConfig,
    analysis: &Analysis,
    count: usize,
    method_tolerance: f64,
) -> Option<Candidate> {
    let shape = config.raw_shape();
    let p = count as f64;
    let cdm = if config.mimo().is_cdm() {
        config.array().num_tx() as f64
    } else {
        1.0
    };
    let (settings, bound) = factored::Settings::for_tolerance(config, analysis, method_tolerance)?;
    let per = match settings.variant {
        Variant::Pairs => PAIRS_PER_PATH_SAMPLE * cdm,
        Variant::Taylor { order } => TAYLOR_PER_PATH_SAMPLE_TERM * order as f64,
    };
    let coefficients = p * (shape.chirps * shape.channels) as f64 * cdm;
    let seeds = if analysis.rotates {
        p * shape.samples as f64 * (shape.chirps as f64 / settings.reseed_chirps as f64 + 1.0)
    } else {
        p * shape.samples as f64
    };
    let pair_vectors = if settings.variant == Variant::Pairs {
        p * shape.samples as f64 * config.array().virtual_channels() as f64
    } else {
        0.0
    };
    Some(Candidate {
        method: Method::Factored(settings),
        error_bound: bound,
        predicted_s: per * p * shape.len() as f64
            + FACTORED_PER_OUTPUT * shape.len() as f64
            + FACTORED_PER_COEFFICIENT * coefficients
            + FACTORED_PER_SEED_SAMPLE * (seeds + pair_vectors),
    })
}

/// The oscillator method for `paths`.
fn oscillator_candidate(
    config: &RadarConfig,
    effects: Effects,
    paths: &[Path],
    method_tolerance: f64,
) -> Option<Candidate> {
    let shape = config.raw_shape();
    let analysis = oscillator::Analysis::new(config, effects, paths);
    let (settings, bound) = oscillator::Settings::for_tolerance(&analysis, method_tolerance)?;
    let cdm = analysis.sources_per_row as f64;
    let pairs = config.array().virtual_channels() as f64;
    let moving = analysis.moving_paths as f64;
    // Seeds per segment: the vectors per pair, the phasors per transmitter.
    let per_segment = moving * (pairs + config.array().num_tx() as f64) * shape.samples as f64;
    let seeds = per_segment * settings.seeds(analysis.chain_steps) as f64;
    let statics = analysis.static_paths as f64 * pairs * shape.samples as f64;
    Some(Candidate {
        method: Method::Oscillator(settings),
        error_bound: bound,
        predicted_s: OSCILLATOR_PER_PATH_SAMPLE * moving * shape.len() as f64 * cdm
            + OSCILLATOR_PER_SEED_SAMPLE * seeds
            + DIRECT_PER_PATH_SAMPLE * statics
            + OSCILLATOR_PER_OUTPUT * shape.len() as f64 * cdm,
    })
}

/// The NUFFT method for `count` (eligible) paths with this analysis;
/// `static_only` when every path is static (only the fast-time line is
/// transformed then, not the 2-D grid).
#[cfg(feature = "std")]
fn nufft_candidate(
    config: &RadarConfig,
    analysis: &Analysis,
    count: usize,
    static_only: bool,
    method_tolerance: f64,
) -> Option<Candidate> {
    let shape = config.raw_shape();
    // The Taylor terms take at most half the budget, the kernel what they
    // leave (all of it when the per-channel offsets vanish, as in S1 eq 21).
    let per_source = method_tolerance / analysis.sources_per_row as f64;
    let (terms, truncation) = super::nufft::terms_for(analysis, shape.samples, 0.5 * per_source)?;
    let kernel = super::nufft::Kernel::for_tolerance_and_points(per_source - truncation, count)?;
    let w = kernel.width as f64;
    let channels = config.array().virtual_channels() as f64;
    let grid = if static_only {
        2.0 * shape.samples as f64
    } else {
        4.0 * (shape.samples * shape.chirps) as f64
            / config
                .mimo()
                .virtual_interval_chirps(config.array().num_tx()) as f64
    };
    let log = libm::log2(grid.max(2.0));
    let cells = if static_only { w } else { w * w };
    Some(Candidate {
        method: Method::Nufft { kernel, terms },
        error_bound: (kernel.error_estimate_for(count) + truncation)
            * analysis.sources_per_row as f64,
        // Static points spread along fast time only (w cells), moving ones w².
        predicted_s: NUFFT_PER_SPREAD_CELL * count as f64 * cells * channels * terms as f64
            + NUFFT_PER_FFT_POINT_LOG * grid * channels * terms as f64 * log
            + NUFFT_PER_OUTPUT * shape.len() as f64
            + NUFFT_SETUP_PER_OUTPUT_TERM * (shape.len() * terms) as f64,
    })
}

/// The planner's decision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// Effects the model keeps.
    pub effects: Effects,
    /// Bound of the effects switched off, rad (relative per path).
    pub model_error_bound: f64,
    /// The chosen candidate.
    pub choice: Candidate,
}

impl Plan {
    /// Total relative error bound: model plus method.
    pub fn error_bound(&self) -> f64 {
        self.model_error_bound + self.choice.error_bound
    }
}

/// Plans the synthesis of `paths` with `config` to `tolerance`.
///
/// # Errors
/// [`Error::NotPositive`] / [`Error::NotFinite`] for a bad tolerance;
/// [`Error::OutOfRange`] when the tolerance is below what f32 methods reach
/// (the direct method's [`DIRECT_ERROR`] plus the model's share); as
/// [`Path::validate`].
pub fn plan(config: &RadarConfig, paths: &[Path], tolerance: f64) -> Result<Plan, Error> {
    let tolerance = crate::error::positive("tolerance", tolerance)?;
    let (effects, model_error_bound) = Fidelity::Auto {
        tolerance: 0.5 * tolerance,
    }
    .resolve(config, paths)?;
    let method_tolerance = tolerance - model_error_bound;
    let choice = candidates(config, effects, paths, method_tolerance)
        .into_iter()
        .filter(|c| c.error_bound <= method_tolerance)
        .min_by(|a, b| a.predicted_s.total_cmp(&b.predicted_s))
        .ok_or(Error::OutOfRange {
            parameter: "tolerance",
            value: tolerance,
            // The model's share cannot be traded away below its floor (the
            // truncation of the second-order motion model, every effect on).
            min: 2.0 * DIRECT_ERROR + model_error_bound,
            max: f64::INFINITY,
        })?;
    Ok(Plan {
        effects,
        model_error_bound,
        choice,
    })
}

/// What [`synthesize`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Report {
    /// The plan carried out.
    pub plan: Plan,
    /// Paths left out by [`OutOfBand::Skip`].
    pub skipped_paths: usize,
}

/// Plans and synthesizes the raw f32 cube (overwriting `out`).
///
/// # Errors
/// As [`plan`] and the chosen method.
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, Complex, FrontEnd, FrontEndSpec, MimoScheme, OutOfBand, Path, RadarConfig, Vec3, Waveform, WaveformSpec};
/// use beatsim::synth::plan::synthesize;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let cfg = RadarConfig::new(w, AntennaArray::siso(), MimoScheme::Tdm,
///     FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
/// let p = Path::far_field(3.0, 0.5, Complex::new(1e-3, 0.0), Vec3::X).unwrap();
/// let mut cube = vec![num_complex::Complex32::new(0.0, 0.0); cfg.raw_shape().len()];
/// let report = synthesize(&cfg, &[p], 1e-5, OutOfBand::Reject, &mut cube).unwrap();
/// assert!(report.plan.error_bound() <= 1e-5);
/// ```
#[cfg(feature = "alloc")]
pub fn synthesize(
    config: &RadarConfig,
    paths: &[Path],
    tolerance: f64,
    out_of_band: OutOfBand,
    out: &mut [num_complex::Complex32],
) -> Result<Report, Error> {
    let plan = plan(config, paths, tolerance)?;
    let report = run(config, paths, plan, out_of_band, out)?;
    Ok(Report {
        plan,
        skipped_paths: report.skipped_paths,
    })
}

/// Runs a given plan (e.g. to benchmark a method the planner did not pick).
///
/// # Errors
/// As the method.
#[cfg(feature = "alloc")]
pub fn run(
    config: &RadarConfig,
    paths: &[Path],
    plan: Plan,
    out_of_band: OutOfBand,
    out: &mut [num_complex::Complex32],
) -> Result<crate::reference::SynthesisReport, Error> {
    let options = SynthesisOptions {
        fidelity: Fidelity::Custom(plan.effects),
        out_of_band,
    };
    match plan.choice.method {
        Method::Direct => super::direct::synthesize_raw_f32(config, paths, options, out),
        Method::Factored(settings) => factored::synthesize(config, paths, options, settings, out),
        #[cfg(feature = "std")]
        Method::Oscillator(settings) => with_oscillator_scratch(config, settings, paths, |s| {
            oscillator::synthesize_with_scratch(config, paths, options, settings, out, s)
        }),
        #[cfg(not(feature = "std"))]
        Method::Oscillator(settings) => {
            oscillator::synthesize(config, paths, options, settings, out)
        }
        #[cfg(feature = "std")]
        Method::Nufft { kernel, terms } => {
            with_nufft_plan(config, kernel, terms, |p| p.synthesize(paths, options, out))
        }
        #[cfg(feature = "std")]
        Method::Hybrid {
            kernel,
            terms,
            settings,
        } => split_static(
            config,
            paths,
            options,
            (kernel, terms),
            out,
            |moving, out| {
                // The factored method rescales its whole output: into a second
                // cube, added.
                let mut rest = std::vec![num_complex::Complex32::new(0.0, 0.0); out.len()];
                let report = factored::synthesize(config, moving, options, settings, &mut rest)?;
                for (o, r) in out.iter_mut().zip(&rest) {
                    *o += *r;
                }
                Ok(report)
            },
        ),
        #[cfg(feature = "std")]
        Method::HybridOscillator {
            kernel,
            terms,
            settings,
        } => split_static(
            config,
            paths,
            options,
            (kernel, terms),
            out,
            |moving, out| {
                with_oscillator_scratch(config, settings, moving, |s| {
                    oscillator::add_with_scratch(config, moving, options, settings, out, s)
                })
            },
        ),
    }
}

/// The hybrids: the static paths through the NUFFT into `out`, then the
/// moving ones added by `add_moving`.
#[cfg(feature = "std")]
fn split_static(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
    (kernel, terms): (super::nufft::Kernel, usize),
    out: &mut [num_complex::Complex32],
    add_moving: impl FnOnce(
        &[Path],
        &mut [num_complex::Complex32],
    ) -> Result<crate::reference::SynthesisReport, Error>,
) -> Result<crate::reference::SynthesisReport, Error> {
    let (fixed, moving): (std::vec::Vec<Path>, std::vec::Vec<Path>) =
        paths.iter().partition(|p| p.range_rate_mps == 0.0);
    let report = with_nufft_plan(config, kernel, terms, |p| {
        p.synthesize(&fixed, options, out)
    })?;
    let moving_report = add_moving(&moving, out)?;
    Ok(crate::reference::SynthesisReport {
        skipped_paths: report.skipped_paths + moving_report.skipped_paths,
        ..report
    })
}

#[cfg(feature = "std")]
std::thread_local! {
    /// The most recent NUFFT plan of this thread (see [`with_nufft_plan`]).
    static NUFFT_PLAN: core::cell::RefCell<Option<super::nufft::Plan>> =
        const { core::cell::RefCell::new(None) };
}

/// Runs `f` on this thread's cached NUFFT plan when it was made for the same
/// configuration, kernel and terms, otherwise on a new one, which then
/// replaces it. A plan's buffers (its transposes, strengths and FFT plans,
/// about 8 MB for the S1 frame) are thus set up once for a run of frames,
/// as FFTW keeps its plans; every execution overwrites all of them, so the
/// output does not depend on what ran before (bit for bit, tested).
/// [`clear_plan_cache`] frees the plan.
#[cfg(feature = "std")]
fn with_nufft_plan<R>(
    config: &RadarConfig,
    kernel: super::nufft::Kernel,
    terms: usize,
    f: impl FnOnce(&mut super::nufft::Plan) -> Result<R, Error>,
) -> Result<R, Error> {
    let cached = NUFFT_PLAN.with(|c| c.borrow_mut().take());
    let mut plan = match cached {
        Some(p) if p.is_for(config, kernel, terms) => p,
        _ => super::nufft::Plan::new(config, kernel, terms)?,
    };
    let result = f(&mut plan);
    NUFFT_PLAN.with(|c| *c.borrow_mut() = Some(plan));
    result
}

/// This thread's oscillator scratch (see [`with_oscillator_scratch`]).
#[cfg(feature = "std")]
#[derive(Default)]
struct OscillatorBuffers {
    bank: std::vec::Vec<f32>,
    sums: std::vec::Vec<f32>,
    forms: std::vec::Vec<bool>,
    codes: std::vec::Vec<num_complex::Complex32>,
}

#[cfg(feature = "std")]
std::thread_local! {
    /// The oscillator method's scratch of this thread's last run.
    static OSCILLATOR_SCRATCH: core::cell::RefCell<OscillatorBuffers> =
        core::cell::RefCell::new(OscillatorBuffers::default());
}

/// Runs `f` on this thread's oscillator scratch, grown to what `paths`
/// need: its buffers (about 0.4 MB for the firmware scene) are allocated
/// and zeroed once for a run of frames instead of every frame. The method
/// writes every value it reads before reading it, so the output does not
/// depend on what ran before (bit for bit, tested). [`clear_plan_cache`]
/// frees it.
#[cfg(feature = "std")]
fn with_oscillator_scratch<R>(
    config: &RadarConfig,
    settings: oscillator::Settings,
    paths: &[Path],
    f: impl FnOnce(oscillator::Scratch<'_>) -> R,
) -> R {
    let len = oscillator::Scratch::lengths_for(config, settings, paths);
    OSCILLATOR_SCRATCH.with(|cell| {
        let mut buffers = cell.borrow_mut();
        let OscillatorBuffers {
            bank,
            sums,
            forms,
            codes,
        } = &mut *buffers;
        grow(bank, len.bank, 0.0);
        grow(sums, len.sums, 0.0);
        grow(forms, len.forms, false);
        grow(codes, len.codes, num_complex::Complex32::new(0.0, 0.0));
        f(oscillator::Scratch {
            bank: &mut bank[..len.bank],
            sums: &mut sums[..len.sums],
            forms: &mut forms[..len.forms],
            codes: &mut codes[..len.codes],
        })
    })
}

/// Grows `buffer` to at least `len` values (new ones `fill`), never shrinks.
#[cfg(feature = "std")]
fn grow<T: Clone>(buffer: &mut std::vec::Vec<T>, len: usize, fill: T) {
    if buffer.len() < len {
        buffer.resize(len, fill);
    }
}

/// Frees the NUFFT plan and the oscillator scratch [`run`] keeps for this
/// thread (they are rebuilt on the next run that needs them).
///
/// # Examples
/// ```
/// beatsim::synth::plan::clear_plan_cache();
/// ```
#[cfg(feature = "std")]
pub fn clear_plan_cache() {
    NUFFT_PLAN.with(|c| *c.borrow_mut() = None);
    OSCILLATOR_SCRATCH.with(|c| *c.borrow_mut() = OscillatorBuffers::default());
}
