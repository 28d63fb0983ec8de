//! Rendered and ray-shot scenes through `beatsim run`: S1's chamber sites
//! rendered and detected where the geometry puts them, S1 Fig. 15's
//! corridor mirror images at the mirror azimuths, differenced velocities
//! against the exact ones, shooting and bouncing rays against the image
//! method, and the physical-optics reflectors of S2's room.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::{bin, ok};

fn scratch(name: &str) -> PathBuf {
    common::scratch("render", name)
}

fn show(name: &str) -> String {
    ok(&bin().args(["scenes", "show", name]).output().unwrap())
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// Writes `text` as `name.toml` in a fresh directory and runs it; the
/// output directory.
fn run_text(name: &str, text: &str) -> PathBuf {
    let dir = scratch(name);
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    ok(&bin()
        .args(["run", file.to_str().unwrap(), "-q", "--out"])
        .arg(&out)
        .output()
        .unwrap());
    out
}

/// One `paths.csv` row.
#[derive(Clone, Debug)]
struct Row {
    frame: u64,
    range_m: f64,
    rate_mps: f64,
    power_w: f64,
    azimuth_deg: f64,
    faces: String,
}

fn paths(dir: &Path) -> Vec<Row> {
    let text = std::fs::read_to_string(dir.join("paths.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (f, r, v, p, a, s) = (
        col("frame"),
        col("range_m"),
        col("range_rate_mps"),
        col("received_power_dbm"),
        col("arrival_azimuth_deg"),
        col("faces"),
    );
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            Row {
                frame: c[f].parse().unwrap(),
                range_m: c[r].parse().unwrap(),
                rate_mps: c[v].parse().unwrap(),
                power_w: 1e-3 * 10f64.powf(c[p].parse::<f64>().unwrap() / 10.0),
                azimuth_deg: c[a].parse().unwrap(),
                faces: c[s].to_string(),
            }
        })
        .collect()
}

/// Power-weighted mean azimuth, range and range rate of `rows`.
fn centroid<'a>(rows: impl Iterator<Item = &'a Row>) -> (f64, f64, f64, usize) {
    let (mut w, mut az, mut r, mut v, mut n) = (0.0, 0.0, 0.0, 0.0, 0);
    for row in rows {
        w += row.power_w;
        az += row.power_w * row.azimuth_deg;
        r += row.power_w * row.range_m;
        v += row.power_w * row.rate_mps;
        n += 1;
    }
    (az / w, r / w, v / w, n)
}

