//! Rigid-body motion of a scene's surfaces at one instant.
//!
//! A body moves with the velocity `v` and acceleration `a` of a reference
//! point `c` (its trajectory's origin) and rotates with the angular velocity
//! `ω` about it. The velocity of the body's material point at `p` is
//! `v + ω × (p − c)`; its acceleration `a + ω × (ω × (p − c))` (the
//! angular acceleration is not represented). Scene frame, m, m/s, m/s²,
//! rad/s.

use glam::DVec3;

use crate::error::Error;

/// Velocity, acceleration and rotation rate of a rigid body at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidMotion {
    /// Velocity of the reference point, m/s.
    pub velocity_mps: DVec3,
    /// Acceleration of the reference point, m/s².
    pub acceleration_mps2: DVec3,
    /// Angular velocity, rad/s (right-handed about its direction).
    pub angular_velocity_radps: DVec3,
    /// The reference point, scene frame, m.
    pub centre_m: DVec3,
}

impl Default for RigidMotion {
    fn default() -> Self {
        RigidMotion::STATIC
    }
}

impl RigidMotion {
    /// At rest.
    pub const STATIC: RigidMotion = RigidMotion {
        velocity_mps: DVec3::ZERO,
        acceleration_mps2: DVec3::ZERO,
        angular_velocity_radps: DVec3::ZERO,
        centre_m: DVec3::ZERO,
    };

    /// True when nothing moves.
    pub fn is_static(&self) -> bool {
        self.velocity_mps == DVec3::ZERO
            && self.acceleration_mps2 == DVec3::ZERO
            && self.angular_velocity_radps == DVec3::ZERO
    }

    /// Velocity of the material point at `point_m`, m/s.
    pub fn velocity_at(&self, point_m: DVec3) -> DVec3 {
        self.velocity_mps + self.angular_velocity_radps.cross(point_m - self.centre_m)
    }

    /// Acceleration of the material point at `point_m` (translation and
    /// centripetal parts), m/s².
    pub fn acceleration_at(&self, point_m: DVec3) -> DVec3 {
        let w = self.angular_velocity_radps;
        self.acceleration_mps2 + w.cross(w.cross(point_m - self.centre_m))
    }

    /// Checks that every field is finite.
    ///
    /// # Errors
    /// [`Error::NotFinite`].
    pub fn validate(&self) -> Result<(), Error> {
        let finite = self.velocity_mps.is_finite()
            && self.acceleration_mps2.is_finite()
            && self.angular_velocity_radps.is_finite()
            && self.centre_m.is_finite();
        if finite {
            Ok(())
        } else {
            Err(Error::NotFinite {
                what: "rigid motion",
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_velocity_is_translation_plus_rotation() {
        let m = RigidMotion {
            velocity_mps: DVec3::new(1.0, 0.0, 0.0),
            acceleration_mps2: DVec3::ZERO,
            angular_velocity_radps: DVec3::new(0.0, 0.0, 2.0),
            centre_m: DVec3::new(1.0, 1.0, 0.0),
        };
        // ω × (p − c) = 2ẑ × 0.5x̂ = ŷ.
        let p = DVec3::new(1.5, 1.0, 0.0);
        assert_eq!(m.velocity_at(p), DVec3::new(1.0, 1.0, 0.0));
        // Centripetal: −ω²r towards the centre.
        assert_eq!(m.acceleration_at(p), DVec3::new(-2.0, 0.0, 0.0));
        assert!(!m.is_static());
        assert!(RigidMotion::STATIC.is_static());
        let bad = RigidMotion {
            centre_m: DVec3::NAN,
            ..m
        };
        assert!(bad.validate().is_err());
    }
}
