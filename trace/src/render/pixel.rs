//! One pixel's echoes: the first hit along its direction and, optionally,
//! the mirror path through that hit's face (S1 Fig. 15).
//!
//! # First hit
//! The camera sits at Rx 0. The pixel's ray meets the mesh at `p` (faces
//! are double-sided; the normal `n̂` is taken on the side the ray arrives
//! from, incidence `θ` from it). The path is Tx 0 → `p` → Rx 0 (S1 eq 2):
//! one-way distance `r = |p − a_rx|`, range `(|p − a_tx| + |p − a_rx|)/2`.
//! When Tx 0 is elsewhere than Rx 0 a triangle between Tx 0 and `p`
//! shadows the echo (it is absent).
//!
//! # Mirror path
//! The ray's specular continuation `d̂' = d̂ − 2(d̂·n̂)n̂` from `p` meets the
//! mesh at `p₂`. The echo returns along the same mirror path: the radar
//! sees `p₂`'s image `q = p₂ − 2n̂(n̂·(p₂ − p))` in the face's plane, at the
//! pixel's direction (the image's azimuth), with legs `|q − a_tx|` and
//! `|q − a_rx| = r + |p₂ − p|`. Its strength is the second face's `σ` (its
//! patch seen through the mirror at the unfolded distance) times both
//! legs' polarization factors through the first face (Fresnel
//! coefficients times `√(1 − roughness)`, [`crate::image::leg_polarization`]).
//! The image moves with `M·v₂ + 2(n̂·w)n̂` (`M = 1 − 2n̂n̂ᵀ`, `v₂` the
//! velocity of `p₂`, `w` that of `p`: a translating mirror; its rotation is
//! neglected). The Tx side is assumed to see the same mirror point (exact
//! for co-located Tx 0 and Rx 0).
//!
//! # Kinematics and strength
//! Range rate `½(û_tx + û_rx)·(v − v_radar)`, `û` the unit vectors from the
//! reference elements to the (apparent) point, `v` its velocity. Power
//! from the bistatic radar equation (S1 eq 3 with `R/2` the one-way
//! distance): `P_t·G_t·G_r·λ²·σ·|Π|²/((4π)³·l_tx²·l_rx²)`.

use beatsim::target::Platform;
use glam::DVec3;
use num_complex::Complex64;

use crate::error::Error;
use crate::image::{Bounce, Isometry, Leg, leg_polarization};
use crate::material::{Fresnel, Material};
use crate::ray::{Ray, RayCaster};
use crate::scene::Scene;
use crate::to_path::bistatic_power_w;

use super::camera::Camera;
use super::shading::{Shading, glint_sigma_m2};

/// The face a mirror echo reflected on (its first hit).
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

/// One echo of a pixel: a point of the scene seen directly or as a mirror
/// image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Echo {
    /// The scattering triangle, index into the scene's mesh.
    pub triangle: usize,
    /// The scattering point, scene frame, m.
    pub point_m: DVec3,
    /// Unit normal of the scattering face on the side the wave arrives
    /// from.
    pub normal: DVec3,
    /// Incidence angle at the scattering point, rad (`[0, π/2]`).
    pub incidence_rad: f64,
    /// One-way unfolded distance from Rx 0 to the scattering point, m.
    pub distance_m: f64,
    /// Half the round-trip length Tx 0 → … → Rx 0, m.
    pub range_m: f64,
    /// Where the radar sees the point, scene frame, m: the point itself, or
    /// its mirror image.
    pub apparent_point_m: DVec3,
    /// Unit direction from Tx 0 to the apparent point, radar frame.
    pub departure: DVec3,
    /// Unit direction from Rx 0 to the apparent point, radar frame (the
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
    /// Velocity of the apparent point, scene frame, m/s.
    pub apparent_velocity_mps: DVec3,
    /// Exact rate of `range_m`, m/s (negative approaching).
    pub range_rate_mps: f64,
    /// The mirror face, for a mirror echo.
    pub mirror: Option<MirrorBounce>,
}

impl Echo {
    /// The legs Tx 0 → (mirror) → point and Rx 0 → (mirror) → point.
    pub(crate) fn legs(&self, tx0: DVec3, rx0: DVec3, frequency_hz: f64) -> (Leg, Leg) {
        echo_legs(
            self.mirror.as_ref(),
            self.point_m,
            self.apparent_point_m,
            [tx0, rx0],
            frequency_hz,
        )
    }
}

