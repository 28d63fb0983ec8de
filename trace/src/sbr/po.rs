//! Physical-optics scattering of a finite object by shooting and bouncing
//! ray tubes (SBR-PO, Ling–Chou–Lee 1989, with the PO currents radiated
//! from every hit point).
//!
//! # Convention
//! A plane wave `E_inc(r) = ê·e^{−jk k̂·(r − r₀)}` (`e^{+jωt}`, the core's
//! convention; `k̂ = −û` its propagation direction, `û` the *incidence*:
//! the unit vector from the object towards the radar, as
//! [`beatsim::rcs`] takes it; `r₀` the reference point; `ê ⊥ û` unit)
//! illuminates the object. Its far field towards the unit `ŝ` is
//! `E_s(R ŝ) = S·e^{−jkR}/(√(4π)·R)·p̂` along the receive polarization `p̂`
//! (`R` measured from `r₀`), so that `σ = 4πR²|E_s|²/|E_inc|² = |S|²` m²
//! and `arg S` is the phase referenced to `r₀`: moving the object by `Δ`
//! towards the radar multiplies a monostatic `S` by `e^{+2jkΔ}`.
//!
//! # Physical optics
//! On a lit face (unit normal `n̂` turned towards the incoming wave) the
//! geometric-optics field is the incident wave `E_i` plus its reflection
//! `E_r` ([`reflect`], Fresnel `Γ_TE`, `Γ_TM`
//! times `√(1 − roughness)`), and the equivalent currents are
//! `ηJ = n̂ × (k̂ × E_i + k̂_r × E_r)` and `M = −n̂ × (E_i + E_r)` (a
//! perfect conductor: `E_r = −M_n E_i`, so `M = 0` and `J = 2 n̂ × H_i`).
//! Their far field (Balanis, *Advanced Engineering Electromagnetics*,
//! eqs 6-122 with `N`, `L` the radiation vectors) gives
//!
//! `S = (−jk/√(4π)) Σ_hits p̂·[ηJ − (ηJ·ŝ)ŝ + M × ŝ]·∫_foot e^{jk(ŝ − k̂)·(r − q)} dA · e^{−jk s(q)}·e^{jk ŝ·(q − r₀)}`,
//!
//! `q` the hit of a tube's centre ray, `s(q)` its optical path from the
//! reference wavefront (`k̂·(r − r₀) = 0`), and the integral over the
//! tube's footprint on the face. A square plate of side `2a` at normal
//! incidence has `ηJ = 2ê`, hence `S = −2jkA/√(4π)` and `σ = 4πA²/λ²`;
//! a half-space of normal-incidence coefficient `Γ` gives `−Γ` times the
//! conductor's `S`, an absorber nothing back.
//!
//! # Ray tubes
//! Tubes are launched from a plane in front of the object, on a grid over
//! the bounding rectangle of the mesh's projection along `k̂`, cells
//! `d_u × d_v` with `d ≤` the tube size. Each centre ray is traced through
//! up to [`PoOptions::max_bounces`] specular reflections; the tube keeps
//! its parallelogram cross-section (planar mirrors map parallel rays to
//! parallel rays), its edge vectors mirrored with the ray. Its footprint
//! on a face is the parallelogram `a' = a − k̂ (n̂·a)/(n̂·k̂)`, `b'` alike,
//! and the footprint integral is exact:
//! `|a' × b'|·sinc(w·a'/2)·sinc(w·b'/2)`, `w = k(ŝ − k̂)`. A hit's current
//! contributes only when the observer sees the hit (a ray towards `ŝ`
//! meets no face).
//!
//! # Tube-size rule
//! The only approximation beyond PO is that a whole tube follows its
//! centre ray: a tube straddling the projection of a face edge counts all
//! or none of its area. Those tubes lie in bands of width `d` along the
//! projected edges, so the illuminated area is wrong by at most
//! `P·d` (and by about zero on average), `P` the summed projected length
//! of all triangle edges; relative to the projected area `A_p = Σ|n̂·k̂|·A`
//! this is below the tolerance `τ` when `d = τ·A_p/P`
//! ([`PoOptions::tube_tolerance`]). Images of edges in multiply
//! reflected apertures are edges of the same faces, so the rule bounds
//! them alike. Wavelength does not enter: the footprint integral is exact
//! for any tube size.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use glam::DVec3;
use num_complex::Complex64;

