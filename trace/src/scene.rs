//! A static scene at one instant: the world mesh with a material per slot,
//! point scatterers, and the radar that looks at them.
//!
//! # Frames
//! Mesh vertices, scatterers and the radar's kinematics are in scene
//! coordinates (m, m/s, m/s²). The radar's [`Orientation`](beatsim::Orientation) maps radar-frame
//! vectors into the scene; the array's element positions, the antenna
//! patterns' directions and the antennas' polarizations are in the radar
//! frame (x boresight, y left, z up). The radar translates within a frame
//! (its rotation rate is neglected, as in [`beatsim::target`]).

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

use beatsim::target::{Platform, PointTarget};
use beatsim::{GainPattern, RadarConfig, RadarVec3};
use glam::DVec3;

use crate::error::Error;
use crate::material::Material;
use crate::mesh::Mesh;
use crate::motion::RigidMotion;

/// A gain pattern shared between scenes (any [`GainPattern`]).
pub type SharedPattern = Arc<dyn GainPattern + Send + Sync>;

/// The radar: platform kinematics, configuration (array, waveform, front
/// end), element patterns and antenna polarizations.
#[derive(Clone)]
pub struct Radar {
    /// Position, velocity, acceleration (scene frame) and orientation of the
    /// radar frame.
    pub platform: Platform,
    /// Waveform (its ADC-window centre frequency is the carrier of the
    /// amplitudes and Fresnel coefficients), array (element positions in
    /// the radar frame) and front end (transmit power, load).
    pub config: RadarConfig,
    /// Transmit element pattern, radar frame (boresight +x).
    pub tx_pattern: SharedPattern,
    /// Receive element pattern, radar frame (boresight +x).
    pub rx_pattern: SharedPattern,
    /// Unit vector of the transmit antennas' electric field, radar frame
    /// (vertical polarization: `DVec3::Z`).
    pub tx_polarization: DVec3,
    /// Unit vector of the receive antennas' electric field, radar frame.
    pub rx_polarization: DVec3,
}

impl fmt::Debug for Radar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Radar")
            .field("platform", &self.platform)
            .field("config", &self.config)
            .field("tx_polarization", &self.tx_polarization)
            .field("rx_polarization", &self.rx_polarization)
            .finish_non_exhaustive()
    }
}

impl Radar {
    /// Checks the platform's kinematics (finite) and the polarizations
    /// (finite unit vectors within 1e-6).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite position, velocity or
    /// acceleration; [`Error::Core`] with the core's `NotFinite` or
    /// `NotUnitVector` for a bad polarization.
    pub fn validate(&self) -> Result<(), Error> {
        let p = &self.platform;
        for (what, v) in [
            ("radar position_m", p.position_m),
            ("radar velocity_mps", p.velocity_mps),
            ("radar acceleration_mps2", p.acceleration_mps2),
        ] {
            if !v.is_finite() {
                return Err(Error::NotFinite { what });
            }
        }
        self.tx_polarization.check_unit("radar tx_polarization")?;
        self.rx_polarization.check_unit("radar rx_polarization")?;
        Ok(())
    }

    /// Scene position of Tx element `m` at the reference time, m.
    pub fn tx_position_m(&self, m: usize) -> Option<DVec3> {
        let e = self.config.array().tx_positions_m().get(m)?;
        Some(self.platform.position_m + self.platform.orientation.to_parent(*e))
    }

    /// Scene position of Rx element `n` at the reference time, m.
    pub fn rx_position_m(&self, n: usize) -> Option<DVec3> {
        let e = self.config.array().rx_positions_m().get(n)?;
        Some(self.platform.position_m + self.platform.orientation.to_parent(*e))
    }

    /// Scene positions of the reference elements Tx 0 and Rx 0 at the
    /// reference time, m.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for an array without a transmitter or a
    /// receiver.
    pub fn reference_elements_m(&self) -> Result<(DVec3, DVec3), Error> {
        let tx0 = self.tx_position_m(0).ok_or(Error::OutOfRange {
            what: "radar array",
            allowed: "at least one transmitter",
        })?;
        let rx0 = self.rx_position_m(0).ok_or(Error::OutOfRange {
            what: "radar array",
            allowed: "at least one receiver",
        })?;
        Ok((tx0, rx0))
    }

    /// The carrier, Hz: the waveform's ADC-window centre frequency.
    pub fn carrier_hz(&self) -> f64 {
        self.config.waveform().centre_frequency_hz()
    }

