//! The `[[objects]]` with `scattering = "physical_optics"`: finite objects
//! (corner reflectors, plates) whose echo is the SBR-PO scattering
//! amplitude of their mesh, seen from their origin.
//!
//! Each such object is a point scatterer at its origin moving on its
//! trajectory. Its direct echo is the core's point-target path with
//! `σ = |S(k̂)|²` and the scattering phase `arg S(k̂)`, `k̂` the direction
//! from the object to the radar in the object's frame, the polarization the
//! radar's; it is a target of the frame (in `truth.csv`, matched by the
//! detections). Its echoes via the faces of the other objects are the image
//! method's scatterer paths with `S` evaluated at the bisector of the two
//! directions at the object (the monostatic amplitude at the bisector, as
//! the core's RCS models are evaluated). The object's faces do not occlude
//! the other paths (as a point target's).

use std::collections::BTreeMap;

use beatsim::Orientation;
use beatsim::rcs::RcsModel;
use beatsim::target::{NearField, Platform, PointTarget};
use beatsim::{Complex, Path, Vec3};
use beatsim_trace::sbr::{PoObject, PoOptions};
use beatsim_trace::{Material, Mesh};
use num_complex::Complex64;

use crate::error::CliError;
use crate::scenario::Resolved;
use crate::scenario::model::SceneObject;

/// The unit cross-section the scatterers carry before scaling.
const UNIT_RCS: RcsModel = RcsModel::Constant { rcs_m2: 1.0 };

/// One physical-optics object.
struct Body {
    name: String,
    object: SceneObject,
    po: PoObject,
}

/// The physical-optics objects of a scenario.
pub struct PoBodies {
    bodies: Vec<Body>,
}

impl PoBodies {
    /// The objects of `r` with `scattering = "physical_optics"`, their
    /// meshes in their own frames (the scattering amplitude is referenced
    /// to the origin).
    ///
    /// # Errors
    /// [`CliError::Run`] when an object's mesh or materials are rejected.
    pub fn build(r: &Resolved) -> Result<PoBodies, CliError> {
        let mut bodies = Vec::new();
        for o in r.objects.iter().filter(|o| o.physical_optics) {
            let materials: BTreeMap<String, Material> = o
                .mesh
                .material_names()
                .iter()
                .cloned()
                .zip(o.materials.iter().copied())
                .collect();
            let options = PoOptions {
                tube_tolerance: r.propagation.po_tube_tolerance,
                ..PoOptions::default()
            };
            let mesh: Mesh = o.mesh.clone();
            let po = PoObject::new(mesh, &materials, Vec3::ZERO, options)
                .map_err(|e| CliError::Run(format!("object {}: physical optics: {e}", o.name)))?;
            bodies.push(Body {
                name: o.name.clone(),
                object: o.clone(),
                po,
            });
        }
        Ok(PoBodies { bodies })
    }

    /// Name of object `k`.
    pub fn name(&self, k: usize) -> &str {
        &self.bodies[k].name
    }

    /// The objects at `t_s` as point scatterers of unit `σ` and zero phase
    /// (their paths are scaled by [`PoBodies::amplitude`] afterwards).
    pub fn scatterers_at(&self, t_s: f64) -> Vec<PointTarget> {
        self.bodies
            .iter()
            .map(|b| {
                let pose = b.object.trajectory.pose_at(t_s);
                PointTarget {
                    position_m: pose.position_m,
                    velocity_mps: pose.motion.velocity_mps,
                    acceleration_mps2: pose.motion.acceleration_mps2,
                    orientation: Orientation::from_quat(pose.orientation)
                        .unwrap_or(Orientation::IDENTITY),
                    rcs: UNIT_RCS,
                    scattering_phase_rad: 0.0,
                }
            })
            .collect()
    }

    /// The scattering amplitude of object `k` at `t_s` for the incidence
    /// `towards_m` − origin (scene frame) and the scene-frame polarization
    /// `polarization` at `frequency_hz`: `√σ·e^{j·phase}`, m.
    ///
    /// # Errors
    /// [`CliError::Run`] when the evaluation is refused.
    pub fn amplitude(
        &self,
        k: usize,
        t_s: f64,
        incidence: Vec3,
        polarization: Vec3,
        frequency_hz: f64,
    ) -> Result<Complex64, CliError> {
        let b = &self.bodies[k];
        let pose = b.object.trajectory.pose_at(t_s);
        let to_body = pose.orientation.inverse();
        b.po.scattering_amplitude(to_body * incidence, to_body * polarization, frequency_hz)
            .map_err(|e| CliError::Run(format!("object {}: physical optics: {e}", b.name)))
    }

    /// The direct echo of every object at frame time `t_s` seen from
    /// `platform`, named after the object.
    ///
    /// # Errors
    /// As [`PoBodies::amplitude`]; [`CliError::Run`] when the core rejects
    /// the path (an object on an antenna).
    pub fn direct_paths(
        &self,
        r: &Resolved,
        t_s: f64,
        platform: &Platform,
    ) -> Result<Vec<(String, Path)>, CliError> {
        let polarization = platform.orientation.to_parent(r.propagation.polarization);
        let carrier = r.config.waveform().centre_frequency_hz();
        let mut out = Vec::with_capacity(self.bodies.len());
        for (k, s) in self.scatterers_at(t_s).into_iter().enumerate() {
            let name = &self.bodies[k].name;
            let incidence = (platform.position_m - s.position_m)
                .try_normalize()
                .ok_or_else(|| CliError::Run(format!("object {name} sits on the radar")))?;
            let a = self.amplitude(k, t_s, incidence, polarization, carrier)?;
            if a.norm_sqr() == 0.0 {
                // Seen from where it scatters nothing back.
                continue;
            }
            let target = PointTarget {
                rcs: RcsModel::constant(a.norm_sqr())
                    .map_err(|e| CliError::Run(format!("object {name}: {e}")))?,
                scattering_phase_rad: a.arg(),
                ..s
            };
            let path = r
                .tx_pattern
                .with(|tx| {
                    r.rx_pattern
                        .with(|rx| target.path(platform, &r.config, tx, rx, NearField::default()))
                })
                .map_err(|e| CliError::Run(format!("object {name}: {e}")))?;
            out.push((name.clone(), path));
        }
        Ok(out)
    }
}

/// `path` (through a unit-`σ` scatterer) with its amplitude multiplied by
/// the scattering amplitude `s`.
pub fn scaled(mut path: Path, s: Complex64) -> Path {
    let a = Complex64::new(path.amplitude_v.re, path.amplitude_v.im) * s;
    path.amplitude_v = Complex::new(a.re, a.im);
    path
}
