//! Trajectories of the radar platform and of scene objects: a pose
//! (position and orientation) and its rates at any time.
//!
//! # Kinds
//! - [`Trajectory::Constant`]: from a pose at `t = 0` with a constant
//!   velocity and a constant angular velocity `ω` about the moving origin:
//!   `p(t) = p₀ + v·t`, `q(t) = exp(ω t)·q₀` (scene-frame axis).
//! - [`Trajectory::Waypoints`]: timed waypoints (strictly increasing
//!   times), held still before the first and after the last; at a
//!   waypoint's time the pose already follows the segment that starts
//!   there.
//!   - [`Interpolation::Linear`]: straight segments at constant velocity.
//!   - [`Interpolation::CatmullRom`]: the non-uniform Catmull-Rom spline, a
//!     cubic Hermite segment per interval with the tangents
//!     `mᵢ = (p_{i+1} − p_{i−1}) / (t_{i+1} − t_{i−1})` (one-sided
//!     differences at the two ends): through every waypoint, continuous
//!     velocity; the acceleration is linear and the jerk constant within a
//!     segment.
//!
//!   Orientation between waypoints is spherical linear interpolation
//!   (`slerp`, the shorter arc): a rotation about a fixed scene axis at the
//!   constant rate `ω = log(q_{i+1} q_i⁻¹) / (t_{i+1} − t_i)`.
//!
//! Units: s, m, m/s, m/s², rad/s; quaternions rotate body vectors into the
//! scene (active, body-to-parent).

use glam::{DQuat, DVec3};

use crate::error::Error;
use crate::motion::RigidMotion;

/// How waypoints are joined.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight segments at constant velocity.
    #[default]
    Linear,
    /// The non-uniform Catmull-Rom spline (see the [module docs](self)).
    CatmullRom,
}

/// A timed pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// Time, s.
    pub time_s: f64,
    /// Position of the body's origin, scene frame, m.
    pub position_m: DVec3,
    /// Orientation (unit quaternion, body to scene).
    pub orientation: DQuat,
}

/// A body's pose and its rates at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position of the body's origin, m.
    pub position_m: DVec3,
    /// Orientation (unit quaternion, body to scene).
    pub orientation: DQuat,
    /// Velocity, acceleration and angular velocity, about the origin
    /// (`centre_m = position_m`).
    pub motion: RigidMotion,
    /// Third derivative of the position, m/s³ (non-zero only on a
    /// Catmull-Rom segment).
    pub jerk_mps3: DVec3,
}

/// A validated trajectory.
#[derive(Clone, Debug, PartialEq)]
pub enum Trajectory {
    /// Constant velocity and rotation rate from a pose at `t = 0`.
    Constant {
        /// Position at `t = 0`, m.
        position_m: DVec3,
        /// Velocity, m/s.
        velocity_mps: DVec3,
        /// Orientation at `t = 0`.
        orientation: DQuat,
        /// Angular velocity, scene frame, rad/s.
        angular_velocity_radps: DVec3,
    },
    /// Through timed waypoints.
    Waypoints {
        /// The waypoints, times strictly increasing.
        points: Vec<Waypoint>,
        /// How they are joined.
        interpolation: Interpolation,
    },
}

impl Trajectory {
    /// At rest at `position_m` with `orientation`.
    pub fn fixed(position_m: DVec3, orientation: DQuat) -> Self {
        Trajectory::Constant {
            position_m,
            velocity_mps: DVec3::ZERO,
            orientation,
            angular_velocity_radps: DVec3::ZERO,
        }
    }

