//! Point targets seen from a moving radar platform, turned into
//! [`Path`]s with amplitudes from the radar equation.
//!
//! # Geometry (S2 eqs 2.3, 2.51, 3.4)
//! The platform carries the radar frame: its position and velocity are in
//! scene coordinates and its [`Orientation`] maps radar-frame axes into the
//! scene. A target at scene position `p_t` with velocity `v_t` is, in the
//! radar frame, at `d = O⁻¹(p_t − p_r)` moving at `O⁻¹(v_t − v_r)` (platform
//! rotation rate is neglected within a frame). With the reference antennas
//! at `a_tx`, `a_rx` (element 0 of each side), the path's range is
//! `½(|d − a_tx| + |d − a_rx|)` and its range rate the projection of the
//! relative velocity on the two lines of sight, `½(û_tx + û_rx)·v` —
//! negative when approaching. S2 eq 3.4 projects the *robot's* velocity on
//! the line of sight, which is the same magnitude with the opposite sign.
//!
//! # Amplitude (S2 eqs 2.5, 2.45, 2.67; S1 eq 3)
//! `P_r = P_t·G_t(û_tx)·G_r(û_rx)·λ²·σ / ((4π)³·R_tx²·R_rx²)`, the bistatic
//! radar equation, which is S2 eq 2.45's `r⁴` law when Tx and Rx coincide;
//! `λ` is taken at the ADC window's centre frequency, `σ` is evaluated for
//! the incidence along the bisector of the directions to the two antennas,
//! expressed in the target's body frame. The path amplitude is
//! `√(P_r·R_load)·e^{jφ}` with `φ` the target's scattering phase.

use num_complex::Complex;

use crate::config::RadarConfig;
use crate::error::{Error, finite};
use crate::geometry::{Orientation, Vec3};
use crate::path::{Path, PathGeometry};
use crate::pattern::GainPattern;
use crate::rcs::RcsModel;

/// The radar's platform in the scene.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Platform {
    /// Radar-frame origin in scene coordinates, m.
    pub position_m: Vec3,
    /// Platform velocity in scene coordinates, m/s.
    pub velocity_mps: Vec3,
    /// Radar frame axes in the scene.
    pub orientation: Orientation,
}

/// A point scatterer in the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointTarget {
    /// Position in scene coordinates, m.
    pub position_m: Vec3,
    /// Velocity in scene coordinates, m/s.
    pub velocity_mps: Vec3,
    /// Body axes of the target in the scene (the frame its RCS model uses).
    pub orientation: Orientation,
    /// Radar cross-section model.
    pub rcs: RcsModel,
    /// Phase of the scattering coefficient, rad.
    pub scattering_phase_rad: f64,
}

/// When to give a target's path exact element distances instead of the
/// far-field plane-wave approximation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NearField {
    /// Always far field.
    Never,
    /// Always exact distances.
    Always,
    /// Exact distances when the plane-wave approximation errs by more than
    /// `tolerance_rad` of carrier phase on some element pair.
    Auto {
        /// Carrier-phase tolerance, rad.
        tolerance_rad: f64,
    },
}

impl Default for NearField {
    fn default() -> Self {
        NearField::Auto {
            tolerance_rad: 1e-6,
        }
    }
}

