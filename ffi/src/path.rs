//! Path records as C writes them ([`BeatsimPath`]) and their conversion
//! into validated core [`Path`]s.

use beatsim::{Complex, Path, RadarVec3, Vec3};

use crate::status::FfiError;

/// One monostatic far-field propagation path, for the reference pair
/// Tx 0 → Rx 0, at the frame's reference time (the start of its first
/// ramp).
///
/// Radar frame: x along boresight, y to the left, z up; the arrival
/// direction is `(cos el·cos az, cos el·sin az, sin el)`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeatsimPath {
    /// Half the round-trip length, m (≥ 0); the beat frequency is
    /// `2·slope·range_m / c`.
    pub range_m: f64,
    /// d(range)/dt, m/s: negative when approaching, positive when receding.
    pub range_rate_mps: f64,
    /// Real part of the complex baseband amplitude, V (across the load,
    /// before receiver gain: `|a|²/R_load` is the received power).
    pub amplitude_re_v: f64,
    /// Imaginary part of the amplitude, V.
    pub amplitude_im_v: f64,
    /// Azimuth of the arrival direction, rad: from x towards y (left).
    pub azimuth_rad: f64,
    /// Elevation of the arrival direction, rad: upwards from the x–y plane.
    pub elevation_rad: f64,
}

impl BeatsimPath {
    /// The validated core path; errors name the path's index.
    pub(crate) fn to_path(self, index: usize) -> Result<Path, FfiError> {
        let named = |e: beatsim::Error| {
            let e = FfiError::from(e);
            FfiError::new(e.code, format!("paths[{index}]: {}", e.message))
        };
        for (parameter, v) in [
            ("path.azimuth_rad", self.azimuth_rad),
            ("path.elevation_rad", self.elevation_rad),
        ] {
            if !v.is_finite() {
                return Err(named(beatsim::Error::NotFinite { parameter }));
            }
        }
        Path::far_field(
            self.range_m,
            self.range_rate_mps,
            Complex::new(self.amplitude_re_v, self.amplitude_im_v),
            Vec3::from_az_el(self.azimuth_rad, self.elevation_rad),
        )
        .map_err(named)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::status::{BEATSIM_ERR_INVALID_VALUE, BEATSIM_ERR_NOT_FINITE};

    #[test]
    fn direction_follows_azimuth_and_elevation() {
        let p = BeatsimPath {
            range_m: 2.0,
            amplitude_re_v: 1e-3,
            azimuth_rad: core::f64::consts::FRAC_PI_2,
            ..Default::default()
        }
        .to_path(0)
        .unwrap();
        assert!((p.direction - Vec3::Y).length() < 1e-15);
        assert_eq!(p.amplitude_v, Complex::new(1e-3, 0.0));
    }

    #[test]
    fn bad_fields_name_the_path() {
        let nan = BeatsimPath {
            elevation_rad: f64::NAN,
            ..Default::default()
        };
        let e = nan.to_path(3).unwrap_err();
        assert_eq!(e.code, BEATSIM_ERR_NOT_FINITE);
        assert!(
            e.message.starts_with("paths[3]: path.elevation_rad"),
            "{}",
            e.message
        );
        let behind = BeatsimPath {
            range_m: -1.0,
            ..Default::default()
        };
        assert_eq!(
            behind.to_path(0).unwrap_err().code,
            BEATSIM_ERR_INVALID_VALUE
        );
    }
}
