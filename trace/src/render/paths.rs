//! Rendered pixels as the core's paths.
//!
//! Each echo is a point scatterer seen by every Tx element at its exact
//! distance to the echo's departure point and by every Rx element at its
//! exact distance to the arrival point (the hit point, or its mirror image
//! on a mirror leg): an exactly separable
//! [`beatsim::PathGeometry::NearField`] path with those two points, as a
//! traced scatterer path ([`crate::to_path`]). Range is half the round trip
//! through the reference elements; the amplitude is the bistatic radar
//! equation with the echo's `σ`, both element patterns at the echo's
//! departure and arrival directions (radar frame), the mirror legs'
//! polarization factors, and `√(P·R_load)`; an FDM transmitter's ratio
//! re-evaluates `λ` and the polarization at its carrier (`σ` of
//! [`super::Shading`] does not depend on `λ`). The point's acceleration is
//! taken as zero in the scene (the caller gives velocities only).
//!
//! The range rate is either the exact one (the apparent point's velocity)
//! or S1's differenced one: both points are then given the velocity
//! `v_radar + ṙ·b/|b|²`, `b = (û_tx + û_rx)/2` (`û` from the reference
//! elements to the points they see), whose range rate is exactly the
//! differenced `ṙ` (S1's model has no other component).
//! Echoes of zero power are left out.

use glam::DVec3;
use num_complex::Complex64;

use crate::error::Error;
use crate::image::leg_polarization;
use crate::scene::Scene;
use crate::to_path::{RadarPath, SeenPoint, bistatic_power_w, separable_path};

use super::Rendered;
use super::echo::Echo;
use super::velocity::{MigrationFilter, differenced_velocity};

/// Where the paths' range rates come from.
#[derive(Clone, Copy, Debug)]
pub enum VelocityMode<'a> {
    /// The exact range rate from the kinematics (`velocity_of`).
    Exact,
    /// S1 eq 5: differenced against `previous` over `frame_interval_s`,
    /// through `filter`.
    Differenced {
        /// The frame before.
        previous: &'a Rendered,
        /// Time between the frames, s (> 0).
        frame_interval_s: f64,
        /// The pixel-migration filter.
        filter: MigrationFilter,
    },
}

/// The core paths of every echo of `rendered` with non-zero power, in
/// pixel order (a pixel's first hit before its mirror echo).
///
/// # Errors
/// As [`differenced_velocity`] and [`MigrationFilter::validate`];
/// [`Error::OutOfRange`] for a radar without a transmitter or receiver;
/// [`Error::Core`] for a path the core rejects (an echo on an antenna).
pub fn to_paths(
    scene: &Scene,
    rendered: &Rendered,
    mode: VelocityMode<'_>,
) -> Result<Vec<RadarPath>, Error> {
    Ok(to_pixel_paths(scene, rendered, mode)?
        .into_iter()
        .map(|p| p.path)
        .collect())
}

/// A rendered echo's core path and where it came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelPath {
    /// Index of the pixel in [`Rendered::pixels`].
    pub pixel: usize,
    /// True for the pixel's second-bounce echo.
    pub second: bool,
    /// The path.
    pub path: RadarPath,
}

/// [`to_paths`] with each path's pixel and echo.
///
/// # Errors
/// As [`to_paths`].
pub fn to_pixel_paths(
    scene: &Scene,
    rendered: &Rendered,
    mode: VelocityMode<'_>,
) -> Result<Vec<PixelPath>, Error> {
    let radar = scene.radar();
    let (tx0, rx0) = radar.reference_elements_m()?;
    let rates = match mode {
        VelocityMode::Exact => None,
        VelocityMode::Differenced {
            previous,
            frame_interval_s,
            filter,
        } => {
            filter.validate()?;
            let raw = differenced_velocity(previous, rendered, frame_interval_s)?;
            Some(filter.apply(&raw))
        }
    };
    let o = radar.platform.orientation;
    let (p_tx, p_rx) = (
        o.to_parent(radar.tx_polarization),
        o.to_parent(radar.rx_polarization),
    );
    let mut out = Vec::new();
    for (index, pixel) in rendered.pixels.iter().enumerate() {
        for (echo, second) in [(&pixel.first, false), (&pixel.second, true)] {
            let Some(echo) = echo else { continue };
            if echo.power_w <= 0.0 {
                continue;
            }
            let velocities = match &rates {
                None => [
                    echo.departure_point_velocity_mps,
                    echo.arrival_point_velocity_mps,
                ],
                Some(r) => {
                    let rate = if second {
                        r[index].second
                    } else {
                        r[index].first
                    };
                    let Some(rate) = rate else { continue };
                    let v = radar.platform.velocity_mps
                        + radial_velocity(echo, tx0, rx0, rate).unwrap_or(DVec3::ZERO);
                    [v, v]
                }
            };
            out.push(PixelPath {
                pixel: index,
                second,
                path: echo_to_path(scene, echo, velocities, [tx0, rx0], [p_tx, p_rx])?,
            });
        }
    }
    Ok(out)
}

/// The velocity relative to the radar, purely along `b = (û_tx + û_rx)/2`,
/// whose range rate `b·v` is `rate_mps`: `rate·b/|b|²` (`None` when `b` is
/// zero).
fn radial_velocity(echo: &Echo, tx0: DVec3, rx0: DVec3, rate_mps: f64) -> Option<DVec3> {
    let u_tx = (echo.departure_point_m - tx0).try_normalize()?;
    let u_rx = (echo.arrival_point_m - rx0).try_normalize()?;
    let b = 0.5 * (u_tx + u_rx);
    let b2 = b.length_squared();
    (b2 > 0.0).then(|| b * (rate_mps / b2))
}

/// The core path of one echo with its departure and arrival points moving
/// at `velocities` (scene frame).
fn echo_to_path(
    scene: &Scene,
    echo: &Echo,
    velocities: [DVec3; 2],
    elements: [DVec3; 2],
    polarizations: [DVec3; 2],
) -> Result<RadarPath, Error> {
    let radar = scene.radar();
    let seen = |position_m: DVec3, velocity_mps: DVec3| SeenPoint {
        position_m,
        velocity_mps,
        acceleration_mps2: DVec3::ZERO,
    };
    let first = seen(echo.departure_point_m, velocities[0]);
    let last = seen(echo.arrival_point_m, velocities[1]);
    let (dep, arr) = echo.legs(elements[0], elements[1], radar.carrier_hz());
    let amplitude_at = |frequency_hz: f64, l_dep: f64, l_arr: f64| -> Result<Complex64, Error> {
        let lambda = radar.wave_speed_mps() / frequency_hz;
        // A direct leg's factor is 1 (σ is co-polar with the antenna).
        let factor = |leg: &crate::image::Leg, p: DVec3| {
            if leg.bounces.is_empty() {
                Complex64::new(1.0, 0.0)
            } else {
                leg_polarization(leg, p, frequency_hz).unwrap_or(Complex64::new(0.0, 0.0))
            }
        };
        let polarization = factor(&dep, polarizations[0]) * factor(&arr, polarizations[1]);
        let power = bistatic_power_w(
            radar,
            echo.departure,
            echo.arrival,
            lambda,
            echo.sigma_m2,
            l_dep,
            l_arr,
        );
        Ok(polarization * radar.config.front_end().amplitude_v(power))
    };
    separable_path(radar, first, last, echo.arrival, &amplitude_at)
}
