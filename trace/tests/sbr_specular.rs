//! Shooting and bouncing rays against the image method and closed forms:
//! the PEC box room up to order 4 (monostatic and bistatic), reciprocity,
//! a twelve-bounce path between parallel plates, typed errors.

mod common;

use std::f64::consts::PI;

use beatsim::AntennaArray;
use beatsim_trace::image::{Reflectors, planar_faces};
use beatsim_trace::primitives::{box_room, plate};
use beatsim_trace::sbr::{LaunchCone, SbrOptions, specular_legs, trace_specular};
use beatsim_trace::to_path::specular_to_path;
use beatsim_trace::{Bvh, Error, ImageOptions, Leg, Material, Mesh, Scene};
use common::{all, close, radar, traced};
use glam::{DQuat, DVec3};

fn pec_room(at: DVec3) -> Scene {
    let room = box_room(DVec3::new(4.0, 3.0, 2.5)).unwrap();
    let materials = all(&room, Material::METAL);
    let r = radar(at, AntennaArray::siso(), DVec3::Z, DVec3::Z);
    Scene::new(room, &materials, vec![], r).unwrap()
}

fn faces_of(legs: &[Leg]) -> Vec<Vec<usize>> {
    legs.iter().map(Leg::faces).collect()
}

/// Both sets of legs have the same face sequences in the same order and
/// lengths equal to `1e-9` relative.
fn assert_same_legs(sbr: &[Leg], image: &[Leg]) {
    assert_eq!(faces_of(sbr), faces_of(image));
    for (a, b) in sbr.iter().zip(image) {
        assert!(close(a.length_m, b.length_m, 1e-9), "{a:?} {b:?}");
    }
}

#[test]
fn box_room_paths_up_to_order_4_match_the_image_method() {
    let scene = pec_room(DVec3::new(1.3, 1.1, 0.9));
    let image = traced(&scene, 4);
    let longest = image
        .specular
        .iter()
        .map(|p| p.leg.length_m)
        .fold(0.0, f64::max);
    let bvh = Bvh::new(scene.mesh());
    let options = SbrOptions {
        max_bounces: 4,
        max_length_m: longest + 0.5,
        resolution_m: 0.1,
        ..SbrOptions::default()
    };
    let sbr = trace_specular(&scene, &bvh, &options).unwrap();
    let c = sbr.counts;
    eprintln!(
        "monostatic room: {} image paths (longest {longest:.3} m), counts {c:?}",
        image.specular.len()
    );
    assert_eq!(sbr.traced.faces, image.faces);
    let sbr_legs: Vec<Leg> = sbr.traced.specular.iter().map(|p| p.leg.clone()).collect();
    let image_legs: Vec<Leg> = image.specular.iter().map(|p| p.leg.clone()).collect();
    assert_same_legs(&sbr_legs, &image_legs);
    for (a, b) in sbr.traced.specular.iter().zip(&image.specular) {
        let (pa, pb) = (
            specular_to_path(&scene, a).unwrap(),
            specular_to_path(&scene, b).unwrap(),
        );
        let (x, y) = (pa.path.amplitude_v, pb.path.amplitude_v);
        assert!((x - y).norm() <= 1e-6 * y.norm(), "{x} {y}");
        assert!(close(pa.path.range_m, pb.path.range_m, 1e-9));
    }
    assert_eq!(c.rays_launched, c.lattice_points);
    assert!(c.unique_sequences >= image.specular.len());
}

/// A bistatic pair in the room: SBR's legs against the image search's.
#[test]
fn bistatic_room_legs_match_the_image_search_and_are_reciprocal() {
    let scene = pec_room(DVec3::new(1.3, 1.1, 0.9));
    let (a, b) = (DVec3::new(0.7, 2.1, 1.6), DVec3::new(3.1, 0.8, 0.5));
    let faces = planar_faces(&scene, 1e-7);
    let bvh = Bvh::new(scene.mesh());
    let reflectors = Reflectors {
        faces: &faces,
        mesh: scene.mesh(),
        caster: &bvh,
        options: ImageOptions {
            max_order: 3,
            ..ImageOptions::default()
        },
        frequency_hz: scene.radar().carrier_hz(),
    };
    let image = reflectors.legs(a, b, 1).unwrap();
    let longest = image.iter().map(|l| l.length_m).fold(0.0, f64::max);
    let options = SbrOptions {
        max_bounces: 3,
        max_length_m: longest + 0.5,
        resolution_m: 0.1,
        ..SbrOptions::default()
    };
    let forward = specular_legs(&scene, &bvh, a, b, &options).unwrap();
    eprintln!(
        "bistatic room: {} image legs, counts {:?}",
        image.len(),
        forward.counts
    );
    assert_same_legs(&forward.legs, &image);
    // Reciprocity: the rays from b find the same paths, walked backwards.
    let backward = specular_legs(&scene, &bvh, b, a, &options).unwrap();
    let mut l1: Vec<f64> = forward.legs.iter().map(|l| l.length_m).collect();
    let mut l2: Vec<f64> = backward.legs.iter().map(|l| l.length_m).collect();
    l1.sort_by(f64::total_cmp);
    l2.sort_by(f64::total_cmp);
    assert_eq!(l1.len(), l2.len());
    for (x, y) in l1.iter().zip(&l2) {
        assert!(close(*x, *y, 1e-12), "{x} {y}");
    }
    let mut reversed: Vec<Vec<usize>> = backward
        .legs
        .iter()
        .map(|l| l.faces().into_iter().rev().collect())
        .collect();
    reversed.sort();
    let mut direct = faces_of(&forward.legs);
    direct.sort();
    assert_eq!(reversed, direct);
}

