//! The image method against closed forms: the two-ray model over a floor,
//! the image lattice of a rectangular room, reciprocity and occlusion.

mod common;

use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI};

use beatsim::AntennaArray;
use beatsim_trace::image::planar_faces;
use beatsim_trace::primitives::{box_room, plate};
use beatsim_trace::to_path::{scatter_to_path, specular_to_path};
use beatsim_trace::{Material, Mesh, Scene};
use common::{all, close, radar, scatterer, traced};
use glam::{DQuat, DVec3};
use num_complex::Complex64;

/// A 1 km square floor plate at z = 0, normal +z, slot "floor".
fn floor() -> Mesh {
    plate(1000.0, 1000.0, "floor")
        .unwrap()
        .transformed(DQuat::from_rotation_y(-FRAC_PI_2), DVec3::ZERO)
}

/// Fresnel coefficients (TE, TM) of a half-space `η` at incidence `θ` with
/// `cos θ = c`, written out from P.2040 eqs 31a/31b.
fn fresnel(eta: Complex64, c: f64) -> (Complex64, Complex64) {
    let root = (eta - Complex64::new(1.0 - c * c, 0.0)).sqrt();
    let te = (c - root) / (c + root);
    let tm = (eta * c - root) / (eta * c + root);
    (te, tm)
}

const EPS0: f64 = 8.854_187_812_8e-12;

#[test]
fn two_ray_model_over_a_floor() {
    let (h1, h2, d) = (1.2, 0.4, 7.0);
    let (eps_r, sigma) = (5.3, 0.2);
    let ground = Material::dielectric(eps_r, sigma, 0.0).unwrap();
    let mesh = floor();
    let target = scatterer(DVec3::new(d, 0.0, h2), 1.0);
    for (pol, transverse_electric) in [(DVec3::Y, true), (DVec3::Z, false)] {
        let r = radar(DVec3::new(0.0, 0.0, h1), AntennaArray::siso(), pol, pol);
        let f = r.carrier_hz();
        let scene = Scene::new(mesh.clone(), &all(&mesh, ground), vec![target], r).unwrap();
        let t = traced(&scene, 2);
        // The radar's own Tx → floor → Rx bounce (siso: straight down).
        assert_eq!(t.specular.len(), 1);
        assert!(close(t.specular[0].leg.length_m, 2.0 * h1, 1e-15));
        // Scatterer legs: direct and floor bounce on each side, k1 + k2 ≤ 2.
        assert_eq!(t.scattered.len(), 4);
        let direct = (d * d + (h1 - h2) * (h1 - h2)).sqrt();
        let bounce = (d * d + (h1 + h2) * (h1 + h2)).sqrt();
        for p in &t.scattered {
            for leg in [&p.departure_leg, &p.arrival_leg] {
                let want = if leg.order() == 0 { direct } else { bounce };
                assert!(
                    close(leg.length_m, want, 1e-12),
                    "{} vs {want}",
                    leg.length_m
                );
                let walked: f64 = leg
                    .points_m()
                    .windows(2)
                    .map(|w| (w[1] - w[0]).length())
                    .sum();
                assert!(close(walked, want, 1e-12));
            }
        }
        let by_order = |k1: usize, k2: usize| {
            let p = t
                .scattered
                .iter()
                .find(|p| p.departure_leg.order() == k1 && p.arrival_leg.order() == k2)
                .unwrap();
            scatter_to_path(&scene, p).unwrap().path
        };
        let (p00, p10, p01, p11) = (
            by_order(0, 0),
            by_order(1, 0),
            by_order(0, 1),
            by_order(1, 1),
        );
        // Independent Fresnel coefficient at the specular point.
        let eta = Complex64::new(eps_r, -sigma / (2.0 * PI * f * EPS0));
        let (te, tm) = fresnel(eta, (h1 + h2) / bounce);
        let gamma = if transverse_electric { te } else { tm };
        let ratio = Complex64::new(p10.amplitude_v.re, p10.amplitude_v.im)
            / Complex64::new(p00.amplitude_v.re, p00.amplitude_v.im);
        let want = gamma * (direct / bounce);
        eprintln!(
            "two-ray ({}): |Γ| = {:.6}, amplitude ratio error {:e}",
            if transverse_electric { "TE" } else { "TM" },
            gamma.norm(),
            (ratio - want).norm() / want.norm()
        );
        assert!(
            (ratio - want).norm() < 1e-12 * want.norm(),
            "{ratio} vs {want}"
        );
        let ratio01 = Complex64::new(p01.amplitude_v.re, p01.amplitude_v.im)
            / Complex64::new(p00.amplitude_v.re, p00.amplitude_v.im);
        assert!((ratio01 - want).norm() < 1e-12 * want.norm());
        let ratio11 = Complex64::new(p11.amplitude_v.re, p11.amplitude_v.im)
            / Complex64::new(p00.amplitude_v.re, p00.amplitude_v.im);
        let want11 = want * want;
        assert!((ratio11 - want11).norm() < 1e-12 * want11.norm());
        assert!(close(p11.range_m, bounce, 1e-12));
        assert!(close(p10.range_m, 0.5 * (direct + bounce), 1e-12));
    }
}

