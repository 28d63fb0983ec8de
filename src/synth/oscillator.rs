//! The oscillator method: per Tx–Rx pair and path, one fast-time vector
//! carried from chirp to chirp by a second-order resonator (the recurrence
//! of a fixed per-sample phasor), with periodic exact re-seeding; paths
//! that do not move cost nothing per chirp.
//!
//! # Decomposition
//! Pair `(m, n)` is active in a chain of raw chirps `l_j = l₀ + j·s` (TDM:
//! every `M`-th chirp from `l₀ = m`; CDM and FDM: every chirp), at times
//! `t_j = t₀ + jΔ` (`Δ = s·Tp`; the effective chirp times of the exact model). Its row at step `j`
//! receives from path `p` the tone
//! `c·e^{j2π(p₀(t_j) + p₁(t_j)k + p₂k²)}` (the pair phase of the factored method): the
//! rate `p₁(t) = q₀ + q₁t` is linear in `t` (range migration), `p₂` does
//! not depend on `t`, and the row constant
//! `p₀(t) = frac(c₀ + c₁t) + r₀ + r₁t + r₂t²` is quadratic. So from one step
//! to the next the contribution `z_j[k]` is multiplied by
//! `w[k] = e^{j2π(Δ₀ + q₁Δ·k)}` — exactly, when `r₂ = 0`, with
//! `Δ₀ = (c₁ + r₁)Δ`. `r₂ = −½μ(2v/c)²` (residual video phase under range
//! migration) makes the step phase drift by `2r₂Δ²` per step. A segment of
//! `n` steps is seeded in its middle step `s = j₀ + ⌊n/2⌋` and uses the
//! tangent there, `Δ₀ = (c₁ + r₁)Δ + 2r₂Δ·t_s`, which leaves the phase
//! error `r₂(t − t_s)²`, between 0 and `r₂(Δd)²` for rows at most `d`
//! steps from the seed; the seed's phase is raised by half of that, so the
//! error is at most `|r₂|(Δd)²/2` turns either way.
//!
//! Each segment seeds the bank exactly from the fixed-point tone kernel
//! ([`tones_to_tiled`]) at its middle step. Since `z_j[k] = z_s[k]·w[k]^{j−s}`
//! is a geometric sequence at every sample, it satisfies the real
//! three-term recurrence `z_{j+1} = 2cos θ·z_j − z_{j−1}` (`θ = arg w[k]`):
//! [`resonator::advance`] forms every step's sum over paths with one fused
//! multiply-subtract per path, component and sample (half the
//! multiplications of rotating by `w`), forwards from the seed and its
//! successor `z_s·w` to the segment's end and, from a copy of the seed,
//! backwards (successor `z_s·w̄`) to its start, so no row is more than
//! `⌊n/2⌋` steps from a seed (half the drift of seeding at the start, or
//! one seed where two were needed), and [`tiled_to_rows`] writes the sums
//! into the chain's rows (ascending, then descending; scaled back to
//! volts). The recurrence amplifies rounding by `1/|sin θ|`; each tile of 8
//! samples whose step phase lies nearer 0 or π than ±π/2 runs in the
//! shifted form instead (`z_{j+1} = z_{j−1} ± j·2 sin θ·z_j`, amplification
//! `1/|cos θ|`), chosen at the tile's first sample, so a step phase that
//! migrates across a row never nears the unstable points of its form. A
//! path with zero range rate has no time dependence at all: its
//! contributions to a pair, summed over the static paths once, are the
//! same in every step (the kernel's base vector).
//!
//! # Error bound (relative to the sum of the paths' amplitudes)
//! Every output sample is wrong by at most the bound times `Σ_p |a_p|`.
//! With `d = ⌊R/2⌋` for segments of `R` steps, each moving path `p`
//! contributes, weighted by `|a_p|`:
//! - its successor ([`ROTATION_ERROR`]) and per step its coefficient's
//!   phase slip ([`COEFFICIENT_PHASE_ERROR`]) and the kernel's rounding
//!   ([`resonator::step_rounding`]), all amplified by the path's `A_p`
//!   ([`Analysis::weighted_amplification`]);
//! - the tangent: `2π·|r₂,p|·(Δd)²/2`;
//! - shared phasors: a transmitter's receivers share the step phasors of
//!   its receiver 0; their step phases differ by the residual video
//!   phase's `r₁` across the aperture, [`Analysis::rate_spread`] turns per
//!   step, so `2π·spread·(d + A)`;
//!
//! and every path the f32 evaluation ([`Analysis::evaluation_bound`]:
//! seeds, codes, and the summation, which grows with the number of terms
//! summed); all times the transmitters meeting in one raw row (CDM).

use beatsim_kernels::QuadraticTone;
use beatsim_kernels::factored::{tiled_index, tiled_len, tiles, tones_to_tiled};
use beatsim_kernels::oscillator::{Chain, RowUpdate, sums_len, tiled_to_rows};
use beatsim_kernels::resonator::{self, ResonatorBank, Successors};
use num_complex::Complex32;

use super::phase::PhaseConstants;
use super::{frac, scaled_gain};
use crate::config::RadarConfig;
use crate::effects::Effects;
use crate::error::{Error, buffer_len};
use crate::mimo::MimoScheme;
use crate::path::Path;
use crate::reference::{SynthesisOptions, SynthesisReport, chirp_times, is_kept};
use crate::screen::prepare_capable;

/// Relative error of a seed's successor, the seed times its step phasor
/// (the resonator's second starting value):
/// the f32 phasor, rounded once from f64 (≤ `√2·2⁻²⁵` = 4.2·10⁻⁸), and the
/// f32 complex product (≤ `√5·2⁻²⁴` = 1.33·10⁻⁷).
pub const ROTATION_ERROR: f64 = 1.8e-7;

/// Error of a resonator coefficient `2cos θ` or `2 sin θ`, rounded once
/// from f64 (≤ 2⁻²⁴ below 2).
pub const COEFFICIENT_ERROR: f64 = 5.97e-8;

