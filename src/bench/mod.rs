//! The speed-versus-error report (`std`): every synthesis method on the
//! standard 256 × 128 × 8 cube, for several path counts and tolerances,
//! timed (medians of repeated runs in one process) and checked against the
//! f64 reference.
//!
//! The error of a method is measured against the **exact** model (every
//! effect on), so it includes what the model left out; the S1-model rows
//! measure against S1 eq 21 (every effect off), the separable problem a
//! 3-D NUFFT solves. When the reference for the whole cube would take too
//! long, it is evaluated at [`SAMPLED_CELLS`] random cells
//! ([`reference::synthesize_raw_at`](crate::reference::synthesize_raw_at)).
//! `max_error` is the largest error over the cells compared, relative to the
//! RMS of the reference.

pub mod report;
pub mod scenes;

use std::string::String;
use std::time::Instant;
use std::vec::Vec;

use num_complex::{Complex, Complex32};

use crate::config::RadarConfig;
use crate::effects::{Effects, Fidelity};
use crate::error::Error;
use crate::path::Path;
use crate::reference::{OutOfBand, SynthesisOptions, synthesize_raw, synthesize_raw_at};
use crate::synth::plan::{self, Candidate, Method, Plan};

/// Cells of the cube compared when the full f64 reference is too costly.
pub const SAMPLED_CELLS: usize = 4096;

/// Path-samples above which the reference is sampled instead of complete.
const FULL_REFERENCE_LIMIT: f64 = 4e7;

/// Predicted run time above which a method is not run (reported as skipped).
pub const SKIP_ABOVE_S: f64 = 20.0;

/// Which signal model a row measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// The exact model; methods run with the effects the tolerance needs.
    Exact,
    /// S1 eq 21 (every effect off), the problem a 3-D NUFFT solves.
    S1Equation21,
}

impl Model {
    /// Name in reports.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Exact => "exact",
            Model::S1Equation21 => "s1-eq21",
        }
    }
}

/// One measured (or skipped) method.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Method name ([`Method::name`]).
    pub method: &'static str,
    /// Scene name.
    pub scene: &'static str,
    /// Signal model.
    pub model: Model,
    /// Paths.
    pub paths: usize,
    /// Requested tolerance.
    pub tolerance: f64,
    /// Median run time, s (`NaN` when skipped).
    pub median_s: f64,
    /// Path-samples per second (paths × cube samples / median).
    pub path_samples_per_s: f64,
    /// Relative RMS error against the reference.
    pub rel_rms_error: f64,
    /// Largest error relative to the reference RMS.
    pub max_error: f64,
    /// The method's error bound (model plus method).
    pub error_bound: f64,
    /// True on the planner's pick.
    pub chosen: bool,
    /// Runs in the median.
    pub runs: usize,
    /// True when the reference was evaluated at sampled cells only.
    pub sampled: bool,
    /// Free-form remark (e.g. why a method was skipped).
    pub note: String,
}

impl Row {
    /// The row as one JSON object (keys `method`, `paths`, `tolerance`,
    /// `median_s`, `path_samples_per_s`, `rel_rms_error`, `max_error`,
    /// `chosen`, plus `scene`, `model`, `error_bound`, `runs`, `sampled`,
    /// `note`).
    pub fn to_json(&self) -> String {
        let num = |x: f64| {
            if x.is_finite() {
                std::format!("{x:e}")
            } else {
                String::from("null")
            }
        };
        std::format!(
            "{{\"method\":\"{}\",\"paths\":{},\"tolerance\":{},\"median_s\":{},\"path_samples_per_s\":{},\"rel_rms_error\":{},\"max_error\":{},\"chosen\":{},\"scene\":\"{}\",\"model\":\"{}\",\"error_bound\":{},\"runs\":{},\"sampled\":{},\"note\":\"{}\"}}",
            self.method,
            self.paths,
            num(self.tolerance),
            num(self.median_s),
            num(self.path_samples_per_s),
            num(self.rel_rms_error),
            num(self.max_error),
            self.chosen,
            self.scene,
            self.model.name(),
            num(self.error_bound),
            self.runs,
            self.sampled,
            self.note.replace('"', "'"),
        )
    }
}

/// Median of a non-empty list of times.
fn median(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    let n = t.len();
    if n % 2 == 1 {
        t[n / 2]
    } else {
        0.5 * (t[n / 2 - 1] + t[n / 2])
    }
}