#[test]
fn bistatic_floor_bounce_is_friis_times_fresnel() {
    // Tx 0 at height 1.2 m, Rx 0 3 m away at 0.7 m: L = √(d² + (h_t + h_r)²).
    let (ht, hr, d) = (1.2, 0.7, 3.0);
    let ground = Material::dielectric(4.0, 0.05, 0.0).unwrap();
    let mesh = floor();
    let array = AntennaArray::new(&[DVec3::ZERO], &[DVec3::new(d, 0.0, hr - ht)]).unwrap();
    let r = radar(DVec3::new(0.0, 0.0, ht), array, DVec3::Y, DVec3::Y);
    let (f, c) = (r.carrier_hz(), r.wave_speed_mps());
    let front = *r.config.front_end();
    let scene = Scene::new(mesh.clone(), &all(&mesh, ground), vec![], r).unwrap();
    let t = traced(&scene, 3);
    assert_eq!(t.specular.len(), 1);
    let length = (d * d + (ht + hr) * (ht + hr)).sqrt();
    assert!(close(t.specular[0].leg.length_m, length, 1e-12));
    let p = specular_to_path(&scene, &t.specular[0]).unwrap();
    assert!(close(p.path.range_m, 0.5 * length, 1e-12));
    let eta = Complex64::new(4.0, -0.05 / (2.0 * PI * f * EPS0));
    let (te, _) = fresnel(eta, (ht + hr) / length);
    let lambda = c / f;
    let friis = front.tx_power_w() * (lambda / (4.0 * PI * length)).powi(2);
    let want = te * front.amplitude_v(friis);
    let got = Complex64::new(p.path.amplitude_v.re, p.path.amplitude_v.im);
    eprintln!(
        "bistatic floor: amplitude error {:e}",
        (got - want).norm() / want.norm()
    );
    assert!((got - want).norm() < 1e-12 * want.norm(), "{got} vs {want}");
}

/// The room of the lattice tests and its size.
const ROOM: DVec3 = DVec3::new(4.0, 3.0, 2.5);

/// Image of `x` in the mirrored room `(p, q, r)` of a box `[0, a]×[0, b]×[0, c]`
/// and the linear part of the composed reflection (diagonal signs).
fn lattice_image(x: DVec3, index: [i32; 3]) -> (DVec3, DVec3) {
    let mut image = DVec3::ZERO;
    let mut signs = DVec3::ZERO;
    for axis in 0..3 {
        let (p, a, v) = (index[axis], ROOM[axis], x[axis]);
        let even = p.rem_euclid(2) == 0;
        image[axis] = f64::from(p) * a + if even { v } else { a - v };
        signs[axis] = if even { 1.0 } else { -1.0 };
    }
    (image, signs)
}