/// Phase error per step, radians, that a coefficient wrong by
/// [`COEFFICIENT_ERROR`] gives a resonator, per unit of its amplification:
/// `2cos θ̂ = 2cos θ + δc` runs at `θ̂ = θ − δc/(2 sin θ)`, so the phase
/// slips by `|δc|/2 · 1/|sin θ|` per step (`1/|cos θ|` for the shifted
/// form's `2 sin θ`).
pub const COEFFICIENT_PHASE_ERROR: f64 = COEFFICIENT_ERROR / 2.0;

/// Error of one value from the tone kernel (f32 sin/cos ≤ 7.4·10⁻⁸ per
/// component, the amplitude product), relative to its amplitude.
pub const SEED_ERROR: f64 = 1.2e-7;

/// Error of a complex f32 product (`√5·2⁻²⁴`), here the CDM code.
pub const CDM_CODE_ERROR: f64 = 1.34e-7;

/// Unit roundoff of f32 (2⁻²⁴).
pub const UNIT_ROUNDOFF: f64 = 5.960_464_477_539_063e-8;

/// Moving paths whose vectors are held at once.
pub const PATH_CHUNK: usize = 64;

/// Planes of the bank scratch: the forward bank (vectors, successors),
/// the backward bank, the step phasors and the resonator coefficients.
const BANK_PLANES: usize = 11;

/// The bank's planes of `set` values each, from the front of `bank` (which
/// holds at least `BANK_PLANES·set`, as checked on entry).
fn bank_planes(bank: &mut [f32], set: usize) -> [&mut [f32]; BANK_PLANES] {
    let mut rest = bank;
    core::array::from_fn(|_| {
        let (plane, tail) = core::mem::take(&mut rest).split_at_mut(set);
        rest = tail;
        plane
    })
}

/// Static tones summed by the tone kernel per chunk.
pub const STATIC_CHUNK: usize = 16;

/// Settings of the oscillator method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Steps of a pair's chain between exact seeds (≥ 1; 1 seeds every
    /// step and never rotates).
    pub reseed_steps: usize,
}

/// What a frame needs from the oscillator method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Analysis {
    /// Paths with a non-zero range rate (the ones rotated per step).
    pub moving_paths: usize,
    /// Paths with zero range rate (summed once per pair).
    pub static_paths: usize,
    /// Largest `|r₂|` over the paths, turns/s².
    pub max_phase_curvature: f64,
    /// Longest step of a pair's chain, s.
    pub step_s: f64,
    /// Longest chain, steps.
    pub chain_steps: usize,
    /// Transmitters whose signals meet in one raw row (M for CDM, else 1).
    pub sources_per_row: usize,
    /// Largest difference, turns per step, between the step phase of a
    /// moving path through a pair and through the same transmitter's
    /// receiver 0, whose step phasors all the transmitter's pairs share:
    /// the residual video phase's `−μ·(2δ/c)·(2v/c)` across the aperture
    /// (~10⁻¹¹ turn for the S1 radar).
    pub rate_spread: f64,
    /// Largest change, turns, of a moving path's step phase across a
    /// row's samples (range migration, `q₁Δ·(samples − 1)`).
    pub step_phase_drift: f64,
    /// Largest factor by which a moving path's resonators amplify an error
    /// (see [`Analysis::weighted_amplification`]); 1 without moving paths.
    pub max_amplification: f64,
    /// `Σ |a_p|·A_p / Σ |a_p|`: the moving paths' amplifications `A_p`
    /// weighted by their amplitudes, over the amplitudes of all paths.
    /// `A_p = 1/sin(μ − ε)`, worst over the transmitters: each tile of 8
    /// samples runs in the form whose unstable points (0 and π for the
    /// plain form, ±π/2 for the shifted one) lie farther from its first
    /// sample's step phase, at an angular distance `μ ≥ π/4` — at least
    /// what is left of sample 0's distance after the step phase's moves
    /// across the row ([`Analysis::step_phase_drift`]) and the frame (the
    /// residual video phase's curvature); `ε` is its move across the
    /// tile's 8 samples; infinite when `ε ≥ μ`.
    pub weighted_amplification: f64,
    /// `Σ |a_p|·|r₂,p| / Σ |a_p|`, turns/s²: the chord's curvature
    /// weighted alike (static paths count 0).
    pub weighted_phase_curvature: f64,
    /// `Σ |a_p|·spread_p / Σ |a_p|`, turns per step (see
    /// [`Analysis::rate_spread`]).
    pub weighted_rate_spread: f64,
}

/// `1/sin(μ − ε)` for an angular margin `μ` and a drift `ε` (radians),
/// infinite when nothing is left of the margin.
fn amplification(margin: f64, drift: f64) -> f64 {
    let left = margin - drift;
    if left > 0.0 {
        1.0 / libm::sin(left)
    } else {
        f64::INFINITY
    }
}