/// Two parallel 4 m plates 1 m apart (normals facing each other).
fn plates() -> Mesh {
    let near = plate(4.0, 4.0, "metal").unwrap();
    let far = plate(4.0, 4.0, "metal")
        .unwrap()
        .transformed(DQuat::from_rotation_z(PI), DVec3::new(1.0, 0.0, 0.0));
    let mut m = near;
    m.append(&far).unwrap();
    m
}

#[test]
fn twelve_bounces_between_parallel_plates_have_the_closed_form_length() {
    let mesh = plates();
    let materials = all(&mesh, Material::METAL);
    let (tx, rx) = (DVec3::new(0.3, 0.0, 0.0), DVec3::new(0.6, 0.5, 0.2));
    let r = radar(tx, AntennaArray::siso(), DVec3::Z, DVec3::Z);
    let scene = Scene::new(mesh, &materials, vec![], r).unwrap();
    let bvh = Bvh::new(scene.mesh());
    let d = 1.0;
    // The image of Tx after k bounces starting on the plate x = 0 (x = d):
    // x = (−1)^k·x_t + (k even: k·d, odd: −(k − 1)·d) (and the mirror).
    let image_x = |k: usize, first_near: bool| -> f64 {
        let k_f = k as f64;
        match (first_near, k % 2 == 0) {
            (true, true) => k_f * d + tx.x,
            (true, false) => -(k_f - 1.0) * d - tx.x,
            (false, true) => -k_f * d + tx.x,
            (false, false) => (k_f + 1.0) * d - tx.x,
        }
    };
    let lateral = (rx.y - tx.y).powi(2) + (rx.z - tx.z).powi(2);
    let length =
        |k: usize, first_near: bool| ((image_x(k, first_near) - rx.x).powi(2) + lateral).sqrt();
    let options = SbrOptions {
        max_bounces: 12,
        max_length_m: length(12, false) + 0.2,
        resolution_m: 0.1,
        ..SbrOptions::default()
    };
    let sbr = specular_legs(&scene, &bvh, tx, rx, &options).unwrap();
    eprintln!(
        "parallel plates: {} legs, counts {:?}",
        sbr.legs.len(),
        sbr.counts
    );
    // Two paths of every order 1..=12: one starting on each plate.
    assert_eq!(sbr.legs.len(), 24);
    for k in 1..=12 {
        for first_near in [true, false] {
            let first_face = if first_near { 0 } else { 1 };
            let leg = sbr
                .legs
                .iter()
                .find(|l| l.order() == k && l.faces()[0] == first_face)
                .unwrap_or_else(|| panic!("order {k}, first near {first_near}"));
            let expected = length(k, first_near);
            assert!(
                close(leg.length_m, expected, 1e-12),
                "{k}: {} {expected}",
                leg.length_m
            );
            // The sum of the segments is the unfolded length.
            let points = leg.points_m();
            let walked: f64 = points.windows(2).map(|w| (w[1] - w[0]).length()).sum();
            assert!(close(walked, expected, 1e-12));
        }
    }
    // Rays launched only towards +x find the paths that start on the far
    // plate (face 1), the same ones.
    let cone = SbrOptions {
        launch_cone: Some(LaunchCone {
            axis: DVec3::X,
            half_angle_rad: 1.0,
        }),
        ..options
    };
    let half = specular_legs(&scene, &bvh, tx, rx, &cone).unwrap();
    assert!(half.counts.rays_launched < half.counts.lattice_points / 3);
    let far: Vec<&Leg> = sbr.legs.iter().filter(|l| l.faces()[0] == 1).collect();
    assert_eq!(half.legs.len(), far.len());
    for (a, b) in half.legs.iter().zip(far) {
        assert_eq!(a, b);
    }
}

#[test]
fn bad_options_are_typed_errors() {
    let scene = pec_room(DVec3::new(1.3, 1.1, 0.9));
    let bvh = Bvh::new(scene.mesh());
    let o = SbrOptions {
        rays: Some(100),
        ..SbrOptions::default()
    };
    for bounces in [0, 33] {
        let bad = SbrOptions {
            max_bounces: bounces,
            ..o
        };
        assert!(matches!(
            trace_specular(&scene, &bvh, &bad),
            Err(Error::OutOfRange { .. })
        ));
    }
    let bad = SbrOptions {
        epsilon_m: f64::INFINITY,
        ..o
    };
    assert!(matches!(
        trace_specular(&scene, &bvh, &bad),
        Err(Error::NotFinite { .. })
    ));
    let bad = SbrOptions {
        max_ray_segments: 1000,
        ..o
    };
    assert!(matches!(
        trace_specular(&scene, &bvh, &bad),
        Err(Error::TooLarge { .. })
    ));
    let bad = SbrOptions {
        launch_cone: Some(LaunchCone {
            axis: DVec3::ZERO,
            half_angle_rad: 1.0,
        }),
        ..o
    };
    assert!(matches!(
        trace_specular(&scene, &bvh, &bad),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        specular_legs(&scene, &bvh, DVec3::NAN, DVec3::ONE, &o),
        Err(Error::NotFinite { .. })
    ));
    // 32 bounces is allowed.
    let deep = SbrOptions {
        max_bounces: 32,
        ..o
    };
    assert!(trace_specular(&scene, &bvh, &deep).is_ok());
}
