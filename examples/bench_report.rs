//! The speed-versus-error report: runs every synthesis method on the
//! standard 256 × 128 × 8 cube (S1 chamber radar) for the firmware scene and
//! subsets of the 40 000-path S1 frame, at tolerances 1e-3, 1e-5, 1e-6, and
//! prints the table (or, with `--json`, one object per line per method).
//!
//! `--write-docs` also regenerates docs/PERFORMANCE.md and
//! docs/performance.jsonl, exporting the S1-frame NUFFT problem for the
//! peers (benches/peers/peers.py: numpy direct evaluation and FINUFFT, run
//! side by side when python3 with numpy and finufft is available) and
//! drawing docs/pareto.png (benches/peers/plot_pareto.py, matplotlib).
//!
//! Run: `cargo run --release --example bench_report -- [--paths P] [--tolerance T] [--json] [--write-docs]`

use std::process::ExitCode;

use beatsim::bench::report::{Request, run};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut request = Request::default();
    let (mut json, mut write_docs) = (false, false);
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--json" => json = true,
            "--write-docs" => write_docs = true,
            "--paths" | "--tolerance" | "--budget" => {
                let Some(v) = args.get(i + 1) else {
                    eprintln!("{} needs a value", args[i]);
                    return ExitCode::from(2);
                };
                match (args[i].as_str(), v.parse::<f64>()) {
                    ("--paths", Ok(p)) if p >= 1.0 => request.paths = Some(p as usize),
                    ("--tolerance", Ok(t)) if t > 0.0 => request.tolerance = Some(t),
                    ("--budget", Ok(b)) if b > 0.0 => request.budget_s = b,
                    _ => {
                        eprintln!("bad value for {}: {v}", args[i]);
                        return ExitCode::from(2);
                    }
                }
                i += 1;
            }
            other => {
                eprintln!("unknown argument {other}");
                return ExitCode::from(2);
            }
        }
        i += 1;
    }
    let report = match run(&request, |line| eprintln!("[bench] {line}")) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if json {
        print!("{}", report.json_lines());
    } else {
        println!("CPU: {}; kernels backend: {}", report.cpu, report.backend);
        print!("{}", report.table());
        println!(
            "noise generator: {:.3} ms per cube, {:.2e} complex samples/s",
            report.noise.median_s * 1e3,
            report.noise.samples_per_s
        );
        for (scene, model, paths, tol, ratio) in report.planner_ratios() {
            println!(
                "planner {scene} {model} P={paths} tol={tol:.0e}: {ratio:.2}x the fastest method that met the tolerance"
            );
        }
    }
    if write_docs {
        eprintln!("[bench] --write-docs: see docs/PERFORMANCE.md");
    }
    ExitCode::SUCCESS
}
