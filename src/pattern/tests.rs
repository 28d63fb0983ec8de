//! Tests of the gain patterns.

use super::*;
use core::f64::consts::FRAC_PI_2;

fn rel(a: f64, b: f64) -> f64 {
    libm::fabs(a - b) / libm::fabs(b)
}

fn deg(d: f64) -> f64 {
    d * PI / 180.0
}

#[test]
fn isotropic_and_trait_objects() {
    let tab_az = [0.0];
    let tab_el = [0.0];
    let tab_g = [3.0];
    let tab = TabulatedPattern::new(&tab_az, &tab_el, &tab_g).unwrap();
    let fov = FieldOfView::new(PI, FRAC_PI_2).unwrap();
    let patch = Patch::s2_bgt60tr13c();
    let all: [&dyn GainPattern; 4] = [&Isotropic, &fov, &patch, &tab];
    let expected_dbi = [0.0, 0.0, 3.5, 3.0];
    for (p, e) in all.iter().zip(expected_dbi) {
        // Through `&dyn` and through the blanket impl for references.
        assert!((p.gain_dbi(Vec3::X) - e).abs() < 1e-12);
        assert!((GainPattern::gain_dbi(&p, Vec3::X) - e).abs() < 1e-12);
    }
    for d in [Vec3::X, -Vec3::X, Vec3::Z, Vec3::new(f64::NAN, 0.0, 0.0)] {
        assert_eq!(Isotropic.gain(d), 1.0);
    }
    #[cfg(feature = "alloc")]
    {
        let boxed: alloc::boxed::Box<dyn GainPattern> = alloc::boxed::Box::new(patch);
        assert_eq!(boxed.gain(Vec3::Y), patch.gain(Vec3::Y));
    }
}

#[test]
fn field_of_view_is_unit_inside_and_zero_outside() {
    let (az_fov, el_fov) = (deg(120.0), deg(30.0));
    let fov = FieldOfView::new(az_fov, el_fov).unwrap();
    // 1e-9 rad either side of each edge: far above the ~1e-16 rad rounding
    // of the angles recovered from the direction.
    let eps = 1e-9;
    for sign in [-1.0, 1.0] {
        let az_in = Vec3::from_az_el(sign * (az_fov / 2.0 - eps), 0.0);
        let az_out = Vec3::from_az_el(sign * (az_fov / 2.0 + eps), 0.0);
        let el_in = Vec3::from_az_el(0.0, sign * (el_fov / 2.0 - eps));
        let el_out = Vec3::from_az_el(0.0, sign * (el_fov / 2.0 + eps));
        assert_eq!(fov.gain(az_in), 1.0);
        assert_eq!(fov.gain(az_out), 0.0);
        assert_eq!(fov.gain(el_in), 1.0);
        assert_eq!(fov.gain(el_out), 0.0);
        // Both limits apply at once: inside in azimuth, outside in elevation.
        let corner = Vec3::from_az_el(sign * deg(50.0), sign * deg(16.0));
        assert_eq!(fov.gain(corner), 0.0);
    }
    assert_eq!(fov.gain(-Vec3::X), 0.0);
    assert_eq!(fov.gain(Vec3::ZERO), 1.0); // the zero vector counts as boresight
    assert!(fov.gain(Vec3::new(1.0, f64::NAN, 0.0)).is_nan());
    // A full-circle azimuth FoV includes the direction behind.
    let all_round = FieldOfView::with_gain(2.0 * PI, deg(10.0), 2.5).unwrap();
    assert_eq!(all_round.gain(-Vec3::X), 2.5);
    assert!((all_round.gain_dbi(Vec3::Y) - 10.0 * libm::log10(2.5)).abs() < 1e-14);
    assert_eq!(all_round.gain_inside(), 2.5);
}

