//! Shooting and bouncing rays: 10⁶ rays × 4 bounces in S2's L-room and one
//! SBR-PO evaluation of S2's trihedral (a = 0.2 m at 60 GHz).

use std::collections::BTreeMap;
use std::hint::black_box;
use std::sync::Arc;

use beatsim::{
    AntennaArray, FrontEnd, FrontEndSpec, Isotropic, MimoScheme, Platform, RadarConfig, Waveform,
    WaveformSpec,
};
use beatsim_trace::primitives::{TRIHEDRAL_BORESIGHT, s2_l_room, trihedral};
use beatsim_trace::sbr::{PoObject, PoOptions, SbrOptions, trace_specular};
use beatsim_trace::{Bvh, Material, Radar, Scene};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::DVec3;

fn room_scene() -> Scene {
    let room = s2_l_room();
    let materials: BTreeMap<String, Material> = room
        .material_names()
        .iter()
        .map(|n| (n.clone(), Material::METAL))
        .collect();
    let waveform = Waveform::new(WaveformSpec::s2_table_2_1()).expect("waveform");
    let config = RadarConfig::new(
        waveform,
        AntennaArray::siso(),
        MimoScheme::Tdm,
        FrontEnd::new(FrontEndSpec::default()).expect("front end"),
    )
    .expect("config");
    let radar = Radar {
        platform: Platform {
            position_m: DVec3::new(-5.0, -5.0, 1.5),
            ..Platform::default()
        },
        config,
        tx_pattern: Arc::new(Isotropic),
        rx_pattern: Arc::new(Isotropic),
        tx_polarization: DVec3::Z,
        rx_polarization: DVec3::Z,
    };
    Scene::new(room, &materials, vec![], radar).expect("scene")
}

fn sbr(c: &mut Criterion) {
    let scene = room_scene();
    let bvh = Bvh::new(scene.mesh());
    let options = SbrOptions {
        max_bounces: 4,
        max_length_m: 80.0,
        rays: Some(1_000_000),
        ..SbrOptions::default()
    };
    let mut group = c.benchmark_group("sbr");
    group.sample_size(10);
    group.throughput(Throughput::Elements(1_000_000));
    group.bench_function("1e6 rays x 4 bounces, S2 room", |b| {
        b.iter(|| {
            trace_specular(black_box(&scene), &bvh, &options)
                .expect("trace")
                .traced
                .specular
                .len()
        })
    });
    group.finish();

    let mesh = trihedral(0.2, "metal").expect("trihedral");
    let materials: BTreeMap<String, Material> = [("metal".to_owned(), Material::METAL)].into();
    let object =
        PoObject::new(mesh, &materials, DVec3::ZERO, PoOptions::default()).expect("object");
    let mut po = c.benchmark_group("sbr-po");
    po.sample_size(10);
    po.bench_function("trihedral 0.2 m at 60 GHz, boresight", |b| {
        b.iter(|| {
            object
                .scattering_amplitude(black_box(TRIHEDRAL_BORESIGHT), DVec3::Z, 60e9)
                .expect("amplitude")
        })
    });
    po.finish();
}

criterion_group!(benches, sbr);
criterion_main!(benches);
