//! SBR-PO scattering amplitudes against closed forms: flat plates (PO),
//! the triangular trihedral (S2 eqs 2.4 and 3.7), the phase reference,
//! dielectric and absorbing faces, typed errors.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use beatsim::rcs::RcsModel;
use beatsim_trace::primitives::{TRIHEDRAL_BORESIGHT, plate, trihedral};
use beatsim_trace::sbr::{PoObject, PoOptions};
use beatsim_trace::{Error, Material, Mesh};
use glam::DVec3;

const C: f64 = 299_792_458.0;

fn with(mesh: &Mesh, material: Material) -> BTreeMap<String, Material> {
    mesh.material_names()
        .iter()
        .map(|n| (n.clone(), material))
        .collect()
}

fn db(x: f64) -> f64 {
    10.0 * x.log10()
}

/// The unit vector at azimuth `az` and elevation `el` (rad).
fn dir(az: f64, el: f64) -> DVec3 {
    DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin())
}

/// A polarization transverse to `u`.
fn pol(u: DVec3) -> DVec3 {
    (DVec3::Z - u * u.z).try_normalize().unwrap_or(DVec3::Y)
}

#[test]
fn plate_normal_incidence_is_4_pi_a2_over_lambda2() {
    let f = 77e9;
    let lambda = C / f;
    for (w, h) in [(0.1, 0.1), (0.12, 0.05)] {
        let mesh = plate(w, h, "metal").unwrap();
        let materials = with(&mesh, Material::METAL);
        let options = PoOptions {
            tube_tolerance: 0.005,
            ..PoOptions::default()
        };
        let object = PoObject::new(mesh, &materials, DVec3::ZERO, options).unwrap();
        for side in [DVec3::X, -DVec3::X] {
            let s = object.scattering_amplitude(side, DVec3::Z, f).unwrap();
            let expected = 4.0 * PI * (w * h / lambda).powi(2);
            let err = (db(s.norm_sqr()) - db(expected)).abs();
            eprintln!(
                "plate {w}×{h} from {side}: σ = {:.4} m², {err:.2e} dB off",
                s.norm_sqr()
            );
            assert!(err < 0.1, "{err}");
            // PO phase at the reference point on the plate: −j.
            assert!((s.arg() + PI / 2.0).abs() < 1e-6, "{}", s.arg());
        }
    }
}

#[test]
fn plate_main_lobe_follows_the_sinc_closed_form() {
    // σ(u) = 4πA²/λ²·u_x²·[sinc(k w u_y)·sinc(k h u_z)]² (the core's
    // FlatPlate, the PO closed form), over the main lobe in azimuth and
    // elevation.
    let f = 77e9;
    let lambda = C / f;
    let k = 2.0 * PI / lambda;
    let (w, h) = (0.12, 0.08);
    let mesh = plate(w, h, "metal").unwrap();
    let materials = with(&mesh, Material::METAL);
    let object = PoObject::new(mesh, &materials, DVec3::ZERO, PoOptions::default()).unwrap();
    let closed = RcsModel::flat_plate(w, h).unwrap();
    let mut worst: f64 = 0.0;
    for (extent, vary_az) in [(w, true), (h, false)] {
        let null = (PI / (k * extent)).asin();
        for i in -9..=9 {
            let angle = 0.95 * null * i as f64 / 9.0;
            let u = if vary_az {
                dir(angle, 0.0)
            } else {
                dir(0.0, angle)
            };
            let sigma = object
                .scattering_amplitude(u, pol(u), f)
                .unwrap()
                .norm_sqr();
            let expected = closed.rcs_m2(beatsim::Vec3::new(u.x, u.y, u.z), lambda);
            worst = worst.max((db(sigma) - db(expected)).abs());
        }
    }
    eprintln!("plate main lobe: worst {worst:.3} dB");
    assert!(worst < 1.0, "{worst}");
    // Off the main lobe's axes, a tilted incidence (both sincs).
    let u = dir(0.004, 0.006);
    let sigma = object
        .scattering_amplitude(u, pol(u), f)
        .unwrap()
        .norm_sqr();
    let expected = closed.rcs_m2(beatsim::Vec3::new(u.x, u.y, u.z), lambda);
    assert!((db(sigma) - db(expected)).abs() < 1.0);
}

#[test]
fn moving_the_object_towards_the_radar_advances_the_phase_by_2k_delta() {
    let f = 77e9;
    let k = 2.0 * PI * f / C;
    let mesh = plate(0.05, 0.05, "metal").unwrap();
    let materials = with(&mesh, Material::METAL);
    let u = dir(0.01, -0.02);
    let at = |delta: f64| {
        let moved = mesh.transformed(glam::DQuat::IDENTITY, u * delta);
        PoObject::new(moved, &materials, DVec3::ZERO, PoOptions::default())
            .unwrap()
            .scattering_amplitude(u, DVec3::Z, f)
            .unwrap()
    };
    let (s0, s1) = (at(0.0), at(0.0123));
    let expected = s0 * num_complex::Complex64::from_polar(1.0, 2.0 * k * 0.0123);
    assert!((s1 - expected).norm() < 1e-6 * s0.norm(), "{s1} {expected}");
}