use crate::bvh::Bvh;
use crate::error::Error;
use crate::material::Material;
use crate::mesh::Mesh;
use crate::polarization::{FieldVector, reflect, transverse};
use crate::ray::{Ray, RayCaster};

/// Tuning of [`PoObject`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoOptions {
    /// Largest number of reflections per tube (1..=32; 3 for a
    /// trihedral's triple bounce).
    pub max_bounces: usize,
    /// Tolerance `τ` of the tube-size rule (see the [module docs](self)),
    /// in (0, 1).
    pub tube_tolerance: f64,
    /// An explicit tube side, m (> 0), overriding the rule.
    pub tube_size_m: Option<f64>,
    /// Self-intersection margin of reflected rays, m (> 0).
    pub epsilon_m: f64,
    /// Largest number of tube segments (tubes × (bounces + 1)) one
    /// evaluation may trace before it refuses ([`Error::TooLarge`]).
    pub max_tube_segments: usize,
}

impl Default for PoOptions {
    fn default() -> Self {
        PoOptions {
            max_bounces: 10,
            tube_tolerance: 0.02,
            tube_size_m: None,
            epsilon_m: 1e-9,
            max_tube_segments: 200_000_000,
        }
    }
}

impl PoOptions {
    /// Checks the fields.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::OutOfRange`] for a value outside
    /// its documented range.
    pub fn validate(&self) -> Result<(), Error> {
        if !(1..=super::MAX_BOUNCES).contains(&self.max_bounces) {
            return Err(Error::OutOfRange {
                what: "PO max_bounces",
                allowed: "in 1..=32",
            });
        }
        let size = self.tube_size_m.unwrap_or(1.0);
        for (what, v) in [
            ("PO tube_tolerance", self.tube_tolerance),
            ("PO tube_size_m", size),
            ("PO epsilon_m", self.epsilon_m),
        ] {
            if !v.is_finite() {
                return Err(Error::NotFinite { what });
            }
            if v <= 0.0 {
                return Err(Error::OutOfRange {
                    what,
                    allowed: "positive",
                });
            }
        }
        if self.tube_tolerance >= 1.0 {
            return Err(Error::OutOfRange {
                what: "PO tube_tolerance",
                allowed: "in (0, 1)",
            });
        }
        Ok(())
    }
}

/// A finite object of reflecting faces with a reference point: its
/// physical-optics scattering amplitude by SBR-PO (see the [module
/// docs](self)).
#[derive(Clone, Debug)]
pub struct PoObject {
    mesh: Mesh,
    bvh: Bvh,
    /// Material of each triangle.
    materials: Vec<Material>,
    reference_m: DVec3,
    options: PoOptions,
}

/// What one evaluation traced.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoTrace {
    /// The scattering amplitude `S` (`σ = |S|²`, m²).
    pub amplitude: Complex64,
    /// Tubes launched (the grid over the projected bounding rectangle).
    pub tubes: usize,
    /// Tubes whose centre ray met the object.
    pub tubes_hit: usize,
    /// Tube side used, m.
    pub tube_size_m: f64,
    /// Hits per reflection order: `hits[i]` tubes made an `(i + 1)`-th hit
    /// (up to 4; deeper ones counted in `hits[3]`).
    pub hits: [usize; 4],
    /// The part of [`amplitude`](Self::amplitude) radiated by the currents
    /// of `(i + 1)`-th hits (deeper ones summed in `by_order[3]`).
    pub by_order: [Complex64; 4],
}

