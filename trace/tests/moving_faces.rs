//! Paths via moving faces: range rates (and, for translating faces, range
//! accelerations) against finite differences of scenes re-traced with the
//! faces moved, for a plate that translates and one that rotates.

mod common;

use std::collections::BTreeMap;

use beatsim::target::PointTarget;
use beatsim_trace::to_path::{scatter_to_path, specular_to_path};
use beatsim_trace::{Material, Mesh, RigidMotion, Scene, Traced, primitives};
use common::{radar, scatterer, traced};
use glam::{DQuat, DVec3};

/// A metal plate facing −x at x = 3 (one wall) and a floor, with the
/// plate posed by `rotation` about and `shift` of its centre.
fn scene_with_plate(
    rotation: DQuat,
    shift: DVec3,
    motion: RigidMotion,
    targets: &[PointTarget],
) -> Scene {
    let centre = DVec3::new(3.0, 0.2, 1.0);
    let plate = primitives::plate(2.0, 1.5, "plate")
        .unwrap()
        .transformed(DQuat::from_rotation_z(std::f64::consts::PI), DVec3::ZERO)
        .transformed(rotation, centre + shift);
    let mut floor = primitives::plate(8.0, 8.0, "floor").unwrap().transformed(
        DQuat::from_rotation_y(-std::f64::consts::FRAC_PI_2),
        DVec3::new(1.0, 0.0, 0.0),
    );
    floor.append(&plate).unwrap();
    let mesh: Mesh = floor;
    let mut materials = BTreeMap::new();
    materials.insert("plate".to_string(), Material::METAL);
    materials.insert(
        "floor".to_string(),
        Material::dielectric(5.3, 0.4, 0.0).unwrap(),
    );
    let mut r = radar(
        DVec3::new(0.0, 0.0, 0.8),
        beatsim::AntennaArray::siso(),
        DVec3::Z,
        DVec3::Z,
    );
    r.platform.velocity_mps = DVec3::new(0.4, 0.1, 0.0);
    let mut motions = BTreeMap::new();
    motions.insert("plate".to_string(), motion);
    Scene::new(mesh, &materials, targets.to_vec(), r)
        .unwrap()
        .with_slot_motions(&motions)
        .unwrap()
}

/// Path lengths by face sequence, specular and scattered.
fn lengths(t: &Traced) -> BTreeMap<(Vec<usize>, Vec<usize>, bool), f64> {
    let spec = t
        .specular
        .iter()
        .map(|p| ((p.leg.faces(), vec![], false), p.leg.length_m));
    let scat = t.scattered.iter().map(|p| {
        (
            (p.departure_leg.faces(), p.arrival_leg.faces(), true),
            p.length_m(),
        )
    });
    spec.chain(scat).collect()
}

/// Checks the rate (and the acceleration when `check_acceleration`) of
/// every path touching the plate against differences of scenes posed at
/// `±h`, the radar moved with it.
fn check(
    pose: &dyn Fn(f64) -> (DQuat, DVec3),
    motion: RigidMotion,
    check_acceleration: bool,
) -> (f64, f64, usize) {
    let target = scatterer(DVec3::new(1.5, -0.6, 1.2), 0.5);
    let at = |t: f64| {
        let (q, s) = pose(t);
        let mut scene = scene_with_plate(q, s, motion, &[target]);
        let mut r = scene.radar().clone();
        r.platform.position_m += r.platform.velocity_mps * t;
        scene = Scene::new(
            scene.mesh().clone(),
            &{
                let mut m = BTreeMap::new();
                m.insert("plate".to_string(), Material::METAL);
                m.insert(
                    "floor".to_string(),
                    Material::dielectric(5.3, 0.4, 0.0).unwrap(),
                );
                m
            },
            vec![target],
            r,
        )
        .unwrap();
        lengths(&traced(&scene, 2))
    };
    let now_scene = scene_with_plate(pose(0.0).0, pose(0.0).1, motion, &[target]);
    let now = traced(&now_scene, 2);
    let (h1, h2) = (1e-6, 1e-3);
    let (m1, p1, m2, p2, z) = (at(-h1), at(h1), at(-h2), at(h2), at(0.0));
    let (mut worst_rate, mut worst_acc, mut moving) = (0.0_f64, 0.0_f64, 0);
    let plate_face = now.faces.iter().position(|f| f.slot == 1).unwrap();
    let mut compare = |key: (Vec<usize>, Vec<usize>, bool), path: beatsim::Path| {
        if !key.0.contains(&plate_face) && !key.1.contains(&plate_face) {
            return;
        }
        moving += 1;
        let rate = (p1[&key] - m1[&key]) / (4.0 * h1);
        worst_rate = worst_rate.max((rate - path.range_rate_mps).abs());
        let acc = (p2[&key] - 2.0 * z[&key] + m2[&key]) / (2.0 * h2 * h2);
        if check_acceleration {
            worst_acc = worst_acc.max((acc - path.motion.range_acceleration_mps2).abs());
        }
    };
    for p in &now.specular {
        compare(
            (p.leg.faces(), vec![], false),
            specular_to_path(&now_scene, p).unwrap().path,
        );
    }
    for p in &now.scattered {
        compare(
            (p.departure_leg.faces(), p.arrival_leg.faces(), true),
            scatter_to_path(&now_scene, p).unwrap().path,
        );
    }
    (worst_rate, worst_acc, moving)
}

#[test]
fn a_translating_plate_gives_exact_rates_and_accelerations() {
    let (v, a) = (DVec3::new(-1.2, 0.5, 0.3), DVec3::new(2.0, -1.0, 0.0));
    let motion = RigidMotion {
        velocity_mps: v,
        acceleration_mps2: a,
        angular_velocity_radps: DVec3::ZERO,
        centre_m: DVec3::new(3.0, 0.2, 1.0),
    };
    let pose = |t: f64| (DQuat::IDENTITY, v * t + a * (0.5 * t * t));
    let (rate, acc, n) = check(&pose, motion, true);
    eprintln!(
        "translating plate: {n} paths, rate error {rate:e} m/s, acceleration error {acc:e} m/s²"
    );
    assert!(n >= 4, "{n}");
    assert!(rate < 1e-7, "{rate:e}");
    assert!(acc < 1e-5, "{acc:e}");
}

#[test]
fn a_rotating_plate_gives_exact_rates() {
    let w = DVec3::new(0.1, 0.3, 0.8);
    let motion = RigidMotion {
        velocity_mps: DVec3::ZERO,
        acceleration_mps2: DVec3::ZERO,
        angular_velocity_radps: w,
        centre_m: DVec3::new(3.0, 0.2, 1.0),
    };
    let pose = |t: f64| (DQuat::from_scaled_axis(w * t), DVec3::ZERO);
    let (rate, _, n) = check(&pose, motion, false);
    eprintln!("rotating plate: {n} paths, rate error {rate:e} m/s");
    assert!(n >= 4, "{n}");
    assert!(rate < 1e-7, "{rate:e}");
    // Without the rotation the rates would be wrong by ~|ω|·lever arm.
    let (frozen, _, _) = check(&pose, RigidMotion::STATIC, false);
    assert!(frozen > 1e-2, "{frozen:e}");
}
