//! One pixel's echoes: the first hit along its direction and, optionally,
//! a second-bounce echo through that hit's face (S1 Fig. 15).
//!
//! # First hit
//! The camera sits at Rx 0. The pixel's ray `d̂` meets the mesh at `p`
//! (faces are double-sided; the normal `n̂` is taken on the side the ray
//! arrives from, incidence `θ` from it). The path is Tx 0 → `p` → Rx 0
//! (S1 eq 2): one-way distance `r = |p − a_rx|`, range
//! `(|p − a_tx| + |p − a_rx|)/2`. When Tx 0 is elsewhere than Rx 0 a
//! triangle between Tx 0 and `p` shadows the echo (it is absent).
//!
//! # Second bounce
//! The ray's specular continuation `d̂' = d̂ − 2(d̂·n̂)n̂` from `p` meets the
//! mesh at `p₂`, whose image in the first face's plane is
//! `q = p₂ − 2n̂(n̂·(p₂ − p))`. Rx 0 sees `q` along the pixel's direction
//! (the image's azimuth) at the unfolded distance `|q − a_rx| = r + |p₂ − p|`.
//! - [`SecondBounce::MirrorBothWays`]: Tx 0 also reaches `p₂` through the
//!   mirror; range `(|q − a_tx| + |q − a_rx|)/2` (`|q − a|` when
//!   co-located), both legs' polarization factors through the face
//!   (Fresnel coefficients times `√(1 − roughness)`,
//!   [`crate::image::leg_polarization`]). The Tx side is assumed to see the
//!   same mirror point (exact for co-located Tx 0 and Rx 0).
//! - [`SecondBounce::MirrorOnReturn`] (S1's rendered two-bounce path): Tx 0
//!   lights `p₂` directly (no echo when a triangle lies between them or Tx 0
//!   is behind the face); range `(|p₂ − a_tx| + |q − a_rx|)/2`, the return
//!   leg's polarization factor only, `σ` bistatic (incidence from Tx 0,
//!   scattering towards the mirror).
//!
//! `σ` is the second face's, for the pixel's patch seen through the mirror
//! at the unfolded distance ([`super::shading`]); no glint. The image moves
//! with `M·v₂ + 2(n̂·w)n̂` (`M = 1 − 2n̂n̂ᵀ`, `v₂` the velocity of `p₂`, `w`
//! that of `p`: a translating mirror; its rotation is neglected).
//!
//! # Kinematics and strength
//! Range rate `½(û_tx·(v_tx − v_radar) + û_rx·(v_rx − v_radar))`, `û` the
//! unit vectors from the reference elements to the points each sees, `v`
//! those points' velocities. Power from the bistatic radar equation (S1 eq
//! 3 with its `R/2` read as the one-way distance):
//! `P_t·G_t·G_r·λ²·σ·|Π|²/((4π)³·l_tx²·l_rx²)`, the patterns at the
//! radar-frame directions of the two legs.

use beatsim::target::Platform;
use glam::DVec3;
use num_complex::Complex64;

use crate::error::Error;
use crate::image::{Isometry, leg_polarization};
use crate::material::Material;
use crate::ray::{Ray, RayCaster};
use crate::scene::Scene;
use crate::to_path::bistatic_power_w;

use super::camera::Camera;
use super::echo::{Echo, MirrorBounce, Route, SecondBounce, leg};
use super::shading::{Shading, glint_sigma_m2};