/// `(range, velocity, azimuth)` of every detection of `frame`.
fn detections(dir: &Path, frame: u64) -> Vec<(f64, f64, f64)> {
    json(&dir.join("detections.json"))
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["frame"].as_u64() == Some(frame))
        .map(|d| {
            (
                d["range_m"].as_f64().unwrap(),
                d["radial_velocity_mps"].as_f64().unwrap(),
                d["azimuth_deg"].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn rendered_s1_sites_are_detected_within_half_a_bin_and_a_degree() {
    let text = show("s1-chamber-render");
    // S1 Table III's sites: 3.3 m ahead, 0.8 m left (d), centre (a), 0.8 m
    // right (c); the cylinder's nearest surface is 0.15 m nearer than its
    // axis.
    for (site, lateral_m) in [("d", 0.8), ("a", 0.0), ("c", -0.8)] {
        let placed = text.replacen(
            "position_m = [3.3, 0.8, 0.5]",
            &format!("position_m = [3.3, {lateral_m}, 0.5]"),
            1,
        );
        assert!(placed.contains(&format!("position_m = [3.3, {lateral_m}, 0.5]")));
        let out = run_text(&format!("site-{site}"), &placed);
        let m = json(&out.join("manifest.json"));
        let bin_m = m["radar"]["range_resolution_m"].as_f64().unwrap();
        let surface_m = (3.3f64.hypot(lateral_m)) - 0.15;
        let azimuth_deg = lateral_m.atan2(3.3).to_degrees();
        let dets = detections(&out, 0);
        let hit = dets.iter().any(|&(r, v, az)| {
            (r - surface_m).abs() <= bin_m / 2.0
                && v.abs() < 0.05
                && (az - azimuth_deg).abs() <= 1.0
        });
        assert!(
            hit,
            "site {site}: no detection within {:.3} m of {surface_m:.3} m and 1° of {azimuth_deg:.2}°: {dets:?}",
            bin_m / 2.0
        );
        // The absorber chamber adds nothing: every path is the person's.
        let rows = paths(&out);
        assert!(
            rows.iter().all(|r| r.faces == "person/surface"),
            "{:?}",
            &rows[..3]
        );
        assert!(
            m["trace"]["method"]
                .as_str()
                .unwrap()
                .contains("200 x 200 pixels")
        );
    }
}

/// The corridor's person: 0.4 m right of the centre line, walking from
/// x = 4.5 m at 1 m/s, frames 0.5 s apart; side walls at y = ±1 m.
fn person_x_m(frame: u64) -> f64 {
    4.5 - 0.5 * frame as f64
}

#[test]
fn corridor_mirror_images_sit_at_the_mirror_azimuths() {
    // Three frames: the person at 4.5, 4 and 3.5 m.
    let text = show("s1-corridor").replacen("frames = 5", "frames = 3", 1);
    let out = run_text("corridor", &text);
    let rows = paths(&out);
    let dets_all = json(&out.join("detections.json"));
    let bin_m = json(&out.join("manifest.json"))["radar"]["range_resolution_m"]
        .as_f64()
        .unwrap();
    for frame in 0..3 {
        let x = person_x_m(frame);
        let of = |faces: &'static str| {
            centroid(
                rows.iter()
                    .filter(move |r| r.frame == frame && r.faces == faces),
            )
        };
        let (az, range, rate, n) = of("person/surface");
        assert!(n > 50, "frame {frame}: {n} person pixels");
        assert!(
            (az - (-0.4f64).atan2(x).to_degrees()).abs() < 1.0,
            "frame {frame}: {az}"
        );
        assert!((rate + 1.0).abs() < 0.1, "frame {frame}: {rate} m/s");
        // S1 Fig. 16: the right wall's (y = −1) image at about −25°, the
        // left wall's at about 35° (at x = 3.5 m): the mirror images of the
        // person's axis, y' = −2 − y and 2 − y.
        for (faces, image_y) in [
            ("person/surface;right wall/plate", -1.6),
            ("person/surface;left wall/plate", 2.4),
        ] {
            let (maz, mrange, mrate, mn) = of(faces);
            let expected = f64::atan2(image_y, x).to_degrees();
            assert!(mn > 20, "frame {frame} {faces}: {mn} pixels");
            assert!(
                (maz - expected).abs() < 1.0,
                "frame {frame} {faces}: {maz:.2}° vs {expected:.2}°"
            );
            // Lit directly, seen in the wall: half of the direct and the
            // mirror distances, beyond the person's own range.
            assert!(mrange > range && mrate < 0.0, "{faces}: {mrange} {mrate}");
        }
        // The person is detected within its pixels' range extent (half a
        // bin either side), at its speed and azimuth.
        let person: Vec<&Row> = rows
            .iter()
            .filter(|r| r.frame == frame && r.faces == "person/surface")
            .collect();
        let near = person
            .iter()
            .map(|r| r.range_m)
            .fold(f64::INFINITY, f64::min);
        let far = person.iter().map(|r| r.range_m).fold(0.0, f64::max);
        let hit = dets_all.as_array().unwrap().iter().any(|d| {
            let r = d["range_m"].as_f64().unwrap();
            d["frame"].as_u64() == Some(frame)
                && r >= near - bin_m / 2.0
                && r <= far + bin_m / 2.0
                && (d["radial_velocity_mps"].as_f64().unwrap() - rate).abs() < 0.1
                && (d["azimuth_deg"].as_f64().unwrap() - az).abs() < 2.0
        });
        assert!(hit, "frame {frame}: the person is not detected");
    }
}

#[test]
fn differenced_velocities_match_the_exact_ones_inside_the_filter() {
    // The person walking sideways (S1 Fig. 3's case): its silhouette
    // sweeps across pixels.
    let text = show("s1-corridor")
        .replacen("frames = 5", "frames = 1", 1)
        .replacen(
            "velocity_mps = [-1.0, 0.0, 0.0]",
            "velocity_mps = [0.0, 1.0, 0.0]",
            1,
        )
        // Crossing motion: the second-order model's truncation is larger.
        .replacen("tolerance = 0.001", "tolerance = 0.01", 1);
    assert!(text.contains("[0.0, 1.0, 0.0]"));
    let exact = run_text("exact", &text);
    let differenced = run_text(
        "differenced",
        &text.replacen(
            "[propagation.render]",
            "[propagation.render]\nvelocity = \"differenced\"",
            1,
        ),
    );
    let person = |dir: &Path| -> Vec<Row> {
        paths(dir)
            .into_iter()
            .filter(|r| r.faces == "person/surface")
            .collect()
    };
    let (e, d) = (person(&exact), person(&differenced));
    assert_eq!(e.len(), d.len(), "zeroed outliers keep their pixels");
    for (a, b) in e.iter().zip(&d) {
        assert!((a.range_m - b.range_m).abs() < 1e-12);
    }
    // The pixel-migration filter zeroes every differenced rate above 6 m/s
    // (S1 Fig. 3 b); at the silhouette and across the cylinder's facets
    // pixels migrate, so some were over it (Fig. 3 a).
    assert!(d.iter().all(|r| r.rate_mps.abs() <= 6.0));
    let zeroed = d.iter().filter(|r| r.rate_mps == 0.0).count();
    assert!(
        zeroed > 0 && zeroed * 4 < d.len(),
        "{zeroed} of {} zeroed",
        d.len()
    );
    // The body's speed survives: the median differenced rate of the kept
    // pixels is the median exact one.
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let kept: Vec<f64> = d.iter().map(|r| r.rate_mps).filter(|v| *v != 0.0).collect();
    let (md, me) = (median(kept), median(e.iter().map(|r| r.rate_mps).collect()));
    assert!((md - me).abs() < 0.05, "median {md} vs exact {me} m/s");
}

/// Specular path ranges of frame 0 by face-slot sequence, sorted.
fn lengths(dir: &Path) -> BTreeMap<String, Vec<f64>> {
    let mut out: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for r in paths(dir) {
        if r.frame == 0 && !r.faces.contains("target:") && !r.faces.contains("reflector") {
            out.entry(r.faces).or_default().push(r.range_m);
        }
    }
    for v in out.values_mut() {
        v.sort_by(f64::total_cmp);
    }
    out
}

#[test]
fn shooting_and_bouncing_rays_find_the_image_methods_paths() {
    let text = show("s2-room");
    let image = run_text("image", &text);
    let sbr = run_text(
        "sbr",
        &(text.replacen("method = \"image\"", "method = \"sbr\"", 1)
            + "\n[propagation.sbr]\nmax_length_m = 120.0\nresolution_m = 0.5\n"),
    );
    // Rays followed for 120 m of unfolded length (beyond every path of two
    // bounces in the 20 m room) find every image-method path, and nothing
    // else, with the same lengths.
    let (a, b) = (lengths(&image), lengths(&sbr));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same face sequences"
    );
    let mut count = 0;
    for (k, ranges) in &a {
        assert_eq!(ranges.len(), b[k].len(), "{k}: {ranges:?} vs {:?}", b[k]);
        for (r, s) in ranges.iter().zip(&b[k]) {
            // paths.csv prints ranges to 1 µm.
            assert!((r - s).abs() <= 2e-6, "{k}: {r} vs {s}");
            count += 1;
        }
    }
    assert!(count >= 20, "{count} paths: {a:?}");
    let m = json(&sbr.join("manifest.json"));
    assert!(
        m["trace"]["method"]
            .as_str()
            .unwrap()
            .starts_with("shooting and bouncing rays")
    );
}

#[test]
fn physical_optics_reflectors_are_targets_of_the_frame() {
    let out = run_text("po", &show("s2-room"));
    let truth = std::fs::read_to_string(out.join("truth.csv")).unwrap();
    // The five reflectors, by physical optics, within 0.5 dB of S2 eq 3.7's
    // point targets (s2-localization's truth).
    let reference = run_text("points", &show("s2-localization"));
    let powers = |text: &str| -> Vec<f64> {
        text.lines()
            .skip(1)
            .map(|l| l.split(',').nth(7).unwrap().parse().unwrap())
            .collect()
    };
    let (po, points) = (
        powers(&truth),
        powers(&std::fs::read_to_string(reference.join("truth.csv")).unwrap()),
    );
    assert_eq!(po.len(), 5, "{truth}");
    for (a, b) in po.iter().zip(&points) {
        assert!((a - b).abs() < 0.5, "{a} dBm vs {b} dBm");
    }
    let m = json(&out.join("manifest.json"));
    assert_eq!(m["detection"]["targets_matched"].as_u64(), Some(5));
}
