//! The benchmark scenes: the S1 chamber radar and its standard cube, the
//! 16-path firmware scene and the 40 000-path S1 frame.

use std::vec::Vec;

use num_complex::Complex;

use crate::array::AntennaArray;
use crate::config::RadarConfig;
use crate::constants::SPEED_OF_LIGHT_MPS;
use crate::error::Error;
use crate::frontend::{FrontEnd, FrontEndSpec};
use crate::geometry::Vec3;
use crate::mimo::MimoScheme;
use crate::path::Path;
use crate::waveform::{Sweep, Waveform, WaveformSpec};

/// The S1 Table II chamber radar (TI 1642: 77 GHz, 30 MHz/µs, 10 MHz,
/// 256 samples, 2 Tx × 4 Rx TDM at λ/2), 128 chirps per transmitter
/// (256 raw chirps of 156.25 µs in the 40 ms frame): the standard
/// 256 × 128 × 8 benchmark cube.
///
/// # Errors
/// None in practice (constant, valid parameters).
pub fn s1_chamber_radar() -> Result<RadarConfig, Error> {
    let spec = WaveformSpec {
        start_frequency_hz: 77e9,
        sweep: Sweep::Slope { hz_per_s: 30e12 },
        chirp_duration_s: 60e-6,
        chirp_interval_s: 156.25e-6,
        adc_start_delay_s: 6e-6,
        sample_rate_hz: 10e6,
        samples_per_chirp: 256,
        chirps_per_frame: 256,
        frame_period_s: 40e-3,
        wave_speed_mps: SPEED_OF_LIGHT_MPS,
    };
    let w = Waveform::new(spec)?;
    let array = AntennaArray::ula(2, 4, w.wavelength_m())?;
    RadarConfig::new(
        w,
        array,
        MimoScheme::Tdm,
        FrontEnd::new(FrontEndSpec::default())?,
    )
}

/// A deterministic xorshift sequence in `[0, 1)` for scene generation.
struct Uniform(u64);

