//! The image method for planar faces: every specular path from a source to
//! a destination through up to `K` reflections, found by mirroring the
//! source through the face planes.
//!
//! # Faces
//! Coplanar triangles with the same material slot and the same normal form
//! one [`PlanarFace`]: a wall made of two triangles is one reflector, and a
//! path through their shared edge is found once. A face reflects on the
//! side its normal points to (the mesh's winding); its back only occludes.
//!
//! # Paths
//! For a face sequence `f₁…f_k` (no face twice in a row) the source `S₀`
//! is mirrored into `S_i = R_{f_i}(S_{i−1})`; the path exists when every
//! `S_{i−1}` lies on the reflecting side of `f_i` (necessary, the image
//! tree is pruned with it), the reflection points found backwards from the
//! destination (`P_k` on the segment from the destination to `S_k`,
//! `P_{i−1}` on the segment from `P_i` to `S_{i−1}`) lie inside their faces,
//! every segment leaves and reaches the reflecting side of the faces it
//! touches, and no segment is occluded ([`RayCaster::occluded`]). The path's
//! length is the unfolded distance `|I(S₀) − D|`, `I = R_{f_k}∘…∘R_{f₁}`
//! the composed reflection ([`Isometry`]).
//!
//! A path may run through an edge where two non-parallel faces meet: with
//! the transmitter and receiver at one point, every dihedral return does
//! (the image through two perpendicular walls is the point's reflection
//! about their edge line) and every trihedral one runs through the corner.
//! Consecutive reflection points then coincide; the path is the limit of
//! the paths of nearby antenna positions and is kept, once: sequences of
//! the same order with the same image and the same composed reflection
//! (perpendicular mirrors commute) are one path, with the first sequence's
//! Fresnel factors. Only a concave edge (each face on the other's
//! reflecting side) has such paths: at a reflex edge (a room's re-entrant
//! corner) the double-bounce image lies on the line through the edge, but
//! no nearby antenna position has a path through both faces, so none is
//! kept. Edge diffraction itself is not modelled.
//!
//! The direct coupling (`k = 0`)
//! between the radar's own transmitter and receiver is not a path of
//! [`trace`] (antenna leakage is outside the propagation model); a point
//! scatterer's legs include it. Point scatterers do not occlude.

use beatsim::Orientation;
use beatsim::target::PointTarget;
use glam::DVec3;
use num_complex::Complex64;

use crate::error::Error;
use crate::material::{Fresnel, Material};
use crate::polarization::{BounceSurface, FieldVector, track, transverse};
use crate::ray::RayCaster;
use crate::scene::Scene;

mod faces;
mod search;

pub use faces::{Isometry, PlanarFace, planar_faces};
pub use search::Reflectors;
pub(crate) use search::same_edge_path;

/// Highest reflection order [`ImageOptions::max_order`] may ask for.
pub const MAX_ORDER: usize = 16;

/// Tuning of the image method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageOptions {
    /// Largest number of face reflections `K` per path (1..=[`MAX_ORDER`];
    /// for a scatterer path, on both legs together).
    pub max_order: usize,
    /// Geometric tolerance, m (> 0): triangles within it of a plane are
    /// coplanar, a reflection point within it of a face's edge is inside,
    /// points within it of a plane are not on its reflecting side, and
    /// segment ends are excluded by it from occlusion.
    pub epsilon_m: f64,
    /// Largest number of (image, face) candidates one search may examine
    /// before it refuses ([`Error::TooLarge`]): the image tree grows as
    /// `F·(F − 1)^(K−1)` for `F` faces, this bounds the work before it is
    /// done.
    pub max_candidates: usize,
}

impl Default for ImageOptions {
    fn default() -> Self {
        ImageOptions {
            max_order: 4,
            epsilon_m: 1e-7,
            max_candidates: 10_000_000,
        }
    }
}

impl ImageOptions {
    /// Checks the fields.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for an order outside `1..=MAX_ORDER`,
    /// [`Error::NotFinite`] or [`Error::OutOfRange`] for a non-positive
    /// tolerance.
    pub fn validate(&self) -> Result<(), Error> {
        if !(1..=MAX_ORDER).contains(&self.max_order) {
            return Err(Error::OutOfRange {
                what: "image method max_order",
                allowed: "in 1..=16",
            });
        }
        if !self.epsilon_m.is_finite() {
            return Err(Error::NotFinite {
                what: "image method epsilon_m",
            });
        }
        if self.epsilon_m <= 0.0 {
            return Err(Error::OutOfRange {
                what: "image method epsilon_m",
                allowed: "positive",
            });
        }
        Ok(())
    }
}

