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
