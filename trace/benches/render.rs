//! One rendered frame of 200 × 200 pixels (S1 Fig. 3's image size) in an
//! S1-like anechoic chamber: a box room with absorber walls and a metal
//! sphere 3.3 m ahead of the radar, first hits and mirror paths, on one
//! thread and on rayon's pool.

use std::collections::BTreeMap;
use std::hint::black_box;
use std::sync::Arc;

use beatsim::target::Platform;
use beatsim::{
    AntennaArray, FrontEnd, FrontEndSpec, Isotropic, MimoScheme, RadarConfig, Waveform,
    WaveformSpec,
};
use beatsim_trace::primitives::{ROOM_SLOTS, box_room, sphere};
use beatsim_trace::render::SecondBounce;
use beatsim_trace::{Bvh, Camera, Material, Radar, RenderOptions, Scene, render};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::DVec3;

fn chamber() -> Scene {
    let mut mesh = box_room(DVec3::new(7.0, 4.0, 3.0)).expect("room");
    let ball = sphere(0.15, 4, "target").expect("sphere");
    mesh.append(&ball.transformed(Default::default(), DVec3::new(4.3, 2.0, 1.5)))
        .expect("append");
    let mut materials: BTreeMap<String, Material> = ROOM_SLOTS
        .iter()
        .map(|s| (s.to_string(), Material::ABSORBER))
        .collect();
    materials.insert(
        "target".into(),
        Material::dielectric(5.0, 0.1, 0.5).expect("material"),
    );
    let w = Waveform::new(WaveformSpec::s2_table_2_1()).expect("waveform");
    let config = RadarConfig::new(
        w,
        AntennaArray::siso(),
        MimoScheme::Tdm,
        FrontEnd::new(FrontEndSpec::default()).expect("front end"),
    )
    .expect("config");
    let radar = Radar {
        platform: Platform {
            position_m: DVec3::new(1.0, 2.0, 1.5),
            ..Platform::default()
        },
        config,
        tx_pattern: Arc::new(Isotropic),
        rx_pattern: Arc::new(Isotropic),
        tx_polarization: DVec3::Z,
        rx_polarization: DVec3::Z,
    };
    Scene::new(mesh, &materials, vec![], radar).expect("scene")
}

fn rendered_frame(c: &mut Criterion) {
    let scene = chamber();
    let bvh = Bvh::new(scene.mesh());
    let camera = Camera::new(1.2, 1.0, 200, 200).expect("camera");
    let mut group = c.benchmark_group("render");
    group.throughput(Throughput::Elements(camera.len() as u64));
    group.sample_size(10);
    let still = |_: usize, _: DVec3| DVec3::ZERO;
    for parallel in [false, true] {
        let options = RenderOptions {
            second_bounce: SecondBounce::MirrorBothWays,
            parallel,
            ..RenderOptions::new(camera)
        };
        let name = if parallel {
            "S1 chamber 200x200, rayon"
        } else {
            "S1 chamber 200x200, one thread"
        };
        group.bench_function(name, |b| {
            b.iter(|| render(&scene, &bvh, black_box(&options), &still).expect("render"))
        });
    }
    group.finish();
}

criterion_group!(benches, rendered_frame);
criterion_main!(benches);
