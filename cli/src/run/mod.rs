//! The simulation pipeline behind `beatsim run`:
//!
//! ```text
//! scenario ─► paths per frame ─► physics checks ─► synthesize (planner or direct, f32)
//!   ─► thermal noise (seed, frame) ─► ADC quantization (bits, full scale, clipping)
//!   ─► adc.bin (DCA1000 layout) and cube.npy (volts before quantization)
//!   ─► dequantized codes ─► MIMO decode ─► virtual_cube.npy
//!   ─► range-Doppler maps ─► CFAR and sub-bin location (processing::detect) ─► azimuth per detection
//!   ─► range-angle map, time-Doppler map ─► PNGs; truth matching ─► CSV, JSON, manifest
//! ```

pub mod angle;
pub mod detect;
mod manifest;
pub mod report;
pub mod scene;

use std::io::{IsTerminal, Write};
use std::path::{Path as FsPath, PathBuf};
use std::time::{Duration, Instant};

use beatsim::mimo::{TdmCompensation, decode};
use beatsim::noise::add_thermal_noise_f32;
use beatsim::processing::Symmetry;
use beatsim::processing::maps::{MapOptions, RangeDopplerCube};
use beatsim::processing::microdoppler::{
    FrameLayout, RangeSelection, TimeDopplerMap, TimeDopplerOptions,
};
use beatsim::reference::SynthesisOptions;
use beatsim::synth::plan::{DIRECT_ERROR, synthesize};
use beatsim::synth::synthesize_raw_f32;
use beatsim::{Effects, Fidelity};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use num_complex::Complex32;

pub use detect::Detection;
pub use report::Match;
pub use scene::Truth;

use crate::error::CliError;
use crate::output::{self, adc::Quantizer, npy};
use crate::plot::{self, Heatmap};
use crate::scenario::model::FidelityMode;
use crate::scenario::{Resolved, physics};

/// Most bytes of cubes a run may keep in memory (8 GiB).
pub const MAX_HELD_BYTES: u64 = 8 << 30;

/// Options of `beatsim run`.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOptions {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Frames, overriding the scenario.
    pub frames: Option<u64>,
    /// Seed, overriding the scenario.
    pub seed: Option<u64>,
    /// No progress bar and no report on standard output.
    pub quiet: bool,
    /// Where the scenario came from (file name or `built-in NAME`).
    pub source: String,
}

/// What one frame's synthesis chose.
#[derive(Clone, Debug, PartialEq)]
pub struct SynthesisChoice {
    /// Method name (`direct`, `factored-pairs`, `factored-taylor`, `nufft`).
    pub method: String,
    /// Relative error bound of model and method.
    pub error_bound: f64,
    /// Bound of the effects switched off.
    pub model_error_bound: f64,
    /// Effects modelled.
    pub effects: Effects,
    /// Paths skipped as out of band.
    pub skipped_paths: usize,
}

/// The result of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOutcome {
    /// Every detection of every frame.
    pub detections: Vec<Detection>,
    /// Every target of every frame.
    pub truth: Vec<Truth>,
    /// Truth matched to detections.
    pub matches: Vec<Match>,
    /// Clipped samples over all frames.
    pub clipped: u64,
    /// Physics warnings.
    pub warnings: Vec<String>,
    /// Files written (names in the output directory).
    pub files: Vec<String>,
}

