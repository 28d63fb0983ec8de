//! The whole report: scenes × path counts × tolerances, the noise generator,
//! the peers (Python: numpy direct evaluation and FINUFFT) and the markdown
//! of docs/PERFORMANCE.md.

use std::string::String;
use std::vec::Vec;

use num_complex::Complex32;

use super::scenes::{firmware_paths, s1_chamber_radar, s1_frame_paths};
use super::{Model, Reference, Row, measure, time_median};
use crate::effects::Fidelity;
use crate::error::Error;

/// Path counts of the full report.
pub const PATH_COUNTS: [usize; 5] = [1, 16, 256, 4096, 40_000];
/// Tolerances of the full report.
pub const TOLERANCES: [f64; 3] = [1e-3, 1e-5, 1e-6];

/// What to measure.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// Only this path count (S1-frame subsets), or all of [`PATH_COUNTS`].
    pub paths: Option<usize>,
    /// Only this tolerance, or all of [`TOLERANCES`].
    pub tolerance: Option<f64>,
    /// Timing budget per method, s (more runs while under it).
    pub budget_s: f64,
}

impl Default for Request {
    fn default() -> Self {
        Request {
            paths: None,
            tolerance: None,
            budget_s: 1.0,
        }
    }
}

/// The noise generator's throughput on the standard cube.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseFigures {
    /// Median time for one cube, s.
    pub median_s: f64,
    /// Complex samples per second.
    pub samples_per_s: f64,
}

/// The measured report.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Measured rows (ours).
    pub rows: Vec<Row>,
    /// Noise generator figures.
    pub noise: NoiseFigures,
    /// CPU model.
    pub cpu: String,
    /// SIMD backend of the kernels.
    pub backend: &'static str,
    /// Median time to write the standard cube once (a fill of the caller's
    /// buffer), s: the floor under any synthesis method.
    pub cube_write_s: f64,
}

/// Runs the report; `progress` receives one line per step.
///
/// # Errors
/// As the methods and references.
pub fn run(request: &Request, mut progress: impl FnMut(&str)) -> Result<Report, Error> {
    let config = s1_chamber_radar()?;
    let frame = s1_frame_paths()?;
    let tolerances: Vec<f64> = request
        .tolerance
        .map(|t| std::vec![t])
        .unwrap_or_else(|| TOLERANCES.to_vec());
    let counts: Vec<usize> = request
        .paths
        .map(|p| std::vec![p])
        .unwrap_or_else(|| PATH_COUNTS.to_vec());
    let mut rows = Vec::new();
    // The firmware scene.
    if request.paths.is_none() || request.paths == Some(16) {
        let paths = firmware_paths()?;
        progress("firmware scene: reference");
        let reference = Reference::new(&config, &paths, Fidelity::Exact)?;
        for &tol in &tolerances {
            progress(&std::format!("firmware scene, tolerance {tol:e}"));
            rows.extend(measure(
                &config,
                "firmware",
                &paths,
                tol,
                Model::Exact,
                &reference,
                request.budget_s,
            )?);
        }
    }
    // S1-frame subsets, exact model.
    for &p in &counts {
        let paths = &frame[..p.min(frame.len())];
        progress(&std::format!("S1 frame, {p} paths: reference"));
        let reference = Reference::new(&config, paths, Fidelity::Exact)?;
        for &tol in &tolerances {
            progress(&std::format!("S1 frame, {p} paths, tolerance {tol:e}"));
            rows.extend(measure(
                &config,
                "s1-frame",
                paths,
                tol,
                Model::Exact,
                &reference,
                request.budget_s,
            )?);
        }
        // The S1 eq 21 model of the full frame: the problem FINUFFT solves.
        if p == frame.len() {
            progress("S1 frame, S1 eq 21 model: reference");
            let reference = Reference::new(
                &config,
                paths,
                Fidelity::Custom(crate::effects::Effects::NONE),
            )?;
            for &tol in tolerances.iter().filter(|&&t| t == 1e-6 || t == 1e-3) {
                progress(&std::format!("S1 frame, S1 eq 21 model, tolerance {tol:e}"));
                rows.extend(measure(
                    &config,
                    "s1-frame",
                    paths,
                    tol,
                    Model::S1Equation21,
                    &reference,
                    request.budget_s,
                )?);
            }
        }
    }
    // Noise generator.
    let mut cube = std::vec![Complex32::new(0.0, 0.0); config.raw_shape().len()];
    let mut frame_index = 0;
    let (t, _) = time_median(request.budget_s, || {
        frame_index += 1;
        crate::noise::add_thermal_noise_f32(&config, 1, frame_index, &mut cube)
    })?;
    // The cube-write floor: every method writes each output sample once.
    let mut value = 0.0_f32;
    let (cube_write_s, _) = time_median(request.budget_s, || {
        value += 1.0;
        cube.fill(Complex32::new(value, -value));
        core::hint::black_box(&mut cube);
        Ok(())
    })?;
    Ok(Report {
        rows,
        noise: NoiseFigures {
            median_s: t,
            samples_per_s: cube.len() as f64 / t,
        },
        cpu: super::cpu_name(),
        backend: beatsim_kernels::backend(),
        cube_write_s,
    })
}

