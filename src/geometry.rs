//! Minimal 3-D vector and rotation types for the radar and scene frames.
//!
//! # Frames and angles
//! The **radar frame** has `x` along the boresight, `y` to the left and `z`
//! up (right-handed). A direction with azimuth `az` and elevation `el` is
//! `(cos el cos az, cos el sin az, sin el)` (S2 eqs 3.1–3.3): azimuth grows
//! from `x` towards `y` (to the left), elevation grows upwards.

use core::ops::{Add, AddAssign, Mul, Neg, Sub};

use crate::error::{Error, finite};

/// A 3-vector of `f64` (metres, metres per second or a unit direction,
/// depending on use).
///
/// # Examples
/// ```
/// use beatsim::Vec3;
/// let a = Vec3::new(3.0, 4.0, 0.0);
/// assert_eq!(a.norm(), 5.0);
/// assert_eq!(a.dot(Vec3::X), 3.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Vec3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3::new(0.0, 0.0, 0.0);
    /// Unit vector along x (radar boresight).
    pub const X: Vec3 = Vec3::new(1.0, 0.0, 0.0);
    /// Unit vector along y (radar left).
    pub const Y: Vec3 = Vec3::new(0.0, 1.0, 0.0);
    /// Unit vector along z (radar up).
    pub const Z: Vec3 = Vec3::new(0.0, 0.0, 1.0);

    /// Builds a vector from its components.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 { x, y, z }
    }

    /// Builds a vector from an array `[x, y, z]`.
    pub const fn from_array(a: [f64; 3]) -> Self {
        Vec3::new(a[0], a[1], a[2])
    }

    /// The components as an array `[x, y, z]`.
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }

    /// Unit direction from azimuth and elevation in radians (S2 eqs 3.1–3.3).
    ///
    /// # Examples
    /// ```
    /// use beatsim::Vec3;
    /// let u = Vec3::from_az_el(core::f64::consts::FRAC_PI_2, 0.0);
    /// assert!((u.y - 1.0).abs() < 1e-15);
    /// ```
    pub fn from_az_el(azimuth_rad: f64, elevation_rad: f64) -> Self {
        let (sa, ca) = libm::sincos(azimuth_rad);
        let (se, ce) = libm::sincos(elevation_rad);
        Vec3::new(ce * ca, ce * sa, se)
    }

    /// Azimuth `atan2(y, x)` in radians, in `(-π, π]`.
    pub fn azimuth_rad(self) -> f64 {
        libm::atan2(self.y, self.x)
    }

    /// Elevation `atan2(z, hypot(x, y))` in radians, in `[-π/2, π/2]`.
    pub fn elevation_rad(self) -> f64 {
        libm::atan2(self.z, libm::hypot(self.x, self.y))
    }

    /// Dot product.
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Cross product.
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }

    /// Euclidean norm.
    pub fn norm(self) -> f64 {
        libm::sqrt(self.dot(self))
    }

    /// Euclidean distance to `o`.
    pub fn distance(self, o: Vec3) -> f64 {
        (self - o).norm()
    }

    /// The vector scaled to unit length, or `None` for a zero or non-finite vector.
    pub fn normalized(self) -> Option<Vec3> {
        let n = self.norm();
        if n > 0.0 && n.is_finite() {
            Some(self * (1.0 / n))
        } else {
            None
        }
    }

    /// Component-wise absolute value.
    pub fn abs(self) -> Vec3 {
        Vec3::new(libm::fabs(self.x), libm::fabs(self.y), libm::fabs(self.z))
    }

    /// True when every component is finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// Checks that every component is finite.
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming `parameter`.
    pub fn check_finite(self, parameter: &'static str) -> Result<Vec3, Error> {
        finite(parameter, self.x)?;
        finite(parameter, self.y)?;
        finite(parameter, self.z)?;
        Ok(self)
    }

    /// Checks that the vector is finite and of unit length within 1e-6.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::NotUnitVector`] naming `parameter`.
    #[inline]
    pub fn check_unit(self, parameter: &'static str) -> Result<Vec3, Error> {
        self.check_finite(parameter)?;
        // Clearly inside the accepted band by the squared norm (no square
        // root): |n² − 1| ≤ 1.9·10⁻⁶ puts |n − 1| below 0.96·10⁻⁶.
        let squared = self.dot(self);
        if libm::fabs(squared - 1.0) <= 1.9e-6 {
            return Ok(self);
        }
        let norm = self.norm();
        if libm::fabs(norm - 1.0) <= 1e-6 {
            Ok(self)
        } else {
            Err(Error::NotUnitVector { parameter, norm })
        }
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl AddAssign for Vec3 {
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}

impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

impl Mul<f64> for Vec3 {
    type Output = Vec3;
    fn mul(self, s: f64) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
}

/// A rotation: the orientation of a body frame (radar, target) in a parent
/// frame (the scene), stored as the 3×3 matrix whose **columns** are the
/// body axes expressed in the parent frame.
///
/// [`to_parent`](Self::to_parent) maps body coordinates to parent coordinates,
/// [`to_body`](Self::to_body) the reverse.
///
/// # Examples
/// ```
/// use beatsim::{Orientation, Vec3};
/// // A radar turned 90° to the left: its boresight points along the scene's +y.
/// let o = Orientation::from_yaw_pitch_roll(core::f64::consts::FRAC_PI_2, 0.0, 0.0);
/// let boresight = o.to_parent(Vec3::X);
/// assert!((boresight.y - 1.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orientation {
    /// Columns are the body x, y, z axes in parent coordinates.
    m: [[f64; 3]; 3],
}

