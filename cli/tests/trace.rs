//! Traced scenes through `beatsim run`: the wall of S2's plausibility check
//! is found where the geometry puts it, a mesh file gives the same wall as
//! the primitive, and bad `[[objects]]` stop at their file:line:column.

use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::{bin, ok};

fn scratch(name: &str) -> PathBuf {
    common::scratch("trace", name)
}

fn show(name: &str) -> String {
    ok(&bin().args(["scenes", "show", name]).output().unwrap())
}

/// Runs `file` into `dir/out`; the output directory.
fn run_file(file: &Path) -> PathBuf {
    let out = file.with_extension("out");
    ok(&bin()
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ])
        .output()
        .unwrap());
    out
}

/// Runs `file` quietly into `out`: the process's status and its standard
/// error.
fn run_quiet(file: &Path, out: &Path) -> (std::process::Output, String) {
    let output = bin()
        .args(["run", file.to_str().unwrap(), "-q", "--out"])
        .arg(out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&output.stderr).into_owned();
    (output, err)
}

/// `paths.csv` as (range, range rate, bounces, faces) rows.
fn paths(dir: &Path) -> Vec<(f64, f64, usize, String)> {
    let text = std::fs::read_to_string(dir.join("paths.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (r, v, b, f) = (
        col("range_m"),
        col("range_rate_mps"),
        col("bounces"),
        col("faces"),
    );
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (
                c[r].parse().unwrap(),
                c[v].parse().unwrap(),
                c[b].parse().unwrap(),
                c[f].to_string(),
            )
        })
        .collect()
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn the_wall_check_finds_the_wall_where_the_geometry_puts_it() {
    let dir = scratch("wall");
    let file = dir.join("wall.toml");
    std::fs::write(&file, show("s2-wall-check")).unwrap();
    let out = run_file(&file);
    let rows = paths(&out);
    // The radar at (0, 0, 0.5) driving at 0.5 m/s along +x towards the wall
    // plane x = 3.2: the normal-incidence echo at 3.2 m closing at 0.5 m/s.
    let wall: Vec<_> = rows.iter().filter(|r| r.3 == "wall/plate").collect();
    assert_eq!(wall.len(), 1, "{rows:?}");
    assert!((wall[0].0 - 3.2).abs() < 1e-9, "{wall:?}");
    assert!((wall[0].1 + 0.5).abs() < 1e-9, "{wall:?}");
    assert_eq!(wall[0].2, 1);
    // The reflector faces the radar: its echoes via the wall would meet it
    // from behind, where a trihedral's RCS is zero, so no such path is kept.
    let via = rows
        .iter()
        .filter(|r| r.3.contains("target:reflector"))
        .count();
    assert_eq!(via, 0, "{rows:?}");

    let m = json(&out.join("manifest.json"));
    assert_eq!(m["trace"]["triangles"].as_u64(), Some(2));
    assert_eq!(m["trace"]["traced_paths"].as_u64(), Some(rows.len() as u64));
    let sep = m["trace"]["separability_bound_rad"].as_f64().unwrap();
    assert!(sep.is_finite() && sep >= 0.0);
    assert!(m["files"]["paths.csv"]["columns"].is_array());
    assert!(m["files"]["scene.png"]["content"].is_string());
    let png = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(out.join("scene.png")).unwrap(),
    ));
    let info = png.read_info().unwrap();
    assert_eq!((info.info().width, info.info().height), (960, 720));

    // The wall is detected at its range and velocity.
    let dr = m["radar"]["range_resolution_m"].as_f64().unwrap();
    let dv = m["radar"]["velocity_resolution_mps"].as_f64().unwrap();
    let dets = json(&out.join("detections.json"));
    assert!(
        dets.as_array().unwrap().iter().any(|d| {
            (d["range_m"].as_f64().unwrap() - 3.2).abs() <= dr / 2.0
                && (d["radial_velocity_mps"].as_f64().unwrap() + 0.5).abs() <= dv / 2.0
        }),
        "the wall is not detected: {dets:#}"
    );
}