/// The legs from each of `starts` to `point` through `mirror` (none: direct),
/// `apparent` the point's image; each bounce's `face` is the mirror's
/// triangle index.
fn echo_legs(
    mirror: Option<&MirrorBounce>,
    point: DVec3,
    apparent: DVec3,
    starts: [DVec3; 2],
    frequency_hz: f64,
) -> (Leg, Leg) {
    let leg = |start: DVec3| {
        let (bounces, reflection) = match mirror {
            None => (Vec::new(), Isometry::IDENTITY),
            Some(m) => {
                let k = (m.point_m - start).normalize_or_zero();
                let cos = -k.dot(m.normal);
                let fresnel: Fresnel = m.material.fresnel(cos, frequency_hz);
                let bounce = Bounce {
                    face: m.triangle,
                    point_m: m.point_m,
                    normal: m.normal,
                    incidence_rad: cos.clamp(-1.0, 1.0).acos(),
                    material: m.material,
                    fresnel,
                };
                (vec![bounce], m.reflection())
            }
        };
        Leg {
            start_m: start,
            end_m: point,
            bounces,
            length_m: (apparent - start).length(),
            reflection,
        }
    };
    (leg(starts[0]), leg(starts[1]))
}

/// Everything one pixel needs that is the same for the whole image.
pub(crate) struct Context<'a> {
    pub scene: &'a Scene,
    pub caster: &'a (dyn RayCaster + Sync),
    pub camera: Camera,
    pub shading: Vec<Shading>,
    pub glint: bool,
    pub second_bounce: bool,
    pub epsilon_m: f64,
    pub max_distance_m: f64,
    pub tx0: DVec3,
    pub rx0: DVec3,
    pub p_tx: DVec3,
    pub p_rx: DVec3,
    pub frequency_hz: f64,
    pub wavelength_m: f64,
    pub velocity_of: &'a (dyn Fn(usize, DVec3) -> DVec3 + Sync),
}

/// A surface point the ray met.
struct Surface {
    triangle: usize,
    point: DVec3,
    normal: DVec3,
    cos: f64,
    material: Material,
    shading: Shading,
}