/// Wall-clock timings per stage, in order of first use.
#[derive(Default)]
struct Timings(Vec<(&'static str, Duration)>);

impl Timings {
    fn add(&mut self, stage: &'static str, since: Instant) {
        let d = since.elapsed();
        match self.0.iter_mut().find(|(s, _)| *s == stage) {
            Some((_, t)) => *t += d,
            None => self.0.push((stage, d)),
        }
    }
}

/// A progress bar that appears once the run has taken a second (and only
/// on a terminal, and never with `--quiet`).
struct Progress {
    bar: ProgressBar,
    start: Instant,
    shown: bool,
    enabled: bool,
}

impl Progress {
    fn new(len: u64, quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        Progress {
            bar,
            start: Instant::now(),
            shown: false,
            enabled: !quiet && std::io::stderr().is_terminal(),
        }
    }

    fn step(&mut self, msg: &str) {
        if self.enabled && !self.shown && self.start.elapsed() >= Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_message(msg.to_string());
        self.bar.inc(1);
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

fn write(
    out_dir: &FsPath,
    name: &str,
    bytes: &[u8],
    files: &mut Vec<String>,
) -> Result<(), CliError> {
    output::write_file(&out_dir.join(name), bytes)?;
    files.push(name.to_string());
    Ok(())
}

/// Runs a resolved scenario and writes its outputs; `report` receives the
/// printed summary (unless quiet).
///
/// # Errors
/// [`CliError::Physics`] when a physics check fails (before any work);
/// [`CliError::Run`] / [`CliError::Io`] for failures while running.
pub fn run(
    mut r: Resolved,
    opts: &RunOptions,
    report: &mut dyn Write,
) -> Result<RunOutcome, CliError> {
    let total = Instant::now();
    if let Some(f) = opts.frames {
        if f == 0 || f > 100_000 {
            return Err(CliError::Usage(format!(
                "--frames {f} is out of range (1 to 100000)"
            )));
        }
        r.frames = f;
    }
    if let Some(s) = opts.seed {
        r.seed = s;
    }
    r.file.frames = Some(r.frames);
    r.file.seed = Some(r.seed);
    let mut timings = Timings::default();

    let config = r.config.clone();
    let raw = config.raw_shape();
    let virt = config.virtual_shape();
    // The run keeps every frame's cubes for the output files: refuse runs
    // that would not fit in memory before doing any work.
    let keep_virtual = r.outputs.virtual_cube || (r.outputs.plots && r.frames > 1);
    let per_frame = 8 * raw.len() as u64 * u64::from(r.outputs.cube)
        + 8 * virt.len() as u64 * u64::from(keep_virtual)
        + 4 * raw.len() as u64 * u64::from(r.outputs.adc);
    let held = per_frame.saturating_mul(r.frames) + 48 * raw.len().max(virt.len()) as u64;
    if held > MAX_HELD_BYTES {
        return Err(CliError::Usage(format!(
            "{} frames of {} x {} x {} would hold {:.1} GiB of cubes in memory, more than the {} GiB limit; \
             lower --frames, or set outputs.cube / outputs.virtual_cube / outputs.adc = false",
            r.frames,
            raw.chirps,
            raw.channels,
            raw.samples,
            held as f64 / (1u64 << 30) as f64,
            MAX_HELD_BYTES >> 30
        )));
    }
    // Scene and physics checks, before any work.
    let t = Instant::now();
    let mut frame_paths = Vec::with_capacity(r.frames as usize);
    let mut truth = Vec::new();
    for f in 0..r.frames {
        let p = scene::frame_paths(&r, f)?;
        truth.extend(scene::truth(&r, f, &p));
        frame_paths.push(p);
    }
    let findings = physics::check(&r, &frame_paths);
    if !findings.errors.is_empty() {
        return Err(CliError::Physics(findings.errors));
    }
    for w in &findings.warnings {
        eprintln!("{w}");
    }
    timings.add("scene and checks", t);

    std::fs::create_dir_all(&opts.out_dir).map_err(|e| CliError::io(&opts.out_dir, e))?;
    let array = config.array();
    let w = config.waveform();
    let quantizer = Quantizer {
        bits: r.adc.bits,
        lsb_v: r.adc.lsb_v(),
    };
    let p = &r.processing;
    let map_options = MapOptions {
        range_window: p.range_window,
        doppler_window: p.doppler_window,
        angle_window: p.angle_window,
        symmetry: Symmetry::Symmetric,
        range_fft_len: Some(p.range_fft_len),
        doppler_fft_len: Some(p.doppler_fft_len),
        angle_fft_len: None,
    };
    let mut angle_weights = vec![0.0f32; virt.channels];
    p.angle_window
        .fill(Symmetry::Symmetric, &mut angle_weights)
        .map_err(|e| CliError::run("angle window", e))?;
    let cfar = detect::CfarParams {
        kind: p.cfar_kind,
        guard: p.guard_cells,
        training: p.training_cells,
        pfa: p.pfa,
        looks: virt.channels,
        group_peaks: p.group_peaks,
    };
    let azimuth = angle::has_azimuth(&config);

    let mut progress = Progress::new(r.frames + 1, opts.quiet);
    let mut cube_all: Vec<Complex32> = Vec::new();
    let mut virtual_all: Vec<Complex32> = Vec::new();
    let mut adc_bytes: Vec<u8> = Vec::new();
    let mut clipped = 0u64;
    let mut detections = Vec::new();
    let mut dropped_detections = 0u64;
    let mut choices: Vec<SynthesisChoice> = Vec::new();
    let mut first_rdm: Option<(Vec<f32>, Vec<f64>, Vec<f64>)> = None;
    let mut first_virtual: Vec<Complex32> = Vec::new();
    let keep_virtual = r.outputs.virtual_cube || (r.outputs.plots && r.frames > 1);
    let mut codes = Vec::new();
    let mut cube = vec![Complex32::new(0.0, 0.0); raw.len()];
    let mut dequantized = vec![Complex32::new(0.0, 0.0); raw.len()];
    let mut virtual_cube = vec![Complex32::new(0.0, 0.0); virt.len()];
    for (f, named) in frame_paths.iter().enumerate() {
        let f = f as u64;
        let paths: Vec<beatsim::Path> = named.iter().map(|(_, p)| *p).collect();
        let t = Instant::now();
        let choice = match r.fidelity {
            FidelityMode::Auto { tolerance } => {
                let rep = synthesize(&config, &paths, tolerance, r.out_of_band, &mut cube)
                    .map_err(|e| CliError::run(&format!("synthesis of frame {f}"), e))?;
                SynthesisChoice {
                    method: rep.plan.choice.method.name().to_string(),
                    error_bound: rep.plan.error_bound(),
                    model_error_bound: rep.plan.model_error_bound,
                    effects: rep.plan.effects,
                    skipped_paths: rep.skipped_paths,
                }
            }
            FidelityMode::Exact | FidelityMode::Custom(_) => {
                let fidelity = match r.fidelity {
                    FidelityMode::Custom(e) => Fidelity::Custom(e),
                    _ => Fidelity::Exact,
                };
                let options = SynthesisOptions {
                    fidelity,
                    out_of_band: r.out_of_band,
                };
                let rep = synthesize_raw_f32(&config, &paths, options, &mut cube)
                    .map_err(|e| CliError::run(&format!("synthesis of frame {f}"), e))?;
                SynthesisChoice {
                    method: "direct".into(),
                    error_bound: rep.error_bound_rad + DIRECT_ERROR,
                    model_error_bound: rep.error_bound_rad,
                    effects: rep.effects,
                    skipped_paths: rep.skipped_paths,
                }
            }
        };
        choices.push(choice);
        timings.add("synthesis", t);
        let t = Instant::now();
        if r.noise {
            add_thermal_noise_f32(&config, r.seed, f, &mut cube)
                .map_err(|e| CliError::run("noise", e))?;
        }
        timings.add("noise", t);
        let t = Instant::now();
        clipped += quantizer.quantize(&cube, &mut codes);
        if r.outputs.adc {
            output::adc::write_dca1000(&codes, raw.samples, &mut adc_bytes)
                .map_err(CliError::Run)?;
        }
        for (d, c) in dequantized.iter_mut().zip(&codes) {
            *d = Complex32::new(quantizer.volts(c[0]), quantizer.volts(c[1]));
        }
        if r.outputs.cube {
            cube_all.extend_from_slice(&cube);
        }
        timings.add("adc", t);
        let t = Instant::now();
        decode(
            config.mimo(),
            array.num_tx(),
            array.num_rx(),
            w.chirps_per_frame(),
            w.samples_per_chirp(),
            &dequantized,
            &mut virtual_cube,
            TdmCompensation::None,
            w.wavelength_m(),
            w.chirp_interval_s(),
        )
        .map_err(|e| CliError::run("MIMO decoding", e))?;
        if keep_virtual {
            virtual_all.extend_from_slice(&virtual_cube);
        }
        timings.add("decode", t);
        let t = Instant::now();
        let rd = RangeDopplerCube::compute(&config, &virtual_cube, &map_options)
            .map_err(|e| CliError::run("range-Doppler map", e))?;
        let map = rd.power_map();
        let nr = map.range_bins();
        timings.add("range-Doppler", t);
        let t = Instant::now();
        let (peaks, dropped) = detect::detect_peaks(&map, cfar)?;
        dropped_detections += dropped as u64;
        for peak in &peaks {
            let (d, rb) = (peak.doppler_bin, peak.range_bin);
            let az = if azimuth {
                let snapshot: Vec<Complex32> = (0..virt.channels)
                    .map(|c| rd.data()[(d * virt.channels + c) * nr + rb])
                    .collect();
                angle::detection_azimuth_deg(
                    &config,
                    &snapshot,
                    &angle_weights,
                    p.tdm_compensation
                        .then_some(peak.refined_radial_velocity_mps),
                )
            } else {
                None
            };
            detections.push(Detection::new(f, peak, az));
        }
        timings.add("detection", t);
        if first_rdm.is_none() {
            first_rdm = Some((
                map.power_db(),
                map.range_axis_m.clone(),
                map.velocity_axis_mps.clone(),
            ));
            first_virtual = virtual_cube.clone();
        }
        progress.step(&format!("frame {}/{}", f + 1, r.frames));
    }

    // Outputs.
    let mut files = Vec::new();
    let dir = opts.out_dir.as_path();
    let t = Instant::now();
    let lead = |s: [usize; 3]| -> Vec<usize> {
        if r.frames > 1 {
            vec![r.frames as usize, s[0], s[1], s[2]]
        } else {
            s.to_vec()
        }
    };
    let raw_dims = lead([raw.chirps, raw.channels, raw.samples]);
    let virt_dims = lead([virt.chirps, virt.channels, virt.samples]);
    if r.outputs.cube {
        write(
            dir,
            "cube.npy",
            &npy::encode_c64(&raw_dims, &cube_all).map_err(CliError::Run)?,
            &mut files,
        )?;
    }
    if r.outputs.virtual_cube {
        write(
            dir,
            "virtual_cube.npy",
            &npy::encode_c64(&virt_dims, &virtual_all).map_err(CliError::Run)?,
            &mut files,
        )?;
    }
    if r.outputs.adc {
        write(dir, "adc.bin", &adc_bytes, &mut files)?;
    }
    timings.add("write cubes", t);

    let t = Instant::now();
    let mut ram_written = false;
    if r.outputs.plots {
        if let Some((full_db, full_range_axis, vel_axis)) = &first_rdm {
            // Show the ranges that matter: 1.5 times the farthest target or
            // detection of frame 0, at least a fifth of the map.
            let farthest = truth
                .iter()
                .filter(|t| t.frame == 0)
                .map(|t| t.range_m)
                .chain(
                    detections
                        .iter()
                        .filter(|d| d.frame == 0)
                        .map(|d| d.range_m),
                )
                .fold(0.0, f64::max);
            let nr_all = full_range_axis.len();
            let step = full_range_axis.get(1).copied().unwrap_or(1.0) - full_range_axis[0];
            let shown = ((1.5 * farthest / step).ceil() as usize + 1)
                .max(nr_all / 5)
                .clamp(2, nr_all);
            let range_axis = &full_range_axis[..shown];
            let db: Vec<f32> = full_db
                .chunks_exact(nr_all)
                .flat_map(|row| row[..shown].iter().copied())
                .collect();
            let db = &db;
            let (lo, hi) = plot::db_range(db, 60.0);
            let h = Heatmap {
                title: format!("{}: range-Doppler map, frame 0", r.name),
                x_label: "range (m)".into(),
                y_label: "radial velocity (m/s)".into(),
                colorbar_label: "dB".into(),
                x: (range_axis[0], range_axis[range_axis.len() - 1]),
                y: (vel_axis[0], vel_axis[vel_axis.len() - 1]),
                cols: range_axis.len(),
                rows: vel_axis.len(),
                values_db: db,
                db_range: (lo, hi),
            };
            write(
                dir,
                "rdm.png",
                &plot::png::encode(&h.render()).map_err(CliError::Run)?,
                &mut files,
            )?;
            if azimuth {
                let ram = angle::range_angle(
                    &config,
                    &first_virtual,
                    p.range_window,
                    p.range_fft_len,
                    p.capon_loading,
                )?;
                let naz = ram.azimuth_deg.len();
                // Rows = range bins, columns = azimuths; in dB.
                let db: Vec<f32> = ram
                    .power
                    .iter()
                    .map(|v| (10.0 * v.max(1e-300).log10()) as f32)
                    .collect();
                let (lo, hi) = plot::db_range(&db, 50.0);
                let h = Heatmap {
                    title: format!(
                        "{}: range-angle map ({}), frame 0",
                        r.name,
                        if p.capon_loading.is_some() {
                            "Capon"
                        } else {
                            "Bartlett"
                        }
                    ),
                    x_label: "azimuth (deg, + = left)".into(),
                    y_label: "range (m)".into(),
                    colorbar_label: "dB".into(),
                    x: (ram.azimuth_deg[0], ram.azimuth_deg[naz - 1]),
                    y: (range_axis[0], range_axis[range_axis.len() - 1]),
                    cols: naz,
                    rows: shown,
                    values_db: &db,
                    db_range: (lo, hi),
                };
                write(
                    dir,
                    "ram.png",
                    &plot::png::encode(&h.render()).map_err(CliError::Run)?,
                    &mut files,
                )?;
                ram_written = true;
            }
            if r.frames > 1 {
                let layout = FrameLayout::virtual_frames(&config);
                let options = TimeDopplerOptions {
                    range_window: p.range_window,
                    doppler_window: p.doppler_window,
                    symmetry: Symmetry::Symmetric,
                    range_fft_len: Some(p.range_fft_len),
                    doppler_fft_len: Some(p.doppler_fft_len),
                    gate: RangeSelection::All,
                    neighbours: 1,
                };
                let td = TimeDopplerMap::compute(&layout, &virtual_all, &options)
                    .map_err(|e| CliError::run("time-Doppler map", e))?;
                let (frames, nd) = (td.columns(), td.axes.velocity.len);
                let column_db = td.power_db();
                // Rows = velocity bins, columns = frames.
                let mut db = vec![0.0f32; nd * frames];
                for f in 0..frames {
                    for d in 0..nd {
                        db[d * frames + f] = column_db[f * nd + d];
                    }
                }
                let (lo, hi) = plot::db_range(&db, 50.0);
                let time = td.axes.time;
                let vel = td.axes.velocity;
                let h = Heatmap {
                    title: format!("{}: time-Doppler map at the strongest range bin", r.name),
                    x_label: "time (s)".into(),
                    y_label: "radial velocity (m/s)".into(),
                    colorbar_label: "dB".into(),
                    x: (
                        time.first_s,
                        time.first_s + (frames - 1) as f64 * time.frame_period_s,
                    ),
                    y: (vel.value(0), vel.value(nd - 1)),
                    cols: frames,
                    rows: nd,
                    values_db: &db,
                    db_range: (lo, hi),
                };
                write(
                    dir,
                    "microdoppler.png",
                    &plot::png::encode(&h.render()).map_err(CliError::Run)?,
                    &mut files,
                )?;
            }
        }
    }
    timings.add("plots", t);

    let t = Instant::now();
    let ra = beatsim::processing::maps::range_axis(&config, p.range_fft_len)
        .map_err(|e| CliError::run("range axis", e))?;
    let va = beatsim::processing::maps::velocity_axis(&config, p.doppler_fft_len)
        .map_err(|e| CliError::run("velocity axis", e))?;
    let bins = report::Bins {
        range_m: ra.step,
        velocity_mps: va.step,
        velocity_span_mps: 2.0 * config.velocity().nyquist_speed_mps(),
    };
    let matches = report::match_truth(&truth, &detections, bins);
    if r.outputs.detections {
        write(
            dir,
            "detections.csv",
            output::csv::detections(&detections).as_bytes(),
            &mut files,
        )?;
        write(
            dir,
            "detections.json",
            &output::json_bytes(&detections)?,
            &mut files,
        )?;
        write(
            dir,
            "truth.csv",
            output::csv::truth(&truth).as_bytes(),
            &mut files,
        )?;
    }
    timings.add("detections and truth", t);
    files.push("manifest.json".into());
    let mut stage_times: Vec<(&'static str, f64)> = timings
        .0
        .iter()
        .map(|(s, d)| (*s, d.as_secs_f64()))
        .collect();
    stage_times.push(("total", total.elapsed().as_secs_f64()));
    let m = manifest::build(manifest::Inputs {
        r: &r,
        source: &opts.source,
        choices: &choices,
        clipped,
        raw_dims: &raw_dims,
        virt_dims: &virt_dims,
        files: &files,
        warnings: &findings.warnings,
        detections: detections.len(),
        dropped_detections,
        matched: matches.iter().filter(|m| m.detection.is_some()).count(),
        ram_written,
        timings: &stage_times,
    });
    output::write_file(&dir.join("manifest.json"), &output::json_bytes(&m)?)?;
    progress.step("outputs written");
    progress.finish();

    if !opts.quiet {
        let c0 = &choices[0];
        let print = |report: &mut dyn Write, s: String| {
            report
                .write_all(s.as_bytes())
                .map_err(|e| CliError::io("<stdout>", e))
        };
        print(
            report,
            format!(
                "beatsim {}: {} ({}), {} frame{}, seed {}\n",
                env!("CARGO_PKG_VERSION"),
                r.name,
                opts.source,
                r.frames,
                if r.frames == 1 { "" } else { "s" },
                r.seed
            ),
        )?;
        print(
            report,
            format!(
                "  raw cube {} x {} x {} (chirps x receivers x samples), virtual {} x {} x {}; range bin {:.4} m, velocity bin {:.4} m/s, unambiguous [{:.3}, {:.3}) m/s\n",
                raw.chirps,
                raw.channels,
                raw.samples,
                virt.chirps,
                virt.channels,
                virt.samples,
                ra.step,
                va.step,
                -config.velocity().nyquist_speed_mps(),
                config.velocity().nyquist_speed_mps()
            ),
        )?;
        print(
            report,
            format!(
                "  synthesis: {} (error bound {:.2e}); ADC {} bits, noise {:.2} LSB rms per rail, {} clipped sample{}\n",
                c0.method,
                c0.error_bound,
                r.adc.bits,
                r.adc.noise_lsb_rms,
                clipped,
                if clipped == 1 { "" } else { "s" }
            ),
        )?;
        print(
            report,
            format!(
                "  {} detection{} ({} CFAR, P_fa {:.0e}){}\n\n",
                detections.len(),
                if detections.len() == 1 { "" } else { "s" },
                manifest::cfar_name(p.cfar_kind),
                p.pfa,
                if dropped_detections > 0 {
                    format!(
                        ", {dropped_detections} more beyond {} per frame dropped",
                        detect::MAX_DETECTIONS
                    )
                } else {
                    String::new()
                }
            ),
        )?;
        print(
            report,
            report::table(&truth, &detections, &matches, azimuth),
        )?;
        print(
            report,
            format!("\nwrote {} files to {}\n", files.len(), dir.display()),
        )?;
    }
    Ok(RunOutcome {
        detections,
        truth,
        matches,
        clipped,
        warnings: findings.warnings,
        files,
    })
}