/// Every lattice index of order `k` (`|p| + |q| + |r| = k`).
fn lattice(k: i32) -> Vec<[i32; 3]> {
    let mut out = Vec::new();
    for p in -k..=k {
        for q in -k..=k {
            let r = k - p.abs() - q.abs();
            if r < 0 {
                continue;
            }
            out.push([p, q, r]);
            if r != 0 {
                out.push([p, q, -r]);
            }
        }
    }
    out
}

#[test]
fn box_room_paths_are_the_image_lattice() {
    // Bistatic: Rx 0 off Tx 0, every path in general position.
    lattice_check(DVec3::new(0.07, 0.37, 0.21));
}

#[test]
fn monostatic_corner_returns_are_found_once() {
    // Tx 0 = Rx 0: every dihedral return runs through its edge, every
    // trihedral one through the corner; each lattice point once.
    lattice_check(DVec3::ZERO);
}

/// The image-lattice check with Rx 0 at `rx_offset` from Tx 0.
fn lattice_check(rx_offset: DVec3) {
    let room = box_room(ROOM).unwrap();
    let tx = DVec3::new(1.3, 1.1, 0.9);
    let array = AntennaArray::new(&[DVec3::ZERO], &[rx_offset]).unwrap();
    let p_tx = DVec3::new(0.3, 0.5, 0.8).normalize();
    let p_rx = DVec3::new(-0.2, 0.9, 0.4).normalize();
    let r = radar(tx, array, p_tx, p_rx);
    let (f, c) = (r.carrier_hz(), r.wave_speed_mps());
    let front = *r.config.front_end();
    let scene = Scene::new(room.clone(), &all(&room, Material::METAL), vec![], r).unwrap();
    assert_eq!(planar_faces(&scene, 1e-7).len(), 6);
    let k_max = 4;
    let t = traced(&scene, k_max);
    let rx = tx + rx_offset;
    let lambda = c / f;
    let mut worst_length: f64 = 0.0;
    let mut worst_amplitude: f64 = 0.0;
    for k in 1..=k_max {
        let expected = lattice(k as i32);
        let found: Vec<_> = t.specular.iter().filter(|p| p.leg.order() == k).collect();
        assert_eq!(found.len(), expected.len(), "order {k}");
        assert_eq!(expected.len(), [6, 18, 38, 66][k - 1]);
        for index in expected {
            let (image, signs) = lattice_image(tx, index);
            let length = (image - rx).length();
            // The path whose Tx image is this lattice point.
            let p = found
                .iter()
                .find(|p| (p.leg.reflection.point(tx) - image).length() < 1e-9)
                .unwrap_or_else(|| panic!("no path for lattice point {index:?}"));
            worst_length = worst_length.max((p.leg.length_m - length).abs() / length);
            // PEC: each bounce maps E to −M·E; the first segment runs along
            // M⁻¹ of the unfolded direction.
            let u = (rx - image) / length;
            let k0 = signs * u;
            let e0 = p_tx - k0 * k0.dot(p_tx);
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let pi = sign * p_rx.dot(signs * e0);
            let friis = front.tx_power_w() * (lambda / (4.0 * PI * length)).powi(2);
            let want = pi * front.amplitude_v(friis);
            let got = specular_to_path(&scene, p).unwrap().path.amplitude_v;
            worst_amplitude = worst_amplitude
                .max(((got.re - want).powi(2) + got.im.powi(2)).sqrt() / front.amplitude_v(friis));
            assert!((p.polarization - Complex64::new(pi, 0.0)).norm() < 1e-12);
        }
    }
    eprintln!(
        "rx offset {rx_offset}: length error {worst_length:e}, amplitude error {worst_amplitude:e}"
    );
    assert!(worst_length < 1e-12, "length error {worst_length:e}");
    assert!(
        worst_amplitude < 1e-12,
        "amplitude error {worst_amplitude:e}"
    );
    assert_eq!(t.specular.len(), 6 + 18 + 38 + 66);
}

