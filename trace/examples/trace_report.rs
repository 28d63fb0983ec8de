//! The tracing section of docs/PERFORMANCE.md: primary-ray casting through
//! beatsim-trace's BVH side by side with Embree (the `embreex` wheel, run
//! by `benches/peers/embree_peer.py` in the same session on the same rays),
//! single thread.
//!
//! `cargo run --release -p beatsim-trace --example trace_report -- [--write-docs] [--no-peer]`
//!
//! Needs `pip install embreex numpy` for the peer (`--no-peer` leaves it
//! out). `--write-docs` replaces the section between the
//! `trace-report` markers of docs/PERFORMANCE.md (appends it the first
//! time).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use beatsim_trace::primitives::{s2_l_room, sphere};
use beatsim_trace::{Bvh, Mesh, Ray, RayCaster};
use glam::DVec3;

const START: &str = "<!-- trace-report:start -->";
const END: &str = "<!-- trace-report:end -->";

/// `n × n` pinhole-camera rays from `eye` towards `target` over a square
/// field of view of `fov_rad` (as `benches/raycast.rs`).
fn camera(eye: DVec3, target: DVec3, fov_rad: f64, n: usize) -> Vec<Ray> {
    let forward = (target - eye).normalize();
    let right = forward.cross(DVec3::Z).normalize();
    let up = right.cross(forward);
    let half = (0.5 * fov_rad).tan();
    let mut rays = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let x = (2.0 * (i as f64 + 0.5) / n as f64 - 1.0) * half;
            let y = (2.0 * (j as f64 + 0.5) / n as f64 - 1.0) * half;
            rays.push(Ray {
                origin: eye,
                direction: (forward + x * right + y * up).normalize(),
            });
        }
    }
    rays
}