/// Times `f` repeatedly: at least 3 runs, more while under `budget_s`
/// (at most 15). Returns the median and the run count.
pub fn time_median(
    budget_s: f64,
    mut f: impl FnMut() -> Result<(), Error>,
) -> Result<(f64, usize), Error> {
    let mut times = Vec::new();
    let start = Instant::now();
    while times.len() < 3 || (start.elapsed().as_secs_f64() < budget_s && times.len() < 15) {
        let t = Instant::now();
        f()?;
        times.push(t.elapsed().as_secs_f64());
    }
    let runs = times.len();
    Ok((median(times), runs))
}

/// The reference for a scene: full cube or sampled cells.
pub struct Reference {
    /// Linear indices compared (empty: the whole cube).
    pub indices: Vec<usize>,
    /// Reference values at those cells (or the whole cube).
    pub values: Vec<Complex<f64>>,
}

impl Reference {
    /// Computes the reference of `paths` under `fidelity`.
    ///
    /// # Errors
    /// As the reference synthesizer.
    pub fn new(config: &RadarConfig, paths: &[Path], fidelity: Fidelity) -> Result<Self, Error> {
        let options = SynthesisOptions {
            fidelity,
            out_of_band: OutOfBand::Reject,
        };
        let n = config.raw_shape().len();
        if (paths.len() * n) as f64 <= FULL_REFERENCE_LIMIT {
            let mut values = std::vec![Complex::new(0.0, 0.0); n];
            synthesize_raw(config, paths, options, &mut values)?;
            Ok(Reference {
                indices: Vec::new(),
                values,
            })
        } else {
            // Deterministic sample of cells.
            let mut s = 0x9e37_79b9_7f4a_7c15_u64;
            let indices: Vec<usize> = (0..SAMPLED_CELLS)
                .map(|_| {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    (s % n as u64) as usize
                })
                .collect();
            let mut values = std::vec![Complex::new(0.0, 0.0); indices.len()];
            synthesize_raw_at(config, paths, options, &indices, &mut values)?;
            Ok(Reference { indices, values })
        }
    }

    /// Relative RMS error and relative max error of `cube` against it.
    pub fn errors(&self, cube: &[Complex32]) -> (f64, f64) {
        let (mut num, mut den, mut max) = (0.0, 0.0, 0.0_f64);
        let mut add = |x: Complex32, y: Complex<f64>| {
            let d = Complex::new(x.re as f64, x.im as f64) - y;
            num += d.norm_sqr();
            den += y.norm_sqr();
            max = max.max(d.norm());
        };
        if self.indices.is_empty() {
            for (x, y) in cube.iter().zip(&self.values) {
                add(*x, *y);
            }
        } else {
            for (i, y) in self.indices.iter().zip(&self.values) {
                add(cube[*i], *y);
            }
        }
        let count = if self.indices.is_empty() {
            self.values.len()
        } else {
            self.indices.len()
        } as f64;
        let rms = libm::sqrt(den / count);
        (libm::sqrt(num / den), max / rms)
    }

    /// True when only sampled cells are compared.
    pub fn sampled(&self) -> bool {
        !self.indices.is_empty()
    }
}

