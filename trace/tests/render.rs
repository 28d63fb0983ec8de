//! S1's rendering mode against closed forms: pixel angles (eq 4), ranges
//! (eq 2), the Lambertian strength integral (eq 3), exact range rates,
//! frame differencing and the migration filter (eq 5, Fig. 3), mirror
//! images (Fig. 15), the glint against the image method, and S1's sites.

mod common;

use std::collections::BTreeMap;
use std::f64::consts::PI;

use beatsim::target::Platform;
use beatsim::{AntennaArray, Orientation};
use beatsim_trace::primitives::{ROOM_SLOTS, box_room, plate, sphere};
use beatsim_trace::render::{
    MAX_PIXELS_PER_AXIS, MigrationAction, MigrationFilter, Route, SecondBounce, VelocityMode,
    differenced_velocity, to_paths as rendered_paths,
};
use beatsim_trace::{
    BruteForce, Bvh, Camera, Error, Material, Mesh, Radar, RenderOptions, Rendered, Scene, Shading,
    render,
};
use glam::{DQuat, DVec3};

use common::{all, radar, traced};

fn siso_radar(at: DVec3) -> Radar {
    radar(at, AntennaArray::siso(), DVec3::Z, DVec3::Z)
}

/// A scene-frame velocity field `(triangle, point) ↦ velocity`.
type VelocityOf = Box<dyn Fn(usize, DVec3) -> DVec3 + Sync>;

fn still(_: usize, _: DVec3) -> DVec3 {
    DVec3::ZERO
}

/// A plate `w × h` centred on `centre` whose normal points towards `at`.
fn plate_facing(w: f64, h: f64, centre: DVec3, at: DVec3, slot: &str) -> Mesh {
    let turn = DQuat::from_rotation_arc(DVec3::X, (at - centre).normalize());
    plate(w, h, slot).unwrap().transformed(turn, centre)
}

/// An absorber box room `size` with one corner at the origin, plus
/// `target` (slot "target", `material`).
fn chamber(size: DVec3, target: &Mesh, material: Material, radar: Radar) -> Scene {
    let mut mesh = box_room(size).unwrap();
    mesh.append(target).unwrap();
    let mut materials: BTreeMap<String, Material> = ROOM_SLOTS
        .iter()
        .map(|s| (s.to_string(), Material::ABSORBER))
        .collect();
    materials.insert("target".into(), material);
    Scene::new(mesh, &materials, vec![], radar).unwrap()
}

fn rough() -> Material {
    Material::dielectric(5.0, 0.0, 0.5).unwrap()
}

/// `P_t·λ²/(4π)³` of the isotropic radar.
fn radar_constant(scene: &Scene) -> f64 {
    let r = scene.radar();
    let lambda = r.wave_speed_mps() / r.carrier_hz();
    r.config.front_end().tx_power_w() * lambda * lambda / (4.0 * PI).powi(3)
}