impl PoObject {
    /// An object from `mesh` (faces reflect on both sides), the
    /// material of every slot name (`materials`), the phase reference
    /// point `reference_point_m` and `options`.
    ///
    /// # Errors
    /// [`Error::UnmappedMaterial`] for a slot without a material,
    /// [`Error::NotFinite`] for a non-finite reference point, as
    /// [`PoOptions::validate`], [`Error::OutOfRange`] for an empty mesh.
    pub fn new(
        mesh: Mesh,
        materials: &BTreeMap<String, Material>,
        reference_point_m: DVec3,
        options: PoOptions,
    ) -> Result<Self, Error> {
        options.validate()?;
        if !reference_point_m.is_finite() {
            return Err(Error::NotFinite {
                what: "PO reference point",
            });
        }
        if mesh.is_empty() {
            return Err(Error::OutOfRange {
                what: "PO mesh",
                allowed: "at least one triangle",
            });
        }
        let slots = mesh
            .material_names()
            .iter()
            .map(|name| {
                materials
                    .get(name)
                    .copied()
                    .ok_or_else(|| Error::UnmappedMaterial { slot: name.clone() })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let materials = mesh
            .face_slots()
            .iter()
            .map(|&s| slots.get(s as usize).copied().unwrap_or(Material::ABSORBER))
            .collect();
        Ok(PoObject {
            bvh: Bvh::new(&mesh),
            mesh,
            materials,
            reference_m: reference_point_m,
            options,
        })
    }

    /// The monostatic scattering amplitude `S` for the unit `incidence_dir`
    /// (object → radar) and the transmit-and-receive polarization
    /// `polarization` (made transverse to the incidence and normalized) at
    /// `frequency_hz`: `σ = |S|²`, m².
    ///
    /// # Errors
    /// As [`PoObject::trace`].
    pub fn scattering_amplitude(
        &self,
        incidence_dir: DVec3,
        polarization: DVec3,
        frequency_hz: f64,
    ) -> Result<Complex64, Error> {
        self.trace(
            incidence_dir,
            polarization,
            incidence_dir,
            polarization,
            frequency_hz,
        )
        .map(|t| t.amplitude)
    }

    /// The bistatic scattering amplitude towards the unit
    /// `observation_dir` (object → receiver) along `rx_polarization`
    /// (made transverse to it), with the counts of the trace.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for non-finite input; [`Error::OutOfRange`] for
    /// directions that are not unit within 10⁻⁶, a polarization along its
    /// direction, a non-positive frequency; [`Error::TooLarge`] when the
    /// tube grid × (bounces + 1) exceeds
    /// [`PoOptions::max_tube_segments`] (checked before tracing).
    pub fn trace(
        &self,
        incidence_dir: DVec3,
        polarization: DVec3,
        observation_dir: DVec3,
        rx_polarization: DVec3,
        frequency_hz: f64,
    ) -> Result<PoTrace, Error> {
        let finite = incidence_dir.is_finite()
            && polarization.is_finite()
            && observation_dir.is_finite()
            && rx_polarization.is_finite()
            && frequency_hz.is_finite();
        if !finite {
            return Err(Error::NotFinite {
                what: "PO direction, polarization or frequency",
            });
        }
        if frequency_hz <= 0.0 {
            return Err(Error::OutOfRange {
                what: "PO frequency_hz",
                allowed: "positive",
            });
        }
        let unit = |v: DVec3| (v.length() - 1.0).abs() <= 1e-6;
        if !unit(incidence_dir) || !unit(observation_dir) {
            return Err(Error::OutOfRange {
                what: "PO incidence or observation direction",
                allowed: "a unit vector",
            });
        }
        let (u, s) = (incidence_dir.normalize(), observation_dir.normalize());
        let not_transverse = Error::OutOfRange {
            what: "PO polarization",
            allowed: "not along its direction",
        };
        let e = transverse(polarization, u)
            .try_normalize()
            .ok_or(not_transverse.clone())?;
        let p = transverse(rx_polarization, s)
            .try_normalize()
            .ok_or(not_transverse)?;
        let k_hat = -u;
        let grid = self.grid(k_hat)?;
        let k = 2.0 * PI * frequency_hz / beatsim::constants::SPEED_OF_LIGHT_MPS;
        let mut out = PoTrace {
            tubes: grid.nu * grid.nv,
            tube_size_m: grid.size_m,
            ..PoTrace::default()
        };
        let beam = Beam {
            k,
            s,
            p,
            frequency_hz,
        };
        for i in 0..grid.nu {
            for j in 0..grid.nv {
                let origin = grid.origin
                    + grid.e1 * (grid.du * (i as f64 + 0.5))
                    + grid.e2 * (grid.dv * (j as f64 + 0.5));
                let tube = Tube {
                    origin,
                    direction: k_hat,
                    a: grid.e1 * grid.du,
                    b: grid.e2 * grid.dv,
                    field: FieldVector::real(e),
                    path_m: k_hat.dot(origin - self.reference_m),
                };
                self.follow(tube, &beam, &mut out);
            }
        }
        let scale = Complex64::new(0.0, -k / (4.0 * PI).sqrt());
        for part in &mut out.by_order {
            *part *= scale;
        }
        out.amplitude = out.by_order.iter().sum();
        Ok(out)
    }

    /// The launch grid for propagation direction `k_hat`.
    fn grid(&self, k_hat: DVec3) -> Result<Grid, Error> {
        let e1 = k_hat.any_orthonormal_vector();
        let e2 = k_hat.cross(e1);
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for &v in self.mesh.vertices() {
            let c = DVec3::new(e1.dot(v), e2.dot(v), k_hat.dot(v));
            lo = lo.min(c);
            hi = hi.max(c);
        }
        let size = match self.options.tube_size_m {
            Some(d) => d,
            None => {
                let (mut area, mut perimeter) = (0.0, 0.0);
                for t in self.mesh.triangles() {
                    if let Some(n) = t.normal() {
                        area += n.dot(k_hat).abs() * t.area_m2();
                    }
                    for m in 0..3 {
                        let edge = t.vertices[(m + 1) % 3] - t.vertices[m];
                        perimeter += transverse(edge, k_hat).length();
                    }
                }
                let extent = (hi - lo).truncate().max_element();
                if area > 0.0 && perimeter > 0.0 {
                    self.options.tube_tolerance * area / perimeter
                } else {
                    // Edge-on sheets: nothing projected; one tube row.
                    extent.max(self.options.epsilon_m)
                }
            }
        };
        let cells = |extent: f64| -> Result<usize, Error> {
            let n = (extent / size).ceil().max(1.0);
            if n.is_nan() || n > self.options.max_tube_segments as f64 {
                return Err(Error::TooLarge {
                    what: "PO ray tubes",
                    limit: self.options.max_tube_segments,
                });
            }
            Ok(n as usize)
        };
        let (nu, nv) = (cells(hi.x - lo.x)?, cells(hi.y - lo.y)?);
        let segments = nu
            .checked_mul(nv)
            .and_then(|t| t.checked_mul(self.options.max_bounces + 1));
        if segments.is_none_or(|s| s > self.options.max_tube_segments) {
            return Err(Error::TooLarge {
                what: "PO ray tubes",
                limit: self.options.max_tube_segments,
            });
        }
        let depth = hi.z - lo.z;
        let back = lo.z - 1.0 - depth;
        Ok(Grid {
            origin: e1 * lo.x + e2 * lo.y + k_hat * back,
            e1,
            e2,
            du: (hi.x - lo.x) / nu as f64,
            dv: (hi.y - lo.y) / nv as f64,
            nu,
            nv,
            size_m: size,
        })
    }

    /// Traces one tube and adds its (unscaled) contributions
    /// `p̂·V·I_foot·phase` to `out.by_order`.
    fn follow(&self, mut tube: Tube, beam: &Beam, out: &mut PoTrace) {
        let eps = self.options.epsilon_m;
        for bounce in 0..self.options.max_bounces {
            let t_min = if bounce == 0 { 0.0 } else { eps };
            let ray = Ray {
                origin: tube.origin,
                direction: tube.direction,
            };
            let Some(hit) = self.bvh.first_hit(&ray, t_min, f64::INFINITY) else {
                break;
            };
            if bounce == 0 {
                out.tubes_hit += 1;
            }
            out.hits[bounce.min(3)] += 1;
            let Some(triangle) = self.mesh.triangle(hit.triangle as usize) else {
                break;
            };
            let Some(mut n) = triangle.normal() else {
                break;
            };
            let k_in = tube.direction;
            if n.dot(k_in) > 0.0 {
                n = -n;
            }
            let cos = -n.dot(k_in);
            if cos <= 0.0 {
                break;
            }
            let q = tube.origin + k_in * hit.distance_m;
            let path = tube.path_m + hit.distance_m;
            let material = self.materials[hit.triangle as usize];
            let fresnel = material.fresnel(cos, beam.frequency_hz);
            let e_i = tube.field;
            let e_r = reflect(e_i, k_in, n, fresnel, material.specular_amplitude());
            let k_r = k_in - n * (2.0 * k_in.dot(n));
            let visible = !self
                .bvh
                .occluded(q, q + beam.s * self.observer_reach(q), eps);
            if visible {
                let eta_j = cross(n, cross(k_in, e_i).plus(cross(k_r, e_r)));
                let m = cross(-n, e_i.plus(e_r));
                // p̂·(ηJ − (ηJ·ŝ)ŝ + M × ŝ) = p̂·ηJ + M·(ŝ × p̂), as p̂ ⊥ ŝ.
                let radiated = eta_j.dot(beam.p) + m.dot(beam.s.cross(beam.p));
                let foot = footprint(tube.a, tube.b, n, k_in, beam.k * (beam.s - k_in));
                let phase = beam.k * (beam.s.dot(q - self.reference_m) - path);
                out.by_order[bounce.min(3)] += radiated * foot * Complex64::from_polar(1.0, phase);
            }
            if e_r.norm() == 0.0 {
                break;
            }
            let mirror = |v: DVec3| v - n * (2.0 * v.dot(n));
            tube = Tube {
                origin: q,
                direction: k_r,
                a: mirror(tube.a),
                b: mirror(tube.b),
                field: e_r,
                path_m: path,
            };
        }
    }

    /// A distance from `q` that leaves the object's bounding box.
    fn observer_reach(&self, q: DVec3) -> f64 {
        let (lo, hi) = self.mesh.bounds().unwrap_or((q, q));
        let far = (q - lo).abs().max((q - hi).abs());
        far.length() + 1.0
    }
}

/// The complex vector `a × E` for a real `a`.
fn cross(a: DVec3, e: FieldVector) -> FieldVector {
    FieldVector {
        re: a.cross(e.re),
        im: a.cross(e.im),
    }
}

/// `∫ e^{j w·(r − q)} dA` over the parallelogram footprint, on the plane
/// of normal `n`, of a tube with cross-section edges `a`, `b` travelling
/// along `k` (centred on `q`).
fn footprint(a: DVec3, b: DVec3, n: DVec3, k: DVec3, w: DVec3) -> f64 {
    let nk = n.dot(k);
    let a_f = a - k * (n.dot(a) / nk);
    let b_f = b - k * (n.dot(b) / nk);
    a_f.cross(b_f).length() * sinc(0.5 * w.dot(a_f)) * sinc(0.5 * w.dot(b_f))
}

/// `sin x / x`, with the series `1 − x²/6` below |x| = 10⁻⁴.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// The tube grid of one incidence.
struct Grid {
    origin: DVec3,
    e1: DVec3,
    e2: DVec3,
    du: f64,
    dv: f64,
    nu: usize,
    nv: usize,
    size_m: f64,
}

/// The receive side and the wavenumber of one evaluation.
struct Beam {
    k: f64,
    s: DVec3,
    p: DVec3,
    frequency_hz: f64,
}

/// One ray tube: its centre ray, cross-section edges, field and optical
/// path from the reference wavefront.
struct Tube {
    origin: DVec3,
    direction: DVec3,
    a: DVec3,
    b: DVec3,
    field: FieldVector,
    path_m: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_footprint_integral_matches_a_midpoint_quadrature() {
        // An oblique tube on a tilted face, a phase gradient of a few
        // radians across the footprint.
        let n = DVec3::new(0.2, -0.3, 0.9).normalize();
        let k = DVec3::new(0.3, 0.4, -0.8).normalize();
        let a = k.any_orthonormal_vector() * 2e-3;
        let b = k.cross(a.normalize()) * 1.5e-3;
        let w = DVec3::new(1500.0, -900.0, 400.0);
        let exact = footprint(a, b, n, k, w);
        let nk = n.dot(k);
        let a_f = a - k * (n.dot(a) / nk);
        let b_f = b - k * (n.dot(b) / nk);
        let cell = a_f.cross(b_f).length();
        let m = 400;
        let mut sum = Complex64::new(0.0, 0.0);
        for i in 0..m {
            for j in 0..m {
                let (x, y) = (
                    (i as f64 + 0.5) / m as f64 - 0.5,
                    (j as f64 + 0.5) / m as f64 - 0.5,
                );
                let r = a_f * x + b_f * y;
                assert!(r.dot(n).abs() < 1e-15);
                sum += Complex64::from_polar(1.0, w.dot(r));
            }
        }
        let quadrature = sum * (cell / (m * m) as f64);
        // The footprint is centred on the hit: the integral is real.
        assert!(quadrature.im.abs() < 1e-9 * cell, "{quadrature}");
        assert!(
            (quadrature.re - exact).abs() < 1e-5 * cell,
            "{quadrature} {exact}"
        );
        assert!(exact < 0.9 * cell);
        assert_eq!(sinc(0.0), 1.0);
        assert!((sinc(PI)).abs() < 1e-16);
    }
}