impl Default for Orientation {
    fn default() -> Self {
        Orientation::IDENTITY
    }
}

impl Orientation {
    /// No rotation: the body frame coincides with the parent frame.
    pub const IDENTITY: Orientation = Orientation {
        m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };

    /// From a unit quaternion `(w, x, y, z)` describing the body-to-parent
    /// (active) rotation. The quaternion is normalised first.
    ///
    /// S2 eq 3.10 prints the transpose of this matrix (the parent-to-body,
    /// "frame" rotation, as MATLAB's `rotmat(q, 'frame')` returns).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite component,
    /// [`Error::NotPositive`] for the zero quaternion.
    pub fn from_quaternion(w: f64, x: f64, y: f64, z: f64) -> Result<Self, Error> {
        for v in [w, x, y, z] {
            finite("quaternion", v)?;
        }
        let n = libm::sqrt(w * w + x * x + y * y + z * z);
        if n <= 0.0 {
            return Err(Error::NotPositive {
                parameter: "quaternion norm",
                value: n,
            });
        }
        let (w, x, y, z) = (w / n, x / n, y / n, z / n);
        // Row-major active rotation matrix R; columns of R are the body axes.
        let r = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        Ok(Orientation::from_rows(r))
    }

    /// From yaw (about z), pitch (about the new y) and roll (about the new
    /// x), radians, applied in that order (aerospace z-y-x convention, with
    /// this crate's y-left, z-up axes: positive yaw turns the boresight left,
    /// positive pitch tilts it down).
    pub fn from_yaw_pitch_roll(yaw_rad: f64, pitch_rad: f64, roll_rad: f64) -> Self {
        let (sy, cy) = libm::sincos(yaw_rad);
        let (sp, cp) = libm::sincos(pitch_rad);
        let (sr, cr) = libm::sincos(roll_rad);
        Orientation::from_rows([
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ])
    }