#[test]
fn pixel_angles_follow_s1_eq_4_and_ranges_of_a_plate_are_d_over_cos() {
    let camera = Camera::new(0.4, 0.2, 9, 5).unwrap();
    for n in 0..9 {
        let expected = 0.4 * (-0.5 + n as f64 / 8.0);
        assert_eq!(camera.azimuth_rad(n), expected);
    }
    for n in 0..5 {
        assert_eq!(camera.elevation_rad(n), 0.2 * (-0.5 + n as f64 / 4.0));
    }
    // Positive azimuth is to the left (+y), positive elevation up.
    let top_left = camera.direction(8, 4);
    assert!(top_left.y > 0.0 && top_left.z > 0.0);
    let single = Camera::new(0.4, 0.2, 1, 1).unwrap();
    assert_eq!(single.direction(0, 0), DVec3::X);

    // A plate 2.5 m straight ahead of a radar looking along +x.
    let d = 2.5;
    let at = DVec3::new(0.3, -0.2, 1.1);
    let mesh = plate_facing(6.0, 6.0, at + DVec3::X * d, at, "p");
    let scene = Scene::new(mesh.clone(), &all(&mesh, rough()), vec![], siso_radar(at)).unwrap();
    let caster = BruteForce::new(scene.mesh());
    let image = render(&scene, &caster, &RenderOptions::new(camera), &still).unwrap();
    let centre = image.pixel(4, 2).unwrap().first.unwrap();
    assert!((centre.range_m - d).abs() < 1e-12, "{}", centre.range_m - d);
    let mut worst = 0.0_f64;
    for n_el in 0..5 {
        for n_az in 0..9 {
            let e = image.pixel(n_az, n_el).unwrap().first.unwrap();
            let cos = camera.azimuth_rad(n_az).cos() * camera.elevation_rad(n_el).cos();
            worst = worst.max((e.range_m - d / cos).abs() / d);
            assert!((e.distance_m - e.range_m).abs() < 1e-12);
            assert!((e.incidence_rad.cos() - cos).abs() < 1e-12);
            assert!((e.arrival - camera.direction(n_az, n_el)).length() < 1e-15);
        }
    }
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn strength_of_a_lambertian_plane_is_its_integral_at_any_resolution() {
    // Σ P over pixels of a plane x = d: K·4ρ/d²·∫cos³Θ dΘ·∫cos⁴Φ dΦ over
    // the cells' extent (σ/r⁴ = 4ρΩcos θ/r², r = d/cos θ, cos θ = cos Θ cos Φ,
    // dΩ = cos Φ dΘ dΦ).
    let d = 2.0;
    let mesh = plate_facing(40.0, 40.0, DVec3::X * d, DVec3::ZERO, "p");
    let scene = Scene::new(
        mesh.clone(),
        &all(&mesh, rough()),
        vec![],
        siso_radar(DVec3::ZERO),
    )
    .unwrap();
    let bvh = Bvh::new(scene.mesh());
    let rho = 0.5 * ((1.0 - 5f64.sqrt()) / (1.0 + 5f64.sqrt())).powi(2);
    let int_cos3 = |x: f64| x.sin() - x.sin().powi(3) / 3.0;
    let int_cos4 = |x: f64| 3.0 * x / 8.0 + (2.0 * x).sin() / 4.0 + (4.0 * x).sin() / 32.0;
    for n in [21, 41, 81] {
        let camera = Camera::new(1.0, 0.6, n, n).unwrap();
        let options = RenderOptions {
            glint: false,
            ..RenderOptions::new(camera)
        };
        let image = render(&scene, &bvh, &options, &still).unwrap();
        let total: f64 = image.echoes().map(|(_, e)| e.power_w).sum();
        let a = 0.5 * (1.0 + camera.azimuth_pitch_rad());
        let e = 0.5 * (0.6 + camera.elevation_pitch_rad());
        let expected =
            radar_constant(&scene) * 4.0 * rho / (d * d) * 2.0 * int_cos3(a) * 2.0 * int_cos4(e);
        let error = (total / expected - 1.0).abs();
        // The midpoint rule's O(pitch²) error.
        let pitch = camera.azimuth_pitch_rad();
        println!(
            "{n}×{n}: relative error {error:.2e}, /pitch² {:.3}",
            error / (pitch * pitch)
        );
        assert!(error < 0.16 * pitch * pitch, "{n}: {error:e}");
        // The same albedo as a Phong face without its lobe, set per slot.
        let phong = RenderOptions {
            shading: [(
                "p".to_string(),
                Shading::Phong {
                    diffuse_albedo: rho,
                    specular_albedo: 0.0,
                    exponent: 4.0,
                },
            )]
            .into(),
            ..options.clone()
        };
        let again = render(&scene, &bvh, &phong, &still).unwrap();
        let total_phong: f64 = again.echoes().map(|(_, e)| e.power_w).sum();
        assert!((total_phong / total - 1.0).abs() < 1e-14);
    }
}

#[test]
fn the_glint_of_a_mirror_is_the_image_methods_specular_path() {
    let d = 1.7;
    let at = DVec3::new(0.0, 0.0, 1.0);
    let mesh = plate_facing(3.0, 3.0, at + DVec3::X * d, at, "p");
    let scene = Scene::new(
        mesh.clone(),
        &all(&mesh, Material::METAL),
        vec![],
        siso_radar(at),
    )
    .unwrap();
    let camera = Camera::new(0.5, 0.5, 31, 31).unwrap();
    let caster = BruteForce::new(scene.mesh());
    let image = render(&scene, &caster, &RenderOptions::new(camera), &still).unwrap();
    let lit: Vec<_> = image.echoes().filter(|(_, e)| e.power_w > 0.0).collect();
    assert_eq!(lit.len(), 1);
    assert_eq!(lit[0].0, camera.index(15, 15));
    let rendered = rendered_paths(&scene, &image, VelocityMode::Exact).unwrap();
    let imaged = beatsim_trace::to_paths(&scene, &traced(&scene, 1)).unwrap();
    assert_eq!((rendered.len(), imaged.len()), (1, 1));
    let (a, b) = (rendered[0].path, imaged[0].path);
    assert!((a.amplitude_v.norm() / b.amplitude_v.norm() - 1.0).abs() < 1e-12);
    assert!((a.range_m - b.range_m).abs() < 1e-12);
}

#[test]
fn exact_range_rates_are_the_radial_velocities_of_the_points() {
    let radar_at = DVec3::new(0.5, 0.2, 0.5);
    let c = DVec3::new(3.3, 0.4, 0.6);
    let ball = sphere(0.3, 3, "target")
        .unwrap()
        .transformed(DQuat::IDENTITY, c);
    let camera = Camera::new(0.6, 0.6, 41, 41).unwrap();
    let cases: [(&str, Platform, VelocityOf); 3] = [
        (
            "translating",
            Platform {
                position_m: radar_at,
                ..Platform::default()
            },
            Box::new(|_, _| DVec3::new(-0.7, 1.1, 0.3)),
        ),
        (
            "rotating",
            Platform {
                position_m: radar_at,
                ..Platform::default()
            },
            Box::new(move |_, p| DVec3::new(0.4, -0.3, 2.0).cross(p - c)),
        ),
        (
            "moving radar",
            Platform {
                position_m: radar_at,
                velocity_mps: DVec3::new(0.4, -0.9, 0.1),
                orientation: Orientation::from_yaw_pitch_roll(0.08, -0.02, 0.3),
                ..Platform::default()
            },
            Box::new(|_, _| DVec3::new(0.2, 0.0, -0.1)),
        ),
    ];
    for (name, platform, velocity_of) in cases {
        let mut r = siso_radar(radar_at);
        r.platform = platform;
        let scene = Scene::new(ball.clone(), &all(&ball, rough()), vec![], r).unwrap();
        let bvh = Bvh::new(scene.mesh());
        let image = render(&scene, &bvh, &RenderOptions::new(camera), &*velocity_of).unwrap();
        let paths = rendered_paths(&scene, &image, VelocityMode::Exact).unwrap();
        let echoes: Vec<_> = image.echoes().map(|(_, e)| *e).collect();
        assert!(echoes.len() > 100, "{name}: {}", echoes.len());
        assert_eq!(paths.len(), echoes.len());
        for (e, p) in echoes.iter().zip(&paths) {
            let u = (e.point_m - radar_at).normalize();
            let radial = u.dot(velocity_of(e.triangle, e.point_m) - platform.velocity_mps);
            assert!((e.range_rate_mps - radial).abs() < 1e-12, "{name}");
            assert!((p.path.range_rate_mps - radial).abs() < 1e-12, "{name}");
            assert!((p.path.range_m - (e.point_m - radar_at).length()).abs() < 1e-12);
            // The pixel direction is the radar-frame arrival direction.
            let seen = platform.orientation.to_body(u);
            assert!((seen - e.arrival).length() < 1e-12, "{name}");
            assert!(p.separability_error_m < 1e-12);
        }
    }
}

/// The S1 chamber (absorbers, radar 0.5 m high) with a square plate of
/// side `side_m` of rough dielectric 3.3 m ahead at `lateral_m` facing the
/// radar, translated by `shift`; also the number of room triangles.
fn chamber_with_plate(side_m: f64, lateral_m: f64, shift: DVec3) -> (Scene, usize) {
    let radar_at = DVec3::new(1.0, 3.0, 0.5);
    let centre = radar_at + DVec3::new(3.3, lateral_m, 0.0);
    let target = plate_facing(side_m, side_m, centre, radar_at, "target")
        .transformed(DQuat::IDENTITY, shift);
    let scene = chamber(
        DVec3::new(7.0, 6.0, 3.0),
        &target,
        rough(),
        siso_radar(radar_at),
    );
    (scene, 12)
}

#[test]
fn differencing_matches_the_exact_rate_inside_and_the_filter_removes_edge_outliers() {
    // S1 Fig. 3: 60 Hz frames, a target moving at 1 m/s, mostly sideways.
    let frame_s = 1.0 / 60.0;
    let v = DVec3::new(-0.6, 0.8, 0.0);
    let camera = Camera::new(0.3, 0.3, 101, 101).unwrap();
    let frame = |k: f64| -> (Scene, Rendered) {
        let (scene, room) = chamber_with_plate(0.3, 0.0, v * (k * frame_s));
        let bvh = Bvh::new(scene.mesh());
        let moving = move |t: usize, _: DVec3| if t >= room { v } else { DVec3::ZERO };
        let image = render(&scene, &bvh, &RenderOptions::new(camera), &moving).unwrap();
        (scene, image)
    };
    let (_, before) = frame(0.0);
    let (scene, now) = frame(1.0);
    let rates = differenced_velocity(&before, &now, frame_s).unwrap();
    let (mut interior, mut outliers, mut worst) = (0, 0, 0.0_f64);
    for (i, (p, q)) in before.pixels.iter().zip(&now.pixels).enumerate() {
        let (a, b) = (p.first.unwrap(), q.first.unwrap());
        let rate = rates[i].first.unwrap();
        if a.triangle >= 12 && b.triangle >= 12 {
            // Along a fixed ray a translating plane's hit distance is
            // linear in time: the difference is n̂·v/(n̂·d̂) exactly; the
            // material point's radial velocity d̂·v differs by the sideways
            // motion seen at the pixel's angle.
            interior += 1;
            worst = worst.max((rate - b.range_rate_mps).abs());
            let d = b.point_m - scene.radar().platform.position_m;
            let along = b.normal.dot(v) / b.normal.dot(d.normalize());
            assert!((rate - along).abs() < 1e-9, "{rate} {along}");
        } else if a.triangle != b.triangle && (a.triangle >= 12 || b.triangle >= 12) {
            // The edge: the target in one frame, the wall in the other.
            assert!(rate.abs() > 6.0, "{rate}");
            outliers += 1;
        } else {
            assert!(rate.abs() < 1e-9);
        }
    }
    // The moved plate reaches 2.85° from boresight: |d̂·v − n̂·v/(n̂·d̂)| ≤
    // 0.8·sin 2.85° + 0.6·(1/cos − cos) of it = 0.041 m/s.
    println!(
        "{interior} interior pixels, worst |differenced − exact| {worst:.4} m/s; {outliers} edge outliers"
    );
    assert!(interior > 200 && outliers > 10, "{interior} {outliers}");
    assert!(worst < 0.042, "{worst}");
    for action in [MigrationAction::Drop, MigrationAction::ZeroVelocity] {
        let filter = MigrationFilter {
            action,
            ..MigrationFilter::default()
        };
        let kept = filter.apply(&rates);
        let over = kept
            .iter()
            .filter_map(|r| r.first)
            .filter(|r| r.abs() > 6.0)
            .count();
        assert_eq!(over, 0);
        let removed = kept.iter().filter(|r| r.first.is_none()).count();
        let zeroed = kept
            .iter()
            .zip(&rates)
            .filter(|(k, r)| k.first == Some(0.0) && r.first != Some(0.0))
            .count();
        match action {
            MigrationAction::Drop => assert_eq!((removed, zeroed), (outliers, 0)),
            MigrationAction::ZeroVelocity => assert_eq!((removed, zeroed), (0, outliers)),
        }
        // As paths: the filtered rates (absorber walls have no power).
        let mode = VelocityMode::Differenced {
            previous: &before,
            frame_interval_s: frame_s,
            filter,
        };
        let paths = rendered_paths(&scene, &now, mode).unwrap();
        let lit = now.echoes().filter(|(_, e)| e.power_w > 0.0).count();
        let expected = match action {
            MigrationAction::Drop => lit - outliers_on_target(&before, &now),
            MigrationAction::ZeroVelocity => lit,
        };
        assert_eq!(paths.len(), expected);
        assert!(paths.iter().all(|p| p.path.range_rate_mps.abs() <= 6.0));
    }
}

/// Outlier pixels whose current echo is on the target.
fn outliers_on_target(before: &Rendered, now: &Rendered) -> usize {
    before
        .pixels
        .iter()
        .zip(&now.pixels)
        .filter(|(a, b)| {
            let (a, b) = (a.first.unwrap(), b.first.unwrap());
            b.triangle >= 12 && a.triangle < 12
        })
        .count()
}

/// A smooth metal wall y = 1 (normal −y, triangles 0 and 1), a rough
/// sphere (radius 0.1 m) at `c = (3.3, 0.3, 0)`, a radar at the origin;
/// also `c` and the radius.
fn beside_a_wall() -> (Scene, DVec3, f64) {
    let wall = plate(8.0, 2.0, "wall")
        .unwrap()
        .transformed(DQuat::from_rotation_z(-PI / 2.0), DVec3::new(4.0, 1.0, 0.0));
    let c = DVec3::new(3.3, 0.3, 0.0);
    let radius = 0.1;
    let ball = sphere(radius, 3, "target")
        .unwrap()
        .transformed(DQuat::IDENTITY, c);
    let mut mesh = wall.clone();
    mesh.append(&ball).unwrap();
    let mut materials = all(&wall, Material::METAL);
    materials.insert("target".into(), rough());
    let scene = Scene::new(mesh, &materials, vec![], siso_radar(DVec3::ZERO)).unwrap();
    (scene, c, radius)
}

#[test]
fn a_target_lit_directly_and_seen_in_a_mirror_has_the_one_way_mirror_length() {
    // S1's rendered two-bounce path Tx → sphere → wall → Rx: range
    // (|p| + |q|)/2, arrival at the image's azimuth, one TE bounce
    // (Π = −1); exact rates ½(û_p·v + û_q·Mv), M flipping y.
    let (scene, c, _) = beside_a_wall();
    let bvh = Bvh::new(scene.mesh());
    let camera = Camera::new(PI / 2.0, 0.4, 361, 81).unwrap();
    let options = RenderOptions {
        second_bounce: SecondBounce::MirrorOnReturn,
        ..RenderOptions::new(camera)
    };
    let v = DVec3::new(-0.5, 0.3, 0.1);
    let moving = move |t: usize, _: DVec3| if t >= 2 { v } else { DVec3::ZERO };
    let image = render(&scene, &bvh, &options, &moving).unwrap();
    let mirrored: Vec<_> = image
        .pixels
        .iter()
        .filter_map(|p| p.second)
        .filter(|e| e.triangle >= 2)
        .collect();
    assert!(mirrored.len() > 20, "{}", mirrored.len());
    let flip = |x: DVec3| DVec3::new(x.x, -x.y, x.z);
    for e in &mirrored {
        assert_eq!(e.route, Route::MirrorOnReturn);
        let p = e.point_m;
        let q = DVec3::new(p.x, 2.0 - p.y, p.z);
        assert!((e.range_m - 0.5 * (p.length() + q.length())).abs() < 1e-12);
        assert!((e.arrival - q.normalize()).length() < 1e-12);
        assert!((e.departure - p.normalize()).length() < 1e-12);
        assert!((e.polarization.re + 1.0).abs() < 1e-12);
        let rate = 0.5 * (p.normalize().dot(v) + q.normalize().dot(flip(v)));
        assert!((e.range_rate_mps - rate).abs() < 1e-12);
    }
    let weighted = mirrored
        .iter()
        .fold(DVec3::ZERO, |s, e| s + e.arrival * e.power_w);
    let truth = (2.0 - c.y).atan2(c.x);
    let azimuth = weighted.y.atan2(weighted.x);
    assert!((azimuth - truth).abs() < 1f64.to_radians());
    // As core paths: the exact rate, separable (Tx sees p, Rx sees q).
    let paths = rendered_paths(&scene, &image, VelocityMode::Exact).unwrap();
    let lit: Vec<_> = image.echoes().filter(|(_, e)| e.power_w > 0.0).collect();
    assert_eq!(paths.len(), lit.len());
    for ((_, e), p) in lit.iter().zip(&paths) {
        assert!((p.path.range_rate_mps - e.range_rate_mps).abs() < 1e-12);
        assert!((p.path.range_m - e.range_m).abs() < 1e-12);
        let power = p.path.amplitude_v.norm_sqr()
            / scene.radar().config.front_end().amplitude_v(1.0).powi(2);
        assert!((power / e.power_w - 1.0).abs() < 1e-12);
    }
}

#[test]
fn a_target_beside_a_mirror_wall_appears_at_its_image() {
    // A smooth metal wall y = 1 (normal −y), a rough sphere at (3.3, 0.3, 0):
    // its image is (3.3, 1.7, 0), at azimuth atan(1.7/3.3) and range
    // |image| (S1 Fig. 15).
    let (scene, c, radius) = beside_a_wall();
    let bvh = Bvh::new(scene.mesh());
    let camera = Camera::new(PI / 2.0, 0.4, 361, 81).unwrap();
    let options = RenderOptions {
        second_bounce: SecondBounce::MirrorBothWays,
        ..RenderOptions::new(camera)
    };
    let image = render(&scene, &bvh, &options, &still).unwrap();
    let mirrored: Vec<_> = image
        .pixels
        .iter()
        .filter_map(|p| p.second)
        .filter(|e| e.triangle >= 2)
        .collect();
    assert!(mirrored.len() > 20, "{}", mirrored.len());
    let image_centre = DVec3::new(c.x, 2.0 - c.y, c.z);
    for e in &mirrored {
        assert_eq!(e.route, Route::MirrorBothWays);
        let m = e.mirror.unwrap();
        assert!(m.triangle < 2);
        let q = DVec3::new(e.point_m.x, 2.0 - e.point_m.y, e.point_m.z);
        assert!((e.arrival_point_m - q).length() < 1e-12);
        assert!((e.departure_point_m - q).length() < 1e-12);
        assert!((e.range_m - q.length()).abs() < 1e-12);
        let unfolded = m.point_m.length() + (e.point_m - m.point_m).length();
        assert!((e.distance_m - unfolded).abs() < 1e-12);
        // Two TE bounces on a conductor: Π = (−1)(−1).
        assert!((e.polarization.re - 1.0).abs() < 1e-12);
    }
    let nearest = mirrored
        .iter()
        .map(|e| e.range_m)
        .fold(f64::INFINITY, f64::min);
    assert!((nearest - (image_centre.length() - radius)).abs() < 2e-3);
    let weighted = mirrored
        .iter()
        .fold(DVec3::ZERO, |s, e| s + e.arrival * e.power_w);
    let azimuth = weighted.y.atan2(weighted.x);
    let truth = image_centre.y.atan2(image_centre.x);
    assert!(
        (azimuth - truth).abs() < 1f64.to_radians(),
        "{azimuth} {truth}"
    );

    // The mirror image carries the power of the same sphere seen directly
    // at the image's place (a lossless mirror, S1's "virtual one-bounce
    // path").
    let twin = sphere(radius, 3, "target")
        .unwrap()
        .transformed(DQuat::IDENTITY, image_centre);
    let direct = Scene::new(
        twin.clone(),
        &all(&twin, rough()),
        vec![],
        siso_radar(DVec3::ZERO),
    )
    .unwrap();
    let bvh = Bvh::new(direct.mesh());
    let seen = render(&direct, &bvh, &RenderOptions::new(camera), &still).unwrap();
    let p_direct: f64 = seen.echoes().map(|(_, e)| e.power_w).sum();
    let p_mirror: f64 = mirrored.iter().map(|e| e.power_w).sum();
    println!(
        "{} mirror pixels; nearest {:.2e} m from |image| − r; azimuth error {:.3}°; power ratio − 1 = {:.1e}",
        mirrored.len(),
        nearest - (image_centre.length() - radius),
        (azimuth - truth).to_degrees(),
        p_mirror / p_direct - 1.0
    );
    assert!(
        (p_mirror / p_direct - 1.0).abs() < 1e-9,
        "{p_mirror} {p_direct}"
    );
    // As core paths: the mirror echoes are separable points at the image.
    let paths = rendered_paths(&scene, &image, VelocityMode::Exact).unwrap();
    assert!(
        paths
            .iter()
            .any(|p| (p.path.direction.y.atan2(p.path.direction.x) - truth).abs() < 0.02)
    );
}

#[test]
fn s1_sites_give_the_targets_range_and_direction() {
    let camera = Camera::new(60f64.to_radians(), 30f64.to_radians(), 201, 101).unwrap();
    for lateral in [0.0, 0.8, -0.8] {
        let (scene, _) = chamber_with_plate(0.1, lateral, DVec3::ZERO);
        let bvh = Bvh::new(scene.mesh());
        for glint in [true, false] {
            let options = RenderOptions {
                glint,
                ..RenderOptions::new(camera)
            };
            let image = render(&scene, &bvh, &options, &still).unwrap();
            let (mut power, mut direction, mut range) = (0.0, DVec3::ZERO, 0.0);
            for (_, e) in image.echoes() {
                power += e.power_w;
                direction += e.arrival * e.power_w;
                range += e.range_m * e.power_w;
            }
            assert!(power > 0.0);
            let truth = DVec3::new(3.3, lateral, 0.0);
            let angle = direction.angle_between(truth);
            let range = range / power;
            assert!(angle < 1f64.to_radians(), "{lateral}: {angle}");
            assert!((range - truth.length()).abs() < 1e-3, "{lateral}: {range}");
            println!(
                "site {lateral:+}: glint {glint}: direction error {:.3}°, range error {:.2e} m",
                angle.to_degrees(),
                range - truth.length()
            );
        }
    }
}

#[test]
fn parallel_rendering_is_the_serial_image() {
    let (scene, room) = chamber_with_plate(0.3, 0.8, DVec3::ZERO);
    let bvh = Bvh::new(scene.mesh());
    let camera = Camera::new(1.0, 0.5, 64, 33).unwrap();
    let moving = move |t: usize, p: DVec3| {
        if t >= room {
            DVec3::new(0.1, -0.3, 0.0) + DVec3::Z.cross(p)
        } else {
            DVec3::ZERO
        }
    };
    let serial = RenderOptions {
        second_bounce: SecondBounce::MirrorBothWays,
        ..RenderOptions::new(camera)
    };
    let parallel = RenderOptions {
        parallel: true,
        ..serial.clone()
    };
    let a = render(&scene, &bvh, &serial, &moving).unwrap();
    let b = render(&scene, &bvh, &parallel, &moving).unwrap();
    assert_eq!(a, b);
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert!(matches!(
        Camera::new(f64::NAN, 0.3, 10, 10),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(
        Camera::new(0.3, f64::INFINITY, 10, 10),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(
        Camera::new(0.0, 0.3, 10, 10),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        Camera::new(0.3, 0.3, 0, 10),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        Camera::new(0.3, 0.3, MAX_PIXELS_PER_AXIS + 1, 1),
        Err(Error::TooLarge { .. })
    ));
    assert!(matches!(
        Camera::new(0.3, 0.3, MAX_PIXELS_PER_AXIS, MAX_PIXELS_PER_AXIS),
        Err(Error::TooLarge { .. })
    ));
    let (scene, _) = chamber_with_plate(0.3, 0.0, DVec3::ZERO);
    let caster = BruteForce::new(scene.mesh());
    // A camera built field by field is checked before anything is allocated.
    let huge = Camera {
        azimuth_fov_rad: 0.3,
        elevation_fov_rad: 0.3,
        pixels_az: usize::MAX,
        pixels_el: usize::MAX,
    };
    assert!(matches!(
        render(&scene, &caster, &RenderOptions::new(huge), &still),
        Err(Error::TooLarge { .. })
    ));
    let camera = Camera::new(0.3, 0.3, 5, 5).unwrap();
    let bad_epsilon = RenderOptions {
        epsilon_m: f64::NAN,
        ..RenderOptions::new(camera)
    };
    assert!(render(&scene, &caster, &bad_epsilon, &still).is_err());
    let nan_velocity = |_: usize, _: DVec3| DVec3::NAN;
    assert!(matches!(
        render(&scene, &caster, &RenderOptions::new(camera), &nan_velocity),
        Err(Error::NotFinite { .. })
    ));
    let a = render(&scene, &caster, &RenderOptions::new(camera), &still).unwrap();
    let other = Camera::new(0.3, 0.3, 5, 4).unwrap();
    let b = render(&scene, &caster, &RenderOptions::new(other), &still).unwrap();
    assert!(differenced_velocity(&a, &b, 0.1).is_err());
    assert!(differenced_velocity(&a, &a, 0.0).is_err());
    assert!(differenced_velocity(&a, &a, f64::NAN).is_err());
    let nan_filter = MigrationFilter {
        threshold_mps: f64::NAN,
        ..MigrationFilter::default()
    };
    let mode = VelocityMode::Differenced {
        previous: &a,
        frame_interval_s: 0.1,
        filter: nan_filter,
    };
    assert!(rendered_paths(&scene, &a, mode).is_err());
}

#[test]
fn virtual_channels_are_s1_eq_6_halved_in_the_far_field() {
    // S1 eq 6 adds ((m−1)N + (n−1))·λ/2·sin Θ to the reference range for a
    // ULA. Each pixel is a separable near-field point here, so every pair
    // sees its exact distances; to first order in the element offsets the
    // half-path offset is −½(mN + n)·(λ/2)·sin Θ·cos Φ (elements along +y,
    // a target on the left nearer), the second-order term (aperture²/(4R))
    // bounding the difference.
    let at = DVec3::new(1.0, 3.0, 0.5);
    let probe = siso_radar(at);
    let lambda = probe.wave_speed_mps() / probe.carrier_hz();
    let array = AntennaArray::ula(2, 4, lambda).unwrap();
    let radar = radar(at, array.clone(), DVec3::Z, DVec3::Z);
    let target = plate_facing(0.1, 0.1, at + DVec3::new(3.3, 0.8, 0.0), at, "target");
    let scene = chamber(DVec3::new(7.0, 6.0, 3.0), &target, rough(), radar);
    let bvh = Bvh::new(scene.mesh());
    let camera = Camera::new(1.0, 0.5, 101, 51).unwrap();
    let image = render(&scene, &bvh, &RenderOptions::new(camera), &still).unwrap();
    let paths = rendered_paths(&scene, &image, VelocityMode::Exact).unwrap();
    assert!(paths.len() > 4);
    let aperture = 7.0 * lambda / 2.0;
    let mut worst = 0.0_f64;
    for p in &paths {
        let (az, el) = (
            p.path.direction.y.atan2(p.path.direction.x),
            p.path
                .direction
                .z
                .atan2(p.path.direction.truncate().length()),
        );
        for m in 0..2 {
            for n in 0..4 {
                let eq6 = -0.5 * ((m * 4 + n) as f64) * lambda / 2.0 * az.sin() * el.cos();
                let exact = p.path.half_path_offset_m(&array, m, n);
                worst = worst.max((exact - eq6).abs());
            }
        }
    }
    println!("largest |offset − eq 6 halved| {worst:.2e} m (λ = {lambda:.2e} m)");
    assert!(worst < aperture * aperture / (4.0 * 3.3), "{worst}");
}