/// Everything one pixel needs that is the same for the whole image.
pub(crate) struct Context<'a> {
    pub scene: &'a Scene,
    pub caster: &'a (dyn RayCaster + Sync),
    pub camera: Camera,
    pub shading: Vec<Shading>,
    pub glint: bool,
    pub second_bounce: SecondBounce,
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
    /// `origin`, beyond `epsilon_m` and before the unfolded distance
    /// reaches `max_distance_m` (`already_m` of it travelled before
    /// `origin`).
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

    /// An echo: Tx 0 sees `points[0]` moving at `velocities[0]`, Rx 0
    /// sees `points[1]` moving at `velocities[1]`; `at` the scattering
    /// surface met at unfolded distance `distance_m`.
    #[allow(clippy::too_many_arguments)]
    fn echo(
        &self,
        route: Route,
        at: &Surface,
        distance_m: f64,
        points: [DVec3; 2],
        velocities: [DVec3; 2],
        v: DVec3,
        sigma_m2: f64,
        polarization: Complex64,
        mirror: Option<MirrorBounce>,
    ) -> Option<Echo> {
        let o = self.platform().orientation;
        let (to_tx, to_rx) = (points[0] - self.tx0, points[1] - self.rx0);
        let (u_tx, u_rx) = (to_tx.try_normalize()?, to_rx.try_normalize()?);
        let (l_tx, l_rx) = (to_tx.length(), to_rx.length());
        let (departure, arrival) = (o.to_body(u_tx), o.to_body(u_rx));
        let v_radar = self.platform().velocity_mps;
        let power_w = if sigma_m2 == 0.0 {
            0.0
        } else {
            bistatic_power_w(
                self.scene.radar(),
                departure,
                arrival,
                self.wavelength_m,
                sigma_m2,
                l_tx,
                l_rx,
            ) * polarization.norm_sqr()
        };
        Some(Echo {
            route,
            triangle: at.triangle,
            point_m: at.point,
            normal: at.normal,
            incidence_rad: at.cos.acos(),
            distance_m,
            range_m: 0.5 * (l_tx + l_rx),
            departure_point_m: points[0],
            arrival_point_m: points[1],
            departure,
            arrival,
            sigma_m2,
            polarization,
            power_w,
            velocity_mps: v,
            departure_point_velocity_mps: velocities[0],
            arrival_point_velocity_mps: velocities[1],
            range_rate_mps: 0.5
                * (u_tx.dot(velocities[0] - v_radar) + u_rx.dot(velocities[1] - v_radar)),
            mirror,
        })
    }

    /// The echoes of pixel `(n_az, n_el)`, whose radar-frame direction is
    /// `direction`: the first hit and the second bounce (see the [module
    /// docs](self)), written into `out` (cleared first).
    pub fn pixel_into(
        &self,
        n_az: usize,
        n_el: usize,
        direction: DVec3,
        out: &mut super::Pixel,
    ) -> Result<(), Error> {
        out.first = None;
        out.second = None;
        let o = self.platform().orientation;
        let d = o.to_parent(direction);
        let Some(s) = self.cast(self.rx0, d, 0.0) else {
            return Ok(());
        };
        let r = (s.point - self.rx0).length();
        let omega = self.camera.solid_angle_sr(n_el);
        let v = self.velocity(s.triangle, s.point)?;
        let cos_alpha = 2.0 * s.cos * s.cos - 1.0;
        let mut sigma =
            s.shading
                .pixel_sigma_m2(&s.material, s.cos, cos_alpha, omega, r, self.frequency_hz);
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
        // An echo even where nothing scatters back (an absorber, a smooth
        // face off its glint): its range is the pixel's (S1's distance
        // matrix), for the differencing.
        if self.lit(s.point) {
            let one = Complex64::new(1.0, 0.0);
            let points = [s.point, s.point];
            out.first = self.echo(Route::Direct, &s, r, points, [v, v], v, sigma, one, None);
        }
        if self.second_bounce != SecondBounce::Off && s.material.specular_amplitude() > 0.0 {
            out.second = self.second_echo(&s, d, r, v, omega)?;
        }
        Ok(())
    }

    /// True when Tx 0 sees `point` (always when it is at Rx 0).
    fn lit(&self, point: DVec3) -> bool {
        self.tx0.distance(self.rx0) <= self.epsilon_m
            || !self.caster.occluded(self.tx0, point, self.epsilon_m)
    }

    /// The second-bounce echo through the first surface `s` met along `d`
    /// at distance `r` (velocity `w`) by a pixel of solid angle `omega`.
    fn second_echo(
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
        let zero = Complex64::new(0.0, 0.0);
        let f = self.frequency_hz;
        let back = leg(self.rx0, Some(&mirror), s2.point, f);
        let pi_arr = leg_polarization(&back, self.p_rx, f).unwrap_or(zero);
        let echo = match self.second_bounce {
            SecondBounce::Off => None,
            SecondBounce::MirrorBothWays => {
                let cos_alpha = 2.0 * s2.cos * s2.cos - 1.0;
                let sigma =
                    s2.shading
                        .pixel_sigma_m2(&s2.material, s2.cos, cos_alpha, omega, unfolded, f);
                let out = leg(self.tx0, Some(&mirror), s2.point, f);
                let pi_dep = leg_polarization(&out, self.p_tx, f).unwrap_or(zero);
                self.echo(
                    Route::MirrorBothWays,
                    &s2,
                    unfolded,
                    [q, q],
                    [image_velocity, image_velocity],
                    v2,
                    sigma,
                    pi_dep * pi_arr,
                    Some(mirror),
                )
            }
            SecondBounce::MirrorOnReturn => {
                // Lit from Tx 0 on the face's side the mirrored ray meets.
                let Some(k_in) = (s2.point - self.tx0).try_normalize() else {
                    return Ok(None);
                };
                let cos_in = -k_in.dot(s2.normal);
                if cos_in <= 0.0 || !self.lit(s2.point) {
                    return Ok(None);
                }
                // Angle between the mirror direction of the incoming wave
                // and the way out (back along the mirrored ray).
                let mirror_in = k_in - s2.normal * (2.0 * k_in.dot(s2.normal));
                let cos_alpha = mirror_in.dot(-reflected);
                let sigma =
                    s2.shading
                        .pixel_sigma_m2(&s2.material, cos_in, cos_alpha, omega, unfolded, f);
                self.echo(
                    Route::MirrorOnReturn,
                    &s2,
                    unfolded,
                    [s2.point, q],
                    [v2, image_velocity],
                    v2,
                    sigma,
                    pi_arr,
                    Some(mirror),
                )
            }
        };
        Ok(echo)
    }
}