impl Analysis {
    /// Scans the (valid) paths.
    pub fn new(config: &RadarConfig, effects: Effects, paths: &[Path]) -> Self {
        let constants = PhaseConstants::new(config, effects);
        let array = config.array();
        let num_tx = array.num_tx();
        let (mut step_s, mut chain_steps) = (0.0_f64, 0);
        // Per transmitter: its chain's step and latest seed time, s.
        let mut chains = [(0.0_f64, 0.0_f64); crate::array::MAX_TX];
        for (tx, slot) in chains.iter_mut().enumerate().take(num_tx) {
            let c = PairChain::new(config, effects, tx, 0);
            step_s = step_s.max(c.step_s);
            chain_steps = chain_steps.max(c.steps);
            let last = c.time(c.steps.saturating_sub(1));
            *slot = (c.step_s, libm::fabs(c.t0).max(libm::fabs(last)));
        }
        let mut moving_paths = 0;
        let mut max_phase_curvature: f64 = 0.0;
        let mut rate_spread: f64 = 0.0;
        let mut step_phase_drift: f64 = 0.0;
        let mut max_amplification: f64 = 1.0;
        let (mut amplified, mut curved, mut spread_sum, mut total) = (0.0, 0.0, 0.0, 0.0);
        let span = config.raw_shape().samples.saturating_sub(1) as f64;
        let tau = core::f64::consts::TAU;
        for p in paths {
            let weight = p.amplitude_v.norm();
            total += weight;
            if p.range_rate_mps == 0.0 {
                continue;
            }
            moving_paths += 1;
            let (_, q1, _, phase) = constants.pair(p, 0, 0.0);
            let curvature = libm::fabs(phase.rest2);
            max_phase_curvature = max_phase_curvature.max(curvature);
            step_phase_drift = step_phase_drift.max(libm::fabs(q1) * step_s * span);
            let (mut path_amplification, mut path_spread): (f64, f64) = (1.0, 0.0);
            for (tx, &(step, latest)) in chains.iter().enumerate().take(num_tx) {
                let rest1 = |rx| {
                    let delta = p.half_path_offset_m(array, tx, rx);
                    constants.pair(p, tx, delta).3.rest1
                };
                let reference = rest1(0);
                for rx in 1..array.num_rx() {
                    path_spread = path_spread.max(libm::fabs(rest1(rx) - reference) * step_s);
                }
                // The step phase as `Frame::run` forms it (receiver 0's
                // pair), here at t = 0; the seeds' times move it by
                // `2r₂Δ·t`.
                let delta = p.half_path_offset_m(array, tx, 0);
                let (_, q1, _, phase) = constants.pair(p, tx, delta);
                let d0 = (phase.carrier1 + phase.rest1) * step;
                let quarter = libm::fabs(frac(4.0 * d0));
                let margin = (1.0 - quarter) * core::f64::consts::FRAC_PI_2;
                // Radians the step phase moves per sample (migration) and
                // at the seeds' times (the residual video phase).
                let per_sample = tau * libm::fabs(q1) * step;
                let timing = tau * 2.0 * libm::fabs(phase.rest2) * step * latest;
                // Each tile takes its form at its first sample, so its
                // margin there is at least π/4, and at least what is left
                // of sample 0's; its other samples move it further.
                let start = (margin - timing - per_sample * span).max(core::f64::consts::FRAC_PI_4);
                let within = per_sample * (beatsim_kernels::factored::TILE - 1) as f64;
                path_amplification = path_amplification.max(amplification(start, within));
            }
            rate_spread = rate_spread.max(path_spread);
            max_amplification = max_amplification.max(path_amplification);
            amplified += weight * path_amplification;
            curved += weight * curvature;
            spread_sum += weight * path_spread;
        }
        // Weights over all paths' amplitudes (none when they are all 0).
        let share = |x: f64| if total > 0.0 { x / total } else { 0.0 };
        Analysis {
            moving_paths,
            static_paths: paths.len() - moving_paths,
            max_phase_curvature,
            step_s,
            chain_steps,
            sources_per_row: if config.mimo().is_cdm() { num_tx } else { 1 },
            rate_spread,
            step_phase_drift,
            max_amplification,
            weighted_amplification: share(amplified),
            weighted_phase_curvature: share(curved),
            weighted_rate_spread: share(spread_sum),
        }
    }

    /// Bound of the f32 evaluation apart from drift and chord, relative to
    /// the sum of the row's path amplitudes: a seed or phasor from the tone
    /// kernel ([`SEED_ERROR`]), a CDM code multiplication, and the f32
    /// summation. A sum whose terms pass through at most `d` roundings is
    /// wrong by at most `d·2⁻²⁴·Σ|term|`: a static tone passes through the
    /// tone kernel's sum of its chunk ([`STATIC_CHUNK`]), the compensated
    /// chunk sum (2), then, as the base, the resonator kernel's sum
    /// ([`resonator::BASE_SUM_DEPTH`]) and the scaling into the rows (1); a
    /// moving vector through the kernel's sum ([`resonator::sum_depth`] of
    /// a chunk) and one scaling or addition into the rows per chunk of
    /// [`PATH_CHUNK`].
    pub fn evaluation_bound(&self) -> f64 {
        let statics = if self.static_paths > 0 {
            self.static_paths.min(STATIC_CHUNK) + 3 + resonator::BASE_SUM_DEPTH
        } else {
            0
        };
        let moving = if self.moving_paths > 0 {
            resonator::sum_depth(self.moving_paths.min(PATH_CHUNK))
                + self.moving_paths.div_ceil(PATH_CHUNK)
        } else {
            0
        };
        let depth = statics.max(moving).max(1) as f64;
        let code = if self.sources_per_row > 1 {
            CDM_CODE_ERROR
        } else {
            0.0
        };
        SEED_ERROR + code + depth * UNIT_ROUNDOFF
    }

    /// Bound of the tangent approximation up to `distance` steps from a
    /// seed, relative to the sum of all paths' amplitudes: step phasors
    /// with the phase slope at the seed leave the curvature
    /// `r₂(t − t_seed)²`, between 0 and `r₂(Δ·distance)²`; the seed's phase
    /// is offset by half of that, so a path is wrong by at most
    /// `|r₂|(Δ·d)²/2` turns of its amplitude (weighted by
    /// [`Analysis::weighted_phase_curvature`]).
    pub fn chord_bound(&self, distance: usize) -> f64 {
        let span = self.step_s * distance as f64;
        core::f64::consts::TAU * self.weighted_phase_curvature * span * span / 2.0
    }
}

impl Settings {
    /// The longest segments whose error bound fits `tolerance`, with that
    /// bound; `None` when even one-step segments (every row seeded) exceed
    /// it.
    pub fn for_tolerance(analysis: &Analysis, tolerance: f64) -> Option<(Self, f64)> {
        let budget = tolerance / analysis.sources_per_row as f64 - analysis.evaluation_bound();
        if budget.is_nan() || budget <= 0.0 {
            return None;
        }
        let longest = analysis.chain_steps.max(1);
        let fits = |r: usize| {
            let s = Settings { reseed_steps: r };
            s.error_bound(analysis) <= tolerance
        };
        // The bound grows with R: the largest R that fits, by bisection.
        let (mut lo, mut hi) = (1, longest);
        if fits(hi) {
            lo = hi;
        }
        while lo < hi {
            let mid = (lo + hi).div_ceil(2);
            if fits(mid) { lo = mid } else { hi = mid - 1 }
        }
        let settings = Settings { reseed_steps: lo };
        Some((settings, settings.error_bound(analysis)))
    }