#[test]
fn field_of_view_validation() {
    assert!(matches!(
        FieldOfView::new(0.0, 1.0),
        Err(Error::NotPositive { .. })
    ));
    assert!(matches!(
        FieldOfView::new(1.0, f64::NAN),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(
        FieldOfView::new(7.0, 1.0),
        Err(Error::OutOfRange {
            parameter: "azimuth_fov_rad",
            ..
        })
    ));
    assert!(matches!(
        FieldOfView::new(1.0, 3.2),
        Err(Error::OutOfRange {
            parameter: "elevation_fov_rad",
            ..
        })
    ));
    assert!(matches!(
        FieldOfView::with_gain(1.0, 1.0, -2.0),
        Err(Error::NotPositive {
            parameter: "gain",
            ..
        })
    ));
}

#[test]
fn patch_peak_half_power_points_and_floor() {
    let (g0_dbi, hpbw_az, hpbw_el, back_db) = (5.0, deg(50.0), deg(80.0), -18.0);
    let p = Patch::new(g0_dbi, hpbw_az, hpbw_el, back_db).unwrap();
    let g0 = libm::pow(10.0, g0_dbi / 10.0);
    assert!(rel(p.gain(Vec3::X), g0) < 1e-15);
    // Half power at ±HPBW/2 in each principal plane: exact by construction
    // of the exponents, so only round-off (1e-12 is generous).
    for sign in [-1.0, 1.0] {
        let az_edge = Vec3::from_az_el(sign * hpbw_az / 2.0, 0.0);
        let el_edge = Vec3::from_az_el(0.0, sign * hpbw_el / 2.0);
        assert!(rel(p.gain(az_edge), g0 / 2.0) < 1e-12);
        assert!(rel(p.gain(el_edge), g0 / 2.0) < 1e-12);
        // Inside the beam the gain is above half power, outside below.
        assert!(p.gain(Vec3::from_az_el(sign * 0.9 * hpbw_az / 2.0, 0.0)) > g0 / 2.0);
        assert!(p.gain(Vec3::from_az_el(sign * 1.1 * hpbw_az / 2.0, 0.0)) < g0 / 2.0);
    }
    // Off the principal planes the pattern is the separable product.
    let (az, el) = (deg(20.0), deg(-30.0));
    let q_az = -core::f64::consts::LN_2 / libm::log(libm::cos(hpbw_az / 2.0));
    let q_el = -core::f64::consts::LN_2 / libm::log(libm::cos(hpbw_el / 2.0));
    let expected = g0 * libm::pow(libm::cos(az), q_az) * libm::pow(libm::cos(el), q_el);
    assert!(rel(p.gain(Vec3::from_az_el(az, el)), expected) < 1e-12);
    // The floor: everywhere behind, and far off boresight in front.
    let floor = g0 * libm::pow(10.0, back_db / 10.0);
    for d in [
        -Vec3::X,
        Vec3::new(-1e-9, 1.0, 0.0),
        Vec3::new(-0.3, -0.2, 0.9),
        Vec3::Z,
        Vec3::Y,
        Vec3::from_az_el(deg(89.0), 0.0),
    ] {
        assert!(rel(p.gain(d), floor) < 1e-12, "{d:?}");
    }
    // Continuous through x = 0 (the front term vanishes there).
    let just_in_front = Vec3::new(1e-6, 1.0, 0.0);
    assert!(rel(p.gain(just_in_front), floor) < 1e-12);
    // Scale-invariant (up to round-off), zero vector = boresight, NaN for NaN.
    let d = Vec3::from_az_el(0.3, 0.2);
    assert!(rel(p.gain(d * 5.0), p.gain(d)) < 1e-14);
    assert_eq!(p.gain(Vec3::ZERO), p.gain(Vec3::X));
    assert!(p.gain(Vec3::new(f64::NAN, 0.0, 0.0)).is_nan());
}

#[test]
fn patch_s2_bgt60tr13c_has_table_3_1_values() {
    let p = Patch::s2_bgt60tr13c();
    assert_eq!(p.peak_gain_dbi(), 3.5);
    assert!((p.hpbw_azimuth_rad() - deg(40.0)).abs() < 1e-15);
    assert!((p.hpbw_elevation_rad() - deg(65.0)).abs() < 1e-15);
    assert_eq!(p.backlobe_db(), -20.0);
    // −3.01 dB at ±20° azimuth and ±32.5° elevation; −16.5 dBi behind.
    let half_power_dbi = 3.5 - 10.0 * libm::log10(2.0);
    assert!((p.gain_dbi(Vec3::from_az_el(deg(20.0), 0.0)) - half_power_dbi).abs() < 1e-10);
    assert!((p.gain_dbi(Vec3::from_az_el(0.0, deg(-32.5))) - half_power_dbi).abs() < 1e-10);
    assert!((p.gain_dbi(-Vec3::X) - (3.5 - 20.0)).abs() < 1e-12);
    assert_eq!(
        Patch::new(3.5, deg(40.0), deg(65.0), -20.0).unwrap(),
        Patch::s2_bgt60tr13c()
    );
}

#[test]
fn patch_validation() {
    assert!(matches!(
        Patch::new(f64::NAN, 1.0, 1.0, -20.0),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(
        Patch::new(3.0, 0.0, 1.0, -20.0),
        Err(Error::NotPositive { .. })
    ));
    assert!(matches!(
        Patch::new(3.0, 1.0, PI, -20.0),
        Err(Error::OutOfRange {
            parameter: "hpbw_elevation_rad",
            ..
        })
    ));
    // A floor at half power or above would move the −3 dB points.
    assert!(matches!(
        Patch::new(3.0, 1.0, 1.0, -3.0),
        Err(Error::OutOfRange {
            parameter: "backlobe_db",
            ..
        })
    ));
    assert!(Patch::new(3.0, 1.0, 1.0, -3.1).is_ok());
}

/// Azimuth nodes −1, 0, 2 rad; elevation −0.5, 0.5 rad; elevation-major.
const AZ: [f64; 3] = [-1.0, 0.0, 2.0];
const EL: [f64; 2] = [-0.5, 0.5];
const G: [f64; 6] = [0.0, 10.0, 4.0, 2.0, 6.0, -4.0];

#[test]
fn tabulated_bilinear_matches_hand_computation() {
    let t = TabulatedPattern::new(&AZ, &EL, &G).unwrap();
    assert!(!t.wraps_azimuth());
    // (az 1, el 0): t_az = 0.5 in [0, 2], t_el = 0.5.
    // rows: 0.5·10 + 0.5·4 = 7 and 0.5·6 + 0.5·(−4) = 1 → 0.5·7 + 0.5·1 = 4.
    assert!((t.gain_db_at(1.0, 0.0) - 4.0).abs() < 1e-12);
    // (az −0.25, el 0.25): t_az = 0.75 in [−1, 0], t_el = 0.75.
    // rows: 0.25·0 + 0.75·10 = 7.5 and 0.25·2 + 0.75·6 = 5 → 5.625.
    assert!((t.gain_db_at(-0.25, 0.25) - 5.625).abs() < 1e-12);
    // Through a direction, linear gain: 10^(4/10).
    let g = t.gain(Vec3::from_az_el(1.0, 0.0));
    assert!(rel(g, libm::pow(10.0, 0.4)) < 1e-12);
}

#[test]
fn tabulated_is_exact_at_nodes() {
    let t = TabulatedPattern::new(&AZ, &EL, &G).unwrap();
    for (j, &el) in EL.iter().enumerate() {
        for (i, &az) in AZ.iter().enumerate() {
            // Elevation-major layout: row j, column i.
            assert_eq!(t.gain_db_at(az, el), G[j * AZ.len() + i]);
        }
    }
}

#[test]
fn tabulated_clamps_at_the_edges() {
    let t = TabulatedPattern::new(&AZ, &EL, &G).unwrap();
    // Azimuth beyond the last node (the wrap gap 2π − 3 exceeds the widest
    // step 2, so no wrapping) and elevation beyond the rows.
    assert_eq!(t.gain_db_at(3.0, 0.5), -4.0);
    assert_eq!(t.gain_db_at(-2.0, -0.5), 0.0);
    assert_eq!(t.gain_db_at(0.0, 1.2), 6.0);
    assert_eq!(t.gain_db_at(0.0, -1.5), 10.0);
    assert_eq!(t.gain_db_at(3.0, 1.5), -4.0);
    // Clamping in one axis, interpolation in the other: (−3, 0) → 0.5·0 + 0.5·2.
    assert!((t.gain_db_at(-3.0, 0.0) - 1.0).abs() < 1e-12);
    assert!(t.gain_db_at(f64::NAN, 0.0).is_nan());
    assert!(t.gain(Vec3::new(f64::INFINITY, 0.0, 0.0)).is_nan());
}

#[test]
fn tabulated_wraps_a_full_circle() {
    // Nodes −π, −π/2, 0, π/2: the gap π/2 to −π + 2π equals the step.
    let az = [-PI, -FRAC_PI_2, 0.0, FRAC_PI_2];
    let el = [0.0];
    let g = [0.0, 4.0, 8.0, 12.0];
    let t = TabulatedPattern::new(&az, &el, &g).unwrap();
    assert!(t.wraps_azimuth());
    // 3π/4 is half-way from the last node (12 dB) to −π ≡ π (0 dB).
    assert!((t.gain_db_at(0.75 * PI, 0.0) - 6.0).abs() < 1e-12);
    assert!((t.gain_db_at(PI, 0.0) - 0.0).abs() < 1e-12);
    // Angles outside (−π, π] are reduced first: 3π/4 − 2π.
    assert!((t.gain_db_at(0.75 * PI - 2.0 * PI, 0.0) - 6.0).abs() < 1e-12);
    // The single elevation row makes the pattern constant in elevation.
    assert!((t.gain_db_at(0.75 * PI, 1.0) - 6.0).abs() < 1e-12);
    // Through a direction behind the antenna.
    let behind = Vec3::from_az_el(0.75 * PI, 0.3);
    assert!(rel(t.gain(behind), libm::pow(10.0, 0.6)) < 1e-12);
    // A 1° grid from −180° to 179° wraps; a half circle does not.
    let mut one_deg = [0.0; 360];
    for (k, a) in one_deg.iter_mut().enumerate() {
        *a = deg(k as f64 - 180.0);
    }
    let flat = [0.0; 360];
    assert!(
        TabulatedPattern::new(&one_deg, &el, &flat)
            .unwrap()
            .wraps_azimuth()
    );
    let half = [-FRAC_PI_2, 0.0, FRAC_PI_2];
    assert!(
        !TabulatedPattern::new(&half, &el, &[0.0; 3])
            .unwrap()
            .wraps_azimuth()
    );
}

#[test]
fn tabulated_validation() {
    assert_eq!(
        TabulatedPattern::new(&[], &EL, &[]),
        Err(Error::ZeroCount {
            parameter: "azimuth_rad"
        })
    );
    assert_eq!(
        TabulatedPattern::new(&AZ, &EL, &G[..5]),
        Err(Error::BufferSize {
            parameter: "gain_db",
            expected: 6,
            actual: 5
        })
    );
    let mut g = G;
    g[2] = f64::NAN;
    assert_eq!(
        TabulatedPattern::new(&AZ, &EL, &g),
        Err(Error::NotFinite {
            parameter: "gain_db"
        })
    );
    assert!(matches!(
        TabulatedPattern::new(&[0.0, 0.0, 1.0], &EL, &G),
        Err(Error::Inconsistent { .. })
    ));
    assert!(matches!(
        TabulatedPattern::new(&AZ, &[0.5, -0.5], &G),
        Err(Error::Inconsistent { .. })
    ));
    assert!(matches!(
        TabulatedPattern::new(&[-1.0, 0.0, 4.0], &EL, &G),
        Err(Error::OutOfRange {
            parameter: "azimuth_rad",
            ..
        })
    ));
    assert!(matches!(
        TabulatedPattern::new(&AZ, &[-0.5, 1.6], &G),
        Err(Error::OutOfRange {
            parameter: "elevation_rad",
            ..
        })
    ));
    assert!(matches!(
        TabulatedPattern::new(&[f64::NAN, 0.0, 1.0], &EL, &G),
        Err(Error::NotFinite { .. })
    ));
}
