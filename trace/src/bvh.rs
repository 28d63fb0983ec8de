//! A bounding volume hierarchy over a mesh's triangles, in f64.
//!
//! [`Bvh`] answers the same queries as [`BruteForce`](crate::ray::BruteForce)
//! with the same answers: it tests candidate triangles with the very
//! [`intersect_triangle`] (Möller–Trumbore, f64) the brute-force caster
//! uses, keeps the nearest hit in `(t_min, t_max)` and breaks a tie in
//! distance by the lower triangle index, as the brute force's scan order
//! does. The hierarchy only decides which triangles to test.
//!
//! # Construction
//! Binned surface-area heuristic (16 bins on each axis of the centroids'
//! bounds, traversal and intersection costs 1), leaves of at most
//! [`Bvh::MAX_LEAF_TRIANGLES`] triangles unless their centroids coincide;
//! an object-median split when the bins cannot separate the centroids.
//! Built iteratively (no recursion, so no stack overflow on deep trees).
//!
//! # Robustness
//! [`intersect_triangle`] reports a hit only where its point lies in the
//! triangle's bounding box, within `2⁻⁴⁰` of the magnitudes involved (the
//! ray's origin, the distance, the vertices). The hierarchy pads every box
//! by `2⁻³⁰` of the scene's largest coordinate magnitude plus `2⁻³⁰` of
//! the ray origin's, a thousand times that tolerance and far above the
//! slab tests' rounding, so every triangle that could report a hit in
//! `(t_min, best)` is tested — also for rays in a face's plane, along
//! edges or through vertices, where Möller–Trumbore's determinant is
//! rounding noise.
//!
//! - A ray component that is zero (or whose reciprocal overflows) is
//!   treated as parallel to that slab: the box is hit on that axis exactly
//!   when the origin lies in the closed slab. This keeps rays that run in a
//!   face's plane (along a room's floor into the wall edges) and rays
//!   starting on a box face, where `0 · ∞` would otherwise give NaN.
//! - A node is pruned only when its box is entered strictly beyond the
//!   best hit so far, so an equally distant triangle of lower index is
//!   still found.
//!
//! # Why our own and not a crate
//! The two candidates were evaluated (December 2026):
//! - `bvh` 0.13 requires rustc 1.90 (above the workspace's 1.85). 0.11
//!   builds on 1.65 and is generic over f64, but pulls in nalgebra, `num`
//!   and `rand` 0.9 (heavy to build on two cores), holds one shape per
//!   leaf, its traversal returns every shape whose box the ray crosses
//!   (no nearest-hit pruning), and its ray–box test rejects a box when
//!   `0 · ∞` gives NaN — a ray lying in a face's plane misses the box,
//!   hence edge hits that the brute force finds.
//! - `obvhs` 0.4 (edition 2024, no declared `rust-version`) is fast
//!   (PLOC builds, compressed wide BVHs) but f32 only: exact f64 hits
//!   would need boxes padded for f32 rounding of both the geometry and
//!   the ray, plus a second f64 test on every candidate.
//!
//! The f64 hierarchy here is ~300 lines, adds no dependency, and its
//! answers are bit-identical to the reference caster by construction.

use glam::DVec3;

use crate::mesh::{Mesh, Triangle};
use crate::ray::{Hit, Ray, RayCaster, intersect_triangle, segment_ray};

/// Relative box padding, `2⁻³⁰`.
const PAD: f64 = 1.0 / (1u64 << 30) as f64;

/// Number of SAH bins per axis.
const BINS: usize = 16;

/// One node: a padded box and either two children (`count == 0`, children
/// at `first` and `first + 1`) or `count` triangles from `first` in the
/// leaf order.
#[derive(Clone, Copy, Debug)]
struct Node {
    min: DVec3,
    max: DVec3,
    first: u32,
    count: u32,
}

/// A bounding volume hierarchy over one mesh (see the [module
/// docs](self)). It copies the triangles' vertices, so it does not borrow
/// the mesh; triangle indices in its hits are the mesh's.
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangles in leaf order.
    triangles: Vec<Triangle>,
    /// The mesh's index of each triangle in leaf order.
    ids: Vec<u32>,
}