/// Measures every candidate method for `paths` at `tolerance` under
/// `model`, marking the planner's pick.
///
/// # Errors
/// As the methods and the reference.
pub fn measure(
    config: &RadarConfig,
    scene: &'static str,
    paths: &[Path],
    tolerance: f64,
    model: Model,
    reference: &Reference,
    budget_s: f64,
) -> Result<Vec<Row>, Error> {
    let (effects, model_bound, pick) = match model {
        Model::Exact => {
            let p = plan::plan(config, paths, tolerance)?;
            (p.effects, p.model_error_bound, Some(p.choice))
        }
        Model::S1Equation21 => (Effects::NONE, 0.0, None),
    };
    let method_tolerance = tolerance - model_bound;
    let mut cands: Vec<Candidate> = plan::candidates(config, effects, paths, method_tolerance)
        .into_iter()
        .collect();
    let pick = match pick {
        Some(p) => Some(p),
        None => cands
            .iter()
            .filter(|c| c.error_bound <= method_tolerance)
            .min_by(|a, b| a.predicted_s.total_cmp(&b.predicted_s))
            .copied(),
    };
    cands.sort_by(|a, b| a.predicted_s.total_cmp(&b.predicted_s));
    let mut rows = Vec::new();
    let mut cube = std::vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
    let path_samples = (paths.len() * cube.len()) as f64;
    for c in cands {
        let chosen = pick.map(|p| p.method == c.method).unwrap_or(false);
        let mut row = Row {
            method: c.method.name(),
            scene,
            model,
            paths: paths.len(),
            tolerance,
            median_s: f64::NAN,
            path_samples_per_s: f64::NAN,
            rel_rms_error: f64::NAN,
            max_error: f64::NAN,
            error_bound: model_bound + c.error_bound,
            chosen,
            runs: 0,
            sampled: reference.sampled(),
            note: String::new(),
        };
        if c.predicted_s > SKIP_ABOVE_S {
            row.note = std::format!("skipped: predicted {:.0} s", c.predicted_s);
            rows.push(row);
            continue;
        }
        let run_plan = Plan {
            effects,
            model_error_bound: model_bound,
            choice: c,
        };
        let run = |cube: &mut [Complex32]| {
            plan::run(config, paths, run_plan, OutOfBand::Reject, cube).map(|_| ())
        };
        // Warm-up run, also the one whose error is measured.
        run(&mut cube)?;
        let (rel, max) = reference.errors(&cube);
        let (t, runs) = time_median(budget_s, || run(&mut cube))?;
        row.median_s = t;
        row.path_samples_per_s = path_samples / t;
        row.rel_rms_error = rel;
        row.max_error = max;
        row.runs = runs;
        if c.error_bound > method_tolerance {
            row.note = String::from("bound above tolerance");
        }
        if let Method::Factored(s) = c.method {
            row.note = std::format!(
                "{}reseed {} {:?}",
                if row.note.is_empty() { "" } else { "; " },
                s.reseed_chirps,
                s.variant
            );
        }
        match c.method {
            Method::Oscillator(s) => row.note = std::format!("reseed {}", s.reseed_steps),
            Method::Nufft { kernel, terms } => {
                row.note = std::format!("w {} terms {}", kernel.width, terms)
            }
            Method::Hybrid {
                kernel,
                terms,
                settings,
            } => {
                row.note = std::format!(
                    "static: w {} terms {}; moving: reseed {} {:?}",
                    kernel.width,
                    terms,
                    settings.reseed_chirps,
                    settings.variant
                )
            }
            Method::HybridOscillator {
                kernel,
                terms,
                settings,
            } => {
                row.note = std::format!(
                    "static: w {} terms {}; moving: reseed {}",
                    kernel.width,
                    terms,
                    settings.reseed_steps
                )
            }
            _ => {}
        }
        rows.push(row);
    }
    Ok(rows)
}

/// The CPU model from `/proc/cpuinfo` (or "unknown").
pub fn cpu_name() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().into())
        })
        .unwrap_or_else(|| String::from("unknown"))
}

/// The S1 eq 21 model of a TDM frame on a filled λ/2 ULA as a 3-D type-1
/// NUFFT problem, for peers such as FINUFFT: the virtual cube is
/// `F[k][j][v] = Σ_p c_p e^{j2π(x_p k + y_p j + z_p v)}` over fast-time
/// sample `k`, virtual chirp `j` and virtual element `v = m·N_rx + n`, and
/// raw cell `(chirp j·M + m, receiver n, sample k)` holds `F[k][j][v]`.
#[derive(Clone, Debug, PartialEq)]
pub struct NufftProblem {
    /// `(x, y, z)` per path, cycles per sample, per virtual chirp, per element.
    pub points: Vec<[f64; 3]>,
    /// Strength per path, V.
    pub strengths: Vec<Complex<f64>>,
    /// Output grid `(K, J, V)`.
    pub modes: [usize; 3],
    /// Transmitters and receivers (to map raw cells).
    pub tx_rx: [usize; 2],
}