/// A binary STL of the 4 m × 3 m plate in the y–z plane, normal +x.
fn plate_stl(path: &Path) {
    let v = |y: f32, z: f32| [0.0f32, y, z];
    let (a, b, c, d) = (v(-2.0, -1.5), v(2.0, -1.5), v(2.0, 1.5), v(-2.0, 1.5));
    let mut bytes = vec![0u8; 80];
    bytes.extend(2u32.to_le_bytes());
    for tri in [[a, b, c], [a, c, d]] {
        for x in [1.0f32, 0.0, 0.0] {
            bytes.extend(x.to_le_bytes());
        }
        for p in tri {
            for x in p {
                bytes.extend(x.to_le_bytes());
            }
        }
        bytes.extend([0u8, 0]);
    }
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn a_mesh_file_gives_the_same_wall_as_the_primitive() {
    let dir = scratch("mesh");
    plate_stl(&dir.join("wall.stl"));
    let text = show("s2-wall-check")
        .replace("shape = \"plate\"", "shape = \"mesh\"\nfile = \"wall.stl\"")
        .replace("width_m = 4.0\n", "")
        .replace("height_m = 3.0\n", "")
        .replace("slot = \"*\"", "slot = \"wall\"");
    let file = dir.join("mesh.toml");
    std::fs::write(&file, &text).unwrap();
    let from_file = paths(&run_file(&file));
    let primitive_file = dir.join("plate.toml");
    std::fs::write(&primitive_file, show("s2-wall-check")).unwrap();
    let primitive = paths(&run_file(&primitive_file));
    assert_eq!(from_file.len(), primitive.len(), "{text}");
    for (a, b) in from_file.iter().zip(&primitive) {
        // f32 vertices in the file: the same geometry to their rounding.
        assert!(
            (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6,
            "{a:?} {b:?}"
        );
        assert_eq!(a.2, b.2);
    }
}

/// The wall check with one line replaced, run: the exit code 2 and the
/// error's text, which names the file and the replaced line.
fn fails(name: &str, from: &str, to: &str, needles: &[&str]) {
    let dir = scratch(name);
    let text = show("s2-wall-check");
    let line = text
        .lines()
        .position(|l| l.trim() == from)
        .unwrap_or_else(|| panic!("no line `{from}`"))
        + 1;
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text.replacen(from, to, 1)).unwrap();
    let (out, err) = run_quiet(&file, &dir.join("out"));
    assert_eq!(out.status.code(), Some(2), "{err}");
    let at = format!("{name}.toml:{line}:");
    assert!(err.contains(&at), "expected `{at}` in:\n{err}");
    for n in needles {
        assert!(err.contains(n), "expected `{n}` in:\n{err}");
    }
}

#[test]
fn bad_objects_stop_at_their_line() {
    fails(
        "shape",
        "shape = \"plate\"",
        "shape = \"plat\"",
        &["did you mean \"plate\""],
    );
    fails(
        "material",
        "material = \"concrete\"",
        "material = \"concret\"",
        &["concrete"],
    );
    fails("slot", "slot = \"*\"", "slot = \"walls\"", &["plate"]);
    fails(
        "rough",
        "roughness = 0.5",
        "roughness = 1.5",
        &["out of range"],
    );
    fails("size", "width_m = 4.0", "width_m = -4.0", &["out of range"]);
    fails("bounces", "max_bounces = 1", "max_bounces = 9", &["1 to 6"]);
    fails(
        "extra",
        "width_m = 4.0",
        "edge_m = 0.2\nwidth_m = 4.0",
        &["does not apply"],
    );
}

#[test]
fn paths_csv_needs_objects() {
    let dir = scratch("no-objects");
    let text = show("s1-site-a") + "\n[outputs]\npaths = true\n";
    let file = dir.join("p.toml");
    std::fs::write(&file, text).unwrap();
    let (out, err) = run_quiet(&file, &dir.join("out"));
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("paths.csv lists traced paths"), "{err}");
}

#[test]
fn traced_paths_beyond_the_band_are_summed_up_once() {
    let dir = scratch("band");
    let shown = show("s2-room");
    assert!(shown.contains("out_of_band = \"skip\""));
    // Skipped: one warning for all of them.
    let skip = dir.join("skip.toml");
    std::fs::write(&skip, &shown).unwrap();
    let (out, err) = run_quiet(&skip, &dir.join("skip-out"));
    assert!(out.status.success(), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.contains("traced paths")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].contains("left out"), "{err}");
    // Rejected: the run stops before any work.
    let reject = dir.join("reject.toml");
    std::fs::write(
        &reject,
        shown.replace("out_of_band = \"skip\"", "out_of_band = \"reject\""),
    )
    .unwrap();
    let (out, err) = run_quiet(&reject, &dir.join("reject-out"));
    assert_ne!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("traced paths") && err.contains("out_of_band"),
        "{err}"
    );
    assert!(!dir.join("reject-out").join("cube.npy").exists());
}

#[test]
fn the_thread_count_does_not_change_the_outputs() {
    let dir = scratch("threads");
    let file = dir.join("room.toml");
    std::fs::write(&file, show("s2-room")).unwrap();
    let outs: Vec<PathBuf> = ["1", "3"]
        .iter()
        .map(|n| {
            let out = dir.join(format!("out-{n}"));
            ok(&bin()
                .args([
                    "run",
                    file.to_str().unwrap(),
                    "-q",
                    "--frames",
                    "7",
                    "--threads",
                    n,
                ])
                .arg("--out")
                .arg(&out)
                .output()
                .unwrap());
            out
        })
        .collect();
    for name in [
        "cube.npy",
        "adc.bin",
        "paths.csv",
        "detections.csv",
        "scene.png",
    ] {
        let (a, b) = (
            std::fs::read(outs[0].join(name)).unwrap(),
            std::fs::read(outs[1].join(name)).unwrap(),
        );
        assert!(a == b, "{name} differs between 1 and 3 threads");
    }
    let mut manifests: Vec<Value> = outs
        .iter()
        .map(|o| json(&o.join("manifest.json")))
        .collect();
    for m in &mut manifests {
        m.as_object_mut().unwrap().remove("timings_s");
    }
    assert_eq!(manifests[0], manifests[1]);
}