/// `(length, polarization)` of every specular path and `(length, Π_dep·Π_arr)`
/// of every scatter path, each sorted by length.
type Signature = Vec<(f64, Complex64)>;

fn signature(scene: &Scene, k: usize) -> (Signature, Signature) {
    let t = traced(scene, k);
    let mut spec: Vec<_> = t
        .specular
        .iter()
        .map(|p| (p.leg.length_m, p.polarization))
        .collect();
    let mut scat: Vec<_> = t
        .scattered
        .iter()
        .map(|p| {
            (
                p.length_m(),
                p.departure_polarization * p.arrival_polarization,
            )
        })
        .collect();
    spec.sort_by(|a, b| a.0.total_cmp(&b.0));
    scat.sort_by(|a, b| a.0.total_cmp(&b.0));
    (spec, scat)
}

#[test]
fn swapping_tx_and_rx_keeps_lengths_and_polarization() {
    let room = box_room(ROOM).unwrap();
    let mut materials = BTreeMap::new();
    materials.insert("floor".into(), Material::dielectric(5.3, 0.4, 0.2).unwrap());
    materials.insert(
        "ceiling".into(),
        Material::dielectric(2.5, 0.02, 0.0).unwrap(),
    );
    materials.insert("walls".into(), Material::dielectric(6.1, 1.2, 0.1).unwrap());
    let (a, b) = (DVec3::ZERO, DVec3::new(0.11, -0.42, 0.27));
    let pol = DVec3::new(0.2, 0.6, 0.77).normalize();
    let at = DVec3::new(2.6, 1.9, 1.4);
    let targets = vec![scatterer(DVec3::new(0.9, 0.7, 1.1), 1.0)];
    let forward = radar(at, AntennaArray::new(&[a], &[b]).unwrap(), pol, pol);
    let backward = radar(at, AntennaArray::new(&[b], &[a]).unwrap(), pol, pol);
    let (s1, c1) = signature(
        &Scene::new(room.clone(), &materials, targets.clone(), forward).unwrap(),
        3,
    );
    let (s2, c2) = signature(
        &Scene::new(room.clone(), &materials, targets, backward).unwrap(),
        3,
    );
    assert_eq!(s1.len(), 6 + 18 + 38);
    assert_eq!(s1.len(), s2.len());
    assert_eq!(c1.len(), c2.len());
    assert!(c1.len() > 50, "{}", c1.len());
    let mut lossy = 0;
    for ((l1, p1), (l2, p2)) in s1.iter().zip(&s2).chain(c1.iter().zip(&c2)) {
        assert!(close(*l1, *l2, 1e-12), "{l1} vs {l2}");
        assert!(
            (p1 - p2).norm() <= 1e-12 * p1.norm().max(1e-300),
            "{p1} vs {p2}"
        );
        if p1.im.abs() > 1e-3 * p1.norm() {
            lossy += 1;
        }
    }
    assert!(lossy > 0, "the lossy walls give complex products");
}