#[test]
fn dielectric_and_absorbing_plates() {
    let f = 60e9;
    let mesh = plate(0.1, 0.1, "m").unwrap();
    let pec = PoObject::new(
        mesh.clone(),
        &with(&mesh, Material::METAL),
        DVec3::ZERO,
        PoOptions::default(),
    )
    .unwrap()
    .scattering_amplitude(DVec3::X, DVec3::Y, f)
    .unwrap();
    // ε_r = 4: Γ = −1/3 at normal incidence, S = −Γ·S_PEC... = S_PEC/3.
    let glass = Material::dielectric(4.0, 0.0, 0.0).unwrap();
    let s = PoObject::new(
        mesh.clone(),
        &with(&mesh, glass),
        DVec3::ZERO,
        PoOptions::default(),
    )
    .unwrap()
    .scattering_amplitude(DVec3::X, DVec3::Y, f)
    .unwrap();
    assert!((s - pec / 3.0).norm() < 1e-9 * pec.norm(), "{s} {pec}");
    let black = PoObject::new(
        mesh.clone(),
        &with(&mesh, Material::ABSORBER),
        DVec3::ZERO,
        PoOptions::default(),
    )
    .unwrap()
    .scattering_amplitude(DVec3::X, DVec3::Y, f)
    .unwrap();
    assert!(black.norm() < 1e-9 * pec.norm(), "{black}");
}

fn trihedral_object(a: f64, tolerance: f64) -> PoObject {
    let mesh = trihedral(a, "metal").unwrap();
    let materials = with(&mesh, Material::METAL);
    let options = PoOptions {
        tube_tolerance: tolerance,
        ..PoOptions::default()
    };
    PoObject::new(mesh, &materials, DVec3::ZERO, options).unwrap()
}

#[test]
fn trihedral_boresight_is_4_pi_a4_over_3_lambda2() {
    // S2's reflector: a = 0.2 m at λ = 5 mm (eq 2.49: 268 m², 24.3 dBsm).
    let (a, lambda) = (0.2, 5e-3);
    let f = C / lambda;
    let object = trihedral_object(a, 0.02);
    let u = TRIHEDRAL_BORESIGHT;
    let trace = object.trace(u, pol(u), u, pol(u), f).unwrap();
    let sigma = trace.amplitude.norm_sqr();
    let expected = 4.0 * PI * a.powi(4) / (3.0 * lambda * lambda);
    let err = db(sigma) - db(expected);
    eprintln!(
        "trihedral boresight: σ = {sigma:.2} m² (closed form {expected:.2}), {err:+.3} dB, {trace:?}"
    );
    // The total includes the single-bounce PO terms of the three faces
    // (amplitude ≈ 1 % of the triple bounce's, nearly in opposition:
    // −0.09 dB, the same at τ = 0.005), which the GO formula leaves out.
    assert!(err.abs() < 0.2, "{err}");
    // The triple bounce alone is the GO aperture: 4πA_eff²/λ² with
    // A_eff = a²/√3, two thirds of the projected area √3a²/2 on boresight.
    let triple = db(trace.by_order[2].norm_sqr()) - db(expected);
    let ratio = trace.hits[2] as f64 / trace.hits[0] as f64;
    eprintln!("triple bounce alone: {triple:+.4} dB, lit fraction bouncing thrice {ratio:.5}");
    assert!(triple.abs() < 0.05, "{triple}");
    assert!((ratio - 2.0 / 3.0).abs() < 0.005, "{ratio}");
    assert_eq!(trace.hits[3], 0);
}