/// An axis-aligned box under construction.
#[derive(Clone, Copy, Debug)]
struct Aabb {
    min: DVec3,
    max: DVec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    fn grow(&mut self, other: &Aabb) {
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    fn grow_point(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// Half the surface area (what the SAH compares); 0 for an empty box.
    fn half_area(&self) -> f64 {
        let e = self.max - self.min;
        if e.x < 0.0 {
            return 0.0;
        }
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

impl Bvh {
    /// Largest number of triangles in a leaf, except where the triangles'
    /// centroids coincide and no split can separate them.
    pub const MAX_LEAF_TRIANGLES: usize = 8;

    /// The hierarchy over `mesh`'s triangles.
    pub fn new(mesh: &Mesh) -> Bvh {
        let n = mesh.len();
        let triangles: Vec<Triangle> = mesh.triangles().collect();
        let boxes: Vec<Aabb> = triangles
            .iter()
            .map(|t| {
                let mut b = Aabb::EMPTY;
                t.vertices.iter().for_each(|&v| b.grow_point(v));
                b
            })
            .collect();
        let centroids: Vec<DVec3> = boxes.iter().map(|b| 0.5 * (b.min + b.max)).collect();
        let pad = mesh
            .bounds()
            .map_or(0.0, |(lo, hi)| lo.abs().max(hi.abs()).max_element())
            * PAD;
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes: Vec<Node> = Vec::with_capacity(if n == 0 { 1 } else { 2 * n - 1 });
        nodes.push(Node {
            min: DVec3::ZERO,
            max: DVec3::ZERO,
            first: 0,
            count: 0,
        });
        // (node, first, end) ranges still to build.
        let mut work: Vec<(usize, usize, usize)> = vec![(0, 0, n)];
        while let Some((node, first, end)) = work.pop() {
            let mut bounds = Aabb::EMPTY;
            let mut centre_bounds = Aabb::EMPTY;
            for &i in &order[first..end] {
                bounds.grow(&boxes[i as usize]);
                centre_bounds.grow_point(centroids[i as usize]);
            }
            if first == end {
                bounds = Aabb {
                    min: DVec3::ZERO,
                    max: DVec3::ZERO,
                };
            }
            let split = if end - first <= 2 {
                None
            } else {
                split_range(
                    &mut order[first..end],
                    &boxes,
                    &centroids,
                    &bounds,
                    &centre_bounds,
                )
            };
            let pad3 = DVec3::splat(pad);
            nodes[node].min = bounds.min - pad3;
            nodes[node].max = bounds.max + pad3;
            match split {
                Some(mid) => {
                    let left = nodes.len();
                    nodes[node].first = left as u32;
                    nodes[node].count = 0;
                    for _ in 0..2 {
                        nodes.push(Node {
                            min: DVec3::ZERO,
                            max: DVec3::ZERO,
                            first: 0,
                            count: 0,
                        });
                    }
                    work.push((left + 1, first + mid, end));
                    work.push((left, first, first + mid));
                }
                None => {
                    nodes[node].first = first as u32;
                    nodes[node].count = (end - first) as u32;
                }
            }
        }
        let ids = order;
        let triangles = ids.iter().map(|&i| triangles[i as usize]).collect();
        Bvh {
            nodes,
            triangles,
            ids,
        }
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// True for a hierarchy over an empty mesh.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// Number of nodes (interior and leaves).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Depth of the deepest leaf (a single leaf has depth 0).
    pub fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, d)) = stack.pop() {
            let node = self.nodes[i];
            // Interior nodes have their children after the root.
            if node.count == 0 && node.first != 0 {
                stack.push((node.first as usize, d + 1));
                stack.push((node.first as usize + 1, d + 1));
            } else {
                deepest = deepest.max(d);
            }
        }
        deepest
    }

    /// Visits, nearest first, every leaf whose box the ray crosses within
    /// `[t_min, bound()]`, calling `leaf(first, count)`; `bound` is re-read
    /// after each leaf (the best hit so far), and traversal stops when
    /// `leaf` returns true.
    fn traverse(
        &self,
        ray: &Ray,
        t_min_m: f64,
        mut bound: impl FnMut() -> f64,
        mut leaf: impl FnMut(usize, usize) -> bool,
    ) {
        if self.is_empty() {
            return;
        }
        let slabs = Slabs::new(ray);
        let root = &self.nodes[0];
        let Some(entry) = slabs.entry(root.min, root.max, t_min_m, bound()) else {
            return;
        };
        let mut stack = Stack::new();
        stack.push((0, entry));
        while let Some((i, entry)) = stack.pop() {
            let limit = bound();
            if entry > limit {
                continue;
            }
            let node = &self.nodes[i as usize];
            if node.count > 0 {
                if leaf(node.first as usize, node.count as usize) {
                    return;
                }
                continue;
            }
            let (l, r) = (node.first, node.first + 1);
            let (ln, rn) = (&self.nodes[l as usize], &self.nodes[r as usize]);
            let le = slabs.entry(ln.min, ln.max, t_min_m, limit);
            let re = slabs.entry(rn.min, rn.max, t_min_m, limit);
            match (le, re) {
                (Some(a), Some(b)) => {
                    // Far child first on the stack, near child popped next.
                    if a <= b {
                        stack.push((r, b));
                        stack.push((l, a));
                    } else {
                        stack.push((l, a));
                        stack.push((r, b));
                    }
                }
                (Some(a), None) => stack.push((l, a)),
                (None, Some(b)) => stack.push((r, b)),
                (None, None) => {}
            }
        }
    }
}

/// The SAH split of `order` (a node's triangles), partitioned in place:
/// the size of the left part, or `None` for a leaf.
fn split_range(
    order: &mut [u32],
    boxes: &[Aabb],
    centroids: &[DVec3],
    bounds: &Aabb,
    centre_bounds: &Aabb,
) -> Option<usize> {
    let count = order.len();
    let extent = centre_bounds.max - centre_bounds.min;
    if extent.max_element() <= 0.0 {
        // Coincident centroids: nothing separates them.
        return None;
    }
    let mut best: Option<(f64, usize, usize)> = None; // (cost, axis, bin)
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let scale = BINS as f64 / extent[axis];
        let bin_of =
            |c: DVec3| (((c[axis] - centre_bounds.min[axis]) * scale) as usize).min(BINS - 1);
        let mut bin_boxes = [Aabb::EMPTY; BINS];
        let mut bin_counts = [0usize; BINS];
        for &i in order.iter() {
            let b = bin_of(centroids[i as usize]);
            bin_counts[b] += 1;
            bin_boxes[b].grow(&boxes[i as usize]);
        }
        // Sweep: right-side areas and counts for splits after bin k.
        let mut right_area = [0.0; BINS];
        let mut right_count = [0usize; BINS];
        let mut acc = Aabb::EMPTY;
        let mut acc_count = 0;
        for k in (1..BINS).rev() {
            acc.grow(&bin_boxes[k]);
            acc_count += bin_counts[k];
            right_area[k] = acc.half_area();
            right_count[k] = acc_count;
        }
        let mut left = Aabb::EMPTY;
        let mut left_count = 0;
        for k in 0..BINS - 1 {
            left.grow(&bin_boxes[k]);
            left_count += bin_counts[k];
            let (nl, nr) = (left_count, right_count[k + 1]);
            if nl == 0 || nr == 0 {
                continue;
            }
            let cost = left.half_area() * nl as f64 + right_area[k + 1] * nr as f64;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, k));
            }
        }
    }
    let parent_area = bounds.half_area();
    let leaf_cost = count as f64;
    match best {
        Some((cost, axis, bin)) => {
            let split_cost = 1.0
                + if parent_area > 0.0 {
                    cost / parent_area
                } else {
                    0.0
                };
            if split_cost >= leaf_cost && count <= Bvh::MAX_LEAF_TRIANGLES {
                return None;
            }
            let scale = BINS as f64 / extent[axis];
            let lo = centre_bounds.min[axis];
            let goes_left = |i: u32| {
                ((((centroids[i as usize][axis]) - lo) * scale) as usize).min(BINS - 1) <= bin
            };
            let mid = partition(order, goes_left);
            Some(mid)
        }
        None if count <= Bvh::MAX_LEAF_TRIANGLES => None,
        None => {
            // The bins could not separate the centroids: object median on
            // the widest axis.
            let axis = extent.max_position();
            order.sort_unstable_by(|&a, &b| {
                centroids[a as usize][axis].total_cmp(&centroids[b as usize][axis])
            });
            Some(count / 2)
        }
    }
}