    /// The carrier of Tx `m`, Hz (FDM offsets it).
    pub fn tx_carrier_hz(&self, m: usize) -> f64 {
        self.carrier_hz() + self.config.mimo().carrier_offset_hz(m)
    }

    /// Wave speed, m/s.
    pub fn wave_speed_mps(&self) -> f64 {
        self.config.waveform().wave_speed_mps()
    }

    /// Time of the frame's last sample after the reference time, s (the
    /// horizon of the motion bounds).
    pub fn frame_horizon_s(&self) -> f64 {
        self.config.last_chirp_start_s() + self.config.waveform().last_sample_time_s()
    }
}

/// A static scene: a mesh whose every material slot is mapped to a
/// [`Material`], point scatterers and the radar.
#[derive(Clone, Debug)]
pub struct Scene {
    mesh: Mesh,
    slot_materials: Vec<Material>,
    slot_motions: Vec<RigidMotion>,
    scatterers: Vec<PointTarget>,
    radar: Radar,
}

impl Scene {
    /// A validated scene. `materials` maps slot names (the mesh's
    /// [`material_names`](Mesh::material_names)) to materials; names
    /// without a slot are ignored.
    ///
    /// # Errors
    /// [`Error::UnmappedMaterial`] for a slot without a material, as
    /// [`Radar::validate`] for the radar, [`Error::NotFinite`] for a
    /// scatterer with a non-finite position, velocity, acceleration or
    /// phase, [`Error::Core`] for an invalid RCS model.
    pub fn new(
        mesh: Mesh,
        materials: &BTreeMap<String, Material>,
        scatterers: Vec<PointTarget>,
        radar: Radar,
    ) -> Result<Self, Error> {
        radar.validate()?;
        let slot_materials = mesh
            .material_names()
            .iter()
            .map(|name| {
                materials
                    .get(name)
                    .copied()
                    .ok_or_else(|| Error::UnmappedMaterial { slot: name.clone() })
            })
            .collect::<Result<Vec<_>, _>>()?;
        for s in &scatterers {
            let finite = s.position_m.is_finite()
                && s.velocity_mps.is_finite()
                && s.acceleration_mps2.is_finite()
                && s.scattering_phase_rad.is_finite();
            if !finite {
                return Err(Error::NotFinite {
                    what: "scatterer kinematics or phase",
                });
            }
            s.rcs.validate()?;
        }
        let slot_motions = vec![RigidMotion::STATIC; slot_materials.len()];
        Ok(Scene {
            mesh,
            slot_materials,
            slot_motions,
            scatterers,
            radar,
        })
    }

    /// The world mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The material of slot `slot` (`None` past the mesh's slots).
    pub fn slot_material(&self, slot: u32) -> Option<Material> {
        self.slot_materials.get(slot as usize).copied()
    }

    /// The scene with the rigid motions of the slots `motions` names (by
    /// [`material_names`](Mesh::material_names); other slots stay static,
    /// names without a slot are ignored): the velocities of the surfaces
    /// at the scene's instant.
    ///
    /// # Errors
    /// As [`RigidMotion::validate`].
    pub fn with_slot_motions(
        mut self,
        motions: &BTreeMap<String, RigidMotion>,
    ) -> Result<Self, Error> {
        for (slot, name) in self.mesh.material_names().iter().enumerate() {
            if let Some(m) = motions.get(name) {
                m.validate()?;
                self.slot_motions[slot] = *m;
            }
        }
        Ok(self)
    }

    /// The rigid motion of slot `slot` (static past the mesh's slots).
    pub fn slot_motion(&self, slot: u32) -> RigidMotion {
        self.slot_motions
            .get(slot as usize)
            .copied()
            .unwrap_or(RigidMotion::STATIC)
    }

    /// Velocity of the material point at `point_m` on triangle `triangle`,
    /// m/s (zero past the mesh's end).
    pub fn surface_velocity_mps(&self, triangle: usize, point_m: DVec3) -> DVec3 {
        self.mesh
            .face_slot(triangle)
            .map_or(DVec3::ZERO, |s| self.slot_motion(s).velocity_at(point_m))
    }

    /// The material of triangle `triangle` (`None` past the mesh's end).
    pub fn triangle_material(&self, triangle: usize) -> Option<Material> {
        self.slot_material(self.mesh.face_slot(triangle)?)
    }

    /// The point scatterers.
    pub fn scatterers(&self) -> &[PointTarget] {
        &self.scatterers
    }

    /// The radar.
    pub fn radar(&self) -> &Radar {
        &self.radar
    }
}
