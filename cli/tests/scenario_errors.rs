//! Scenario mistakes that must stop `beatsim run` with exit code 2 at the
//! `file:line:column` of the offending value, before any work: arrays of
//! the wrong length, fields that do not apply to the chosen layout, pattern
//! kind or RCS model, non-orthogonal axes, seeds beyond TOML's integers,
//! targets on the radar or beyond the simulator's range, an ADC full scale
//! no receiver gain can reach, duplicate keys.

use std::path::PathBuf;

mod common;
use common::bin;

fn scratch(name: &str) -> PathBuf {
    common::scratch("scenario-errors", name)
}

/// The S1 site C scene as a scenario file.
fn site_c() -> String {
    let out = bin()
        .args(["scenes", "show", "s1-site-c"])
        .output()
        .unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

/// Writes `text` as `name`, runs it and checks exit code 2, that stderr
/// starts with `name:line:column: error: ` followed by `message`, that it
/// contains every `needle`, and that nothing was written.
fn rejects(text: &str, name: &str, line: usize, column: usize, message: &str, needles: &[&str]) {
    let dir = scratch(name);
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    let out_dir = dir.join("out");
    let out = bin()
        .args(["run", file.to_str().unwrap(), "-q", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    let head = format!("{}:{line}:{column}: error: {message}", file.display());
    assert!(
        err.starts_with(&head),
        "{name}: expected `{head}` in\n{err}"
    );
    for n in needles {
        assert!(err.contains(n), "{name}: expected `{n}` in\n{err}");
    }
    assert!(!out_dir.join("cube.npy").exists(), "{name}: no work");
}

/// Site C with the first line equal to `from` replaced by `to`, and the
/// 1-based number of that line.
fn replaced(from: &str, to: &str) -> (String, usize) {
    let text = site_c();
    let line = text
        .lines()
        .position(|l| l.trim() == from)
        .unwrap_or_else(|| panic!("no line `{from}`"))
        + 1;
    (text.replacen(from, to, 1), line)
}

/// Site C with `table` appended; the line of its first field.
fn appended(table: &str) -> (String, usize) {
    let text = site_c();
    let line = text.lines().count() + 3;
    (format!("{text}\n{table}"), line)
}

#[test]
fn vectors_of_four_or_five_elements_are_rejected_at_the_array() {
    let (t, line) = replaced(
        "position_m = [3.3, -0.8, 0.5]",
        "position_m = [3.3, -0.8, 0.5, 7.0]",
    );
    rejects(
        &t,
        "four.toml",
        line,
        14,
        "invalid length 4, expected an array of exactly 3 elements",
        &[],
    );
    let (t, line) = replaced(
        "velocity_mps = [0.0, 0.0, 0.0]",
        "velocity_mps = [0.0, 0.0, 0.0, 1.0, 2.0]",
    );
    rejects(
        &t,
        "five.toml",
        line,
        16,
        "invalid length 5, expected an array of exactly 3 elements",
        &[],
    );
    let (t, line) = appended("[processing.cfar]\nguard_cells = [2, 2, 2]\n");
    rejects(
        &t,
        "guard.toml",
        line,
        15,
        "invalid length 3, expected an array of exactly 2 elements",
        &[],
    );
}

#[test]
fn fields_of_another_layout_kind_or_model_are_rejected() {
    let (t, line) = replaced("layout = \"ula\"", "layout = \"ula\"\ntx_cols = 3");
    rejects(
        &t,
        "layout.toml",
        line + 1,
        11,
        "`tx_cols` does not apply here",
        &["layout \"ula\" takes only `tx` and `rx`"],
    );
    let (t, line) = appended(
        "[radar.antennas.tx_pattern]\nkind = \"patch\"\nazimuth_fov_deg = 60.0\n\
         peak_gain_dbi = 6.0\nhpbw_azimuth_deg = 60.0\nhpbw_elevation_deg = 60.0\n",
    );
    rejects(
        &t,
        "kind.toml",
        line + 1,
        19,
        "`azimuth_fov_deg` does not apply here",
        &["kind = \"patch\" takes only `peak_gain_dbi`"],
    );
    let (t, line) = replaced("rcs_m2 = 1.0", "rcs_m2 = 1.0\nradius_m = 0.1");
    rejects(
        &t,
        "model.toml",
        line + 1,
        12,
        "`radius_m` does not apply here",
        &["model = \"constant\" takes only `rcs_m2`, `rcs_dbsm`"],
    );
}

#[test]
fn non_orthogonal_orientation_axes_are_rejected() {
    let (t, line) =
        appended("[platform.orientation]\nx_axis = [1.0, 0.0, 0.0]\ny_axis = [0.1, 1.0, 0.0]\n");
    rejects(
        &t,
        "axes.toml",
        line + 1,
        10,
        "x_axis and y_axis are 84.289407° apart, not orthogonal",
        &["must be orthogonal"],
    );
}

#[test]
fn seeds_beyond_two_to_the_63_minus_one_are_rejected() {
    let (t, line) = replaced("seed = 1", "seed = 9223372036854775808");
    rejects(
        &t,
        "seed.toml",
        line,
        8,
        "seed = 9223372036854775808 is out of range",
        &["allowed: an integer from 0 to 9223372036854775807"],
    );
    // The largest seed runs.
    let (t, _) = replaced("seed = 1", "seed = 9223372036854775807");
    let dir = scratch("max-seed");
    std::fs::write(dir.join("s.toml"), t).unwrap();
    let out = bin()
        .args(["run", "s.toml", "-q", "--out", "o"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // `--seed` has the same limit, as a usage error.
    let out = bin()
        .args(["run", "s.toml", "-q", "--out", "o", "--seed"])
        .arg("18446744073709551615")
        .current_dir(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--seed 18446744073709551615 is out of range (0 to 9223372036854775807)"),
        "{err}"
    );
}

#[test]
fn targets_on_the_radar_or_beyond_its_reach_are_scenario_errors() {
    // The platform is at [0, 0, 0.5]: the target sits on the reference antenna.
    let (t, line) = replaced(
        "position_m = [3.3, -0.8, 0.5]",
        "position_m = [0.0, 0.0, 0.5]",
    );
    rejects(
        &t,
        "on.toml",
        line,
        14,
        "site c (frame 0): inconsistent input: target coincides with a reference antenna",
        &["a target must lie away from every antenna element"],
    );
    let (t, line) = replaced(
        "position_m = [3.3, -0.8, 0.5]",
        "position_m = [1e155, -0.8, 0.5]",
    );
    rejects(
        &t,
        "far.toml",
        line,
        15,
        "targets[0].position_m[0] = 1e155 is out of range",
        &["allowed: -1e12 to 1e12 m"],
    );
}

#[test]
fn a_full_scale_no_receiver_gain_reaches_blames_the_full_scale() {
    // Site C: kT·F·fs·R/2 = 1.380649e-23 · 290 · 10^1.5 · 1e7 · 50 / 2 =
    // 3.165e-11 V² per rail at unity gain; 4 LSB of 1e-30 V / 2^15 is
    // 1.2207e-34 V: G = 10 log10(1.4901e-68 / 3.165e-11) = -573.3 dB.
    let (t, line) = replaced("full_scale_v = 1.0", "full_scale_v = 1e-30");
    rejects(
        &t,
        "scale.toml",
        line,
        16,
        "with full_scale_v = 1e-30 V the receiver gain that puts thermal noise at 4 LSB rms would be -573.3 dB, outside -100 to 200 dB",
        &[
            "outside -100 to 200 dB",
            "or give radar.receiver.rx_gain_db",
        ],
    );
}

#[test]
fn duplicate_keys_are_named() {
    let (t, line) = replaced("seed = 1", "seed = 1\nseed = 2");
    rejects(
        &t,
        "dup.toml",
        line + 1,
        1,
        "duplicate key `seed`",
        &["`seed` is already given in this table"],
    );
}