/// Moves the elements for which `left` holds to the front; their count.
fn partition(order: &mut [u32], left: impl Fn(u32) -> bool) -> usize {
    let mut mid = 0;
    for k in 0..order.len() {
        if left(order[k]) {
            order.swap(mid, k);
            mid += 1;
        }
    }
    mid
}

/// The traversal stack: a fixed array for the usual depths, spilling
/// into a vector for deeper trees (no allocation per ray otherwise).
struct Stack {
    fixed: [(u32, f64); 64],
    len: usize,
    spill: Vec<(u32, f64)>,
}

impl Stack {
    fn new() -> Self {
        Stack {
            fixed: [(0, 0.0); 64],
            len: 0,
            spill: Vec::new(),
        }
    }

    #[inline]
    fn push(&mut self, item: (u32, f64)) {
        if self.len < self.fixed.len() {
            self.fixed[self.len] = item;
            self.len += 1;
        } else {
            self.spill.push(item);
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<(u32, f64)> {
        if let Some(item) = self.spill.pop() {
            return Some(item);
        }
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        Some(self.fixed[self.len])
    }
}

/// A ray prepared for slab tests.
struct Slabs {
    origin: DVec3,
    inv: DVec3,
    /// Axes along which the ray does not move (reciprocal not finite).
    parallel: [bool; 3],
    /// Padding for this ray's origin's magnitude, added to every box's.
    extra: DVec3,
    /// Whether any axis is parallel.
    any_parallel: bool,
}

impl Slabs {
    fn new(ray: &Ray) -> Slabs {
        let inv = DVec3::ONE / ray.direction;
        let parallel = [0, 1, 2].map(|i| !inv[i].is_finite());
        Slabs {
            origin: ray.origin,
            inv,
            parallel,
            extra: DVec3::splat(ray.origin.abs().max_element() * PAD),
            any_parallel: parallel.iter().any(|&p| p),
        }
    }

    /// Where the ray enters the box within `[t_min, t_max]`, or `None`
    /// when it misses it there.
    #[inline]
    fn entry(&self, min: DVec3, max: DVec3, t_min: f64, t_max: f64) -> Option<f64> {
        let (min, max) = (min - self.extra, max + self.extra);
        if !self.any_parallel {
            // The same products as below, all three axes at once.
            let t0 = (min - self.origin) * self.inv;
            let t1 = (max - self.origin) * self.inv;
            let near = t0.min(t1).max_element().max(t_min);
            let far = t0.max(t1).min_element().min(t_max);
            return (near <= far).then_some(near);
        }
        let (mut near, mut far) = (t_min, t_max);
        for i in 0..3 {
            if self.parallel[i] {
                if self.origin[i] < min[i] || self.origin[i] > max[i] {
                    return None;
                }
                continue;
            }
            let t0 = (min[i] - self.origin[i]) * self.inv[i];
            let t1 = (max[i] - self.origin[i]) * self.inv[i];
            let (lo, hi) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
            near = near.max(lo);
            far = far.min(hi);
        }
        (near <= far).then_some(near)
    }
}

impl RayCaster for Bvh {
    fn first_hit(&self, ray: &Ray, t_min_m: f64, t_max_m: f64) -> Option<Hit> {
        if !(ray.origin.is_finite() && ray.direction.is_finite()) || t_min_m.is_nan() {
            // Möller–Trumbore accepts no hit for such a ray.
            return None;
        }
        let best = std::cell::Cell::new(None::<Hit>);
        self.traverse(
            ray,
            t_min_m,
            || best.get().map_or(t_max_m, |h| h.distance_m),
            |first, count| {
                let mut current = best.get();
                for k in first..first + count {
                    let Some((t, u, v)) = intersect_triangle(ray, &self.triangles[k]) else {
                        continue;
                    };
                    if !(t > t_min_m && t < t_max_m) {
                        continue;
                    }
                    let id = self.ids[k];
                    let better = current
                        .is_none_or(|b| t < b.distance_m || (t == b.distance_m && id < b.triangle));
                    if better {
                        current = Some(Hit {
                            distance_m: t,
                            triangle: id,
                            barycentric: (u, v),
                        });
                    }
                }
                best.set(current);
                false
            },
        );
        best.get()
    }

    fn occluded(&self, from: DVec3, to: DVec3, epsilon_m: f64) -> bool {
        // The trait's definition, with an any-hit traversal.
        let Some((ray, t_min, t_max)) = segment_ray(from, to, epsilon_m) else {
            return false;
        };
        if !(ray.origin.is_finite() && ray.direction.is_finite()) || t_min.is_nan() {
            return false;
        }
        let mut found = false;
        self.traverse(
            &ray,
            t_min,
            || t_max,
            |first, count| {
                found = (first..first + count).any(|k| {
                    intersect_triangle(&ray, &self.triangles[k])
                        .is_some_and(|(t, _, _)| t > t_min && t < t_max)
                });
                found
            },
        );
        found
    }
}
