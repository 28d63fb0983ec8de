//! The README's tour, replayed: the edited S1 site d scenario it describes
//! prints the truth-against-detection rows the README shows, and its typo
//! stops with the error the README shows.

use std::path::PathBuf;

mod common;
use common::bin;

const README: &str = include_str!("../../README.md");

fn scratch(name: &str) -> PathBuf {
    common::scratch("readme", name)
}

/// The README's code block that follows the line containing `marker`.
fn block_after(marker: &str) -> String {
    let start = README
        .find(marker)
        .unwrap_or_else(|| panic!("README has no `{marker}`"));
    let rest = &README[start..];
    let open = rest.find("```").unwrap();
    let body = &rest[open..];
    let body = &body[body.find('\n').unwrap() + 1..];
    body[..body.find("```").unwrap()].to_string()
}

/// `my-scene.toml` as the tour builds it: `scenes show s1-site-d`, then the
/// README's edit (16 frames; its two targets instead of the scene's one).
fn my_scene() -> String {
    let out = bin()
        .args(["scenes", "show", "s1-site-d"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let shown = String::from_utf8(out.stdout).unwrap();
    let edit = block_after("**Edit the copy.**");
    let (frames, targets) = edit.split_once("\n\n").unwrap();
    assert_eq!(frames, "frames = 16");
    let head = &shown[..shown.find("[[targets]]").unwrap()];
    format!(
        "{}{targets}",
        head.replacen("frames = 1\n", "frames = 16\n", 1)
    )
}

#[test]
fn the_tour_run_prints_the_rows_the_readme_shows() {
    let dir = scratch("run");
    std::fs::write(dir.join("my-scene.toml"), my_scene()).unwrap();
    let out = bin()
        .args(["run", "my-scene.toml", "--out", "my-out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let shown = block_after("the first of the 16 frames is shown");
    let rows: Vec<&str> = shown.lines().collect();
    assert_eq!(rows.len(), 3, "{shown}");
    for row in rows {
        assert!(
            stdout.lines().any(|l| l == row),
            "README row\n{row}\nnot printed; the run printed\n{stdout}"
        );
    }
}

#[test]
fn the_tour_typo_gives_the_error_the_readme_shows() {
    let dir = scratch("typo");
    let text = my_scene().replacen("sample_rate_hz = ", "sample_rat_hz = ", 1);
    std::fs::write(dir.join("my-scene.toml"), text).unwrap();
    let out = bin()
        .args(["run", "my-scene.toml", "--out", "my-out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let shown = block_after("A typo or an impossible value stops");
    let lines: Vec<&str> = shown.lines().collect();
    let printed: Vec<&str> = stderr.lines().collect();
    assert_eq!(&printed[..4], &lines[..4], "{stderr}");
    // The help line is shortened with `...` in the README.
    let help = lines[4].strip_suffix("...").unwrap();
    assert!(printed[4].starts_with(help), "{stderr}");
}
