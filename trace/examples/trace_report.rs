//! The tracing section of docs/PERFORMANCE.md: primary-ray casting through
//! beatsim-trace's BVH side by side with Embree (the `embreex` wheel, run
//! by `benches/peers/embree_peer.py` in the same session on the same rays),
//! single thread; shooting and bouncing rays (10⁶ rays × 4 bounces in S2's
//! room), S1 rendering (200 × 200 pixels) and the image method per frame,
//! on one thread and on rayon pools of 1 and 2 threads.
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

#[path = "../benches/support/camera.rs"]
mod camera;
use camera::camera;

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
    propagation_section(&mut md);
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

/// S2's radar (60 GHz, SISO) at `position_m`.
fn s2_radar(position_m: DVec3) -> beatsim_trace::Radar {
    use beatsim::{
        AntennaArray, FrontEnd, FrontEndSpec, Isotropic, MimoScheme, RadarConfig, Waveform,
        WaveformSpec,
    };
    let w = Waveform::new(WaveformSpec::s2_table_2_1()).expect("waveform");
    let config = RadarConfig::new(
        w,
        AntennaArray::siso(),
        MimoScheme::Tdm,
        FrontEnd::new(FrontEndSpec::default()).expect("front end"),
    )
    .expect("config");
    beatsim_trace::Radar {
        platform: beatsim::target::Platform {
            position_m,
            ..Default::default()
        },
        config,
        tx_pattern: std::sync::Arc::new(Isotropic),
        rx_pattern: std::sync::Arc::new(Isotropic),
        tx_polarization: DVec3::Z,
        rx_polarization: DVec3::Z,
    }
}

/// S2's L-room of concrete (roughness 0.5) with the radar at `position_m`.
fn s2_room_scene(position_m: DVec3) -> beatsim_trace::Scene {
    let room = s2_l_room();
    let concrete = beatsim_trace::Material::dielectric(5.24, 1.2, 0.5).expect("concrete");
    let materials: std::collections::BTreeMap<String, beatsim_trace::Material> = room
        .material_names()
        .iter()
        .map(|n| (n.clone(), concrete))
        .collect();
    beatsim_trace::Scene::new(room, &materials, vec![], s2_radar(position_m)).expect("scene")
}

/// S1's chamber: a 7 × 5 × 3 m absorber box, a person-sized skin cylinder
/// 3.3 m ahead and 0.8 m left (Site d), the radar at 0.5 m.
fn s1_chamber() -> beatsim_trace::Scene {
    use beatsim_trace::primitives::{ROOM_SLOTS, box_room, cylinder};
    let mut mesh = box_room(DVec3::new(7.0, 5.0, 3.0))
        .expect("room")
        .transformed(Default::default(), DVec3::new(-1.5, -2.5, 0.0));
    let person = cylinder(0.15, 1.0, 32, "person").expect("cylinder");
    mesh.append(&person.transformed(Default::default(), DVec3::new(3.3, 0.8, 0.5)))
        .expect("append");
    let mut materials: std::collections::BTreeMap<String, beatsim_trace::Material> = ROOM_SLOTS
        .iter()
        .map(|s| (s.to_string(), beatsim_trace::Material::ABSORBER))
        .collect();
    materials.insert(
        "person".into(),
        beatsim_trace::Material::dielectric(6.63, 38.1, 0.5).expect("skin"),
    );
    beatsim_trace::Scene::new(
        mesh,
        &materials,
        vec![],
        s2_radar(DVec3::new(0.0, 0.0, 0.5)),
    )
    .expect("scene")
}

/// Median time of `f` on a rayon pool of `threads` threads, s.
fn on_pool(threads: usize, repeats: usize, f: &(dyn Fn() + Sync)) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| median_s(repeats, f))
}