#[test]
fn an_occluding_plate_removes_the_paths_through_it() {
    // A 1 m × 1 m plate at x = 3.2 between the radar (x = 1.3) and the
    // x = 4 wall.
    let room = box_room(ROOM).unwrap();
    let centre = DVec3::new(3.2, 1.1, 0.9);
    let occluder = plate(1.0, 1.0, "plate")
        .unwrap()
        .transformed(DQuat::IDENTITY, centre);
    let mut mesh = room.clone();
    mesh.append(&occluder).unwrap();
    let tx = DVec3::new(1.3, 1.05, 0.93);
    let array = AntennaArray::new(&[DVec3::ZERO], &[DVec3::new(0.0, 0.12, 0.0)]).unwrap();
    let make = |m: &Mesh| {
        let r = radar(tx, array.clone(), DVec3::Z, DVec3::Z);
        Scene::new(m.clone(), &all(m, Material::METAL), vec![], r).unwrap()
    };
    let open = traced(&make(&room), 2);
    let blocked = traced(&make(&mesh), 2);
    // Does segment a→b cross the plate's rectangle?
    let crosses = |a: DVec3, b: DVec3| {
        let (da, db) = (a.x - centre.x, b.x - centre.x);
        if da * db >= 0.0 {
            return false;
        }
        let p = a + (b - a) * (da / (da - db));
        (p.y - centre.y).abs() <= 0.5 && (p.z - centre.z).abs() <= 0.5
    };
    let through =
        |p: &beatsim_trace::SpecularPath| p.leg.points_m().windows(2).any(|w| crosses(w[0], w[1]));
    // Room faces come first in both scenes (the plate's triangles are last).
    let plate_faces: Vec<usize> = blocked
        .faces
        .iter()
        .enumerate()
        .filter(|(_, f)| f.slot == 3)
        .map(|(i, _)| i)
        .collect();
    assert_eq!(plate_faces.len(), 1);
    let kept: Vec<_> = blocked
        .specular
        .iter()
        .filter(|p| !p.leg.faces().iter().any(|f| plate_faces.contains(f)))
        .collect();
    let unblocked: Vec<_> = open.specular.iter().filter(|p| !through(p)).collect();
    let removed = open.specular.len() - unblocked.len();
    assert!(
        removed >= 3,
        "the plate blocks the x = 4 wall's paths: {removed}"
    );
    assert_eq!(kept.len(), unblocked.len());
    for p in &unblocked {
        assert!(kept.iter().any(
            |q| q.leg.faces() == p.leg.faces() && close(q.leg.length_m, p.leg.length_m, 1e-15)
        ));
    }
    // The x = 4 wall at normal incidence is behind the plate.
    let wall_x = open
        .faces
        .iter()
        .position(|f| f.normal == -DVec3::X)
        .unwrap();
    assert!(open.specular.iter().any(|p| p.leg.faces() == [wall_x]));
    assert!(!kept.iter().any(|p| p.leg.faces() == [wall_x]));
    // The plate's normal (+x) faces the wall, the radar sees its back: it
    // only occludes, no path reflects on it.
    assert_eq!(kept.len(), blocked.specular.len());
}

#[test]
fn a_bounce_on_the_diagonal_of_a_two_triangle_wall_is_found_once() {
    // The floor quad is split along (0, 0) → (4, 3); a siso radar straight
    // above a point of that diagonal bounces exactly on the shared edge.
    let room = box_room(ROOM).unwrap();
    let above = DVec3::new(0.4 * ROOM.x, 0.4 * ROOM.y, 1.1);
    let r = radar(above, AntennaArray::siso(), DVec3::Y, DVec3::Y);
    let scene = Scene::new(room.clone(), &all(&room, Material::METAL), vec![], r).unwrap();
    let t = traced(&scene, 1);
    let floor = t.faces.iter().position(|f| f.normal == DVec3::Z).unwrap();
    assert_eq!(t.faces[floor].triangles.len(), 2);
    let hits: Vec<_> = t
        .specular
        .iter()
        .filter(|p| p.leg.faces() == [floor])
        .collect();
    assert_eq!(hits.len(), 1);
    assert!(close(hits[0].leg.length_m, 2.2, 1e-15));
    let on_edge = hits[0].leg.bounces[0].point_m;
    assert!((on_edge.x / ROOM.x - on_edge.y / ROOM.y).abs() < 1e-15);
    // Every wall is in front of the radar: six first-order paths.
    assert_eq!(t.specular.len(), 6);
}