impl NufftProblem {
    /// Builds the problem from paths under S1 eq 21 (every effect off).
    ///
    /// # Errors
    /// [`Error::Inconsistent`] unless the scheme is TDM on a uniform λ/2
    /// line of virtual elements.
    pub fn s1_model(config: &RadarConfig, paths: &[Path]) -> Result<Self, Error> {
        use crate::synth::phase_terms;
        let array = config.array();
        let (m_tx, n_rx) = (array.num_tx(), array.num_rx());
        if config.mimo() != crate::mimo::MimoScheme::Tdm {
            return Err(Error::Inconsistent {
                what: "the NUFFT export needs TDM",
            });
        }
        let v_len = array.virtual_channels();
        let shape = config.raw_shape();
        let gain = config.front_end().rx_voltage_gain();
        let block = m_tx as f64 * config.waveform().chirp_interval_s();
        let mut points = Vec::with_capacity(paths.len());
        let mut strengths = Vec::with_capacity(paths.len());
        for p in paths {
            let (x, carrier0, carrier1, rest0) = phase_terms(config, Effects::NONE, p, 0, 0.0);
            let z = if v_len > 1 {
                let d1 = p.half_path_offset_m(array, 1 / n_rx, 1 % n_rx);
                let (_, c1, _, _) = phase_terms(config, Effects::NONE, p, 1 / n_rx, d1);
                crate::turns::frac(c1 - carrier0)
            } else {
                0.0
            };
            // Every element must follow the linear phase (a filled λ/2 line).
            for v in 0..v_len {
                let (m, n) = (v / n_rx, v % n_rx);
                let d = p.half_path_offset_m(array, m, n);
                let (_, cv, _, _) = phase_terms(config, Effects::NONE, p, m, d);
                if libm::fabs(crate::turns::frac(cv - carrier0 - z * v as f64)) > 1e-9 {
                    return Err(Error::Inconsistent {
                        what: "the NUFFT export needs a filled uniform virtual line",
                    });
                }
            }
            points.push([x, carrier1 * block, z]);
            let phase = core::f64::consts::TAU * (crate::turns::frac(carrier0) + rest0);
            strengths.push(p.amplitude_v * gain * Complex::from_polar(1.0, phase));
        }
        Ok(NufftProblem {
            points,
            strengths,
            modes: [shape.samples, shape.chirps / m_tx, v_len],
            tx_rx: [m_tx, n_rx],
        })
    }

    /// `F` at raw cell `index` by direct summation (f64).
    pub fn evaluate(&self, index: usize) -> Complex<f64> {
        let [k_len, _, _] = self.modes;
        let [m_tx, n_rx] = self.tx_rx;
        let (chirp, n, k) = (
            index / (n_rx * k_len),
            (index / k_len) % n_rx,
            index % k_len,
        );
        let (j, m) = (chirp / m_tx, chirp % m_tx);
        let v = m * n_rx + n;
        self.points
            .iter()
            .zip(&self.strengths)
            .map(|(pt, c)| {
                let turns = crate::turns::frac(pt[0] * k as f64)
                    + crate::turns::frac(pt[1] * j as f64)
                    + crate::turns::frac(pt[2] * v as f64);
                c * Complex::from_polar(1.0, core::f64::consts::TAU * turns)
            })
            .sum()
    }

    /// Writes the problem for `benches/peers/peers.py`: `meta.json`,
    /// `points.f64` (P × 3), `strengths.c128` (P), and the reference cells
    /// `ref_index.u64` and `ref_value.c128`.
    ///
    /// # Errors
    /// [`Error::Inconsistent`] on an I/O failure.
    pub fn export(
        &self,
        dir: &std::path::Path,
        reference: &Reference,
        tolerances: &[f64],
    ) -> Result<(), Error> {
        let io = |_| Error::Inconsistent {
            what: "cannot write the NUFFT problem files",
        };
        std::fs::create_dir_all(dir).map_err(io)?;
        let mut pts = Vec::new();
        for p in &self.points {
            for v in p {
                pts.extend_from_slice(&v.to_le_bytes());
            }
        }
        std::fs::write(dir.join("points.f64"), pts).map_err(io)?;
        let c128 = |values: &[Complex<f64>]| {
            let mut b = Vec::with_capacity(16 * values.len());
            for c in values {
                b.extend_from_slice(&c.re.to_le_bytes());
                b.extend_from_slice(&c.im.to_le_bytes());
            }
            b
        };
        std::fs::write(dir.join("strengths.c128"), c128(&self.strengths)).map_err(io)?;
        let indices: Vec<usize> = if reference.sampled() {
            reference.indices.clone()
        } else {
            (0..reference.values.len()).collect()
        };
        let mut idx = Vec::with_capacity(8 * indices.len());
        for i in &indices {
            idx.extend_from_slice(&(*i as u64).to_le_bytes());
        }
        std::fs::write(dir.join("ref_index.u64"), idx).map_err(io)?;
        std::fs::write(dir.join("ref_value.c128"), c128(&reference.values)).map_err(io)?;
        let tol: Vec<String> = tolerances.iter().map(|t| std::format!("{t:e}")).collect();
        let meta = std::format!(
            "{{\"paths\":{},\"modes\":[{},{},{}],\"tx\":{},\"rx\":{},\"tolerances\":[{}]}}\n",
            self.points.len(),
            self.modes[0],
            self.modes[1],
            self.modes[2],
            self.tx_rx[0],
            self.tx_rx[1],
            tol.join(",")
        );
        std::fs::write(dir.join("meta.json"), meta).map_err(io)
    }
}