/// One specular reflection of a traced path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounce {
    /// Index of the face in [`Traced::faces`].
    pub face: usize,
    /// Reflection point, scene frame, m.
    pub point_m: DVec3,
    /// Unit normal of the face (reflecting side).
    pub normal: DVec3,
    /// Incidence angle from the normal, rad (in `[0, π/2)`).
    pub incidence_rad: f64,
    /// The face's material.
    pub material: Material,
    /// Its Fresnel coefficients at the incidence and the carrier (without
    /// the specular factor `√(1 − roughness)`).
    pub fresnel: Fresnel,
    /// Velocity of the face's material point at the reflection point,
    /// scene frame, m/s (zero for a static face).
    pub velocity_mps: DVec3,
    /// Acceleration of that material point, m/s².
    pub acceleration_mps2: DVec3,
}

/// The geometry of a specular path between two points: a leg.
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// Where it starts, scene frame, m.
    pub start_m: DVec3,
    /// Where it ends, scene frame, m.
    pub end_m: DVec3,
    /// The reflections in order (empty for the direct leg).
    pub bounces: Vec<Bounce>,
    /// Unfolded length `|I(start) − end|`, m (the sum of the segments).
    pub length_m: f64,
    /// The composed reflection `I` (the start's image is `I(start)`).
    pub reflection: Isometry,
}

impl Leg {
    /// Number of reflections.
    pub fn order(&self) -> usize {
        self.bounces.len()
    }

    /// The face sequence.
    pub fn faces(&self) -> Vec<usize> {
        self.bounces.iter().map(|b| b.face).collect()
    }

    /// The start, the reflection points and the end, in order.
    pub fn points_m(&self) -> Vec<DVec3> {
        let mut p = Vec::with_capacity(self.bounces.len() + 2);
        p.push(self.start_m);
        p.extend(self.bounces.iter().map(|b| b.point_m));
        p.push(self.end_m);
        p
    }

    /// Unit direction of the first segment (from the start), scene frame.
    pub fn first_direction(&self) -> Option<DVec3> {
        let to = self.bounces.first().map_or(self.end_m, |b| b.point_m);
        (to - self.start_m).try_normalize()
    }

    /// Unit direction of the last segment (towards the end), scene frame.
    pub fn last_direction(&self) -> Option<DVec3> {
        let from = self.bounces.last().map_or(self.start_m, |b| b.point_m);
        (self.end_m - from).try_normalize()
    }

    /// The bounces as the polarization tracker takes them.
    pub fn surfaces(&self) -> Vec<BounceSurface> {
        self.bounces
            .iter()
            .map(|b| BounceSurface {
                point_m: b.point_m,
                normal: b.normal,
                material: b.material,
            })
            .collect()
    }

    /// The same leg walked backwards (end to start): the reflection points
    /// reversed, the composed reflection inverted.
    pub fn reversed(&self) -> Leg {
        Leg {
            start_m: self.end_m,
            end_m: self.start_m,
            bounces: self.bounces.iter().rev().copied().collect(),
            length_m: self.length_m,
            reflection: self.reflection.inverse(),
        }
    }
}

/// A specular path from the reference transmitter to the reference
/// receiver.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecularPath {
    /// The geometry, from Tx 0 to Rx 0.
    pub leg: Leg,
    /// Departure direction, unit, radar frame (towards the first bounce).
    pub departure: DVec3,
    /// Arrival direction, unit, radar frame (from Rx 0 towards the last
    /// bounce).
    pub arrival: DVec3,
    /// Polarization product at the carrier: the Tx polarization projected
    /// perpendicular to the departure direction, carried through every
    /// bounce (`Γ_TE`, `Γ_TM`, `√(1 − roughness)`), projected on the Rx
    /// polarization (dimensionless, `|Π| ≤ 1`).
    pub polarization: Complex64,
}