#[test]
fn fdm_carriers_reevaluate_wavelength_and_fresnel() {
    // Two transmitters 1.8 GHz apart over a lossy floor: Tx 1's echo is
    // (λ₁/λ₀)·|Γ(f₁)|/|Γ(f₀)| of Tx 0's.
    use beatsim::{FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Waveform, WaveformSpec};
    let (ht, hr, d) = (1.2, 0.7, 3.0);
    let (eps_r, sigma) = (3.0, 2.0);
    let ground = Material::dielectric(eps_r, sigma, 0.0).unwrap();
    let mesh = floor();
    let array = AntennaArray::new(
        &[DVec3::ZERO, DVec3::new(0.0, 0.002, 0.0)],
        &[DVec3::new(d, 0.0, hr - ht)],
    )
    .unwrap();
    let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
    let mut r = radar(
        DVec3::new(0.0, 0.0, ht),
        AntennaArray::siso(),
        DVec3::Y,
        DVec3::Y,
    );
    r.config = RadarConfig::new(
        w,
        array,
        MimoScheme::Fdm {
            carrier_step_hz: 1.8e9,
        },
        FrontEnd::new(FrontEndSpec::default()).unwrap(),
    )
    .unwrap();
    let (f0, f1) = (r.carrier_hz(), r.tx_carrier_hz(1));
    assert_eq!(f1 - f0, 1.8e9);
    let scene = Scene::new(mesh.clone(), &all(&mesh, ground), vec![], r).unwrap();
    let t = traced(&scene, 1);
    assert_eq!(t.specular.len(), 1);
    let p = specular_to_path(&scene, &t.specular[0]).unwrap().path;
    let length = (d * d + (ht + hr) * (ht + hr)).sqrt();
    let gamma = |f: f64| {
        let eta = Complex64::new(eps_r, -sigma / (2.0 * PI * f * EPS0));
        fresnel(eta, (ht + hr) / length).0.norm()
    };
    let want = (f0 / f1) * gamma(f1) / gamma(f0);
    let got = p.tx_amplitude_v(1).norm() / p.tx_amplitude_v(0).norm();
    // Ratios are stored as f32 (6·10⁻⁸).
    assert!((got - want).abs() < 2e-7, "{got} vs {want}");
    assert!((want - f0 / f1).abs() > 1e-4, "the Fresnel factor matters");
}

#[test]
fn a_reflex_edge_returns_nothing_a_concave_one_does() {
    // S2's L-room: the re-entrant (270°) corner at the origin. The radar
    // at (3, −2) sees both walls meeting there; their double-bounce image
    // lies on the line through the edge, but no ray can bounce from one to
    // the other: no path.
    let mesh = beatsim_trace::primitives::l_room(
        glam::DVec2::new(20.0, 20.0),
        glam::DVec2::new(10.0, 10.0),
        4.0,
    )
    .unwrap();
    let materials = common::all(&mesh, Material::METAL);
    let at = DVec3::new(3.0, -2.0, 1.5);
    let r = common::radar(at, beatsim::AntennaArray::siso(), DVec3::Z, DVec3::Z);
    let scene = Scene::new(mesh, &materials, vec![], r).unwrap();
    let traced = common::traced(&scene, 2);
    let through_corner = 2.0 * DVec3::new(3.0, -2.0, 0.0).length();
    assert!(
        traced
            .specular
            .iter()
            .all(|p| (p.leg.length_m - through_corner).abs() > 1e-6),
        "a path through the reflex edge"
    );
    // The room's concave vertical corners still return: e.g. the one at
    // (10, −10), 2·|(7, −8)| away in the horizontal plane.
    let concave = 2.0 * DVec3::new(7.0, -8.0, 0.0).length();
    assert!(
        traced
            .specular
            .iter()
            .any(|p| p.leg.order() == 2 && (p.leg.length_m - concave).abs() < 1e-9),
        "no dihedral return from the concave corner"
    );
}