/// Median of `repeats` timings of `f`, s.
fn median_s(repeats: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn write_f64s(path: &Path, values: impl Iterator<Item = f64>) {
    let bytes: Vec<u8> = values.flat_map(f64::to_le_bytes).collect();
    std::fs::write(path, bytes).expect("write peer input");
}

/// One casting case: our figures, and the rays' first hits.
struct Case {
    name: &'static str,
    triangles: usize,
    rays: usize,
    build_s: f64,
    cast_s: f64,
    hits: Vec<Option<(u32, f64)>>,
}

fn run_case(name: &'static str, mesh: &Mesh, rays: &[Ray], repeats: usize, dir: &Path) -> Case {
    let build_s = median_s(3, || {
        std::hint::black_box(Bvh::new(mesh));
    });
    let bvh = Bvh::new(mesh);
    let cast = || -> Vec<Option<(u32, f64)>> {
        rays.iter()
            .map(|r| {
                bvh.first_hit(std::hint::black_box(r), 0.0, f64::INFINITY)
                    .map(|h| (h.triangle, h.distance_m))
            })
            .collect()
    };
    let cast_s = median_s(repeats, || {
        std::hint::black_box(cast());
    });
    let v = mesh.vertices();
    write_f64s(
        &dir.join(format!("{name}.vertices.f64")),
        v.iter().flat_map(|p| p.to_array()),
    );
    let t: Vec<u8> = mesh
        .triangle_indices()
        .iter()
        .flatten()
        .flat_map(|i| i.to_le_bytes())
        .collect();
    std::fs::write(dir.join(format!("{name}.triangles.u32")), t).expect("write triangles");
    write_f64s(
        &dir.join(format!("{name}.origins.f64")),
        rays.iter().flat_map(|r| r.origin.to_array()),
    );
    write_f64s(
        &dir.join(format!("{name}.directions.f64")),
        rays.iter().flat_map(|r| r.direction.to_array()),
    );
    Case {
        name,
        triangles: mesh.len(),
        rays: rays.len(),
        build_s,
        cast_s,
        hits: cast(),
    }
}

/// The peer's line for one case, with the agreement of its hits.
struct Peer {
    build_s: f64,
    cast_s: f64,
    same_triangle: f64,
    distance_rel_max: f64,
}

fn peer(dir: &Path, cases: &[Case], repeats: usize) -> Result<Vec<Peer>, String> {
    let names: Vec<&str> = cases.iter().map(|c| c.name).collect();
    std::fs::write(dir.join("meta.json"), format!("{{\"cases\": {names:?}}}"))
        .map_err(|e| e.to_string())?;
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../benches/peers/embree_peer.py");
    // One core for Embree's (otherwise multi-threaded) build, as ours.
    let taskset = Command::new("taskset").arg("--version").output().is_ok();
    let mut cmd = if taskset {
        let mut c = Command::new("taskset");
        c.args(["-c", "0", "python3"]);
        c
    } else {
        Command::new("python3")
    };
    let out = cmd
        .arg(&script)
        .arg(dir)
        .arg(repeats.to_string())
        .output()
        .map_err(|e| format!("python3: {e}"))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut peers = Vec::new();
    for (line, c) in text.lines().zip(cases) {
        let v: serde_json::Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
        let prim = std::fs::read(dir.join(format!("{}.embree_prim.i32", c.name)))
            .map_err(|e| e.to_string())?;
        let t = std::fs::read(dir.join(format!("{}.embree_t.f32", c.name)))
            .map_err(|e| e.to_string())?;
        let (mut same, mut rel): (usize, f64) = (0, 0.0);
        for (i, ours) in c.hits.iter().enumerate() {
            let p = i32::from_le_bytes(prim[4 * i..4 * i + 4].try_into().unwrap());
            let d = f32::from_le_bytes(t[4 * i..4 * i + 4].try_into().unwrap()) as f64;
            match ours {
                Some((tri, dist)) if p >= 0 => {
                    same += usize::from(p as u32 == *tri);
                    rel = rel.max((d - dist).abs() / dist);
                }
                None if p < 0 => same += 1,
                _ => {}
            }
        }
        peers.push(Peer {
            build_s: v["build_s"].as_f64().unwrap_or(f64::NAN),
            cast_s: v["cast_s"].as_f64().unwrap_or(f64::NAN),
            same_triangle: same as f64 / c.rays as f64,
            distance_rel_max: rel,
        });
    }
    Ok(peers)
}

fn cpu_name() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let write_docs = args.iter().any(|a| a == "--write-docs");
    let no_peer = args.iter().any(|a| a == "--no-peer");
    let dir: PathBuf = std::env::temp_dir().join("beatsim-trace-peers");
    std::fs::create_dir_all(&dir).expect("peer directory");
    let n = 256;
    let repeats = 7;
    // Level 8: 20·4⁸ = 1 310 720 triangles.
    let ball = sphere(1.0, 8, "metal").expect("sphere");
    let room = s2_l_room();
    let cases = vec![
        run_case(
            "sphere_1.3M",
            &ball,
            &camera(DVec3::new(3.0, 0.5, 0.3), DVec3::ZERO, 0.8, n),
            repeats,
            &dir,
        ),
        run_case(
            "s2_room",
            &room,
            &camera(
                DVec3::new(3.0, -2.0, 0.5),
                DVec3::new(-5.0, -5.0, 2.0),
                1.6,
                n,
            ),
            repeats,
            &dir,
        ),
    ];
    let peers = if no_peer {
        Err("left out (--no-peer)".to_string())
    } else {
        peer(&dir, &cases, repeats)
    };

    let mut md = String::new();
    writeln!(md, "{START}").ok();
    writeln!(md, "## Ray casting against Embree (generated)\n").ok();
    writeln!(
        md,
        "Regenerated by `cargo run --release -p beatsim-trace --example trace_report -- --write-docs` on {} (one thread: our casts in this process, Embree 4 through the `embreex` wheel in `benches/peers/embree_peer.py`, pinned to one core with `taskset`, on the same {n} × {n} pinhole-camera rays). Medians of {repeats} runs. Embree works in f32, ours in f64.\n",
        cpu_name()
    )
    .ok();
    writeln!(
        md,
        "| case | triangles | rays | our build | Embree build | our cast | Embree cast | ours / Embree | Mrays/s ours | Mrays/s Embree | same first hit | max rel. distance difference |"
    )
    .ok();
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|").ok();
    for (i, c) in cases.iter().enumerate() {
        let ours = c.rays as f64 / c.cast_s / 1e6;
        match &peers {
            Ok(p) => {
                let p = &p[i];
                writeln!(
                    md,
                    "| {} | {} | {} | {:.1} ms | {:.1} ms | {:.2} ms | {:.2} ms | {:.2}× | {:.2} | {:.2} | {:.4}% | {:.1e} |",
                    c.name,
                    c.triangles,
                    c.rays,
                    1e3 * c.build_s,
                    1e3 * p.build_s,
                    1e3 * c.cast_s,
                    1e3 * p.cast_s,
                    c.cast_s / p.cast_s,
                    ours,
                    c.rays as f64 / p.cast_s / 1e6,
                    100.0 * p.same_triangle,
                    p.distance_rel_max
                )
                .ok();
            }
            Err(_) => {
                writeln!(
                    md,
                    "| {} | {} | {} | {:.1} ms | — | {:.2} ms | — | — | {:.2} | — | — | — |",
                    c.name,
                    c.triangles,
                    c.rays,
                    1e3 * c.build_s,
                    1e3 * c.cast_s,
                    ours
                )
                .ok();
            }
        }
    }
    if let Err(e) = &peers {
        writeln!(md, "\nEmbree: {}", e.lines().last().unwrap_or("failed")).ok();
    }
    writeln!(md, "{END}").ok();
    print!("{md}");
    if write_docs {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/PERFORMANCE.md");
        let old = std::fs::read_to_string(&path).expect("read PERFORMANCE.md");
        let new = match (old.find(START), old.find(END)) {
            (Some(a), Some(b)) if a < b => {
                format!("{}{}{}", &old[..a], md.trim_end(), &old[b + END.len()..])
            }
            _ => format!("{}\n{}", old.trim_end(), md),
        };
        let tmp = path.with_extension("md.tmp");
        std::fs::write(&tmp, new).expect("write PERFORMANCE.md");
        std::fs::rename(&tmp, &path).expect("rename PERFORMANCE.md");
    }
}
