//! Command-line conveniences and the tools' printed numbers: `run NAME`
//! runs a built-in scene, `run -` reads standard input, `design` prints
//! numbers a scenario accepts (and refuses designs it would not), `budget
//! --help` states its S2 figures as it prints them (the numbers `design`
//! prints are checked in `cli.rs`).

use std::io::Write;
use std::path::PathBuf;
use std::process::Stdio;

mod common;
use common::bin;

use serde_json::Value;

fn scratch(name: &str) -> PathBuf {
    common::scratch("commands", name)
}

fn manifest(dir: &std::path::Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn run_takes_a_built_in_scene_by_name_and_a_scenario_on_stdin() {
    let dir = scratch("names");
    let o = bin()
        .args(["run", "s1-site-c", "-q", "--out", "by-name"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let by_name = manifest(&dir.join("by-name"));
    assert_eq!(by_name["scenario_source"], "built-in s1-site-c");

    let shown = bin()
        .args(["scenes", "show", "s1-site-c"])
        .output()
        .unwrap();
    let mut child = bin()
        .args(["run", "-", "-q", "--out", "stdin"])
        .current_dir(&dir)
        .stdin(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(&shown.stdout)
        .unwrap();
    assert!(child.wait().unwrap().success());
    let from_stdin = manifest(&dir.join("stdin"));
    assert_eq!(from_stdin["scenario_source"], "<stdin>");
    // The same scene either way.
    assert_eq!(by_name["scenario"], from_stdin["scenario"]);
    assert_eq!(
        std::fs::read(dir.join("by-name/cube.npy")).unwrap(),
        std::fs::read(dir.join("stdin/cube.npy")).unwrap()
    );

    // Neither a file nor a scene: the nearest scene is suggested.
    let o = bin()
        .args(["run", "s1-site-b", "-q", "--out", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.starts_with("s1-site-b:1:1: error: cannot read the scenario"),
        "{err}"
    );
    assert!(
        err.contains("did you mean the built-in scene `s1-site-a`?"),
        "{err}"
    );
}

#[test]
fn design_refuses_what_a_scenario_rejects() {
    // 10 000 km at 0.1 m: 134 217 728 samples per chirp.
    let o = bin()
        .args(["design", "--max-range", "1e7"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(o.stdout.is_empty(), "nothing printed for a refused design");
    assert!(
        err.contains(
            "the design is not one a scenario accepts: radar.waveform.samples_per_chirp = \
             134217728 is out of range (allowed: an integer from 2 to 16384)"
        ),
        "{err}"
    );
}

#[test]
fn budget_help_gives_the_printed_figure_and_says_why_s2_differs() {
    let help = bin().args(["budget", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("-30.06 ... -23.64"), "{help}");
    assert!(help.contains("S2 lists -23.65 for the last"), "{help}");
    let table = bin().args(["budget", "--decimals", "6"]).output().unwrap();
    let table = String::from_utf8_lossy(&table.stdout);
    let row = table
        .lines()
        .find(|l| l.starts_with("Minimal required TX power (dBm)"))
        .unwrap();
    assert!(row.ends_with("-23.644996"), "{row}");
    assert!(help.contains("-23.644996 dBm"), "{help}");
}
