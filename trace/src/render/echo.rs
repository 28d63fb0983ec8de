//! What a pixel records: its echoes, their routes and the mirror face a
//! second-bounce echo reflected on.

use glam::DVec3;
use num_complex::Complex64;

use crate::image::{Bounce, Isometry, Leg};
use crate::material::Material;

/// Which second-bounce echo [`super::render`] traces through each pixel's
/// first hit (see [`super::pixel`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SecondBounce {
    /// First hits only.
    #[default]
    Off,
    /// Tx 0 → mirror → point → mirror → Rx 0: the echo returns along the
    /// path it came (both legs through the mirror).
    MirrorBothWays,
    /// Tx 0 → point → mirror → Rx 0: the point lit directly and seen in
    /// the mirror, the two-bounce path S1 section IV-C renders ("light
    /// source → pixel/(reflector) → pixel/(reflector) → camera").
    MirrorOnReturn,
}

/// How an echo travels between the radar and its scattering point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Route {
    /// Tx 0 → point → Rx 0.
    Direct,
    /// Tx 0 → mirror → point → mirror → Rx 0.
    MirrorBothWays,
    /// Tx 0 → point → mirror → Rx 0.
    MirrorOnReturn,
}

/// The face a second-bounce echo reflected on (the pixel's first hit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MirrorBounce {
    /// The triangle, index into the scene's mesh.
    pub triangle: usize,
    /// Reflection point, scene frame, m.
    pub point_m: DVec3,
    /// Unit normal on the side the wave arrives from.
    pub normal: DVec3,
    /// Incidence angle from the normal, rad.
    pub incidence_rad: f64,
    /// The face's material.
    pub material: Material,
}

impl MirrorBounce {
    /// The mirror reflection through the face's plane.
    pub fn reflection(&self) -> Isometry {
        Isometry::mirror(self.normal, self.normal.dot(self.point_m))
    }
}

/// One echo of a pixel: a scattering point seen directly or in a mirror.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Echo {
    /// How it travels.
    pub route: Route,
    /// The scattering triangle, index into the scene's mesh.
    pub triangle: usize,
    /// The scattering point, scene frame, m.
    pub point_m: DVec3,
    /// Unit normal of the scattering face on the side the pixel's ray
    /// arrives from.
    pub normal: DVec3,
    /// Angle between that normal and the ray reaching the point from the
    /// camera's side, rad (`[0, π/2]`).
    pub incidence_rad: f64,
    /// One-way unfolded distance from Rx 0 to the scattering point, m.
    pub distance_m: f64,
    /// Half the round-trip length Tx 0 → … → Rx 0, m.
    pub range_m: f64,
    /// Where Tx 0 sees the point (the point, or its mirror image), scene
    /// frame, m.
    pub departure_point_m: DVec3,
    /// Where Rx 0 sees the point, scene frame, m.
    pub arrival_point_m: DVec3,
    /// Unit direction from Tx 0 to its view of the point, radar frame.
    pub departure: DVec3,
    /// Unit direction from Rx 0 to its view of the point, radar frame (the
    /// pixel's direction).
    pub arrival: DVec3,
    /// The pixel's cross-section, m² ([`super::shading`]).
    pub sigma_m2: f64,
    /// Polarization factor of the mirror legs at the carrier (1 for a
    /// direct echo).
    pub polarization: Complex64,
    /// Received power at the carrier, W (S1 eq 3).
    pub power_w: f64,
    /// Velocity of the scattering point, scene frame, m/s (as
    /// `velocity_of` gave it).
    pub velocity_mps: DVec3,
    /// Velocity of [`departure_point_m`](Self::departure_point_m), m/s.
    pub departure_point_velocity_mps: DVec3,
    /// Velocity of [`arrival_point_m`](Self::arrival_point_m), m/s.
    pub arrival_point_velocity_mps: DVec3,
    /// Exact rate of `range_m`, m/s (negative approaching).
    pub range_rate_mps: f64,
    /// The mirror face of a second-bounce echo.
    pub mirror: Option<MirrorBounce>,
}

impl Echo {
    /// The legs Tx 0 → point and Rx 0 → point, through the mirror where the
    /// route has it (each bounce's `face` is the mirror's triangle index).
    pub(crate) fn legs(&self, tx0: DVec3, rx0: DVec3, frequency_hz: f64) -> (Leg, Leg) {
        let (via_tx, via_rx) = match self.route {
            Route::Direct => (None, None),
            Route::MirrorBothWays => (self.mirror.as_ref(), self.mirror.as_ref()),
            Route::MirrorOnReturn => (None, self.mirror.as_ref()),
        };
        (
            leg(tx0, via_tx, self.point_m, frequency_hz),
            leg(rx0, via_rx, self.point_m, frequency_hz),
        )
    }
}

/// The leg from `start` to `point`, through `mirror` if any.
pub(crate) fn leg(
    start: DVec3,
    mirror: Option<&MirrorBounce>,
    point: DVec3,
    frequency_hz: f64,
) -> Leg {
    let (bounces, reflection) = match mirror {
        None => (Vec::new(), Isometry::IDENTITY),
        Some(m) => {
            let cos = -(m.point_m - start).normalize_or_zero().dot(m.normal);
            let bounce = Bounce {
                face: m.triangle,
                point_m: m.point_m,
                normal: m.normal,
                incidence_rad: cos.clamp(-1.0, 1.0).acos(),
                material: m.material,
                fresnel: m.material.fresnel(cos, frequency_hz),
                // The echo's kinematics are its own (`Echo`'s velocities);
                // this leg carries the geometry and polarization.
                velocity_mps: DVec3::ZERO,
                acceleration_mps2: DVec3::ZERO,
            };
            (vec![bounce], m.reflection())
        }
    };
    Leg {
        start_m: start,
        end_m: point,
        bounces,
        length_m: (reflection.inverse().point(point) - start).length(),
        reflection,
    }
}