    /// The error bound of these settings, relative to the sum of the
    /// paths' amplitudes (the error of any output sample is at most the
    /// bound times `Σ|a_p|`): segments of `R` steps are seeded in their
    /// middle step, so no row is more than `d = ⌊R/2⌋` steps from its seed.
    /// Each moving path adds its own errors, weighted by its amplitude: its
    /// successor's ([`ROTATION_ERROR`]) and, per step, its coefficient's
    /// ([`COEFFICIENT_PHASE_ERROR`]) and the kernel's rounding, all
    /// amplified by its `A_p` ([`Analysis::weighted_amplification`]); its
    /// chord ([`Analysis::chord_bound`]); the shared phasors' spread.
    pub fn error_bound(&self, analysis: &Analysis) -> f64 {
        let d = self.reseed_steps.max(1) / 2;
        // With d = 0 every row is a seed: nothing comes from a recurrence.
        let moving = if analysis.moving_paths > 0 && d > 0 {
            let per_step = COEFFICIENT_PHASE_ERROR + resonator::step_rounding(2.0);
            let recurrence = (ROTATION_ERROR + d.saturating_sub(1) as f64 * per_step)
                * analysis.weighted_amplification;
            let spread = if analysis.weighted_rate_spread > 0.0 {
                core::f64::consts::TAU
                    * analysis.weighted_rate_spread
                    * (d as f64 + analysis.max_amplification)
            } else {
                0.0
            };
            recurrence + analysis.chord_bound(d) + spread
        } else {
            0.0
        };
        analysis.sources_per_row as f64 * (moving + analysis.evaluation_bound())
    }

    /// Exact seeds per pair chain of `steps` steps.
    pub fn seeds(&self, steps: usize) -> usize {
        steps.div_ceil(self.reseed_steps.max(1))
    }
}

/// One pair's chain of chirps and rows.
#[derive(Clone, Copy, Debug)]
struct PairChain {
    first_chirp: usize,
    chirp_stride: usize,
    steps: usize,
    /// Rows of the raw cube (step 0 and the stride).
    rows: (usize, usize),
    step_s: f64,
    /// Effective time of step 0, s.
    t0: f64,
}

impl PairChain {
    fn new(config: &RadarConfig, effects: Effects, tx: usize, rx: usize) -> Self {
        let shape = config.raw_shape();
        let num_tx = config.array().num_tx();
        let (first_chirp, chirp_stride) = match config.mimo() {
            MimoScheme::Tdm => (tx, num_tx),
            _ => (0, 1),
        };
        let steps = shape
            .chirps
            .saturating_sub(first_chirp)
            .div_ceil(chirp_stride);
        let channel = match config.mimo() {
            MimoScheme::Fdm { .. } => tx * config.array().num_rx() + rx,
            _ => rx,
        };
        let t_eff = |l: usize| {
            let (start, block) = chirp_times(config, l);
            if effects.tdm_slot_timing {
                start
            } else {
                block
            }
        };
        let t0 = t_eff(first_chirp);
        let step_s = if steps > 1 {
            t_eff(first_chirp + chirp_stride) - t0
        } else {
            0.0
        };
        PairChain {
            first_chirp,
            chirp_stride,
            steps,
            rows: (
                first_chirp * shape.channels + channel,
                chirp_stride * shape.channels,
            ),
            step_s,
            t0,
        }
    }

    fn time(&self, step: usize) -> f64 {
        self.t0 + step as f64 * self.step_s
    }
}

/// Caller-provided scratch of the oscillator method (lengths from
/// [`Scratch::lengths`]).
#[derive(Debug)]
pub struct Scratch<'a> {
    /// The bank: the resonators' vectors and successors, their backward
    /// copies, the step phasors and the coefficients, eleven tiled planes
    /// of [`tiled_len`]`(V, samples)` for up to `V` ≤ [`PATH_CHUNK`] moving
    /// paths at once (see [`Scratch::lengths_for`]).
    pub bank: &'a mut [f32],
    /// Per pair, the static paths' sum and its compensation (four planes of
    /// [`tiled_len`]`(1, samples)`); then the step sums (two planes of
    /// [`sums_len`]`(R, samples)`).
    pub sums: &'a mut [f32],
    /// The resonators' form of every tile of the `V` vectors (see
    /// [`ResonatorBank::shifted`]).
    pub forms: &'a mut [bool],
    /// The MIMO code of each step of a segment (CDM only; may be empty
    /// otherwise).
    pub codes: &'a mut [Complex32],
}

/// Lengths of the two [`Scratch`] buffers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ScratchLengths {
    /// `f32` values of [`Scratch::bank`].
    pub bank: usize,
    /// `f32` values of [`Scratch::sums`].
    pub sums: usize,
    /// Values of [`Scratch::forms`].
    pub forms: usize,
    /// Complex values of [`Scratch::codes`].
    pub codes: usize,
}

