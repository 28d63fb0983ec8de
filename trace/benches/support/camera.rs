//! The pinhole camera shared by the ray-casting bench and the trace
//! report (`examples/trace_report.rs`), so both cast the same rays.

use beatsim_trace::Ray;
use glam::DVec3;

/// `n × n` rays from `eye` towards `target` over a square field of view
/// of `fov_rad`.
pub fn camera(eye: DVec3, target: DVec3, fov_rad: f64, n: usize) -> Vec<Ray> {
    let forward = (target - eye).normalize();
    let right = forward.cross(DVec3::Z).normalize();
    let up = right.cross(forward);
    let half = (0.5 * fov_rad).tan();
    let mut rays = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let x = (2.0 * (i as f64 + 0.5) / n as f64 - 1.0) * half;
            let y = (2.0 * (j as f64 + 0.5) / n as f64 - 1.0) * half;
            rays.push(Ray {
                origin: eye,
                direction: (forward + x * right + y * up).normalize(),
            });
        }
    }
    rays
}
