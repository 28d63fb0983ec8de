//! `beatsim_trace::import::load` on arbitrary bytes as glTF (JSON), GLB,
//! OBJ and STL, written to a temporary file (the importers read paths),
//! with small import limits; for an imported mesh, `Bvh::new` and a few
//! rays whose first hits must equal the brute-force caster's. A typed
//! error or a mesh, never a panic.

#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use beatsim_trace::Bvh;
use beatsim_trace::import::{ImportLimits, load};
use beatsim_trace::ray::{BruteForce, Ray, RayCaster};
use glam::DVec3;
use libfuzzer_sys::fuzz_target;

/// A directory of this process's own (libFuzzer may run several jobs).
fn dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("beatsim-fuzz-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("temporary directory");
        d
    })
}

const LIMITS: ImportLimits = ImportLimits {
    max_file_bytes: 1 << 20,
    max_triangles: 20_000,
    max_vertices: 60_000,
};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, bytes)) = data.split_first() else {
        return;
    };
    let ext = ["gltf", "glb", "obj", "stl"][usize::from(selector % 4)];
    let path = dir().join(format!("mesh.{ext}"));
    std::fs::write(&path, bytes).expect("temporary file");
    let Ok(imported) = load(&path, &LIMITS) else {
        return;
    };
    let mesh = &imported.mesh;
    assert_eq!(imported.materials.len(), mesh.material_names().len());
    let Some((lo, hi)) = mesh.bounds() else {
        return;
    };
    let bvh = Bvh::new(mesh);
    let brute = BruteForce::new(mesh);
    let centre = 0.5 * (lo + hi);
    let outside = centre + (hi - lo).max_element().max(1.0) * DVec3::new(2.0, 1.5, 1.0);
    let rays = [
        (centre, DVec3::X),
        (centre, DVec3::NEG_Z),
        (centre, DVec3::new(1.0, 1.0, 1.0).normalize()),
        (outside, (centre - outside).normalize()),
        (lo - DVec3::ONE, DVec3::ONE.normalize()),
    ];
    for (origin, direction) in rays {
        if !origin.is_finite() || !direction.is_finite() {
            continue;
        }
        let ray = Ray { origin, direction };
        assert_eq!(
            bvh.first_hit(&ray, 0.0, f64::INFINITY),
            brute.first_hit(&ray, 0.0, f64::INFINITY),
            "{ray:?}"
        );
    }
});