    /// Checks a constant-rate trajectory: finite fields, a unit quaternion
    /// (within 1e-6; it is renormalised).
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::OutOfRange`] for a quaternion far
    /// from unit length.
    pub fn constant(
        position_m: DVec3,
        velocity_mps: DVec3,
        orientation: DQuat,
        angular_velocity_radps: DVec3,
    ) -> Result<Self, Error> {
        if !(position_m.is_finite()
            && velocity_mps.is_finite()
            && angular_velocity_radps.is_finite())
        {
            return Err(Error::NotFinite {
                what: "trajectory position, velocity or angular velocity",
            });
        }
        Ok(Trajectory::Constant {
            position_m,
            velocity_mps,
            orientation: unit(orientation)?,
            angular_velocity_radps,
        })
    }

    /// Checks timed waypoints: at least one, finite, times strictly
    /// increasing, unit quaternions (within 1e-6; renormalised, and each
    /// flipped to the hemisphere of the previous one so that slerp takes
    /// the shorter arc).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for an empty list, times not increasing or a
    /// quaternion far from unit length; [`Error::NotFinite`].
    pub fn waypoints(points: Vec<Waypoint>, interpolation: Interpolation) -> Result<Self, Error> {
        if points.is_empty() {
            return Err(Error::OutOfRange {
                what: "trajectory waypoints",
                allowed: "at least one",
            });
        }
        let mut out: Vec<Waypoint> = Vec::with_capacity(points.len());
        for w in points {
            if !(w.time_s.is_finite() && w.position_m.is_finite()) {
                return Err(Error::NotFinite {
                    what: "waypoint time or position",
                });
            }
            let mut q = unit(w.orientation)?;
            if let Some(prev) = out.last() {
                if w.time_s <= prev.time_s {
                    return Err(Error::OutOfRange {
                        what: "waypoint times",
                        allowed: "strictly increasing",
                    });
                }
                if prev.orientation.dot(q) < 0.0 {
                    q = -q;
                }
            }
            out.push(Waypoint {
                orientation: q,
                ..w
            });
        }
        Ok(Trajectory::Waypoints {
            points: out,
            interpolation,
        })
    }

    /// True when the body never moves.
    pub fn is_static(&self) -> bool {
        match self {
            Trajectory::Constant {
                velocity_mps,
                angular_velocity_radps,
                ..
            } => *velocity_mps == DVec3::ZERO && *angular_velocity_radps == DVec3::ZERO,
            Trajectory::Waypoints { points, .. } => points.windows(2).all(|w| {
                w[0].position_m == w[1].position_m && w[0].orientation == w[1].orientation
            }),
        }
    }

    /// The pose at `t_s`.
    pub fn pose_at(&self, t_s: f64) -> Pose {
        match self {
            Trajectory::Constant {
                position_m,
                velocity_mps,
                orientation,
                angular_velocity_radps,
            } => {
                let p = *position_m + *velocity_mps * t_s;
                let turn = rotation_vector_quat(*angular_velocity_radps * t_s);
                pose(
                    p,
                    turn * *orientation,
                    *velocity_mps,
                    DVec3::ZERO,
                    *angular_velocity_radps,
                    DVec3::ZERO,
                )
            }
            Trajectory::Waypoints {
                points,
                interpolation,
            } => waypoint_pose(points, *interpolation, t_s),
        }
    }
}

fn pose(
    position_m: DVec3,
    orientation: DQuat,
    velocity_mps: DVec3,
    acceleration_mps2: DVec3,
    angular_velocity_radps: DVec3,
    jerk_mps3: DVec3,
) -> Pose {
    Pose {
        position_m,
        orientation,
        motion: RigidMotion {
            velocity_mps,
            acceleration_mps2,
            angular_velocity_radps,
            centre_m: position_m,
        },
        jerk_mps3,
    }
}

/// A unit quaternion from one within 1e-6 of unit length.
fn unit(q: DQuat) -> Result<DQuat, Error> {
    if !q.is_finite() {
        return Err(Error::NotFinite {
            what: "trajectory orientation",
        });
    }
    if (q.length() - 1.0).abs() > 1e-6 {
        return Err(Error::OutOfRange {
            what: "trajectory orientation quaternion",
            allowed: "of unit length within 1e-6",
        });
    }
    Ok(q.normalize())
}

/// The rotation by the rotation vector `r` (axis × angle, rad).
fn rotation_vector_quat(r: DVec3) -> DQuat {
    let angle = r.length();
    if angle == 0.0 {
        DQuat::IDENTITY
    } else {
        DQuat::from_axis_angle(r / angle, angle)
    }
}

/// The rotation vector (axis × angle, angle in `[0, π]`) of a unit
/// quaternion.
fn quat_rotation_vector(q: DQuat) -> DVec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let s = q.xyz().length();
    if s == 0.0 {
        return DVec3::ZERO;
    }
    let angle = 2.0 * s.atan2(q.w);
    q.xyz() / s * angle
}

fn waypoint_pose(points: &[Waypoint], interpolation: Interpolation, t_s: f64) -> Pose {
    let (first, last) = (points[0], points[points.len() - 1]);
    let held = |w: Waypoint| {
        pose(
            w.position_m,
            w.orientation,
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::ZERO,
        )
    };
    if points.len() == 1 || t_s < first.time_s {
        return held(first);
    }
    if t_s >= last.time_s {
        return held(last);
    }
    // The segment [t_i, t_{i+1}) holding t.
    let i = points.partition_point(|w| w.time_s <= t_s) - 1;
    let (a, b) = (points[i], points[i + 1]);
    let h = b.time_s - a.time_s;
    let s = (t_s - a.time_s) / h;
    let relative = b.orientation * a.orientation.inverse();
    let omega = quat_rotation_vector(relative) / h;
    let orientation = a.orientation.slerp(b.orientation, s).normalize();
    let (p, v, acc, jerk) = match interpolation {
        Interpolation::Linear => {
            let v = (b.position_m - a.position_m) / h;
            (
                a.position_m + v * (t_s - a.time_s),
                v,
                DVec3::ZERO,
                DVec3::ZERO,
            )
        }
        Interpolation::CatmullRom => {
            let m_a = tangent(points, i);
            let m_b = tangent(points, i + 1);
            hermite(a.position_m, m_a * h, b.position_m, m_b * h, s, h)
        }
    };
    pose(p, orientation, v, acc, omega, jerk)
}

/// The Catmull-Rom tangent at waypoint `i`, m/s.
fn tangent(points: &[Waypoint], i: usize) -> DVec3 {
    let lo = i.saturating_sub(1);
    let hi = (i + 1).min(points.len() - 1);
    (points[hi].position_m - points[lo].position_m) / (points[hi].time_s - points[lo].time_s)
}

/// Position and its first three time derivatives on the cubic Hermite
/// segment from `p0` to `p1` with the scaled tangents `m0`, `m1` (m) at the
/// parameter `s ∈ [0, 1)` of a segment `h` seconds long.
fn hermite(
    p0: DVec3,
    m0: DVec3,
    p1: DVec3,
    m1: DVec3,
    s: f64,
    h: f64,
) -> (DVec3, DVec3, DVec3, DVec3) {
    let (s2, s3) = (s * s, s * s * s);
    let p = p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + m0 * (s3 - 2.0 * s2 + s)
        + p1 * (-2.0 * s3 + 3.0 * s2)
        + m1 * (s3 - s2);
    let dp = p0 * (6.0 * s2 - 6.0 * s)
        + m0 * (3.0 * s2 - 4.0 * s + 1.0)
        + p1 * (-6.0 * s2 + 6.0 * s)
        + m1 * (3.0 * s2 - 2.0 * s);
    let ddp = p0 * (12.0 * s - 6.0)
        + m0 * (6.0 * s - 4.0)
        + p1 * (-12.0 * s + 6.0)
        + m1 * (6.0 * s - 2.0);
    let dddp = p0 * 12.0 + m0 * 6.0 - p1 * 12.0 + m1 * 6.0;
    (p, dp / h, ddp / (h * h), dddp / (h * h * h))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wp(t: f64, p: [f64; 3], q: DQuat) -> Waypoint {
        Waypoint {
            time_s: t,
            position_m: DVec3::from_array(p),
            orientation: q,
        }
    }

    /// Central difference of `f` at `t` with step `h`.
    fn derivative(f: &dyn Fn(f64) -> DVec3, t: f64, h: f64) -> DVec3 {
        (f(t + h) - f(t - h)) / (2.0 * h)
    }

    #[test]
    fn linear_waypoints_move_at_constant_velocity_and_hold_outside() {
        let q = DQuat::IDENTITY;
        let tr = Trajectory::waypoints(
            vec![
                wp(0.0, [0.0; 3], q),
                wp(2.0, [2.0, 4.0, 0.0], q),
                wp(3.0, [2.0, 4.0, 1.0], q),
            ],
            Interpolation::Linear,
        )
        .unwrap();
        let at = |t| tr.pose_at(t);
        assert_eq!(at(0.0).motion.velocity_mps, DVec3::new(1.0, 2.0, 0.0));
        assert_eq!(at(1.0).position_m, DVec3::new(1.0, 2.0, 0.0));
        assert_eq!(at(2.5).motion.velocity_mps, DVec3::new(0.0, 0.0, 1.0));
        assert_eq!(at(-1.0).position_m, DVec3::ZERO);
        assert_eq!(at(-1.0).motion.velocity_mps, DVec3::ZERO);
        assert_eq!(at(5.0).position_m, DVec3::new(2.0, 4.0, 1.0));
    }

    #[test]
    fn catmull_rom_passes_through_waypoints_with_consistent_derivatives() {
        let q = DQuat::IDENTITY;
        let tr = Trajectory::waypoints(
            vec![
                wp(0.0, [0.0; 3], q),
                wp(1.0, [1.0, 2.0, 0.0], q),
                wp(2.5, [3.0, 2.0, 1.0], q),
                wp(3.0, [3.0, 0.0, 1.0], q),
            ],
            Interpolation::CatmullRom,
        )
        .unwrap();
        for (t, p) in [(1.0, [1.0, 2.0, 0.0]), (2.5, [3.0, 2.0, 1.0])] {
            assert!((tr.pose_at(t).position_m - DVec3::from_array(p)).length() < 1e-12);
        }
        // Interior tangent at t = 1: (p₂ − p₀)/(t₂ − t₀).
        let m1 = DVec3::new(3.0, 2.0, 1.0) / 2.5;
        assert!((tr.pose_at(1.0).motion.velocity_mps - m1).length() < 1e-12);
        // Velocity continuous across the waypoint.
        let before = tr.pose_at(1.0 - 1e-9).motion.velocity_mps;
        assert!((before - m1).length() < 1e-7);
        // Each derivative is the difference quotient of the one before.
        let pos = |t: f64| tr.pose_at(t).position_m;
        let vel = |t: f64| tr.pose_at(t).motion.velocity_mps;
        let acc = |t: f64| tr.pose_at(t).motion.acceleration_mps2;
        for t in [0.3, 1.7, 2.8] {
            let p = tr.pose_at(t);
            assert!((derivative(&pos, t, 1e-5) - p.motion.velocity_mps).length() < 1e-8);
            assert!((derivative(&vel, t, 1e-5) - p.motion.acceleration_mps2).length() < 1e-7);
            assert!((derivative(&acc, t, 1e-5) - p.jerk_mps3).length() < 1e-6);
        }
    }

    #[test]
    fn slerp_turns_at_a_constant_rate_about_a_fixed_axis() {
        let q0 = DQuat::IDENTITY;
        let q1 = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
        // −q1 is the same rotation: the shorter arc is still taken.
        let tr = Trajectory::waypoints(
            vec![wp(0.0, [0.0; 3], q0), wp(2.0, [0.0; 3], -q1)],
            Interpolation::Linear,
        )
        .unwrap();
        let p = tr.pose_at(1.0);
        assert!(
            (p.motion.angular_velocity_radps - DVec3::new(0.0, 0.0, std::f64::consts::FRAC_PI_4))
                .length()
                < 1e-12
        );
        let x = p.orientation * DVec3::X;
        let half = std::f64::consts::FRAC_PI_4;
        assert!((x - DVec3::new(half.cos(), half.sin(), 0.0)).length() < 1e-12);
        // ω matches the orientation's rate: d(q·x̂)/dt = ω × (q·x̂).
        let axis = |t: f64| tr.pose_at(t).orientation * DVec3::X;
        let rate = derivative(&axis, 1.0, 1e-6);
        assert!((rate - p.motion.angular_velocity_radps.cross(x)).length() < 1e-8);
    }

    #[test]
    fn constant_rotation_follows_its_angular_velocity() {
        let w = DVec3::new(0.0, 0.0, 0.5);
        let tr = Trajectory::constant(DVec3::X, DVec3::Y, DQuat::IDENTITY, w).unwrap();
        let p = tr.pose_at(2.0);
        assert_eq!(p.position_m, DVec3::new(1.0, 2.0, 0.0));
        assert!(
            (p.orientation * DVec3::X - DVec3::new(1f64.cos(), 1f64.sin(), 0.0)).length() < 1e-12
        );
        assert!(!tr.is_static());
        assert!(Trajectory::fixed(DVec3::ZERO, DQuat::IDENTITY).is_static());
    }

    #[test]
    fn bad_trajectories_are_refused() {
        let q = DQuat::IDENTITY;
        assert!(Trajectory::waypoints(vec![], Interpolation::Linear).is_err());
        assert!(
            Trajectory::waypoints(
                vec![wp(1.0, [0.0; 3], q), wp(1.0, [1.0; 3], q)],
                Interpolation::Linear
            )
            .is_err()
        );
        assert!(
            Trajectory::waypoints(vec![wp(f64::NAN, [0.0; 3], q)], Interpolation::Linear).is_err()
        );
        let long = DQuat::from_xyzw(0.0, 0.0, 0.0, 2.0);
        assert!(
            Trajectory::waypoints(vec![wp(0.0, [0.0; 3], long)], Interpolation::Linear).is_err()
        );
        assert!(Trajectory::constant(DVec3::NAN, DVec3::ZERO, q, DVec3::ZERO).is_err());
    }
}