/// `cube.npy` of `dir` as complex samples.
fn cube(dir: &Path) -> Vec<(f64, f64)> {
    let bytes = std::fs::read(dir.join("cube.npy")).unwrap();
    let header = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    bytes[10 + header..]
        .chunks_exact(8)
        .map(|c| {
            let re = f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
            let im = f32::from_le_bytes([c[4], c[5], c[6], c[7]]);
            (f64::from(re), f64::from(im))
        })
        .collect()
}

#[test]
fn pruned_paths_change_the_cube_within_the_reported_bound() {
    let dir = scratch("prune");
    let base = show("s2-room")
        .replace("noise = true", "noise = false")
        .replace(
            "out_of_band = \"skip\"",
            "out_of_band = \"skip\"\nmode = \"exact\"",
        );
    let run_with = |name: &str, tolerance: &str| {
        let file = dir.join(format!("{name}.toml"));
        let text = base.replace(
            "max_bounces = 2",
            &format!("max_bounces = 2\nprune_tolerance = {tolerance}"),
        );
        std::fs::write(&file, text).unwrap();
        run_file(&file)
    };
    let full = run_with("full", "0.0");
    let pruned = run_with("pruned", "1e-3");
    let (mf, mp) = (
        json(&full.join("manifest.json")),
        json(&pruned.join("manifest.json")),
    );
    assert_eq!(mf["trace"]["pruned_paths"].as_u64(), Some(0));
    let dropped = mp["trace"]["pruned_paths"].as_u64().unwrap();
    let bound = mp["trace"]["prune_bound"].as_f64().unwrap();
    assert!(dropped > 0, "{}", mp["trace"]);
    assert!(bound > 0.0 && bound <= 1e-3, "{}", mp["trace"]);
    let (a, b) = (cube(&full), cube(&pruned));
    assert_eq!(a.len(), b.len());
    let rms = (b.iter().map(|(re, im)| re * re + im * im).sum::<f64>() / b.len() as f64).sqrt();
    let largest = a
        .iter()
        .zip(&b)
        .map(|(x, y)| ((x.0 - y.0).powi(2) + (x.1 - y.1).powi(2)).sqrt())
        .fold(0.0, f64::max);
    // The direct method's f32 rounding on top of the bound.
    assert!(largest / rms <= bound + 1e-5, "{} > {bound}", largest / rms);
    assert!(largest > 0.0, "some path was left out");
}

#[test]
fn a_moving_wall_closes_at_its_own_speed_plus_the_radars() {
    let dir = scratch("moving-wall");
    let file = dir.join("moving.toml");
    let text = show("s2-wall-check").replacen(
        "position_m = [3.2, 0.0, 1.5]",
        "position_m = [3.2, 0.0, 1.5]\nvelocity_mps = [-1.0, 0.0, 0.0]",
        1,
    );
    std::fs::write(&file, text).unwrap();
    let out = run_file(&file);
    let wall: Vec<_> = paths(&out)
        .into_iter()
        .filter(|r| r.3 == "wall/plate")
        .collect();
    // Radar at 0.5 m/s towards the wall, the wall at 1 m/s towards the
    // radar: the normal-incidence echo closes at 1.5 m/s.
    assert_eq!(wall.len(), 1, "{wall:?}");
    assert!((wall[0].0 - 3.2).abs() < 1e-9, "{wall:?}");
    assert!((wall[0].1 + 1.5).abs() < 1e-9, "{wall:?}");
}

#[test]
fn bad_trajectories_stop_at_their_line() {
    fails(
        "interp",
        "shape = \"plate\"",
        "interpolation = \"linear\"\nshape = \"plate\"",
        &["interpolation", "waypoints"],
    );
    fails(
        "spin",
        "position_m = [3.2, 0.0, 1.5]",
        "angular_velocity_dps = [0.0, 0.0, 1e9]",
        &["angular_velocity_dps"],
    );
    fails(
        "both",
        "position_m = [3.2, 0.0, 1.5]",
        "position_m = [3.2, 0.0, 1.5]\nwaypoints = [{ time_s = 0.0, position_m = [3.2, 0.0, 1.5] }]",
        &["waypoints set the pose"],
    );
}
