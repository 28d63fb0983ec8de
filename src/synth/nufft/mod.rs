//! The NUFFT method: the cube as a batched 2-D type-1 non-uniform FFT
//! (`std` feature).
//!
//! When no path needs the chirp-to-chirp change of its beat frequency (range
//! migration of moving paths) nor the within-chirp curvature (coupling of
//! moving paths), the phase of path `p` in virtual channel `d` at fast-time
//! sample `k` and slow-time index `j` is
//! `θ_pd + x_p·k + y_p·j + ε_pd·k` (the exact per-pair phase polynomials):
//! every path is a point `(x_p, y_p)` of a 2-D non-uniform FFT whose
//! strengths are the per-channel constants, and the small per-channel rate
//! offsets `ε` (aperture delay, FDM carriers) are Taylor terms in
//! `k − k₀` ([`engine`]). The slow-time axis is the virtual chirp of one
//! channel: `L/M` chirps at `M·Tp` for TDM (the slot offset of Tx `m` goes
//! into the strength), every chirp for CDM (the codes combine the channels
//! afterwards) and FDM (one transform per transmitter, whose carrier sets
//! its Doppler).
//!
//! # Error
//! The kernel's measured error ([`Kernel::error_estimate`]) plus the Taylor
//! truncation `(π·ε_max·(K − 1))^T / T!`.

pub mod engine;

use std::vec::Vec;

use num_complex::Complex32;

pub use engine::{Engine, Kernel, Point};

use super::factored::Analysis;
use super::phase::{OffsetPolynomial, PhaseConstants};
use super::{rescale, scaled_gain};
use crate::config::RadarConfig;
use crate::effects::Effects;
use crate::error::{Error, buffer_len};
use crate::geometry::Vec3;
use crate::mimo::MimoScheme;
use crate::path::{Path, plane_wave_offset_m};
use crate::reference::{SynthesisOptions, SynthesisReport, is_kept, prepare};

/// Highest number of Taylor terms for the per-channel offsets.
pub const MAX_TERMS: usize = 4;

/// True when every path's phase is separable enough for the NUFFT method:
/// no chirp-to-chirp change of the beat frequency and no within-chirp
/// curvature (both need a moving path with range migration or coupling on).
pub fn is_eligible(effects: Effects, paths: &[Path]) -> bool {
    !((effects.range_migration || effects.range_doppler_coupling)
        && paths.iter().any(|p| p.range_rate_mps != 0.0))
}

/// The number of Taylor terms (1 ..= [`MAX_TERMS`]) whose truncation bound
/// fits `budget`, with that bound.
pub fn terms_for(analysis: &Analysis, samples: usize, budget: f64) -> Option<(usize, f64)> {
    (1..=MAX_TERMS)
        .map(|t| (t, analysis.truncation_bound(samples, t)))
        .find(|&(_, b)| b <= budget)
}

/// One transform of the plan: its engine and which transmitter it serves
/// (FDM) or `None` (all of them).
#[derive(Debug)]
struct Group {
    engine: Engine,
    tx: Option<usize>,
    output: Vec<Complex32>,
}

/// A planned NUFFT synthesis for one radar configuration.
#[derive(Debug)]
pub struct Plan {
    config: RadarConfig,
    kernel: Kernel,
    terms: usize,
    groups: Vec<Group>,
    strengths: Vec<Complex32>,
    points: Vec<Point>,
    scratch: Scratch,
}

/// Paths whose phases are formed per pass (their pair phases stay in L1).
const PATH_CHUNK: usize = 256;

/// The nearest 2⁻³² turn (modulo one turn) of a phase `|θ| < 2⁵¹` turns,
/// without branches (vectorizable): the round-to-integer of `θ` by the
/// 1.5·2⁵² addition, then that of the fractional part scaled by 2³² (both
/// exact), read from the low mantissa bits. Equal to
/// [`beatsim_kernels::turns_to_fixed32`] on that range.
#[inline(always)]
fn small_turns_to_fixed32(theta: f64) -> u32 {
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let fraction = theta - ((theta + MAGIC) - MAGIC);
    (fraction * 4_294_967_296.0 + MAGIC).to_bits() as u32
}