    /// From body axes given in parent coordinates. The axes are
    /// re-orthonormalised (Gram–Schmidt on `x_axis`, then `y_axis`; `z = x × y`).
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::Inconsistent`] when the axes are
    /// degenerate (zero or parallel).
    pub fn from_axes(x_axis: Vec3, y_axis: Vec3) -> Result<Self, Error> {
        x_axis.check_finite("x_axis")?;
        y_axis.check_finite("y_axis")?;
        let ex = x_axis.normalized().ok_or(Error::Inconsistent {
            what: "orientation x axis is zero",
        })?;
        let ey = (y_axis - ex * y_axis.dot(ex))
            .normalized()
            .ok_or(Error::Inconsistent {
                what: "orientation y axis is zero or parallel to x",
            })?;
        let ez = ex.cross(ey);
        Ok(Orientation {
            m: [ex.to_array(), ey.to_array(), ez.to_array()],
        })
    }

    fn from_rows(r: [[f64; 3]; 3]) -> Self {
        Orientation {
            m: [
                [r[0][0], r[1][0], r[2][0]],
                [r[0][1], r[1][1], r[2][1]],
                [r[0][2], r[1][2], r[2][2]],
            ],
        }
    }

    /// The body x axis in parent coordinates.
    pub fn x_axis(&self) -> Vec3 {
        Vec3::from_array(self.m[0])
    }

    /// The body y axis in parent coordinates.
    pub fn y_axis(&self) -> Vec3 {
        Vec3::from_array(self.m[1])
    }

    /// The body z axis in parent coordinates.
    pub fn z_axis(&self) -> Vec3 {
        Vec3::from_array(self.m[2])
    }

    /// Body coordinates → parent coordinates.
    pub fn to_parent(&self, v: Vec3) -> Vec3 {
        self.x_axis() * v.x + self.y_axis() * v.y + self.z_axis() * v.z
    }

    /// Parent coordinates → body coordinates.
    pub fn to_body(&self, v: Vec3) -> Vec3 {
        Vec3::new(
            v.dot(self.x_axis()),
            v.dot(self.y_axis()),
            v.dot(self.z_axis()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).norm() < 1e-12
    }

    #[test]
    fn az_el_round_trip() {
        for &(az, el) in &[(0.3, -0.2), (-2.5, 1.0), (3.0, 0.0)] {
            let u = Vec3::from_az_el(az, el);
            assert!((u.norm() - 1.0).abs() < 1e-15);
            assert!((u.azimuth_rad() - az).abs() < 1e-12);
            assert!((u.elevation_rad() - el).abs() < 1e-12);
        }
    }

    #[test]
    fn quaternion_rotation_about_z() {
        // 90° about z: body x → parent y.
        let h = libm::sqrt(0.5);
        let o = Orientation::from_quaternion(h, 0.0, 0.0, h).unwrap();
        assert!(close(o.to_parent(Vec3::X), Vec3::Y));
        assert!(close(o.to_body(Vec3::Y), Vec3::X));
        let ypr = Orientation::from_yaw_pitch_roll(FRAC_PI_2, 0.0, 0.0);
        assert!(close(ypr.x_axis(), o.x_axis()) && close(ypr.z_axis(), o.z_axis()));
    }

    #[test]
    fn quaternion_rejects_zero_and_nan() {
        assert!(Orientation::from_quaternion(0.0, 0.0, 0.0, 0.0).is_err());
        assert!(Orientation::from_quaternion(f64::NAN, 0.0, 0.0, 0.0).is_err());
    }

    #[test]
    fn from_axes_orthonormalises() {
        let o = Orientation::from_axes(Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 3.0, 0.0)).unwrap();
        assert!(close(o.y_axis(), Vec3::Y));
        assert!(close(o.z_axis(), Vec3::Z));
        assert!(Orientation::from_axes(Vec3::X, Vec3::X).is_err());
    }

    #[test]
    fn check_unit_rejects_long_vectors() {
        assert!(Vec3::new(1.0, 1.0, 0.0).check_unit("u").is_err());
        assert!(Vec3::X.check_unit("u").is_ok());
    }
}