impl Uniform {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The firmware scene: 16 paths a firmware test harness would feed the
/// chamber radar — two walking people (torso, arms, legs), a static chair
/// and wall returns, a ceiling fan blade — at 1.2 to 8 m, azimuths within
/// ±40°, range rates within ±3 m/s, 40 dB of amplitude spread.
///
/// # Errors
/// None in practice.
pub fn firmware_paths() -> Result<Vec<Path>, Error> {
    // (range m, range rate m/s, azimuth deg, elevation deg, relative amplitude dB)
    const PATHS: [(f64, f64, f64, f64, f64); 16] = [
        (3.3, -1.0, 0.0, 5.0, 0.0),
        (3.35, -2.4, 4.0, -10.0, -8.0),
        (3.28, 0.6, -4.0, -12.0, -9.0),
        (3.4, -1.6, 6.0, 8.0, -12.0),
        (3.25, -0.3, -6.0, 9.0, -13.0),
        (5.1, 1.1, -25.0, 2.0, -4.0),
        (5.15, 2.7, -23.0, -15.0, -11.0),
        (5.05, -0.4, -27.0, -14.0, -12.0),
        (5.2, 1.9, -21.0, 10.0, -15.0),
        (2.1, 0.0, 30.0, -20.0, -10.0),
        (6.8, 0.0, 0.0, 0.0, -20.0),
        (7.9, 0.0, 38.0, 0.0, -25.0),
        (7.5, 0.0, -35.0, 3.0, -26.0),
        (1.2, 0.0, -15.0, -35.0, -18.0),
        (2.6, 3.0, 12.0, 40.0, -30.0),
        (4.4, -2.9, 18.0, -5.0, -40.0),
    ];
    PATHS
        .iter()
        .enumerate()
        .map(|(i, &(r, v, az, el, db))| {
            let amplitude = 1e-3 * libm::pow(10.0, db / 20.0);
            let u = Vec3::from_az_el(az.to_radians_f64(), el.to_radians_f64());
            Path::far_field(r, v, Complex::from_polar(amplitude, 0.7 * i as f64), u)
        })
        .collect()
}

/// Degrees to radians without relying on std float methods.
trait ToRadians {
    fn to_radians_f64(self) -> f64;
}

impl ToRadians for f64 {
    fn to_radians_f64(self) -> f64 {
        self * core::f64::consts::PI / 180.0
    }
}

/// The S1 frame: one 200 × 200-pixel rendering (S1 Fig. 3, eq 4) of the
/// anechoic chamber seen by the chamber radar at 0.5 m height: every pixel
/// is a path whose range, strength and direction come from the first
/// surface its ray meets — a walking person at Site a (a vertical
/// 0.5 × 0.3 × 1.75 m ellipsoid 3.3 m ahead, torso approaching at 1 m/s,
/// arms and legs swinging to ±2.5 m/s), the floor, the side walls at
/// ±2.5 m and the back wall at 6 m (absorbers, 30 dB down) — over an
/// azimuth field of view of ±30° and an elevation field of view of ±20°.
/// Strength is Lambertian, `cos(incidence)/R²` times the material
/// reflectivity. The paths are shuffled deterministically so that the first
/// `P` of them are a representative subset.
///
/// # Errors
/// None in practice.
pub fn s1_frame_paths() -> Result<Vec<Path>, Error> {
    const SIDE: usize = 200;
    let radar_height = 0.5;
    let person = Vec3::new(3.3, 0.0, 0.875 - radar_height);
    let semi = Vec3::new(0.15, 0.25, 0.875);
    let mut paths = Vec::with_capacity(SIDE * SIDE);
    for i_el in 0..SIDE {
        for i_az in 0..SIDE {
            // S1 eq 4: angles spread evenly over the field of view.
            let az = 60.0 * (-0.5 + i_az as f64 / (SIDE - 1) as f64);
            let el = 40.0 * (-0.5 + i_el as f64 / (SIDE - 1) as f64);
            let u = Vec3::from_az_el(az.to_radians_f64(), el.to_radians_f64());
            let (range, normal, reflectivity, speed) = first_hit(u, person, semi, radar_height);
            let incidence = libm::fabs(normal.dot(u)).max(0.05);
            let amplitude = reflectivity * incidence / (range * range);
            paths.push(Path::far_field(
                range,
                speed,
                Complex::from_polar(amplitude, 0.0),
                u,
            )?);
        }
    }
    // Deterministic shuffle (Fisher–Yates with a fixed xorshift seed).
    let mut rng = Uniform(0x5eed_1234_5678_9abc);
    for i in (1..paths.len()).rev() {
        let j = (rng.next() * (i + 1) as f64) as usize;
        paths.swap(i, j.min(i));
    }
    Ok(paths)
}

/// Range, surface normal, amplitude reflectivity and range rate of the first
/// surface along `u`.
fn first_hit(u: Vec3, person: Vec3, semi: Vec3, radar_height: f64) -> (f64, Vec3, f64, f64) {
    // The person: ray–ellipsoid intersection in scaled coordinates.
    let scale = |v: Vec3| Vec3::new(v.x / semi.x, v.y / semi.y, v.z / semi.z);
    let (d, o) = (scale(u), scale(-person));
    let (a, b, c) = (d.dot(d), 2.0 * o.dot(d), o.dot(o) - 1.0);
    let disc = b * b - 4.0 * a * c;
    if disc > 0.0 {
        let t = (-b - libm::sqrt(disc)) / (2.0 * a);
        if t > 0.0 {
            let hit = u * t;
            let local = hit - person;
            let normal = Vec3::new(
                local.x / (semi.x * semi.x),
                local.y / (semi.y * semi.y),
                local.z / (semi.z * semi.z),
            )
            .normalized()
            .unwrap_or(-u);
            // Torso approaches at 1 m/s; limbs (off the torso's core or
            // low) swing with a phase set by their height.
            let limb = libm::fabs(local.y) > 0.12 || local.z < -0.35;
            let swing = if limb {
                1.5 * libm::sin(9.0 * local.z + 4.0 * local.y)
            } else {
                0.0
            };
            return (t, normal, 1.0, -1.0 + swing);
        }
    }
    // Room surfaces: floor, side walls, back wall (absorbers).
    let mut best = (6.0 / u.x.max(1e-3), Vec3::new(-1.0, 0.0, 0.0), 0.03);
    if u.z < 0.0 {
        let t = radar_height / -u.z;
        if t < best.0 {
            best = (t, Vec3::Z, 0.1);
        }
    }
    if libm::fabs(u.y) > 1e-6 {
        let t = 2.5 / libm::fabs(u.y);
        if t < best.0 {
            best = (t, Vec3::new(0.0, -u.y.signum_f64(), 0.0), 0.03);
        }
    }
    (best.0.min(40.0), best.1, best.2, 0.0)
}

trait Signum {
    fn signum_f64(self) -> f64;
}

impl Signum for f64 {
    fn signum_f64(self) -> f64 {
        if self < 0.0 { -1.0 } else { 1.0 }
    }
}
