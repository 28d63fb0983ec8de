//! The depth-first walk of the image tree and the validation of each face
//! sequence's path (see the [module docs](super)).

use glam::{DMat3, DVec3};

use super::faces::{Isometry, PlanarFace};
use super::{Bounce, ImageOptions, Leg};
use crate::error::Error;
use crate::mesh::Mesh;
use crate::ray::RayCaster;

/// The reflectors of a scene with what searching them needs: the planar
/// faces of a mesh, a caster over the same mesh, the options and the
/// carrier (for the recorded Fresnel coefficients).
#[derive(Clone, Copy)]
pub struct Reflectors<'a> {
    /// The planar faces ([`planar_faces`](super::planar_faces)).
    pub faces: &'a [PlanarFace],
    /// The mesh the faces' triangles index.
    pub mesh: &'a Mesh,
    /// Visibility queries over the mesh.
    pub caster: &'a dyn RayCaster,
    /// Order, tolerance and size limit.
    pub options: ImageOptions,
    /// Carrier of the recorded Fresnel coefficients, Hz.
    pub frequency_hz: f64,
}

impl Reflectors<'_> {
    /// Every specular leg from `start_m` to `end_m` with
    /// `min_order..=options.max_order` reflections, visible through the
    /// caster.
    ///
    /// # Errors
    /// As [`ImageOptions::validate`], [`Error::NotFinite`] for non-finite
    /// ends, [`Error::TooLarge`] when the search passes
    /// `options.max_candidates`.
    pub fn legs(&self, start_m: DVec3, end_m: DVec3, min_order: usize) -> Result<Vec<Leg>, Error> {
        self.options.validate()?;
        if !start_m.is_finite() || !end_m.is_finite() {
            return Err(Error::NotFinite {
                what: "specular leg end point",
            });
        }
        let mut search = Search {
            faces: self.faces,
            mesh: self.mesh,
            caster: self.caster,
            end_m,
            options: &self.options,
            frequency_hz: self.frequency_hz,
            min_order,
            images: vec![start_m],
            reflections: vec![Isometry::IDENTITY],
            sequence: Vec::new(),
            examined: 0,
            legs: Vec::new(),
        };
        if min_order == 0 {
            search.try_sequence();
        }
        search.extend()?;
        Ok(search.legs)
    }

    /// The leg from `start_m` to `end_m` through exactly the faces
    /// `sequence` (indices into [`Reflectors::faces`]), built and checked
    /// as the search checks each candidate: every image on the reflecting
    /// side of its next face, the reflection points inside their faces,
    /// both neighbours of each on its reflecting side, every segment
    /// visible. `None` when the sequence has no such leg, names a face
    /// that does not exist or repeats a face twice in a row; an empty
    /// sequence is the direct leg.
    pub(crate) fn leg_through(
        &self,
        start_m: DVec3,
        end_m: DVec3,
        sequence: &[usize],
    ) -> Option<Leg> {
        let eps = self.options.epsilon_m;
        let mut images = vec![start_m];
        let mut reflections = vec![Isometry::IDENTITY];
        for (i, &f) in sequence.iter().enumerate() {
            let face = self.faces.get(f)?;
            if i > 0 && sequence[i - 1] == f {
                return None;
            }
            let source = images[i];
            if face.signed_distance_m(source) <= eps {
                return None;
            }
            let mirror = face.mirror();
            images.push(mirror.point(source));
            reflections.push(mirror.after(&reflections[i]));
        }
        let mut search = Search {
            faces: self.faces,
            mesh: self.mesh,
            caster: self.caster,
            end_m,
            options: &self.options,
            frequency_hz: self.frequency_hz,
            min_order: sequence.len(),
            images,
            reflections,
            sequence: sequence.to_vec(),
            examined: 0,
            legs: Vec::new(),
        };
        search.try_sequence();
        search.legs.pop()
    }
}

/// True when two legs of one order from one start are the same path
/// through an edge: the same image of the start (within `epsilon_m`) and
/// the same composed reflection (mirrors in perpendicular planes commute,
/// so the sequences `…a b…` and `…b a…` through the edge where faces `a`
/// and `b` meet give one path).
pub(crate) fn same_edge_path(a: &Leg, b: &Leg, epsilon_m: f64) -> bool {
    a.order() == b.order()
        && a.order() > 1
        && (a.reflection.point(a.start_m) - b.reflection.point(b.start_m)).length() <= epsilon_m
        && (a.reflection.linear - b.reflection.linear).abs_diff_eq(DMat3::ZERO, 1e-9)
}

/// The depth-first walk of the image tree.
struct Search<'a> {
    faces: &'a [PlanarFace],
    mesh: &'a Mesh,
    caster: &'a dyn RayCaster,
    end_m: DVec3,
    options: &'a ImageOptions,
    frequency_hz: f64,
    min_order: usize,
    /// `images[i]`: the start after the first `i` reflections.
    images: Vec<DVec3>,
    /// `reflections[i]`: the composition of the first `i` mirrors.
    reflections: Vec<Isometry>,
    sequence: Vec<usize>,
    examined: usize,
    legs: Vec<Leg>,
}

