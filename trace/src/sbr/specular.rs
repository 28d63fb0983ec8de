//! Specular paths by shooting and bouncing rays, each refined exactly by
//! the image construction of its face sequence.

use std::collections::{BTreeMap, BTreeSet};

use glam::DVec3;

use super::lattice::fibonacci_direction;
use super::options::SbrOptions;
use crate::error::Error;
use crate::image::{
    ImageOptions, Leg, MAX_ORDER, PlanarFace, Reflectors, Traced, planar_faces, same_edge_path,
    specular_path,
};
use crate::ray::{Ray, RayCaster};
use crate::scene::Scene;

/// What one trace did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SbrCounts {
    /// Lattice points over the whole sphere (the density rule's `N`).
    pub lattice_points: usize,
    /// Rays launched (the lattice points inside the launch cone).
    pub rays_launched: usize,
    /// Ray segments that passed through the receiver's reception sphere.
    pub receptions: usize,
    /// Distinct face sequences among the receptions.
    pub unique_sequences: usize,
    /// Face sequences the exact image construction rejected (reflection
    /// point outside a face, wrong side, occluded).
    pub rejected_by_refinement: usize,
    /// Face sequences tried because a refined path runs through an edge
    /// (the same path with the faces meeting there in the other order).
    pub edge_reorderings: usize,
}

/// The specular legs a trace found, with its counts.
#[derive(Clone, Debug, PartialEq)]
pub struct SbrLegs {
    /// The legs, each geometric path once, in the image method's order
    /// (face sequences in lexicographic order).
    pub legs: Vec<Leg>,
    /// What the trace did.
    pub counts: SbrCounts,
}

/// Everything [`trace_specular`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct SbrTraced {
    /// The paths as the image method reports them (no scatterer paths:
    /// [`Traced::scattered`] is empty), ready for
    /// [`to_paths`](crate::to_paths).
    pub traced: Traced,
    /// What the trace did.
    pub counts: SbrCounts,
}

/// Every specular path Tx 0 → faces → Rx 0 with 1..=`max_bounces`
/// reflections that the rays of `options` catch, refined exactly: the same
/// [`SpecularPath`](crate::SpecularPath)s the image method gives for those
/// face sequences. `caster` is built over the scene's mesh (a
/// [`Bvh`](crate::Bvh)).
///
/// # Errors
/// As [`SbrOptions::lattice`], [`Error::OutOfRange`] for a radar without a
/// transmitter or receiver.
pub fn trace_specular(
    scene: &Scene,
    caster: &dyn RayCaster,
    options: &SbrOptions,
) -> Result<SbrTraced, Error> {
    let radar = scene.radar();
    let (tx0, rx0) = radar.reference_elements_m()?;
    let faces = planar_faces(scene, options.epsilon_m);
    let found = legs_between(scene, &faces, caster, tx0, rx0, options)?;
    let o = radar.platform.orientation;
    let (p_tx, p_rx) = (
        o.to_parent(radar.tx_polarization),
        o.to_parent(radar.rx_polarization),
    );
    let frequency = radar.carrier_hz();
    let specular = found
        .legs
        .into_iter()
        .filter_map(|leg| specular_path(leg, p_tx, p_rx, &o, frequency))
        .collect();
    Ok(SbrTraced {
        traced: Traced {
            faces,
            specular,
            scattered: Vec::new(),
        },
        counts: found.counts,
    })
}

/// Every specular leg from `start_m` to `end_m` (1..=`max_bounces`
/// reflections) that rays launched from `start_m` catch in the reception
/// sphere around `end_m`, refined exactly through the scene's planar faces
/// ([`planar_faces`] with `options.epsilon_m`).
///
/// # Errors
/// As [`SbrOptions::lattice`]; [`Error::NotFinite`] for non-finite ends.
pub fn specular_legs(
    scene: &Scene,
    caster: &dyn RayCaster,
    start_m: DVec3,
    end_m: DVec3,
    options: &SbrOptions,
) -> Result<SbrLegs, Error> {
    let faces = planar_faces(scene, options.epsilon_m);
    legs_between(scene, &faces, caster, start_m, end_m, options)
}