impl Scratch<'_> {
    /// The buffer lengths [`synthesize_with_scratch`] needs for any set of
    /// paths.
    pub fn lengths(config: &RadarConfig, settings: Settings) -> ScratchLengths {
        Self::lengths_with_bank(config, settings, PATH_CHUNK)
    }

    /// The buffer lengths [`synthesize_with_scratch`] needs for `paths`:
    /// the bank holds eleven planes of up to [`PATH_CHUNK`] moving paths'
    /// vectors, so fewer moving paths need less of it (a bank of
    /// [`Scratch::lengths`] fits any paths).
    ///
    /// # Examples
    /// ```
    /// # #[cfg(feature = "std")] {
    /// use beatsim::bench::scenes::{firmware_paths, s1_chamber_radar};
    /// use beatsim::synth::oscillator::{Scratch, Settings};
    /// let config = s1_chamber_radar().unwrap();
    /// let settings = Settings { reseed_steps: 64 };
    /// let paths = firmware_paths().unwrap();
    /// let some = Scratch::lengths_for(&config, settings, &paths);
    /// let any = Scratch::lengths(&config, settings);
    /// assert!(some.bank < any.bank && some.sums == any.sums);
    /// # }
    /// ```
    pub fn lengths_for(config: &RadarConfig, settings: Settings, paths: &[Path]) -> ScratchLengths {
        let moving = paths.iter().filter(|p| p.range_rate_mps != 0.0).count();
        Self::lengths_with_bank(config, settings, moving.min(PATH_CHUNK))
    }

    fn lengths_with_bank(
        config: &RadarConfig,
        settings: Settings,
        vectors: usize,
    ) -> ScratchLengths {
        let shape = config.raw_shape();
        let steps = settings.reseed_steps.clamp(1, shape.chirps.max(1));
        ScratchLengths {
            bank: BANK_PLANES * tiled_len(vectors, shape.samples),
            forms: vectors * tiles(shape.samples),
            sums: 4 * tiled_len(1, shape.samples) * config.array().virtual_channels()
                + 2 * sums_len(steps, shape.samples),
            codes: if config.mimo().is_cdm() { steps } else { 0 },
        }
    }
}

/// Synthesizes the raw f32 cube with the oscillator method, using
/// caller-provided scratch; the report is the model's (see
/// [`Settings::error_bound`] for the method's).
///
/// # Errors
/// [`Error::BufferSize`] for a wrong `out` or scratch length;
/// [`Error::ZeroCount`] for `reseed_steps = 0`; as
/// [`reference::synthesize_raw`](crate::reference::synthesize_raw).
pub fn synthesize_with_scratch(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
    settings: Settings,
    out: &mut [Complex32],
    scratch: Scratch<'_>,
) -> Result<SynthesisReport, Error> {
    run(
        config,
        paths,
        options,
        settings,
        RowUpdate::Write,
        out,
        scratch,
    )
}

/// Adds the paths' contribution to the raw f32 cube `out` (a cube from
/// another method, or a recorded background), with the oscillator method
/// and caller-provided scratch; `out` is left unchanged when no path is
/// kept. As [`synthesize_with_scratch`] otherwise.
///
/// # Errors
/// As [`synthesize_with_scratch`].
pub fn add_with_scratch(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
    settings: Settings,
    out: &mut [Complex32],
    scratch: Scratch<'_>,
) -> Result<SynthesisReport, Error> {
    run(
        config,
        paths,
        options,
        settings,
        RowUpdate::Add,
        out,
        scratch,
    )
}

/// [`synthesize_with_scratch`] (`update` = write) or [`add_with_scratch`].
fn run(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
    settings: Settings,
    update: RowUpdate,
    out: &mut [Complex32],
    scratch: Scratch<'_>,
) -> Result<SynthesisReport, Error> {
    let shape = config.raw_shape();
    buffer_len("raw cube", shape.len(), out.len())?;
    if settings.reseed_steps == 0 {
        return Err(Error::ZeroCount {
            parameter: "reseed_steps",
        });
    }
    let lengths = Scratch::lengths_for(config, settings, paths);
    for (parameter, needed, actual) in [
        ("oscillator bank scratch", lengths.bank, scratch.bank.len()),
        (
            "oscillator form scratch",
            lengths.forms,
            scratch.forms.len(),
        ),
    ] {
        if actual < needed {
            return Err(Error::BufferSize {
                parameter,
                expected: needed,
                actual,
            });
        }
    }
    buffer_len("oscillator sums scratch", lengths.sums, scratch.sums.len())?;
    buffer_len(
        "oscillator code scratch",
        lengths.codes,
        scratch.codes.len(),
    )?;
    let (effects, error_bound_rad, skipped_paths) =
        prepare_capable(config, paths, options, super::SHARED_PATH_EFFECTS)?;
    let (gain, multiplier) = scaled_gain(config, paths);
    let kept = |p: &&Path| skipped_paths == 0 || is_kept(config, p, options.out_of_band);
    if shape.samples == 0 || !paths.iter().any(|p| kept(&p)) {
        if update == RowUpdate::Write {
            out.fill(Complex32::new(0.0, 0.0));
        }
    } else {
        let frame = Frame {
            config,
            effects,
            settings,
            gain,
            multiplier,
            update,
        };
        frame.run(paths.iter().filter(kept), scratch, out);
    }
    Ok(SynthesisReport {
        effects,
        error_bound_rad,
        skipped_paths,
    })
}

/// The oscillator method with its scratch allocated internally.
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
    with_scratch(config, settings, paths, |scratch| {
        synthesize_with_scratch(config, paths, options, settings, out, scratch)
    })
}

/// [`add_with_scratch`] with its scratch allocated internally.
///
/// # Errors
/// As [`synthesize_with_scratch`].
///
/// # Examples
/// ```
/// # #[cfg(feature = "std")] {
/// use beatsim::bench::scenes::{firmware_paths, s1_chamber_radar};
/// use beatsim::reference::SynthesisOptions;
/// use beatsim::synth::oscillator::{self, Settings};
/// use num_complex::Complex32;
/// let config = s1_chamber_radar().unwrap();
/// let paths = firmware_paths().unwrap();
/// let options = SynthesisOptions::default();
/// let settings = Settings { reseed_steps: 16 };
/// let mut whole = vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
/// oscillator::synthesize(&config, &paths, options, settings, &mut whole).unwrap();
/// // The same cube, built in two parts.
/// let mut parts = vec![Complex32::new(0.0, 0.0); whole.len()];
/// oscillator::synthesize(&config, &paths[..8], options, settings, &mut parts).unwrap();
/// oscillator::add(&config, &paths[8..], options, settings, &mut parts).unwrap();
/// let worst = whole.iter().zip(&parts).map(|(a, b)| (a - b).norm()).fold(0.0, f32::max);
/// assert!(worst < 1e-8, "{worst}");
/// # }
/// ```
#[cfg(feature = "alloc")]
pub fn add(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
    settings: Settings,
    out: &mut [Complex32],
) -> Result<SynthesisReport, Error> {
    with_scratch(config, settings, paths, |scratch| {
        add_with_scratch(config, paths, options, settings, out, scratch)
    })
}