impl PointTarget {
    /// The path of this target seen by `config`'s radar on `platform`, with
    /// the given element patterns (boresight along the radar's +x).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for non-finite inputs; [`Error::Inconsistent`]
    /// when the target sits on a reference antenna (zero range).
    ///
    /// # Examples
    /// ```
    /// use beatsim::{AntennaArray, FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Vec3, Waveform, WaveformSpec};
    /// use beatsim::pattern::Isotropic;
    /// use beatsim::rcs::RcsModel;
    /// use beatsim::target::{NearField, Platform, PointTarget};
    /// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
    /// let cfg = RadarConfig::new(w, AntennaArray::siso(), MimoScheme::Tdm,
    ///     FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
    /// let radar = Platform { velocity_mps: Vec3::new(1.0, 0.0, 0.0), ..Platform::default() };
    /// let t = PointTarget { position_m: Vec3::new(5.0, 0.0, 0.0), velocity_mps: Vec3::ZERO,
    ///     orientation: Default::default(), rcs: RcsModel::constant(1.0).unwrap(), scattering_phase_rad: 0.0 };
    /// let p = t.path(&radar, &cfg, &Isotropic, &Isotropic, NearField::Never).unwrap();
    /// assert_eq!(p.range_m, 5.0);
    /// assert_eq!(p.range_rate_mps, -1.0); // the radar drives towards it
    /// ```
    pub fn path(
        &self,
        platform: &Platform,
        config: &RadarConfig,
        tx_pattern: &dyn GainPattern,
        rx_pattern: &dyn GainPattern,
        near_field: NearField,
    ) -> Result<Path, Error> {
        self.position_m.check_finite("target.position_m")?;
        self.velocity_mps.check_finite("target.velocity_mps")?;
        platform.position_m.check_finite("platform.position_m")?;
        platform
            .velocity_mps
            .check_finite("platform.velocity_mps")?;
        finite("target.scattering_phase_rad", self.scattering_phase_rad)?;
        let o = &platform.orientation;
        let d = o.to_body(self.position_m - platform.position_m);
        let v = o.to_body(self.velocity_mps - platform.velocity_mps);
        let array = config.array();
        let (a_tx, a_rx) = (array.tx_positions_m()[0], array.rx_positions_m()[0]);
        let (r_tx, r_rx) = (d.distance(a_tx), d.distance(a_rx));
        let degenerate = Error::Inconsistent {
            what: "target coincides with a reference antenna",
        };
        let u_tx = (d - a_tx).normalized().ok_or(degenerate)?;
        let u_rx = (d - a_rx).normalized().ok_or(degenerate)?;
        let range_m = 0.5 * (r_tx + r_rx);
        let range_rate_mps = 0.5 * (u_tx.dot(v) + u_rx.dot(v));

        let w = config.waveform();
        let wavelength_m = w.wave_speed_mps() / w.centre_frequency_hz();
        // Incidence in the target frame: from the target towards the radar,
        // along the bisector of the two lines of sight.
        let bisector = (u_tx + u_rx).normalized().unwrap_or(u_rx);
        let incidence_scene = o.to_parent(-bisector);
        let incidence = self.orientation.to_body(incidence_scene);
        let sigma = self.rcs.try_rcs_m2(incidence, wavelength_m)?;
        let four_pi = 4.0 * core::f64::consts::PI;
        let power_w = config.front_end().tx_power_w()
            * tx_pattern.gain(u_tx)
            * rx_pattern.gain(u_rx)
            * wavelength_m
            * wavelength_m
            * sigma
            / (four_pi * four_pi * four_pi * r_tx * r_tx * r_rx * r_rx);
        let magnitude = config.front_end().amplitude_v(power_w);
        let amplitude_v = Complex::from_polar(magnitude, self.scattering_phase_rad);

        let far = Path {
            range_m,
            range_rate_mps,
            amplitude_v,
            direction: u_rx,
            geometry: PathGeometry::Bistatic { departure: u_tx },
        };
        let near = Path {
            geometry: PathGeometry::NearField {
                first_point_m: d,
                last_point_m: d,
            },
            ..far
        };
        let use_near = match near_field {
            NearField::Never => false,
            NearField::Always => true,
            NearField::Auto { tolerance_rad } => {
                let tol = crate::error::positive("near_field tolerance_rad", tolerance_rad)?;
                let k = 4.0 * core::f64::consts::PI / wavelength_m;
                array.virtual_elements().any(|e| {
                    let diff = near.half_path_offset_m(array, e.tx, e.rx)
                        - far.half_path_offset_m(array, e.tx, e.rx);
                    k * libm::fabs(diff) > tol
                })
            }
        };
        let mut path = if use_near { near } else { far };
        if !use_near && (u_tx - u_rx).norm() == 0.0 {
            path.geometry = PathGeometry::FarField;
        }
        path.validate()?;
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::array::AntennaArray;
    use crate::frontend::{FrontEnd, FrontEndSpec};
    use crate::mimo::MimoScheme;
    use crate::pattern::Isotropic;
    use crate::waveform::{Waveform, WaveformSpec};

    fn cfg(array: AntennaArray) -> RadarConfig {
        let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
        RadarConfig::new(
            w,
            array,
            MimoScheme::Tdm,
            FrontEnd::new(FrontEndSpec::default()).unwrap(),
        )
        .unwrap()
    }

    fn target(at: Vec3, rcs: RcsModel) -> PointTarget {
        PointTarget {
            position_m: at,
            velocity_mps: Vec3::ZERO,
            orientation: Orientation::IDENTITY,
            rcs,
            scattering_phase_rad: 0.0,
        }
    }

    #[test]
    fn radial_velocity_is_the_projection_of_the_relative_velocity() {
        // S2 default robot: at (3, −2, 0.5) m moving at (1, 2, 0) m/s; a static
        // reflector at (9.3, −9.3, 3.5) m. v_r = −v_robot·â (S2 eq 3.4 with our sign).
        let c = cfg(AntennaArray::siso());
        let robot = Platform {
            position_m: Vec3::new(3.0, -2.0, 0.5),
            velocity_mps: Vec3::new(1.0, 2.0, 0.0),
            orientation: Orientation::IDENTITY,
        };
        let refl = Vec3::new(9.3, -9.3, 3.5);
        let t = target(refl, RcsModel::constant(1.0).unwrap());
        let p = t
            .path(&robot, &c, &Isotropic, &Isotropic, NearField::Never)
            .unwrap();
        let a = (refl - robot.position_m).normalized().unwrap();
        assert!((p.range_m - 10.0985).abs() < 1e-4); // S2 Table 2.2: 10.10 m
        assert!((p.range_rate_mps - -robot.velocity_mps.dot(a)).abs() < 1e-12);
        assert!(
            p.range_rate_mps > 0.0,
            "the robot drives away from this reflector"
        );
    }

    #[test]
    fn amplitude_follows_the_radar_equation() {
        let c = cfg(AntennaArray::siso());
        let t = target(
            Vec3::new(10.0, 0.0, 0.0),
            RcsModel::constant(268.0).unwrap(),
        );
        let p = t
            .path(
                &Platform::default(),
                &c,
                &Isotropic,
                &Isotropic,
                NearField::Never,
            )
            .unwrap();
        let lambda = c.waveform().wave_speed_mps() / c.waveform().centre_frequency_hz();
        let pr =
            5e-3 * lambda * lambda * 268.0 / (libm::pow(4.0 * core::f64::consts::PI, 3.0) * 1e4);
        assert!((p.amplitude_v.norm() / libm::sqrt(pr * 50.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn near_field_is_chosen_only_when_needed() {
        let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
        let c = cfg(AntennaArray::ula(2, 4, w.wavelength_m()).unwrap());
        let rcs = RcsModel::constant(1.0).unwrap();
        let close = target(Vec3::new(0.2, 0.05, 0.0), rcs)
            .path(
                &Platform::default(),
                &c,
                &Isotropic,
                &Isotropic,
                NearField::default(),
            )
            .unwrap();
        assert!(matches!(close.geometry, PathGeometry::NearField { .. }));
        let far = target(Vec3::new(1e5, 0.0, 0.0), rcs)
            .path(
                &Platform::default(),
                &c,
                &Isotropic,
                &Isotropic,
                NearField::default(),
            )
            .unwrap();
        assert!(!matches!(far.geometry, PathGeometry::NearField { .. }));
    }

    #[test]
    fn rejects_target_on_the_antenna_and_nan_position() {
        let c = cfg(AntennaArray::siso());
        let rcs = RcsModel::constant(1.0).unwrap();
        assert!(matches!(
            target(Vec3::ZERO, rcs).path(
                &Platform::default(),
                &c,
                &Isotropic,
                &Isotropic,
                NearField::Never
            ),
            Err(Error::Inconsistent { .. })
        ));
        assert!(matches!(
            target(Vec3::new(f64::NAN, 0.0, 0.0), rcs).path(
                &Platform::default(),
                &c,
                &Isotropic,
                &Isotropic,
                NearField::Never
            ),
            Err(Error::NotFinite { .. })
        ));
    }
}
