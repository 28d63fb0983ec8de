//! The rendering camera: a grid of pixel directions over a field of view
//! (S1 eq 4), in the radar frame.
//!
//! # Angles
//! Pixel `(n_az, n_el)` (0-based) looks along azimuth
//! `Θ = θ_bw·(−½ + n_az/(N_az − 1))` and elevation
//! `Φ = φ_bw·(−½ + n_el/(N_el − 1))` (S1 eq 4 with its 1-based indices
//! shifted), `0` on an axis with one pixel. Azimuth is the radar frame's
//! (x boresight, y left, z up): `atan2(y, x)`, positive to the left, so
//! `n_az = 0` is the rightmost column; elevation is positive upwards. The
//! direction is `(cos Φ cos Θ, cos Φ sin Θ, sin Φ)`
//! ([`RadarVec3::from_az_el`]).
//!
//! # Cells
//! Each pixel stands for the cell of directions within half a pitch of its
//! angles (pitch `θ_bw/(N_az − 1)`, or `θ_bw` for one pixel; the same in
//! elevation): its solid angle is `ΔΘ·(sin(Φ + ΔΦ/2) − sin(Φ − ΔΦ/2))`, the
//! elevation edges clamped to `±π/2`. The cells tile the directions within
//! half a pitch of the field of view (pixel centres lie on its edges, as
//! S1's eq 4 places them).

use beatsim::RadarVec3;
use glam::DVec3;

use crate::error::Error;

/// Largest number of pixels along one axis.
pub const MAX_PIXELS_PER_AXIS: usize = 4096;

/// Largest number of pixels of one image (`2²⁰`; a rendered pixel holds
/// two echoes of a few hundred bytes).
pub const MAX_PIXELS: usize = 1 << 20;

/// A pinhole radar camera: field of view and pixel counts (S1 section
/// II-B).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Azimuth field of view `θ_bw`, rad (in `(0, 2π)`).
    pub azimuth_fov_rad: f64,
    /// Elevation field of view `φ_bw`, rad (in `(0, π]`).
    pub elevation_fov_rad: f64,
    /// Number of pixel columns `N_az` (`1..=MAX_PIXELS_PER_AXIS`).
    pub pixels_az: usize,
    /// Number of pixel rows `N_el` (`1..=MAX_PIXELS_PER_AXIS`).
    pub pixels_el: usize,
}