/// Runs `f` on freshly allocated scratch for `settings`.
#[cfg(feature = "alloc")]
fn with_scratch<R>(
    config: &RadarConfig,
    settings: Settings,
    paths: &[Path],
    f: impl FnOnce(Scratch<'_>) -> R,
) -> R {
    let len = Scratch::lengths_for(config, settings, paths);
    let mut bank = alloc::vec![0.0_f32; len.bank];
    let mut sums = alloc::vec![0.0_f32; len.sums];
    let mut codes = alloc::vec![Complex32::new(0.0, 0.0); len.codes];
    let mut forms = alloc::vec![false; len.forms];
    f(Scratch {
        bank: &mut bank,
        sums: &mut sums,
        forms: &mut forms,
        codes: &mut codes,
    })
}

/// Writes the step phasor `w[k] = e^{j2π(d0 + rate·k)}` of vector `v` of a
/// tiled set of `count` into the planes, each tile's form and its resonator
/// coefficients (see [`resonator`](beatsim_kernels::resonator)): a tile
/// whose first step phase lies nearer 0 or π than ±π/2 (`|Re w| > |Im w|`)
/// runs shifted, with `2 Im w`, the others plainly with `2 Re w`. f64
/// rotation from an exact f64 start (set-up work, once per vector and
/// segment), each value rounded once to f32 (≤ 2⁻²⁵ per phasor component,
/// ≤ 2⁻²⁴ per coefficient).
fn step_phasors(
    (d0, rate): (f64, f64),
    (count, v): (usize, usize),
    samples: usize,
    (re, im, coefficient, forms): (&mut [f32], &mut [f32], &mut [f32], &mut [bool]),
) {
    let turn = |x: f64| {
        let (s, c) = libm::sincos(core::f64::consts::TAU * frac(x));
        num_complex::Complex64::new(c, s)
    };
    // Powers step^i for the 8 lanes of a tile, and the tile-to-tile step.
    let step = turn(rate);
    let (mut pow_re, mut pow_im) = ([0.0_f64; 8], [0.0_f64; 8]);
    let mut p = num_complex::Complex64::new(1.0, 0.0);
    for i in 0..8 {
        (pow_re[i], pow_im[i]) = (p.re, p.im);
        p *= step;
    }
    let tile_step = p;
    /// Tiles between exact f64 restarts (bounds the f64 drift far below
    /// f32 resolution).
    const RESTART_TILES: usize = 8;
    let mut base = turn(d0);
    for t in 0..samples.div_ceil(8) {
        if t % RESTART_TILES == 0 && t > 0 {
            base = turn(d0 + rate * (8 * t) as f64);
        }
        let at = tiled_index(count, v, 8 * t);
        let shifted = libm::fabs(base.re) > libm::fabs(base.im);
        forms[t * count + v] = shifted;
        // Whole tiles through fixed-size arrays (vectorised, no masks).
        let (mut tr, mut ti, mut tc) = ([0.0_f32; 8], [0.0_f32; 8], [0.0_f32; 8]);
        for i in 0..8 {
            let w_re = base.re * pow_re[i] - base.im * pow_im[i];
            let w_im = base.re * pow_im[i] + base.im * pow_re[i];
            tr[i] = w_re as f32;
            ti[i] = w_im as f32;
            tc[i] = (2.0 * if shifted { w_im } else { w_re }) as f32;
        }
        // Whole tiles, the padding lanes too (with the phasor's values past
        // the row), so that no lane of a reused scratch keeps stale values.
        re[at..at + 8].copy_from_slice(&tr);
        im[at..at + 8].copy_from_slice(&ti);
        coefficient[at..at + 8].copy_from_slice(&tc);
        base *= tile_step;
    }
}

/// `s += x` with Kahan compensation carried in `c`.
fn kahan(s: &mut f32, c: &mut f32, x: f32) {
    let y = x - *c;
    let t = *s + y;
    *c = (t - *s) - y;
    *s = t;
}

const ZERO_TONE: QuadraticTone = QuadraticTone {
    phase: 0,
    rate: 0,
    curvature: 0,
    amplitude: Complex32::new(0.0, 0.0),
};

/// One leg of a seeded segment in [`Frame::run`]: its direction in time
/// (backwards: one step is taken unrecorded first, from the seed itself),
/// codes, and its rows.
struct Leg<'a> {
    backwards: bool,
    codes: Option<&'a [Complex32]>,
    steps: usize,
    first: usize,
}

/// The per-frame constants.
struct Frame<'a> {
    config: &'a RadarConfig,
    effects: Effects,
    settings: Settings,
    /// Receiver voltage gain times the internal amplitude scaling.
    gain: f64,
    /// Output multiplier undoing the internal scaling.
    multiplier: f32,
    /// Whether the cube is overwritten or added to.
    update: RowUpdate,
}