impl Context<'_> {
    fn platform(&self) -> &Platform {
        &self.scene.radar().platform
    }

    /// The first surface along `direction` (unit, scene frame) from
    /// `origin`, beyond `epsilon_m` and within `max_distance_m` of `from`'s
    /// unfolded distance `already_m`.
    fn cast(&self, origin: DVec3, direction: DVec3, already_m: f64) -> Option<Surface> {
        let ray = Ray { origin, direction };
        let t_max = self.max_distance_m - already_m;
        if t_max <= self.epsilon_m {
            return None;
        }
        let hit = self.caster.first_hit(&ray, self.epsilon_m, t_max)?;
        let triangle = hit.triangle as usize;
        let tri = self.scene.mesh().triangle(triangle)?;
        let mut normal = tri.normal()?;
        if normal.dot(direction) > 0.0 {
            normal = -normal;
        }
        let slot = self.scene.mesh().face_slot(triangle)? as usize;
        Some(Surface {
            triangle,
            point: origin + direction * hit.distance_m,
            normal,
            cos: (-normal.dot(direction)).clamp(0.0, 1.0),
            material: self.scene.slot_material(slot as u32)?,
            shading: self.shading.get(slot).copied().unwrap_or_default(),
        })
    }

    fn velocity(&self, triangle: usize, point: DVec3) -> Result<DVec3, Error> {
        let v = (self.velocity_of)(triangle, point);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Error::NotFinite {
                what: "velocity_of result",
            })
        }
    }

    /// The echo of an apparent point `q` moving with `w`: legs, range,
    /// directions, rate and power for `sigma_m2` and `polarization`.
    #[allow(clippy::too_many_arguments)]
    fn echo(
        &self,
        at: &Surface,
        distance_m: f64,
        q: DVec3,
        w: DVec3,
        v: DVec3,
        sigma_m2: f64,
        polarization: Complex64,
        mirror: Option<MirrorBounce>,
    ) -> Option<Echo> {
        let o = self.platform().orientation;
        let (u_tx, u_rx) = (
            (q - self.tx0).try_normalize()?,
            (q - self.rx0).try_normalize()?,
        );
        let (l_tx, l_rx) = ((q - self.tx0).length(), (q - self.rx0).length());
        let (departure, arrival) = (o.to_body(u_tx), o.to_body(u_rx));
        let relative = w - self.platform().velocity_mps;
        let power_w = bistatic_power_w(
            self.scene.radar(),
            departure,
            arrival,
            self.wavelength_m,
            sigma_m2,
            l_tx,
            l_rx,
        ) * polarization.norm_sqr();
        Some(Echo {
            triangle: at.triangle,
            point_m: at.point,
            normal: at.normal,
            incidence_rad: at.cos.acos(),
            distance_m,
            range_m: 0.5 * (l_tx + l_rx),
            apparent_point_m: q,
            departure,
            arrival,
            sigma_m2,
            polarization,
            power_w,
            velocity_mps: v,
            apparent_velocity_mps: w,
            range_rate_mps: 0.5 * (u_tx + u_rx).dot(relative),
            mirror,
        })
    }

    /// The echoes of pixel `(n_az, n_el)`: the first hit and the mirror
    /// path (see the [module docs](self)).
    pub fn pixel(&self, n_az: usize, n_el: usize) -> Result<super::Pixel, Error> {
        let o = self.platform().orientation;
        let d = o.to_parent(self.camera.direction(n_az, n_el));
        let mut out = super::Pixel::default();
        let Some(s) = self.cast(self.rx0, d, 0.0) else {
            return Ok(out);
        };
        let r = (s.point - self.rx0).length();
        let omega = self.camera.solid_angle_sr(n_el);
        let v = self.velocity(s.triangle, s.point)?;
        let lit = self.tx0.distance(self.rx0) <= self.epsilon_m
            || !self.caster.occluded(self.tx0, s.point, self.epsilon_m);
        if lit {
            let mut sigma =
                s.shading
                    .pixel_sigma_m2(&s.material, s.cos, omega, r, self.frequency_hz);
            if self.glint && s.shading == Shading::Material {
                let normal_cell = self.camera.cell_of(o.to_body(-s.normal));
                if normal_cell == Some((n_az, n_el)) {
                    let plane = Isometry::mirror(s.normal, s.normal.dot(s.point));
                    let specular = (plane.point(self.tx0) - self.rx0).length();
                    let l_tx = (s.point - self.tx0).length();
                    if specular > 0.0 {
                        sigma += glint_sigma_m2(&s.material, l_tx, r, specular, self.frequency_hz);
                    }
                }
            }
            let one = Complex64::new(1.0, 0.0);
            out.first = self.echo(&s, r, s.point, v, v, sigma, one, None);
        }
        if self.second_bounce && s.material.specular_amplitude() > 0.0 {
            out.second = self.mirror_echo(&s, d, r, v, omega)?;
        }
        Ok(out)
    }

    /// The mirror echo through the first surface `s` met along `d` at
    /// distance `r` (velocity `w`) by a pixel of solid angle `omega`.
    fn mirror_echo(
        &self,
        s: &Surface,
        d: DVec3,
        r: f64,
        w: DVec3,
        omega: f64,
    ) -> Result<Option<Echo>, Error> {
        let n = s.normal;
        let reflected = d - n * (2.0 * d.dot(n));
        let Some(s2) = self.cast(s.point, reflected, r) else {
            return Ok(None);
        };
        let mirror = MirrorBounce {
            triangle: s.triangle,
            point_m: s.point,
            normal: n,
            incidence_rad: s.cos.acos(),
            material: s.material,
        };
        let plane = mirror.reflection();
        let q = plane.point(s2.point);
        let unfolded = r + (s2.point - s.point).length();
        let v2 = self.velocity(s2.triangle, s2.point)?;
        let image_velocity = plane.vector(v2) + n * (2.0 * n.dot(w));
        let sigma =
            s2.shading
                .pixel_sigma_m2(&s2.material, s2.cos, omega, unfolded, self.frequency_hz);
        let (dep, arr) = echo_legs(
            Some(&mirror),
            s2.point,
            q,
            [self.tx0, self.rx0],
            self.frequency_hz,
        );
        let zero = Complex64::new(0.0, 0.0);
        let pi_dep = leg_polarization(&dep, self.p_tx, self.frequency_hz).unwrap_or(zero);
        let pi_arr = leg_polarization(&arr, self.p_rx, self.frequency_hz).unwrap_or(zero);
        Ok(self.echo(
            &s2,
            unfolded,
            q,
            image_velocity,
            v2,
            sigma,
            pi_dep * pi_arr,
            Some(mirror),
        ))
    }
}