/// Per-chunk buffers of [`Plan::synthesize`].
#[derive(Debug, Default)]
struct Scratch {
    polys: Vec<(OffsetPolynomial, f64)>,
    rx_offsets: Vec<f64>,
    thetas: Vec<f64>,
    words: Vec<u32>,
    rates: Vec<f64>,
    sin: Vec<f32>,
    cos: Vec<f32>,
}

impl Plan {
    /// Plans the transforms for `config` with `kernel` and `terms` Taylor
    /// terms.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for `terms` outside `1 ..= MAX_TERMS`.
    pub fn new(config: &RadarConfig, kernel: Kernel, terms: usize) -> Result<Self, Error> {
        if terms == 0 || terms > MAX_TERMS {
            return Err(Error::OutOfRange {
                parameter: "terms",
                value: terms as f64,
                min: 1.0,
                max: MAX_TERMS as f64,
            });
        }
        let shape = config.raw_shape();
        let (num_tx, num_rx) = (config.array().num_tx(), config.array().num_rx());
        let k_len = shape.samples;
        let mut groups = Vec::new();
        match config.mimo() {
            MimoScheme::Tdm => {
                let j_len = shape.chirps / num_tx;
                groups.push(group(k_len, j_len, num_tx * num_rx, terms, kernel, None)?);
            }
            MimoScheme::Ddm | MimoScheme::Bpm => {
                groups.push(group(
                    k_len,
                    shape.chirps,
                    num_tx * num_rx,
                    terms,
                    kernel,
                    None,
                )?);
            }
            MimoScheme::Fdm { .. } => {
                for m in 0..num_tx {
                    groups.push(group(k_len, shape.chirps, num_rx, terms, kernel, Some(m))?);
                }
            }
        }
        Ok(Plan {
            config: config.clone(),
            kernel,
            terms,
            groups,
            strengths: Vec::new(),
            points: Vec::new(),
            scratch: Scratch::default(),
        })
    }

    /// True when this plan was made for `config`, `kernel` and `terms`.
    pub fn is_for(&self, config: &RadarConfig, kernel: Kernel, terms: usize) -> bool {
        self.kernel == kernel && self.terms == terms && self.config == *config
    }

    /// The kernel of this plan.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Taylor terms of this plan.
    pub fn terms(&self) -> usize {
        self.terms
    }