/// A path through a point scatterer: Tx 0 → `k₁` faces → scatterer → `k₂`
/// faces → Rx 0.
#[derive(Clone, Debug, PartialEq)]
pub struct ScatterPath {
    /// Index of the scatterer in [`Scene::scatterers`].
    pub scatterer: usize,
    /// Tx 0 to the scatterer.
    pub departure_leg: Leg,
    /// The scatterer to Rx 0.
    pub arrival_leg: Leg,
    /// Departure direction at Tx 0, unit, radar frame.
    pub departure: DVec3,
    /// Arrival direction at Rx 0 (towards the last interaction), unit,
    /// radar frame.
    pub arrival: DVec3,
    /// The departure leg's co-polar factor at the carrier (1 for a direct
    /// leg): the unit Tx field leaving Tx 0, carried through the leg's
    /// bounces, projected on the Tx polarization made transverse to the
    /// wave arriving at the scatterer (the scatterer's RCS is co-polar
    /// with the antenna that sees it, as [`PointTarget::path`] assumes).
    pub departure_polarization: Complex64,
    /// The arrival leg's co-polar factor, the same from the Rx side (by
    /// reciprocity: Rx 0 transmitting back to the scatterer).
    pub arrival_polarization: Complex64,
}

impl ScatterPath {
    /// Total number of face reflections `k₁ + k₂`.
    pub fn order(&self) -> usize {
        self.departure_leg.order() + self.arrival_leg.order()
    }

    /// Unfolded length of both legs, m.
    pub fn length_m(&self) -> f64 {
        self.departure_leg.length_m + self.arrival_leg.length_m
    }

    /// The scatterer's neighbours on the path, scene frame, m: the last
    /// interaction before it (the departure leg's last reflection point,
    /// or Tx 0) and the first after it (the arrival leg's first, or Rx 0).
    pub fn neighbours_m(&self) -> (DVec3, DVec3) {
        let before = self
            .departure_leg
            .bounces
            .last()
            .map_or(self.departure_leg.start_m, |b| b.point_m);
        let after = self
            .arrival_leg
            .bounces
            .first()
            .map_or(self.arrival_leg.end_m, |b| b.point_m);
        (before, after)
    }
}

/// Everything the image method found in a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Traced {
    /// The planar faces the bounces refer to.
    pub faces: Vec<PlanarFace>,
    /// Specular paths Tx 0 → faces → Rx 0, orders 1..=K.
    pub specular: Vec<SpecularPath>,
    /// Paths through point scatterers, `k₁ + k₂ ≤ K`.
    pub scattered: Vec<ScatterPath>,
}

/// Every specular path Tx 0 → faces → Rx 0 (orders 1..=K) and every path
/// through the scene's point scatterers (`k₁ + k₂ ≤ K`), with `caster` for
/// visibility (built over the scene's mesh).
///
/// # Errors
/// As [`ImageOptions::validate`] and [`Reflectors::legs`].
pub fn trace(
    scene: &Scene,
    caster: &dyn RayCaster,
    options: &ImageOptions,
) -> Result<Traced, Error> {
    options.validate()?;
    let radar = scene.radar();
    let faces = planar_faces(scene, options.epsilon_m);
    let mesh = scene.mesh();
    let frequency = radar.carrier_hz();
    let (tx0, rx0) = radar.reference_elements_m()?;
    let o = radar.platform.orientation;
    let p_tx = o.to_parent(radar.tx_polarization);
    let p_rx = o.to_parent(radar.rx_polarization);
    let reflectors = Reflectors {
        faces: &faces,
        mesh,
        caster,
        options: *options,
        frequency_hz: frequency,
    };
    let legs = reflectors.legs(tx0, rx0, 1)?;
    let specular = legs
        .into_iter()
        .filter_map(|leg| specular_path(leg, p_tx, p_rx, &o, frequency))
        .collect();
    let mut scattered = Vec::new();
    for (index, s) in scene.scatterers().iter().enumerate() {
        let ends = Ends {
            tx0,
            rx0,
            p_tx,
            p_rx,
            orientation: o,
        };
        scattered.extend(scatter_paths(&reflectors, index, s, &ends)?);
    }
    Ok(Traced {
        faces,
        specular,
        scattered,
    })
}