fn sci(x: f64) -> String {
    if x.is_finite() {
        std::format!("{x:.2e}")
    } else {
        String::from("—")
    }
}

impl Report {
    /// One JSON object per line, per measured method (ours).
    pub fn json_lines(&self) -> String {
        let mut s = String::new();
        for r in &self.rows {
            s.push_str(&r.to_json());
            s.push('\n');
        }
        s
    }

    /// Rows on the Pareto frontier of (time, error) within each
    /// (scene, model, paths) group: no other row is both faster and more
    /// accurate.
    pub fn pareto(&self) -> Vec<&Row> {
        let measured: Vec<&Row> = self
            .rows
            .iter()
            .filter(|r| r.median_s.is_finite())
            .collect();
        measured
            .iter()
            .filter(|r| {
                !measured.iter().any(|o| {
                    o.scene == r.scene
                        && o.model == r.model
                        && o.paths == r.paths
                        && o.median_s < r.median_s
                        && o.rel_rms_error < r.rel_rms_error
                })
            })
            .copied()
            .collect()
    }

    /// The markdown table of all rows.
    pub fn table(&self) -> String {
        let mut s = String::from(
            "| scene | model | paths | tolerance | method | median | path-samples/s | rel. RMS error | max error | bound | runs | note |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for r in &self.rows {
            s.push_str(&std::format!(
                "| {} | {} | {} | {:.0e} | {}{} | {} | {} | {} | {} | {} | {} | {} |\n",
                r.scene,
                r.model.name(),
                r.paths,
                r.tolerance,
                r.method,
                if r.chosen { " **(planner)**" } else { "" },
                if r.median_s.is_finite() {
                    std::format!("{:.3} ms", r.median_s * 1e3)
                } else {
                    String::from("—")
                },
                sci(r.path_samples_per_s),
                sci(r.rel_rms_error),
                sci(r.max_error),
                sci(r.error_bound),
                r.runs,
                r.note,
            ));
        }
        s
    }

    /// For each (scene, model, paths, tolerance): the planner's time over
    /// the fastest method whose measured error met the tolerance.
    pub fn planner_ratios(&self) -> Vec<(&'static str, &'static str, usize, f64, f64)> {
        let mut out = Vec::new();
        for r in self
            .rows
            .iter()
            .filter(|r| r.chosen && r.median_s.is_finite())
        {
            let best = self
                .rows
                .iter()
                .filter(|o| {
                    o.scene == r.scene
                        && o.model == r.model
                        && o.paths == r.paths
                        && o.tolerance == r.tolerance
                        && o.median_s.is_finite()
                        && o.rel_rms_error <= o.tolerance
                })
                .map(|o| o.median_s)
                .fold(f64::INFINITY, f64::min);
            out.push((
                r.scene,
                r.model.name(),
                r.paths,
                r.tolerance,
                r.median_s / best,
            ));
        }
        out
    }
}