    /// Synthesizes the raw f32 cube (overwriting `out`).
    ///
    /// # Errors
    /// [`Error::BufferSize`] for a wrong `out`; [`Error::Inconsistent`] when
    /// a path is not eligible ([`is_eligible`]); as
    /// [`reference::synthesize_raw`](crate::reference::synthesize_raw).
    pub fn synthesize(
        &mut self,
        paths: &[Path],
        options: SynthesisOptions,
        out: &mut [Complex32],
    ) -> Result<SynthesisReport, Error> {
        let config = &self.config;
        let shape = config.raw_shape();
        buffer_len("raw cube", shape.len(), out.len())?;
        let (effects, error_bound_rad, skipped_paths) = prepare(config, paths, options)?;
        if !is_eligible(effects, paths) {
            return Err(Error::Inconsistent {
                what: "the NUFFT method needs paths without range migration and coupling curvature",
            });
        }
        let kept: Vec<&Path> = if skipped_paths == 0 {
            paths.iter().collect()
        } else {
            paths
                .iter()
                .filter(|p| is_kept(config, p, options.out_of_band))
                .collect()
        };
        let (num_tx, num_rx) = (config.array().num_tx(), config.array().num_rx());
        let k_len = shape.samples;
        let k0 = 0.5 * (k_len as f64 - 1.0);
        let tp = config.waveform().chirp_interval_s();
        let (gain, multiplier) = scaled_gain(config, paths);
        let scheme = config.mimo();
        if scheme != MimoScheme::Tdm {
            out.fill(Complex32::new(0.0, 0.0));
        }
        for g in &mut self.groups {
            let txs = match g.tx {
                Some(m) => m..m + 1,
                None => 0..num_tx,
            };
            let channels = txs.len() * num_rx;
            // Slow-time step of this group's index j, and the chirp-time offset of Tx m.
            let step = if scheme == MimoScheme::Tdm {
                num_tx as f64 * tp
            } else {
                tp
            };
            let slot_offset = |m: usize| match scheme {
                MimoScheme::Tdm if effects.tdm_slot_timing => m as f64 * tp,
                _ => 0.0,
            };
            g.engine.begin();
            let constants = PhaseConstants::new(config, effects);
            let array = config.array();
            let relative = |positions: &[Vec3]| -> Vec<Vec3> {
                positions.iter().map(|q| *q - positions[0]).collect()
            };
            let (rel_tx, rel_rx) = (
                relative(array.tx_positions_m()),
                relative(array.rx_positions_m()),
            );
            let terms = self.terms;
            let pairs = channels;
            let s = &mut self.scratch;
            for chunk in kept.chunks(PATH_CHUNK) {
                // The chunk's points and strengths, handed to the engine at
                // its end (static points are spread while in cache).
                self.points.clear();
                self.strengths.clear();
                // Pass 1: the point, and every pair's phase (turns) and rate offset.
                let len = chunk.len() * pairs;
                s.thetas.resize(len, 0.0);
                s.rates.resize(len, 0.0);
                let pair_slots = s
                    .thetas
                    .chunks_exact_mut(pairs)
                    .zip(s.rates.chunks_exact_mut(pairs));
                for (p, (thetas, rates)) in chunk.iter().zip(pair_slots) {
                    // The slot-free terms once per carrier, the element
                    // offsets from the positions relative to element 0.
                    let shared = constants
                        .single_carrier()
                        .then(|| constants.offset_terms(p, txs.start));
                    let plane_wave = p.plane_wave_directions();
                    s.polys.clear();
                    for m in txs.clone() {
                        let terms = shared.unwrap_or_else(|| constants.offset_terms(p, m));
                        let offset = match plane_wave {
                            Some((u, _)) => plane_wave_offset_m(u, rel_tx[m]),
                            None => p.tx_offset_m(array, m),
                        };
                        s.polys.push((terms.at(slot_offset(m)), offset));
                    }
                    // q₀ and the slow-time rate do not depend on the slot time.
                    let reference = s.polys[0].0;
                    let x = reference.q0;
                    let point = Point {
                        fast: x,
                        slow: reference.carrier1 * step,
                    };
                    let shift = g.engine.index_shift_turns(&point);
                    self.points.push(point);
                    s.rx_offsets.clear();
                    match plane_wave {
                        Some((_, u)) => s
                            .rx_offsets
                            .extend(rel_rx.iter().map(|r| plane_wave_offset_m(u, *r))),
                        None => s
                            .rx_offsets
                            .extend((0..num_rx).map(|n| p.rx_offset_m(array, n))),
                    }
                    let slots = thetas
                        .chunks_exact_mut(num_rx)
                        .zip(rates.chunks_exact_mut(num_rx));
                    for ((poly, tx_offset), (thetas, rates)) in s.polys.iter().zip(slots) {
                        let eps0 = poly.q0 - x;
                        for ((theta, rate), &rx_offset) in
                            thetas.iter_mut().zip(rates.iter_mut()).zip(&s.rx_offsets)
                        {
                            let delta = tx_offset + rx_offset;
                            let eps = eps0 + poly.q1 * delta;
                            *theta = poly.theta0
                                + delta * (poly.theta1 + delta * poly.theta2)
                                + eps * k0
                                + shift;
                            *rate = eps;
                        }
                    }
                }
                // Pass 2: the phase words, then the phasors (both vectorized).
                s.words.clear();
                s.words
                    .extend(s.thetas.iter().map(|&theta| small_turns_to_fixed32(theta)));
                s.sin.resize(len, 0.0);
                s.cos.resize(len, 0.0);
                beatsim_kernels::sincos_turns_fixed_slice(&s.words, &mut s.sin, &mut s.cos)?;
                // Pass 3: strengths and their Taylor terms (j2πε)^t / t!.
                if terms == 1 {
                    // Appended as computed (no zero fill first).
                    for (i, p) in chunk.iter().enumerate() {
                        let a = p.amplitude_v * gain;
                        let a = Complex32::new(a.re as f32, a.im as f32);
                        let range = i * pairs..(i + 1) * pairs;
                        let phasors = s.cos[range.clone()].iter().zip(&s.sin[range]);
                        self.strengths
                            .extend(phasors.map(|(c, s)| a * Complex32::new(*c, *s)));
                    }
                    g.engine.add_shifted(&self.points, &self.strengths);
                    continue;
                }
                self.strengths.resize(len * terms, Complex32::new(0.0, 0.0));
                let out_pairs = self.strengths.chunks_exact_mut(pairs * terms);
                for (i, (p, dst)) in chunk.iter().zip(out_pairs).enumerate() {
                    let a = p.amplitude_v * gain;
                    let a = Complex32::new(a.re as f32, a.im as f32);
                    let range = i * pairs..(i + 1) * pairs;
                    let phasors = s.cos[range.clone()].iter().zip(&s.sin[range.clone()]);
                    let slots = dst
                        .chunks_exact_mut(terms)
                        .zip(phasors.zip(&s.rates[range]));
                    for (o, ((c, s), rate)) in slots {
                        let mut c = a * Complex32::new(*c, *s);
                        o[0] = c;
                        let step = (core::f64::consts::TAU * rate) as f32;
                        for (t, o) in o.iter_mut().enumerate().skip(1) {
                            c = Complex32::new(-c.im * step, c.re * step) * (1.0 / t as f32);
                            *o = c;
                        }
                    }
                }
                g.engine.add_shifted(&self.points, &self.strengths);
            }
            if scheme == MimoScheme::Tdm {
                // The transform's `[j][m·R + n][k]` is the raw cube's
                // `[j·M + m][n][k]`: write it in place.
                g.engine.finish(out);
                continue;
            }
            let output_len = g.engine.output_len();
            g.output.resize(output_len, Complex32::new(0.0, 0.0));
            g.engine.finish(&mut g.output);
            // Place the group's channels into the raw cube.
            let j_len = g.output.len() / (channels * k_len);
            for j in 0..j_len {
                for (local, m) in txs.clone().enumerate() {
                    for n in 0..num_rx {
                        let src = &g.output[(j * channels + local * num_rx + n) * k_len..][..k_len];
                        match scheme {
                            MimoScheme::Tdm => {
                                let dst = shape.index(j * num_tx + m, n, 0);
                                out[dst..dst + k_len].copy_from_slice(src);
                            }
                            MimoScheme::Fdm { .. } => {
                                let dst = shape.index(j, m * num_rx + n, 0);
                                out[dst..dst + k_len].copy_from_slice(src);
                            }
                            MimoScheme::Ddm | MimoScheme::Bpm => {
                                let w = scheme.code(m, j, num_tx);
                                let w = Complex32::new(w.re as f32, w.im as f32);
                                let dst = shape.index(j, n, 0);
                                for (o, s) in out[dst..dst + k_len].iter_mut().zip(src) {
                                    *o += w * s;
                                }
                            }
                        }
                    }
                }
            }
        }
        rescale(out, multiplier);
        Ok(SynthesisReport {
            effects,
            error_bound_rad,
            skipped_paths,
        })
    }
}

fn group(
    k_len: usize,
    j_len: usize,
    channels: usize,
    terms: usize,
    kernel: Kernel,
    tx: Option<usize>,
) -> Result<Group, Error> {
    Ok(Group {
        engine: Engine::new(k_len, j_len, channels, terms, kernel)?,
        tx,
        // Allocated on first use: TDM transforms straight into the raw cube.
        output: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::small_turns_to_fixed32;

    #[test]
    fn small_turn_words_equal_the_kernel_conversion() {
        let mut state = 0x5eed_u64;
        let mut values = std::vec![0.0, -0.0, 0.5, -0.5, 1.0 / 8_589_934_592.0, 1e5 + 0.25];
        for i in 0..100_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            values.push(u * [1.0, 300.0, 4e5, 1e9][i % 4]);
        }
        for v in values {
            assert_eq!(
                small_turns_to_fixed32(v),
                beatsim_kernels::turns_to_fixed32(v),
                "{v:e}"
            );
        }
    }
}
