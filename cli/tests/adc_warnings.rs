//! The ADC's warnings and dither: clipping is reported on standard error
//! and in the manifest; a noiseless undithered ADC is warned about (its
//! quantization spurs are detected as targets) and `radar.adc.dither`
//! removes the spurs.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::bin;

use serde_json::Value;

fn scratch(name: &str) -> PathBuf {
    common::scratch("adc", name)
}

/// Site C with each `(from, to)` line replaced; runs it into `dir/out`.
fn run_site_c(dir: &Path, edits: &[(&str, &str)]) -> (Output, Value, usize) {
    let out = bin()
        .args(["scenes", "show", "s1-site-c"])
        .output()
        .unwrap();
    let mut text = String::from_utf8(out.stdout).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "no `{from}`");
        text = text.replacen(from, to, 1);
    }
    std::fs::write(dir.join("c.toml"), text).unwrap();
    let o = bin()
        .args(["run", "c.toml", "-q", "--out", "out"])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: Value =
        serde_json::from_slice(&std::fs::read(dir.join("out/manifest.json")).unwrap()).unwrap();
    let rows = std::fs::read_to_string(dir.join("out/detections.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    (o, m, rows)
}

#[test]
fn all_samples_clipping_is_a_warning_on_stderr_and_in_the_manifest() {
    let dir = scratch("clip");
    let (o, m, _) = run_site_c(&dir, &[("tx_power_w = 0.0178", "tx_power_w = 1e30")]);
    let err = String::from_utf8_lossy(&o.stderr);
    let want =
        "c.toml:40:16: warning: all 262144 complex samples clipped at the ADC's full scale of 1 V";
    assert!(err.contains(want), "{err}");
    assert!(m["warnings"][0].as_str().unwrap().starts_with(want), "{m}");
    assert_eq!(m["adc"]["clipped_samples"], 262144);
    // The default scene does not clip and has no warning.
    let (o, m, _) = run_site_c(&dir, &[]);
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(m["warnings"].as_array().unwrap().len(), 0);
}

#[test]
fn a_noiseless_undithered_adc_is_warned_about_and_dither_removes_its_spurs() {
    let dir = scratch("dither");
    let (o, m, spurious) = run_site_c(&dir, &[("noise = true", "noise = false")]);
    let err = String::from_utf8_lossy(&o.stderr);
    let want = "c.toml:36:9: warning: with noise = false the 16-bit ADC is undithered";
    assert!(err.contains(want), "{err}");
    assert!(err.contains("set radar.adc.dither = true"), "{err}");
    assert!(m["warnings"][0].as_str().unwrap().starts_with(want));
    // One target, many detections: the quantization spurs.
    assert!(spurious > 10, "{spurious} detections");
    let (o, m, rows) = run_site_c(
        &dir,
        &[
            ("noise = true", "noise = false"),
            ("noise_lsb_rms = 4.0", "noise_lsb_rms = 4.0\ndither = true"),
        ],
    );
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(m["scenario"]["radar"]["adc"]["dither"], true);
    assert_eq!(rows, 1, "the target alone");
}
