//! Primary rays per second through the BVH: a pinhole camera's rays
//! against a geodesic sphere of 1.3 M triangles and inside S2's L-room.

use std::hint::black_box;

use beatsim_trace::primitives::{s2_l_room, sphere};
use beatsim_trace::{Bvh, RayCaster};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::DVec3;

#[path = "support/camera.rs"]
mod camera;
use camera::camera;

fn primary_rays(c: &mut Criterion) {
    let n = 128;
    let mut group = c.benchmark_group("primary rays");
    group.throughput(Throughput::Elements((n * n) as u64));
    group.sample_size(10);

    // Level 8: 20·4⁸ = 1 310 720 triangles.
    let ball = sphere(1.0, 8, "metal").expect("sphere");
    let bvh = Bvh::new(&ball);
    let rays = camera(DVec3::new(3.0, 0.5, 0.3), DVec3::ZERO, 0.8, n);
    group.bench_function("sphere 1.3M triangles", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| bvh.first_hit(black_box(r), 0.0, f64::INFINITY).is_some())
                .count()
        })
    });

    let room = s2_l_room();
    let bvh = Bvh::new(&room);
    let rays = camera(
        DVec3::new(3.0, -2.0, 0.5),
        DVec3::new(-5.0, -5.0, 2.0),
        1.6,
        n,
    );
    group.bench_function("S2 L-room", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| bvh.first_hit(black_box(r), 0.0, f64::INFINITY).is_some())
                .count()
        })
    });
    group.finish();

    c.bench_function("build BVH, sphere 1.3M triangles", |b| {
        b.iter(|| Bvh::new(black_box(&ball)).node_count())
    });
}

criterion_group!(benches, primary_rays);
criterion_main!(benches);