fn legs_between(
    scene: &Scene,
    faces: &[PlanarFace],
    caster: &dyn RayCaster,
    start_m: DVec3,
    end_m: DVec3,
    options: &SbrOptions,
) -> Result<SbrLegs, Error> {
    let (n, spacing) = options.lattice()?;
    if !start_m.is_finite() || !end_m.is_finite() {
        return Err(Error::NotFinite {
            what: "SBR end point",
        });
    }
    let mut triangle_face = vec![usize::MAX; scene.mesh().len()];
    for (f, face) in faces.iter().enumerate() {
        for &t in &face.triangles {
            triangle_face[t as usize] = f;
        }
    }
    let cone = options.launch_cone.map(|c| c.validate()).transpose()?;
    let shooter = Shooter {
        faces,
        triangle_face: &triangle_face,
        caster,
        end_m,
        spacing,
        options,
    };
    let mut counts = SbrCounts {
        lattice_points: n,
        ..SbrCounts::default()
    };
    let mut sequences = BTreeSet::new();
    let mut path = Vec::with_capacity(options.max_bounces);
    for i in 0..n {
        let direction = fibonacci_direction(i, n);
        if cone.is_some_and(|(axis, cos)| axis.dot(direction) < cos) {
            continue;
        }
        counts.rays_launched += 1;
        counts.receptions += shooter.shoot(start_m, direction, &mut path, &mut sequences);
    }
    counts.unique_sequences = sequences.len();
    let reflectors = Reflectors {
        faces,
        mesh: scene.mesh(),
        caster,
        options: ImageOptions {
            max_order: MAX_ORDER,
            epsilon_m: options.epsilon_m,
            max_candidates: usize::MAX,
        },
        frequency_hz: scene.radar().carrier_hz(),
    };
    let mut refined: BTreeMap<Vec<usize>, Leg> = BTreeMap::new();
    let mut tried: BTreeSet<Vec<usize>> = BTreeSet::new();
    for sequence in &sequences {
        let mut queue = vec![sequence.clone()];
        while let Some(seq) = queue.pop() {
            if !tried.insert(seq.clone()) {
                continue;
            }
            let Some(leg) = reflectors.leg_through(start_m, end_m, &seq) else {
                continue;
            };
            // Through an edge the faces meeting there may be walked in
            // either order: try the swapped sequence too.
            let points = leg.points_m();
            for j in 1..seq.len() {
                if (points[j] - points[j + 1]).length() <= options.epsilon_m {
                    let mut swapped = seq.clone();
                    swapped.swap(j - 1, j);
                    if !tried.contains(&swapped) {
                        counts.edge_reorderings += 1;
                        queue.push(swapped);
                    }
                }
            }
            refined.insert(seq, leg);
        }
    }
    counts.rejected_by_refinement = sequences
        .iter()
        .filter(|s| !refined.contains_key(*s))
        .count();
    let mut legs: Vec<Leg> = Vec::with_capacity(refined.len());
    for leg in refined.into_values() {
        if !legs
            .iter()
            .any(|l| same_edge_path(l, &leg, options.epsilon_m))
        {
            legs.push(leg);
        }
    }
    Ok(SbrLegs { legs, counts })
}

/// What following one ray needs.
struct Shooter<'a> {
    faces: &'a [PlanarFace],
    /// Planar face of each triangle (`usize::MAX` for degenerate ones).
    triangle_face: &'a [usize],
    caster: &'a dyn RayCaster,
    end_m: DVec3,
    /// The lattice spacing `δ`, rad.
    spacing: f64,
    options: &'a SbrOptions,
}

impl Shooter<'_> {
    /// Follows the ray from `origin` along the unit `direction` through up
    /// to `max_bounces` specular reflections or `max_length_m`, records the
    /// face sequence of every segment after the first that passes through
    /// the reception sphere (radius `ℓ·δ + ε` at unfolded length `ℓ`) and
    /// returns how many did. A ray stops on the back of a face.
    fn shoot(
        &self,
        origin: DVec3,
        direction: DVec3,
        path: &mut Vec<usize>,
        sequences: &mut BTreeSet<Vec<usize>>,
    ) -> usize {
        let eps = self.options.epsilon_m;
        let (mut origin, mut direction) = (origin, direction);
        let mut travelled = 0.0;
        let mut receptions = 0;
        path.clear();
        loop {
            let remaining = self.options.max_length_m - travelled;
            if remaining <= eps {
                break;
            }
            let ray = Ray { origin, direction };
            let hit = self.caster.first_hit(&ray, eps, remaining);
            if !path.is_empty() {
                let reach = hit.map_or(remaining, |h| h.distance_m);
                let t = (self.end_m - origin).dot(direction).clamp(0.0, reach);
                let miss = (origin + direction * t - self.end_m).length();
                if miss <= (travelled + t) * self.spacing + eps {
                    receptions += 1;
                    if !sequences.contains(path.as_slice()) {
                        sequences.insert(path.clone());
                    }
                }
            }
            if path.len() >= self.options.max_bounces {
                break;
            }
            let Some(hit) = hit else { break };
            let Some(&f) = self.triangle_face.get(hit.triangle as usize) else {
                break;
            };
            let Some(face) = self.faces.get(f) else { break };
            if direction.dot(face.normal) >= 0.0 {
                break;
            }
            origin += direction * hit.distance_m;
            travelled += hit.distance_m;
            direction -= face.normal * (2.0 * direction.dot(face.normal));
            path.push(f);
        }
        receptions
    }
}
