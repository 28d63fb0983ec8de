//! Planar faces (coplanar triangles grouped into reflectors) and the
//! mirror isometries the image method composes.

use std::collections::HashMap;

use glam::{DMat3, DVec3};

use crate::material::Material;
use crate::mesh::Mesh;
use crate::motion::RigidMotion;
use crate::scene::Scene;

/// An affine isometry `x ↦ M·x + t` (a composition of mirror reflections:
/// `M` orthogonal, `det M = (−1)^k`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Isometry {
    /// The linear part `M`.
    pub linear: DMat3,
    /// The translation `t`, m.
    pub translation_m: DVec3,
}

impl Isometry {
    /// The identity.
    pub const IDENTITY: Isometry = Isometry {
        linear: DMat3::IDENTITY,
        translation_m: DVec3::ZERO,
    };

    /// The mirror reflection through the plane `n̂·x = offset_m`.
    pub fn mirror(normal: DVec3, offset_m: f64) -> Self {
        let outer = DMat3::from_cols(normal * normal.x, normal * normal.y, normal * normal.z);
        Isometry {
            linear: DMat3::IDENTITY - outer * 2.0,
            translation_m: normal * (2.0 * offset_m),
        }
    }

    /// Applies it to a point.
    pub fn point(&self, x: DVec3) -> DVec3 {
        self.linear * x + self.translation_m
    }

    /// Applies its linear part to a vector (velocity, acceleration).
    pub fn vector(&self, v: DVec3) -> DVec3 {
        self.linear * v
    }

    /// The inverse `x ↦ Mᵀ(x − t)`.
    pub fn inverse(&self) -> Isometry {
        let lt = self.linear.transpose();
        Isometry {
            linear: lt,
            translation_m: -(lt * self.translation_m),
        }
    }

    /// `self ∘ first` (first `first`, then `self`).
    pub fn after(&self, first: &Isometry) -> Isometry {
        Isometry {
            linear: self.linear * first.linear,
            translation_m: self.linear * first.translation_m + self.translation_m,
        }
    }
}

/// Coplanar triangles with one material slot and one normal: a reflector.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarFace {
    /// Unit normal, pointing to the reflecting side.
    pub normal: DVec3,
    /// Plane offset `n̂·x` of its points, m.
    pub offset_m: f64,
    /// Indices of its triangles in the mesh.
    pub triangles: Vec<u32>,
    /// Its material slot.
    pub slot: u32,
    /// Its material.
    pub material: Material,
    /// The rigid motion of its slot ([`Scene::slot_motion`]).
    pub motion: RigidMotion,
}

impl PlanarFace {
    /// Signed distance of `x` from the plane, m (positive on the reflecting
    /// side).
    pub fn signed_distance_m(&self, x: DVec3) -> f64 {
        self.normal.dot(x) - self.offset_m
    }

    /// The mirror reflection through the face's plane.
    pub fn mirror(&self) -> Isometry {
        Isometry::mirror(self.normal, self.offset_m)
    }

    /// True when `x` (on the plane) lies within `epsilon_m` of one of the
    /// face's triangles, measured in the plane from each edge.
    pub fn contains(&self, mesh: &Mesh, x: DVec3, epsilon_m: f64) -> bool {
        self.triangles.iter().any(|&t| {
            mesh.triangle(t as usize).is_some_and(|tri| {
                let v = tri.vertices;
                (0..3).all(|i| {
                    let (a, b) = (v[i], v[(i + 1) % 3]);
                    let edge = b - a;
                    let len = edge.length();
                    len > 0.0 && edge.cross(x - a).dot(self.normal) / len >= -epsilon_m
                })
            })
        })
    }
}

/// The scene's mesh grouped into [`PlanarFace`]s (degenerate triangles are
/// left out: they neither reflect nor occlude). Triangles are grouped by
/// slot, normal (to 10⁻⁹) and plane offset (to `epsilon_m`) through a hash
/// of the quantized values, then checked: every vertex within `epsilon_m`
/// of the face's plane. Faces come in the order of their first triangle.
pub fn planar_faces(scene: &Scene, epsilon_m: f64) -> Vec<PlanarFace> {
    let mesh = scene.mesh();
    let quantum = if epsilon_m > 0.0 { epsilon_m } else { 1e-9 };
    let mut faces: Vec<PlanarFace> = Vec::new();
    let mut buckets: HashMap<(u32, [i64; 4]), Vec<usize>> = HashMap::new();
    for (i, tri) in mesh.triangles().enumerate() {
        let Some(normal) = tri.normal() else { continue };
        let Some(slot) = mesh.face_slot(i) else {
            continue;
        };
        let Some(material) = scene.slot_material(slot) else {
            continue;
        };
        let offset = normal.dot(tri.vertices[0]);
        // Saturating casts: huge offsets share a bucket, checked below.
        let key = (
            slot,
            [
                (normal.x * 1e9).round() as i64,
                (normal.y * 1e9).round() as i64,
                (normal.z * 1e9).round() as i64,
                (offset / quantum).round() as i64,
            ],
        );
        let bucket = buckets.entry(key).or_default();
        let existing = bucket.iter().copied().find(|&f| {
            let face = &faces[f];
            (face.normal - normal).length() <= 1e-9
                && tri
                    .vertices
                    .iter()
                    .all(|v| face.signed_distance_m(*v).abs() <= epsilon_m)
        });
        match existing {
            Some(f) => faces[f].triangles.push(i as u32),
            None => {
                bucket.push(faces.len());
                faces.push(PlanarFace {
                    normal,
                    offset_m: offset,
                    triangles: vec![i as u32],
                    slot,
                    material,
                    motion: scene.slot_motion(slot),
                });
            }
        }
    }
    faces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isometries_compose_and_invert() {
        let a = Isometry::mirror(DVec3::new(0.6, 0.0, 0.8), 1.5);
        let b = Isometry::mirror(DVec3::new(0.0, -1.0, 0.0), -0.4);
        let x = DVec3::new(0.3, -2.0, 4.1);
        // A mirror is its own inverse and fixes its plane.
        assert!((a.point(a.point(x)) - x).length() < 1e-14);
        let on_plane = DVec3::new(0.6, 0.0, 0.8) * 1.5 + DVec3::new(0.8, 3.0, -0.6);
        assert!((a.point(on_plane) - on_plane).length() < 1e-14);
        let ba = b.after(&a);
        assert!((ba.point(x) - b.point(a.point(x))).length() < 1e-14);
        assert!((ba.inverse().point(ba.point(x)) - x).length() < 1e-14);
        // Distances are preserved, orientation flips with each mirror.
        let y = DVec3::new(-1.0, 0.5, 2.0);
        assert!(((ba.point(x) - ba.point(y)).length() - (x - y).length()).abs() < 1e-14);
        assert!((a.linear.determinant() + 1.0).abs() < 1e-14);
        assert!((ba.linear.determinant() - 1.0).abs() < 1e-14);
    }
}