impl Search<'_> {
    fn extend(&mut self) -> Result<(), Error> {
        if self.sequence.len() >= self.options.max_order {
            return Ok(());
        }
        let eps = self.options.epsilon_m;
        for (f, face) in self.faces.iter().enumerate() {
            self.examined += 1;
            if self.examined > self.options.max_candidates {
                return Err(Error::TooLarge {
                    what: "image method candidates",
                    limit: self.options.max_candidates,
                });
            }
            if self.sequence.last() == Some(&f) {
                continue;
            }
            let source = *self.images.last().unwrap_or(&DVec3::ZERO);
            if face.signed_distance_m(source) <= eps {
                continue;
            }
            let mirror = face.mirror();
            let composed = mirror.after(self.reflections.last().unwrap_or(&Isometry::IDENTITY));
            self.images.push(mirror.point(source));
            self.reflections.push(composed);
            self.sequence.push(f);
            if self.sequence.len() >= self.min_order {
                self.try_sequence();
            }
            let deeper = self.extend();
            self.sequence.pop();
            self.reflections.pop();
            self.images.pop();
            deeper?;
        }
        Ok(())
    }

    /// Builds, validates and records the leg of the current face sequence.
    fn try_sequence(&mut self) {
        let eps = self.options.epsilon_m;
        let k = self.sequence.len();
        let start = self.images[0];
        let mut points = vec![DVec3::ZERO; k];
        let mut target = self.end_m;
        for i in (0..k).rev() {
            let face = &self.faces[self.sequence[i]];
            let image = self.images[i + 1];
            let (dt, di) = (
                face.signed_distance_m(target),
                face.signed_distance_m(image),
            );
            if di >= -eps {
                return;
            }
            let p = if dt > eps {
                target + (image - target) * (dt / (dt - di))
            } else if dt >= -eps
                && i + 1 < k
                && !self.parallel(i, i + 1)
                && self.concave(self.sequence[i], self.sequence[i + 1])
            {
                // The next reflection point lies on this face's plane too:
                // the path runs through the edge where the two faces meet
                // (a monostatic dihedral's return) and both points coincide.
                // Only a concave edge (each face on the other's reflecting
                // side) has such returns: at a reflex edge the path is no
                // limit of paths of nearby antenna positions.
                target
            } else {
                return;
            };
            if !face.contains(self.mesh, p, eps) {
                return;
            }
            points[i] = p;
            target = p;
        }
        // Both neighbours of every reflection point on the reflecting side
        // (a neighbour coinciding with the point, on an edge, excepted).
        for i in 0..k {
            let face = &self.faces[self.sequence[i]];
            let prev = if i == 0 { start } else { points[i - 1] };
            let next = if i + 1 == k {
                self.end_m
            } else {
                points[i + 1]
            };
            for neighbour in [prev, next] {
                let coincident = (neighbour - points[i]).length() <= eps;
                if !coincident && face.signed_distance_m(neighbour) <= eps {
                    return;
                }
            }
        }
        // Visibility of every segment; only segments between two bounces
        // may have zero length (through an edge).
        let mut from = start;
        for (j, &p) in points
            .iter()
            .chain(std::iter::once(&self.end_m))
            .enumerate()
        {
            let zero = (p - from).length() <= eps;
            let inner = j > 0 && j < k;
            if zero && !inner {
                return;
            }
            if !zero && self.caster.occluded(from, p, eps) {
                return;
            }
            from = p;
        }
        let first = points.first().copied().unwrap_or(self.end_m);
        let Some(mut direction) = (first - start).try_normalize() else {
            return;
        };
        let mut bounces = Vec::with_capacity(k);
        for (i, &p) in points.iter().enumerate() {
            let face = &self.faces[self.sequence[i]];
            let cos = (-direction.dot(face.normal)).clamp(0.0, 1.0);
            bounces.push(Bounce {
                face: self.sequence[i],
                point_m: p,
                normal: face.normal,
                incidence_rad: cos.acos(),
                material: face.material,
                fresnel: face.material.fresnel(cos, self.frequency_hz),
                velocity_mps: face.motion.velocity_at(p),
                acceleration_mps2: face.motion.acceleration_at(p),
            });
            direction = reflected(direction, face.normal);
        }
        let image = self.images[k];
        let reflection = self.reflections[k];
        // A path through an edge is found once per order of the faces
        // meeting there; mirrors in perpendicular planes commute, so those
        // sequences share the image and the reflection: keep the first.
        let leg = Leg {
            start_m: start,
            end_m: self.end_m,
            bounces,
            length_m: (image - self.end_m).length(),
            reflection,
        };
        if self.legs.iter().any(|l| same_edge_path(l, &leg, eps)) {
            return;
        }
        self.legs.push(leg);
    }

    /// True when faces `sequence[i]` and `sequence[j]` are (anti)parallel.
    /// True when faces `a` and `b` form a concave dihedral: each lies on
    /// the reflecting side of the other (judged at the centroid of its
    /// first triangle).
    fn concave(&self, a: usize, b: usize) -> bool {
        let centroid = |f: usize| {
            self.faces[f]
                .triangles
                .first()
                .and_then(|&t| self.mesh.triangle(t as usize))
                .map(|t| t.centroid())
        };
        let eps = self.options.epsilon_m;
        match (centroid(a), centroid(b)) {
            (Some(ca), Some(cb)) => {
                self.faces[a].signed_distance_m(cb) > eps
                    && self.faces[b].signed_distance_m(ca) > eps
            }
            _ => false,
        }
    }

    fn parallel(&self, i: usize, j: usize) -> bool {
        let (a, b) = (
            self.faces[self.sequence[i]].normal,
            self.faces[self.sequence[j]].normal,
        );
        a.dot(b).abs() >= 1.0 - 1e-12
    }
}

/// The direction `k − 2(k·n̂)n̂` after a specular reflection.
pub(crate) fn reflected(k: DVec3, normal: DVec3) -> DVec3 {
    k - normal * (2.0 * k.dot(normal))
}
