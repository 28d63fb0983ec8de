//! `beatsim bench` end to end: the JSON lines of the smallest case (16
//! paths, tolerance 1e-3: the firmware scene and the first 16 paths of the
//! S1 frame) parse, carry every key with consistent values and mark one
//! planner pick per case; the table goes to `--out`; bad options exit with
//! 2 and a message before anything is measured.

use std::collections::BTreeMap;
use std::process::{Command, Output};

use serde_json::Value;

mod common;
use common::ok;

fn bench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_beatsim"))
        .arg("bench")
        .args(args)
        .output()
        .unwrap()
}

/// Complex samples of the S1 chamber radar's raw cube: 256 chirps (2 Tx ×
/// 128) × 4 receivers × 256 samples.
const CUBE_SAMPLES: f64 = 256.0 * 4.0 * 256.0;

#[test]
fn json_lines_of_the_smallest_case() {
    let out = bench(&["--paths", "16", "--tolerance", "1e-3", "--json"]);
    let stdout = ok(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("[bench 1/1] firmware scene"), "{stderr}");
    assert!(
        stderr.contains("[bench 1/1] S1 frame, 16 paths"),
        "{stderr}"
    );

    let rows: Vec<Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    assert!(rows.len() >= 4, "{stdout}");
    // Planner picks per (scene, model, paths, tolerance).
    let mut chosen: BTreeMap<(String, String, u64, String), usize> = BTreeMap::new();
    let mut direct = 0;
    for r in &rows {
        for key in [
            "method",
            "paths",
            "tolerance",
            "median_s",
            "path_samples_per_s",
            "rel_rms_error",
            "max_error",
            "chosen",
        ] {
            assert!(r.get(key).is_some(), "no `{key}` in {r}");
        }
        let num = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("`{k}` in {r}"));
        assert_eq!(r["paths"].as_u64(), Some(16), "{r}");
        assert_eq!(num("tolerance"), 1e-3, "{r}");
        let scene = r["scene"].as_str().unwrap().to_string();
        assert!(scene == "firmware" || scene == "s1-frame", "{r}");
        assert_eq!(r["model"].as_str(), Some("exact"), "{r}");
        let method = r["method"].as_str().unwrap();
        assert!(!method.is_empty());
        // At 16 paths every method is cheap enough to be measured.
        let (t, rate) = (num("median_s"), num("path_samples_per_s"));
        assert!(t > 0.0 && t < 10.0, "{r}");
        let implied = rate * t / 16.0;
        assert!((implied / CUBE_SAMPLES - 1.0).abs() < 1e-9, "{r}");
        let (rms, max) = (num("rel_rms_error"), num("max_error"));
        assert!(rms > 0.0 && rms <= max, "{r}");
        // Each method's bound holds for its measured RMS error.
        assert!(rms <= num("error_bound"), "{r}");
        if method == "direct" {
            direct += 1;
            assert!(rms < 1e-6, "{r}");
        }
        let key = (
            scene,
            "exact".to_string(),
            16,
            format!("{}", num("tolerance")),
        );
        let entry = chosen.entry(key).or_insert(0);
        if r["chosen"].as_bool().unwrap() {
            *entry += 1;
            // The planner's pick meets the tolerance.
            assert!(rms <= 1e-3, "{r}");
        }
    }
    assert_eq!(direct, 2, "{stdout}");
    assert_eq!(chosen.len(), 2, "{chosen:?}");
    for (case, n) in &chosen {
        assert_eq!(*n, 1, "planner picks for {case:?}: {n}\n{stdout}");
    }
}

#[test]
fn the_table_goes_to_out() {
    let dir = std::env::temp_dir().join(format!("beatsim-bench-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bench.md");
    let out = bench(&[
        "--paths",
        "16",
        "--tolerance",
        "1e-3",
        "--budget",
        "0.01",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(ok(&out).is_empty());
    let table = std::fs::read_to_string(&file).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert!(lines[0].starts_with("CPU: "), "{table}");
    assert!(lines[1].starts_with("| scene | model | paths | tolerance | method |"));
    let rows: Vec<&&str> = lines.iter().filter(|l| l.starts_with("| ")).collect();
    // Header plus one row per method of each scene, two planner picks.
    assert!(rows.len() >= 5, "{table}");
    assert_eq!(table.matches("**(planner)**").count(), 2, "{table}");
    assert!(table.contains("| firmware | exact | 16 | 1e-3 | direct |"));
    assert!(table.contains("| s1-frame | exact | 16 | 1e-3 | direct |"));
    assert!(table.contains("noise generator: "));
    let ratios = lines.iter().filter(|l| l.starts_with("planner ")).count();
    assert_eq!(ratios, 2, "{table}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("wrote "), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_options_exit_2_with_a_message() {
    for (args, expect) in [
        (&["--paths", "0"][..], "--paths takes a whole number"),
        (&["--paths", "-16"][..], "got `-16`"),
        (&["--paths", "40001"][..], "from 1 to 40000"),
        (&["--paths", "16", "--tolerance", "NaN"][..], "got NaN"),
        (&["--tolerance", "1"][..], "strictly between 0 and 1"),
        (&["--tolerance", "-1e-3"][..], "strictly between 0 and 1"),
        (&["--tolerance", "0"][..], "strictly between 0 and 1"),
        // Below what the planner can meet: refused before measuring.
        (
            &["--paths", "16", "--tolerance", "1e-12"][..],
            "--tolerance 1e-12 cannot be met for the firmware scene with 16 paths",
        ),
        // An --out that cannot be written: refused before measuring.
        (
            &[
                "--paths",
                "16",
                "--tolerance",
                "1e-3",
                "--out",
                "/nonexistent-dir/b.md",
            ][..],
            "--out /nonexistent-dir/b.md cannot be written",
        ),
        (&["--tolerance", "tight"][..], "got `tight`"),
        (&["--budget", "inf"][..], "--budget takes a positive number"),
    ] {
        let out = bench(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        // Rejected before any measurement.
        assert!(!stderr.contains("[bench"), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty());
    }
}