fn propagation_section(md: &mut String) {
    use beatsim_trace::render::{Camera, RenderOptions, SecondBounce, render};
    use beatsim_trace::{ImageOptions, SbrOptions, trace, trace_specular};
    use rayon::prelude::*;

    writeln!(md, "\n## Propagation per frame (generated)\n").ok();
    writeln!(md, "Same run, same machine. \"one thread\": the code's serial path; \"pool of n\": rayon's pool of n threads (rendering parallel over pixel rows; the image method over 16 radar positions, as `beatsim run --threads` parallelizes frames). Medians of 5 runs.\n").ok();
    writeln!(
        md,
        "| work | one thread | pool of 1 | pool of 2 | pool 1 → 2 | one thread → pool of 2 |"
    )
    .ok();
    writeln!(md, "|---|---|---|---|---|---|").ok();

    // SBR: 10⁶ rays × 4 bounces in S2's room.
    let scene = s2_room_scene(DVec3::new(3.0, -2.0, 0.5));
    let bvh = Bvh::new(scene.mesh());
    let options = SbrOptions {
        max_bounces: 4,
        rays: Some(1_000_000),
        max_length_m: 60.0,
        ..SbrOptions::default()
    };
    let mut found = 0;
    let sbr_s = median_s(3, || {
        found = trace_specular(&scene, &bvh, &options)
            .expect("sbr")
            .traced
            .specular
            .len();
    });
    writeln!(
        md,
        "| SBR, S2 room, 10⁶ rays × 4 bounces ({found} specular paths) | {:.0} ms | — | — | — (serial) | — |",
        1e3 * sbr_s
    )
    .ok();

    // Rendering: 200 × 200 pixels.
    let chamber = s1_chamber();
    let cbvh = Bvh::new(chamber.mesh());
    let camera = Camera::new(120f64.to_radians(), 60f64.to_radians(), 200, 200).expect("camera");
    let still = |_: usize, _: DVec3| DVec3::ZERO;
    for (label, second) in [
        ("render S1 chamber 200 × 200, first hits", SecondBounce::Off),
        (
            "render S1 chamber 200 × 200, with mirror echoes",
            SecondBounce::MirrorOnReturn,
        ),
    ] {
        let serial = RenderOptions {
            second_bounce: second,
            ..RenderOptions::new(camera)
        };
        let parallel = RenderOptions {
            parallel: true,
            ..serial.clone()
        };
        let one = median_s(5, || {
            std::hint::black_box(render(&chamber, &cbvh, &serial, &still).expect("render"));
        });
        let p1 = on_pool(1, 5, &|| {
            std::hint::black_box(render(&chamber, &cbvh, &parallel, &still).expect("render"));
        });
        let p2 = on_pool(2, 5, &|| {
            std::hint::black_box(render(&chamber, &cbvh, &parallel, &still).expect("render"));
        });
        writeln!(
            md,
            "| {label} | {:.2} ms | {:.2} ms | {:.2} ms | {:.2}× | {:.2}× |",
            1e3 * one,
            1e3 * p1,
            1e3 * p2,
            p1 / p2,
            one / p2
        )
        .ok();
    }

    // The image method, 16 frames (radar positions) of S2's room, K = 2.
    let frames: Vec<beatsim_trace::Scene> = (0..16)
        .map(|i| {
            s2_room_scene(DVec3::new(
                3.0 + 0.05 * i as f64,
                -2.0 + 0.1 * i as f64,
                0.5,
            ))
        })
        .collect();
    let room_bvh = Bvh::new(frames[0].mesh());
    let image = ImageOptions {
        max_order: 2,
        ..ImageOptions::default()
    };
    let one = median_s(5, || {
        for f in &frames {
            std::hint::black_box(trace(f, &room_bvh, &image).expect("trace"));
        }
    });
    let batch = || {
        frames.par_iter().for_each(|f| {
            std::hint::black_box(trace(f, &room_bvh, &image).expect("trace"));
        })
    };
    let (p1, p2) = (on_pool(1, 5, &batch), on_pool(2, 5, &batch));
    writeln!(
        md,
        "| image method, S2 room, K = 2, 16 frames | {:.2} ms | {:.2} ms | {:.2} ms | {:.2}× | {:.2}× |",
        1e3 * one,
        1e3 * p1,
        1e3 * p2,
        p1 / p2,
        one / p2
    )
    .ok();
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    writeln!(md, "\n{cores} hardware threads available to this run.").ok();
}