#[test]
fn trihedral_main_lobe_follows_s2_eq_3_7() {
    let (a, lambda) = (0.2, 5e-3);
    let f = C / lambda;
    let object = trihedral_object(a, 0.05);
    let closed = RcsModel::trihedral(a).unwrap();
    let (az0, el0) = (PI / 4.0, (1.0 / 2f64.sqrt()).atan());
    let mut worst: f64 = 0.0;
    for i in -3..=3 {
        let d = (15.0 * i as f64 / 3.0).to_radians();
        for u in [dir(az0 + d, el0), dir(az0, el0 + d)] {
            let sigma = object
                .scattering_amplitude(u, pol(u), f)
                .unwrap()
                .norm_sqr();
            let expected = closed.rcs_m2(beatsim::Vec3::new(u.x, u.y, u.z), lambda);
            let err = db(sigma) - db(expected);
            eprintln!(
                "trihedral {:+5.1}°: {:.2} vs {:.2} m², {err:+.3} dB",
                d.to_degrees(),
                sigma,
                expected
            );
            worst = worst.max(err.abs());
        }
    }
    eprintln!("trihedral ±15°: worst {worst:.3} dB");
    assert!(worst < 1.0, "{worst}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let mesh = plate(0.1, 0.1, "metal").unwrap();
    let materials = with(&mesh, Material::METAL);
    let object =
        PoObject::new(mesh.clone(), &materials, DVec3::ZERO, PoOptions::default()).unwrap();
    let f = 77e9;
    assert!(matches!(
        object.scattering_amplitude(DVec3::new(f64::NAN, 0.0, 0.0), DVec3::Z, f),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(
        object.scattering_amplitude(DVec3::new(2.0, 0.0, 0.0), DVec3::Z, f),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        object.scattering_amplitude(DVec3::X, DVec3::X, f),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        object.scattering_amplitude(DVec3::X, DVec3::Z, 0.0),
        Err(Error::OutOfRange { .. })
    ));
    let tiny = PoOptions {
        tube_size_m: Some(1e-7),
        ..PoOptions::default()
    };
    let o = PoObject::new(mesh.clone(), &materials, DVec3::ZERO, tiny).unwrap();
    assert!(matches!(
        o.scattering_amplitude(DVec3::X, DVec3::Z, f),
        Err(Error::TooLarge { .. })
    ));
    for bad in [
        PoOptions {
            max_bounces: 0,
            ..PoOptions::default()
        },
        PoOptions {
            tube_tolerance: 1.5,
            ..PoOptions::default()
        },
        PoOptions {
            tube_size_m: Some(-1.0),
            ..PoOptions::default()
        },
    ] {
        assert!(matches!(
            PoObject::new(mesh.clone(), &materials, DVec3::ZERO, bad),
            Err(Error::OutOfRange { .. })
        ));
    }
    assert!(matches!(
        PoObject::new(
            mesh.clone(),
            &materials,
            DVec3::INFINITY,
            PoOptions::default()
        ),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(
        PoObject::new(mesh, &BTreeMap::new(), DVec3::ZERO, PoOptions::default()),
        Err(Error::UnmappedMaterial { .. })
    ));
}

#[test]
fn plate_bistatic_specular_direction_is_4_pi_a2_cos2_over_lambda2() {
    // Incident at θ from the normal, observed in the specular direction:
    // the footprint integral is A (constant phase) and p̂·ηJ = 2 cos θ for
    // TE, so σ = 4πA²cos²θ/λ²; for TM too (PO, PEC).
    let f = 77e9;
    let lambda = C / f;
    let (w, h) = (0.1, 0.08);
    let mesh = plate(w, h, "metal").unwrap();
    let materials = with(&mesh, Material::METAL);
    let object = PoObject::new(mesh, &materials, DVec3::ZERO, PoOptions::default()).unwrap();
    for theta in [0.2f64, 0.6, 1.0] {
        let u = dir(theta, 0.0);
        let s = dir(-theta, 0.0);
        let expected = 4.0 * PI * (w * h * theta.cos() / lambda).powi(2);
        for (e, p) in [(DVec3::Z, DVec3::Z), (pol_h(u), pol_h(s))] {
            let t = object.trace(u, e, s, p, f).unwrap();
            let err = db(t.amplitude.norm_sqr()) - db(expected);
            assert!(err.abs() < 0.05, "θ = {theta}: {err} dB");
        }
    }
}

/// The horizontal polarization `ẑ × u` (unit) for a horizontal `u`.
fn pol_h(u: DVec3) -> DVec3 {
    DVec3::Z.cross(u).normalize()
}

#[test]
fn right_angle_dihedral_is_8_pi_a2_b2_over_lambda2() {
    // Two a × b PEC faces meeting at a right angle along z, seen along the
    // bisector: every tube bounces twice, A_eff = 2·a·b·cos 45° = √2·ab,
    // σ = 4πA_eff²/λ² = 8πa²b²/λ² (Knott's dihedral).
    let f = 77e9;
    let lambda = C / f;
    let (a, b) = (0.1, 0.08);
    let mut mesh = plate(a, b, "metal")
        .unwrap()
        .transformed(glam::DQuat::IDENTITY, DVec3::new(0.0, a / 2.0, 0.0));
    let other = plate(a, b, "metal").unwrap().transformed(
        glam::DQuat::from_rotation_z(PI / 2.0),
        DVec3::new(a / 2.0, 0.0, 0.0),
    );
    mesh.append(&other).unwrap();
    let materials = with(&mesh, Material::METAL);
    let object = PoObject::new(mesh, &materials, DVec3::ZERO, PoOptions::default()).unwrap();
    let u = dir(PI / 4.0, 0.0);
    let expected = 8.0 * PI * (a * b / lambda).powi(2);
    for e in [DVec3::Z, pol_h(u)] {
        let t = object.trace(u, e, u, e, f).unwrap();
        let err = db(t.amplitude.norm_sqr()) - db(expected);
        eprintln!(
            "dihedral, polarization {e}: {err:+.3} dB, hits {:?}",
            t.hits
        );
        assert!(err.abs() < 0.2, "{err}");
        // Tubes at the outer edges of the first face meet the second one's
        // outer edge, where rounding decides: all but 0.5 % bounce twice.
        assert!(t.hits[1] as f64 >= 0.995 * t.hits[0] as f64, "{:?}", t.hits);
        assert_eq!(t.hits[2], 0);
    }
}