impl Camera {
    /// A validated camera.
    ///
    /// # Errors
    /// As [`Camera::validate`].
    pub fn new(
        azimuth_fov_rad: f64,
        elevation_fov_rad: f64,
        pixels_az: usize,
        pixels_el: usize,
    ) -> Result<Self, Error> {
        let c = Camera {
            azimuth_fov_rad,
            elevation_fov_rad,
            pixels_az,
            pixels_el,
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN or infinite field of view,
    /// [`Error::OutOfRange`] for a field of view outside its range or a
    /// zero pixel count, [`Error::TooLarge`] for more than
    /// [`MAX_PIXELS_PER_AXIS`] pixels on an axis or [`MAX_PIXELS`] in all.
    pub fn validate(&self) -> Result<(), Error> {
        if !self.azimuth_fov_rad.is_finite() {
            return Err(Error::NotFinite {
                what: "camera azimuth_fov_rad",
            });
        }
        if !self.elevation_fov_rad.is_finite() {
            return Err(Error::NotFinite {
                what: "camera elevation_fov_rad",
            });
        }
        if !(self.azimuth_fov_rad > 0.0 && self.azimuth_fov_rad < 2.0 * std::f64::consts::PI) {
            return Err(Error::OutOfRange {
                what: "camera azimuth_fov_rad",
                allowed: "in (0, 2π)",
            });
        }
        if !(self.elevation_fov_rad > 0.0 && self.elevation_fov_rad <= std::f64::consts::PI) {
            return Err(Error::OutOfRange {
                what: "camera elevation_fov_rad",
                allowed: "in (0, π]",
            });
        }
        for (what, n) in [
            ("camera pixels_az", self.pixels_az),
            ("camera pixels_el", self.pixels_el),
        ] {
            if n == 0 {
                return Err(Error::OutOfRange {
                    what,
                    allowed: "at least 1",
                });
            }
            if n > MAX_PIXELS_PER_AXIS {
                return Err(Error::TooLarge {
                    what,
                    limit: MAX_PIXELS_PER_AXIS,
                });
            }
        }
        if self.pixels_az * self.pixels_el > MAX_PIXELS {
            return Err(Error::TooLarge {
                what: "camera pixel count",
                limit: MAX_PIXELS,
            });
        }
        Ok(())
    }

    /// Number of pixels `N_az·N_el`.
    pub fn len(&self) -> usize {
        self.pixels_az * self.pixels_el
    }

    /// True for a camera without pixels (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of pixel `(n_az, n_el)` in an image: rows of constant
    /// elevation, `n_el·N_az + n_az`.
    pub fn index(&self, n_az: usize, n_el: usize) -> usize {
        n_el * self.pixels_az + n_az
    }

    /// The pixel `(n_az, n_el)` at image index `index`.
    pub fn pixel_of(&self, index: usize) -> (usize, usize) {
        (index % self.pixels_az, index / self.pixels_az)
    }

    /// Angle of pixel `n` of `count` over a field of view `fov` (S1 eq 4).
    fn angle(fov: f64, n: usize, count: usize) -> f64 {
        if count > 1 {
            fov * (-0.5 + n as f64 / (count - 1) as f64)
        } else {
            0.0
        }
    }

    /// Azimuth of column `n_az`, rad (S1 eq 4; positive to the left).
    pub fn azimuth_rad(&self, n_az: usize) -> f64 {
        Self::angle(self.azimuth_fov_rad, n_az, self.pixels_az)
    }

    /// Elevation of row `n_el`, rad (S1 eq 4; positive upwards).
    pub fn elevation_rad(&self, n_el: usize) -> f64 {
        Self::angle(self.elevation_fov_rad, n_el, self.pixels_el)
    }

    /// Azimuth pitch, rad: `θ_bw/(N_az − 1)`, `θ_bw` for one column.
    pub fn azimuth_pitch_rad(&self) -> f64 {
        self.azimuth_fov_rad / (self.pixels_az.max(2) - 1) as f64
    }

    /// Elevation pitch, rad: `φ_bw/(N_el − 1)`, `φ_bw` for one row.
    pub fn elevation_pitch_rad(&self) -> f64 {
        self.elevation_fov_rad / (self.pixels_el.max(2) - 1) as f64
    }

    /// Unit direction of pixel `(n_az, n_el)`, radar frame.
    pub fn direction(&self, n_az: usize, n_el: usize) -> DVec3 {
        DVec3::from_az_el(self.azimuth_rad(n_az), self.elevation_rad(n_el))
    }

    /// Solid angle of the cells of row `n_el`, sr (see the [module
    /// docs](self)).
    pub fn solid_angle_sr(&self, n_el: usize) -> f64 {
        let half = std::f64::consts::FRAC_PI_2;
        let el = self.elevation_rad(n_el);
        let d = 0.5 * self.elevation_pitch_rad();
        let (lo, hi) = ((el - d).max(-half), (el + d).min(half));
        self.azimuth_pitch_rad() * (hi.sin() - lo.sin())
    }

    /// The pixel whose cell holds the radar-frame `direction` (any length),
    /// `None` outside every cell. Cells are half-open (`[Θ − ΔΘ/2,
    /// Θ + ΔΘ/2)`), so a direction belongs to at most one pixel.
    pub fn cell_of(&self, direction: DVec3) -> Option<(usize, usize)> {
        let locate = |angle: f64, fov: f64, pitch: f64, count: usize| -> Option<usize> {
            let start = if count > 1 { -0.5 * fov } else { 0.0 };
            let k = ((angle - start) / pitch + 0.5).floor();
            (k >= 0.0 && k < count as f64).then_some(k as usize)
        };
        let (az, el) = (direction.azimuth_rad(), direction.elevation_rad());
        if !az.is_finite() || !el.is_finite() {
            return None;
        }
        Some((
            locate(
                az,
                self.azimuth_fov_rad,
                self.azimuth_pitch_rad(),
                self.pixels_az,
            )?,
            locate(
                el,
                self.elevation_fov_rad,
                self.elevation_pitch_rad(),
                self.pixels_el,
            )?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cells_tile_their_solid_angle_and_locate_their_centres() {
        let c = Camera::new(1.2, 0.6, 7, 5).unwrap();
        // Σ cells = (fov + pitch)_az · (sin(top) − sin(bottom)).
        let total: f64 = (0..5).map(|e| 7.0 * c.solid_angle_sr(e)).sum();
        let top = 0.3 + 0.5 * c.elevation_pitch_rad();
        let expected = (1.2 + c.azimuth_pitch_rad()) * 2.0 * top.sin();
        assert!((total - expected).abs() < 1e-14, "{total} {expected}");
        for e in 0..5 {
            for a in 0..7 {
                assert_eq!(c.cell_of(c.direction(a, e)), Some((a, e)));
            }
        }
        assert_eq!(c.cell_of(DVec3::new(-1.0, 0.0, 0.0)), None);
        assert_eq!(c.cell_of(DVec3::NAN), None);
    }
}