/// The [`SpecularPath`] of a Tx 0 → Rx 0 leg: directions in the radar
/// frame of `orientation`, polarization product of the scene-frame
/// polarizations `p_tx`, `p_rx` at `frequency_hz`. `None` for a leg with
/// coincident consecutive points at either end.
pub(crate) fn specular_path(
    leg: Leg,
    p_tx: DVec3,
    p_rx: DVec3,
    orientation: &Orientation,
    frequency_hz: f64,
) -> Option<SpecularPath> {
    let (dep, arr) = (leg.first_direction()?, leg.reversed().first_direction()?);
    let polarization = specular_polarization(&leg, p_tx, p_rx, frequency_hz)?;
    Some(SpecularPath {
        departure: orientation.to_body(dep),
        arrival: orientation.to_body(arr),
        leg,
        polarization,
    })
}

/// The polarization product of a Tx → Rx leg at `frequency_hz` (scene-frame
/// polarizations): `p_rx · E_k`, `E₀ = p_tx` transverse to the departure.
/// `None` for a leg with coincident consecutive points.
pub fn specular_polarization(
    leg: &Leg,
    p_tx: DVec3,
    p_rx: DVec3,
    frequency_hz: f64,
) -> Option<Complex64> {
    let k0 = leg.first_direction()?;
    let start = FieldVector::real(transverse(p_tx, k0));
    let (e, _) = track(leg.start_m, &leg.surfaces(), leg.end_m, start, frequency_hz)?;
    Some(e.dot(p_rx))
}

/// The co-polar factor of an antenna-to-scatterer leg (see
/// [`ScatterPath::departure_polarization`]): `leg` from the antenna to the
/// scatterer, `p` the antenna's polarization in the scene frame. Zero when
/// `p` is along the leg's first or last segment.
pub fn leg_polarization(leg: &Leg, p: DVec3, frequency_hz: f64) -> Option<Complex64> {
    let k0 = leg.first_direction()?;
    let Some(e0) = transverse(p, k0).try_normalize() else {
        return Some(Complex64::new(0.0, 0.0));
    };
    let (e, k_last) = track(
        leg.start_m,
        &leg.surfaces(),
        leg.end_m,
        FieldVector::real(e0),
        frequency_hz,
    )?;
    Some(
        transverse(p, k_last)
            .try_normalize()
            .map_or(Complex64::new(0.0, 0.0), |r| e.dot(r)),
    )
}

/// The radar's reference elements (scene frame) and polarizations (scene
/// frame) and its orientation.
struct Ends {
    tx0: DVec3,
    rx0: DVec3,
    p_tx: DVec3,
    p_rx: DVec3,
    orientation: Orientation,
}

/// The paths through scatterer `index`.
fn scatter_paths(
    reflectors: &Reflectors<'_>,
    index: usize,
    scatterer: &PointTarget,
    ends: &Ends,
) -> Result<Vec<ScatterPath>, Error> {
    let s = scatterer.position_m;
    let to_scatterer = reflectors.legs(ends.tx0, s, 0)?;
    let from_scatterer = reflectors.legs(s, ends.rx0, 0)?;
    let (p_tx, p_rx, orientation) = (ends.p_tx, ends.p_rx, &ends.orientation);
    let (options, frequency_hz) = (&reflectors.options, reflectors.frequency_hz);
    let mut out = Vec::new();
    for dep in &to_scatterer {
        let Some(dep_dir) = dep.first_direction() else {
            continue;
        };
        let Some(pol_dep) = leg_polarization(dep, p_tx, frequency_hz) else {
            continue;
        };
        for arr in &from_scatterer {
            if dep.order() + arr.order() > options.max_order {
                continue;
            }
            let back = arr.reversed();
            let (Some(arr_dir), Some(pol_arr)) = (
                back.first_direction(),
                leg_polarization(&back, p_rx, frequency_hz),
            ) else {
                continue;
            };
            out.push(ScatterPath {
                scatterer: index,
                departure_leg: dep.clone(),
                arrival_leg: arr.clone(),
                departure: orientation.to_body(dep_dir),
                arrival: orientation.to_body(arr_dir),
                departure_polarization: pol_dep,
                arrival_polarization: pol_arr,
            });
        }
    }
    Ok(out)
}