impl Frame<'_> {
    /// The tone of path `p` through pair `(tx, rx)` at chain time `t`, its
    /// phase plus `r₂·span²/2` turns (`r₂` the pair's slow-time curvature:
    /// the centring offset of [`Analysis::chord_bound`]; `span = 0` for the
    /// exact tone).
    fn tone(
        &self,
        constants: &PhaseConstants,
        p: &Path,
        (tx, rx): (usize, usize),
        t: f64,
        span: f64,
    ) -> QuadraticTone {
        let delta = p.half_path_offset_m(self.config.array(), tx, rx);
        let (q0, q1, p2, phase) = constants.pair(p, tx, delta);
        let a = p.amplitude_v * self.gain;
        QuadraticTone::from_turns(
            phase.constant_turns(t) + 0.5 * phase.rest2 * span * span,
            q0 + q1 * t,
            p2,
            Complex32::new(a.re as f32, a.im as f32),
        )
    }

    /// Writes every row of the raw cube from `paths` (all kept, at least
    /// one): the static paths' base per pair, then the moving paths chunk by
    /// chunk, transmitter by transmitter, segment by segment — one set of
    /// step phasors per transmitter and segment, shared by its receivers —
    /// and receiver by receiver.
    fn run<'p>(
        &self,
        paths: impl Iterator<Item = &'p Path> + Clone,
        scratch: Scratch<'_>,
        out: &mut [Complex32],
    ) {
        let config = self.config;
        let samples = config.raw_shape().samples;
        let array = config.array();
        let scheme = config.mimo();
        let (num_tx, num_rx) = (array.num_tx(), array.num_rx());
        let constants = PhaseConstants::new(config, self.effects);
        let one = tiled_len(1, samples);
        let (bases, sums) = scratch.sums.split_at_mut(4 * one * num_tx * num_rx);
        let codes = scratch.codes;

        // The static paths' sum per pair, the same at every step.
        let has_base = paths.clone().any(|p| p.range_rate_mps == 0.0);
        if has_base {
            for (pair, base) in bases.chunks_exact_mut(4 * one).enumerate() {
                let (tx, rx) = (pair / num_rx, pair % num_rx);
                let statics = paths.clone().filter(|p| p.range_rate_mps == 0.0);
                self.static_base(&constants, statics, tx, rx, base);
            }
        }

        let r = self.settings.reseed_steps.max(1);
        let mut moving = paths.filter(|p| p.range_rate_mps != 0.0);
        let mut first_chunk = true;
        let mut chunk = [ZERO_TONE; PATH_CHUNK];
        let mut selected: [Option<&Path>; PATH_CHUNK] = [None; PATH_CHUNK];
        loop {
            let mut count = 0;
            while count < PATH_CHUNK {
                match moving.next() {
                    Some(p) => {
                        selected[count] = Some(p);
                        count += 1;
                    }
                    None => break,
                }
            }
            if count == 0 && !first_chunk {
                break;
            }
            let chosen = &selected[..count];
            let set = tiled_len(count, samples);
            // Forward bank (vectors, successors), backward bank, phasors
            // and coefficients: eleven planes of the chunk's size, next to
            // each other (planes a power of two apart would share cache
            // sets).
            let [
                z_re,
                z_im,
                zn_re,
                zn_im,
                back_re,
                back_im,
                backn_re,
                backn_im,
                w_re,
                w_im,
                coefficients,
            ] = bank_planes(&mut *scratch.bank, set);
            let forms = &mut scratch.forms[..count * tiles(samples)];
            for tx in 0..num_tx {
                let chain = PairChain::new(config, self.effects, tx, 0);
                let mut j0 = 0;
                while j0 < chain.steps {
                    let n = r.min(chain.steps - j0);
                    // Seeded in its middle step: `ahead` steps from the seed
                    // forwards, `behind` backwards (conjugate phasors).
                    let mid = j0 + n / 2;
                    let (ahead, behind) = (n - n / 2, n / 2);
                    let t_mid = chain.time(mid);
                    // Largest time from the seed (for the centring offset).
                    let span = chain.step_s * behind.max(ahead - 1) as f64;
                    let (wr, wi) = (&mut *w_re, &mut *w_im);
                    let coefficient = &mut *coefficients;
                    // The step phasors of receiver 0's pair, shared by the
                    // transmitter's receivers (see `Analysis::rate_spread`),
                    // with the phase slope at the seed, their coefficients
                    // and the form of each tile.
                    for (v, p) in chosen.iter().flatten().enumerate() {
                        let delta = p.half_path_offset_m(array, tx, 0);
                        let (_, q1, _, phase) = constants.pair(p, tx, delta);
                        let step = chain.step_s;
                        let d0 = (phase.carrier1 + phase.rest1) * step
                            + phase.rest2 * step * (2.0 * t_mid);
                        let planes = (&mut *wr, &mut *wi, &mut *coefficient, &mut *forms);
                        step_phasors((d0, q1 * step), (count, v), samples, planes);
                    }
                    // Codes of the steps ahead (from the seed on), then of
                    // those behind (from the seed's predecessor down).
                    let (codes_ahead, codes_behind) = if scheme.is_cdm() {
                        let code = |j: usize| {
                            let l = chain.first_chirp + j * chain.chirp_stride;
                            let c = scheme.code(tx, l, num_tx);
                            Complex32::new(c.re as f32, c.im as f32)
                        };
                        let (a, b) = codes[..n].split_at_mut(ahead);
                        for (i, wgt) in a.iter_mut().enumerate() {
                            *wgt = code(mid + i);
                        }
                        for (i, wgt) in b.iter_mut().enumerate() {
                            *wgt = code(mid - 1 - i);
                        }
                        (Some(&*a), Some(&*b))
                    } else {
                        (None, None)
                    };
                    for rx in 0..num_rx {
                        let (zr, zi) = (&mut *z_re, &mut *z_im);
                        for (slot, p) in chunk.iter_mut().zip(chosen.iter().flatten()) {
                            *slot = self.tone(&constants, p, (tx, rx), t_mid, span);
                        }
                        // Lengths match by construction.
                        let _ = tones_to_tiled(&chunk[..count], samples, zr, zi);
                        let (br, bi) = (&mut *back_re, &mut *back_im);
                        br.copy_from_slice(zr);
                        bi.copy_from_slice(zi);
                        let pair = tx * num_rx + rx;
                        let base = &bases[pair * 4 * one..pair * 4 * one + 2 * one];
                        let base = (first_chunk && has_base).then(|| base.split_at(one));
                        let writes = self.update == RowUpdate::Write;
                        let update = if writes && first_chunk && (!scheme.is_cdm() || tx == 0) {
                            RowUpdate::Write
                        } else {
                            RowUpdate::Add
                        };
                        let pair_chain = PairChain::new(config, self.effects, tx, rx);
                        let row = |j: usize| pair_chain.rows.0 + j * pair_chain.rows.1;
                        let multiplier = self.multiplier;
                        // One leg of the segment from the seed in `re`, `im`:
                        // its successors one phasor step away (forwards or
                        // backwards), a skipped step backwards (the seed
                        // itself), then `steps` rows from `first`.
                        let mut leg = |banks: [&mut [f32]; 4], leg: Leg<'_>| {
                            let [re, im, next_re, next_im] = banks;
                            let steps_len = sums_len(leg.steps, samples);
                            let (s_re, rest) = sums.split_at_mut(steps_len);
                            let s_im = &mut rest[..steps_len];
                            let bank = ResonatorBank {
                                re,
                                im,
                                next_re,
                                next_im,
                                coefficient: &*coefficient,
                                count,
                                samples,
                                shifted: &*forms,
                            };
                            let seeded = Successors::Phasors { re: wr, im: wi };
                            let successors = if leg.backwards {
                                // The seed itself, unrecorded.
                                let one_step = sums_len(1, samples);
                                let skipped = ResonatorBank {
                                    re: &mut *bank.re,
                                    im: &mut *bank.im,
                                    next_re: &mut *bank.next_re,
                                    next_im: &mut *bank.next_im,
                                    ..bank
                                };
                                let (r, i) = (&mut s_re[..one_step], &mut s_im[..one_step]);
                                let _ = resonator::advance(skipped, true, seeded, None, None, r, i);
                                Successors::Held
                            } else {
                                seeded
                            };
                            let _ = resonator::advance(
                                bank,
                                leg.backwards,
                                successors,
                                base,
                                leg.codes,
                                s_re,
                                s_im,
                            );
                            let rows = Chain {
                                first: leg.first,
                                stride: pair_chain.rows.1,
                                steps: leg.steps,
                                descending: leg.backwards,
                            };
                            let _ =
                                tiled_to_rows(s_re, s_im, samples, rows, update, multiplier, out);
                        };
                        // Forwards from the seed.
                        let forwards = Leg {
                            backwards: false,
                            codes: codes_ahead,
                            steps: ahead,
                            first: row(mid),
                        };
                        let (zn, zin) = (&mut *zn_re, &mut *zn_im);
                        leg([zr, zi, zn, zin], forwards);
                        // Backwards from its copy: the seed's predecessor
                        // first, then the rows down.
                        if behind > 0 {
                            let backwards = Leg {
                                backwards: true,
                                codes: codes_behind,
                                steps: behind,
                                first: row(mid - 1),
                            };
                            let (bn, bin) = (&mut *backn_re, &mut *backn_im);
                            leg([br, bi, bn, bin], backwards);
                        }
                    }
                    j0 += n;
                }
            }
            first_chunk = false;
            if count < PATH_CHUNK {
                break;
            }
        }
    }

    /// The sum of the static `paths` through pair `(tx, rx)` into `base`
    /// (two planes of the sum, two of its compensation): chunks of
    /// [`STATIC_CHUNK`] tones summed by the tone kernel, the chunk sums
    /// added with Kahan compensation (so the rounding does not grow with the
    /// number of static paths).
    fn static_base<'p>(
        &self,
        constants: &PhaseConstants,
        paths: impl Iterator<Item = &'p Path>,
        tx: usize,
        rx: usize,
        base: &mut [f32],
    ) {
        let samples = self.config.raw_shape().samples;
        let one = tiled_len(1, samples);
        base.fill(0.0);
        let (sum, comp) = base.split_at_mut(2 * one);
        let (sum_re, sum_im) = sum.split_at_mut(one);
        let (comp_re, comp_im) = comp.split_at_mut(one);
        let mut tones = [ZERO_TONE; STATIC_CHUNK];
        let mut count = 0;
        let mut row = [Complex32::new(0.0, 0.0); 256];
        let mut flush = |tones: &[QuadraticTone]| {
            let mut start = 0;
            while start < samples {
                let len = row.len().min(samples - start);
                let r = &mut row[..len];
                r.fill(Complex32::new(0.0, 0.0));
                beatsim_kernels::accumulate_tones_from(tones, start as u64, r);
                for (i, z) in r.iter().enumerate() {
                    let k = start + i;
                    kahan(&mut sum_re[k], &mut comp_re[k], z.re);
                    kahan(&mut sum_im[k], &mut comp_im[k], z.im);
                }
                start += len;
            }
        };
        for p in paths {
            tones[count] = self.tone(constants, p, (tx, rx), 0.0, 0.0);
            count += 1;
            if count == STATIC_CHUNK {
                flush(&tones);
                count = 0;
            }
        }
        if count > 0 {
            flush(&tones[..count]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec;

    /// Each tile takes the form farther from its first sample's unstable
    /// points, and the coefficients of that form; whole tiles are written,
    /// the padding lanes included.
    #[test]
    fn step_phasors_choose_each_tiles_form_at_its_first_sample() {
        // Phases 0.1 + 0.02k turns: the tiles start at 0.10, 0.26, 0.42,
        // 0.58 and 0.74 turn (36°, 94°, 151°, 209°, 266°).
        let (d0, rate, samples) = (0.1, 0.02, 36);
        let n = tiled_len(1, samples);
        let (mut re, mut im, mut c) = (vec![f32::NAN; n], vec![f32::NAN; n], vec![f32::NAN; n]);
        let mut forms = vec![false; tiles(samples)];
        step_phasors(
            (d0, rate),
            (1, 0),
            samples,
            (&mut re, &mut im, &mut c, &mut forms),
        );
        assert_eq!(forms, [true, false, true, true, false]);
        for k in 0..n {
            let (s, cos) = libm::sincos(core::f64::consts::TAU * (d0 + rate * k as f64));
            let want = if forms[k / 8] { 2.0 * s } else { 2.0 * cos };
            assert!((re[k] as f64 - cos).abs() < 1e-7, "re at {k}");
            assert!((im[k] as f64 - s).abs() < 1e-7, "im at {k}");
            assert!((c[k] as f64 - want).abs() < 2e-7, "coefficient at {k}");
        }
    }
}
