//! S1's image-rendering mode: the scene rendered from the radar into a
//! grid of pixels, each pixel a point scatterer with a distance, a strength,
//! an angle of arrival and a velocity (S1 section II).
//!
//! - [`camera`]: the pixel directions over the field of view (S1 eq 4).
//! - [`shading`]: the pixel's cross-section `σ` (S1 eq 3's scattering
//!   coefficient).
//! - [`pixel`]: the first hit (S1 eq 2, eq 3) and the second bounce through
//!   it (S1 Fig. 15), with the exact range rate from the kinematics;
//!   [`echo`] what a pixel records.
//! - [`velocity`]: velocity by frame differencing (S1 eq 5) and the pixel
//!   migration filter (S1 Fig. 3).
//! - [`paths`]: the rendered pixels as the core's paths.
//!
//! # Frames
//! The camera sits at the radar's Rx 0 and looks along the radar frame's
//! boresight; pixel directions are radar-frame vectors mapped into the
//! scene by the platform's orientation. Velocities are scene-frame, m/s:
//! the caller's `velocity_of(triangle, point)` gives the velocity of the
//! material point `point` (scene frame, m) of mesh triangle `triangle`
//! (rigid-body motion with rotation is its business).

pub mod camera;
pub mod echo;
pub mod paths;
pub mod pixel;
pub mod shading;
pub mod velocity;

use std::collections::BTreeMap;

use glam::DVec3;
use rayon::prelude::*;

pub use camera::{Camera, MAX_PIXELS, MAX_PIXELS_PER_AXIS};
pub use echo::{Echo, MirrorBounce, Route, SecondBounce};
pub use paths::{PixelPath, VelocityMode, to_paths, to_pixel_paths};
pub use shading::Shading;
pub use velocity::{MigrationAction, MigrationFilter, PixelRates, differenced_velocity};

use crate::error::Error;
use crate::ray::RayCaster;
use crate::scene::Scene;

/// Tuning of [`render`].
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// The camera (field of view and pixels).
    pub camera: Camera,
    /// The second-bounce echo traced through each pixel's first hit.
    pub second_bounce: SecondBounce,
    /// Add the glint of smooth faces ([`Shading::Material`] only).
    pub glint: bool,
    /// Shading per material slot name; slots not named are
    /// [`Shading::Material`], names without a slot are ignored.
    pub shading: BTreeMap<String, Shading>,
    /// Hits nearer than this to a ray's origin are ignored, m (> 0); also
    /// the tolerance of the shadow test.
    pub epsilon_m: f64,
    /// Longest one-way unfolded distance rendered, m (> `epsilon_m`; may be
    /// `+∞`).
    pub max_distance_m: f64,
    /// Render rows on rayon's pool (the image is the same for any number of
    /// threads: each pixel is computed alone and stored in order).
    pub parallel: bool,
}

impl RenderOptions {
    /// Options for `camera`: first hits only, glint on, every face shaded
    /// by its material, `epsilon_m` 10⁻⁷ m, no distance limit, serial.
    pub fn new(camera: Camera) -> Self {
        RenderOptions {
            camera,
            second_bounce: SecondBounce::Off,
            glint: true,
            shading: BTreeMap::new(),
            epsilon_m: 1e-7,
            max_distance_m: f64::INFINITY,
            parallel: false,
        }
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// As [`Camera::validate`] and [`Shading::validate`];
    /// [`Error::NotFinite`] or [`Error::OutOfRange`] for a bad `epsilon_m`
    /// or `max_distance_m`.
    pub fn validate(&self) -> Result<(), Error> {
        self.camera.validate()?;
        for s in self.shading.values() {
            s.validate()?;
        }
        if !self.epsilon_m.is_finite() {
            return Err(Error::NotFinite {
                what: "render epsilon_m",
            });
        }
        if self.epsilon_m <= 0.0 {
            return Err(Error::OutOfRange {
                what: "render epsilon_m",
                allowed: "positive",
            });
        }
        if self.max_distance_m.is_nan() {
            return Err(Error::NotFinite {
                what: "render max_distance_m",
            });
        }
        if self.max_distance_m <= self.epsilon_m {
            return Err(Error::OutOfRange {
                what: "render max_distance_m",
                allowed: "greater than epsilon_m",
            });
        }
        Ok(())
    }
}

/// One pixel's echoes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pixel {
    /// The first hit (`None`: the ray met nothing, or the hit is shadowed
    /// from Tx 0).
    pub first: Option<Echo>,
    /// The second-bounce echo through the first hit (`None`: not asked
    /// for, the first face has no smooth part, the reflected ray met
    /// nothing, or — [`SecondBounce::MirrorOnReturn`] — Tx 0 does not light
    /// the point).
    pub second: Option<Echo>,
}

/// A rendered frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// The camera it was rendered with.
    pub camera: Camera,
    /// The pixels, [`Camera::index`] order (rows of constant elevation).
    pub pixels: Vec<Pixel>,
}

impl Rendered {
    /// Pixel `(n_az, n_el)`, `None` outside the image.
    pub fn pixel(&self, n_az: usize, n_el: usize) -> Option<&Pixel> {
        if n_az >= self.camera.pixels_az || n_el >= self.camera.pixels_el {
            return None;
        }
        self.pixels.get(self.camera.index(n_az, n_el))
    }

    /// Every echo with its pixel index, first hits before mirror echoes
    /// within a pixel.
    pub fn echoes(&self) -> impl Iterator<Item = (usize, &Echo)> + '_ {
        self.pixels
            .iter()
            .enumerate()
            .flat_map(|(i, p)| p.first.iter().chain(p.second.iter()).map(move |e| (i, e)))
    }
}

/// Renders `scene` from the radar (see the [module docs](self)): each
/// pixel's first hit and, with [`RenderOptions::second_bounce`], a
/// second-bounce echo. `caster` is built over the scene's mesh; `velocity_of(triangle,
/// point)` gives scene-frame velocities, m/s.
///
/// # Errors
/// As [`RenderOptions::validate`]; [`Error::OutOfRange`] for a radar
/// without a transmitter or receiver; [`Error::NotFinite`] when
/// `velocity_of` returns a non-finite velocity.
pub fn render(
    scene: &Scene,
    caster: &(dyn RayCaster + Sync),
    options: &RenderOptions,
    velocity_of: &(dyn Fn(usize, DVec3) -> DVec3 + Sync),
) -> Result<Rendered, Error> {
    options.validate()?;
    let radar = scene.radar();
    let (tx0, rx0) = radar.reference_elements_m()?;
    let o = radar.platform.orientation;
    let shading = scene
        .mesh()
        .material_names()
        .iter()
        .map(|name| options.shading.get(name).copied().unwrap_or_default())
        .collect();
    let frequency_hz = radar.carrier_hz();
    let context = pixel::Context {
        scene,
        caster,
        camera: options.camera,
        shading,
        glint: options.glint,
        second_bounce: options.second_bounce,
        epsilon_m: options.epsilon_m,
        max_distance_m: options.max_distance_m,
        tx0,
        rx0,
        p_tx: o.to_parent(radar.tx_polarization),
        p_rx: o.to_parent(radar.rx_polarization),
        frequency_hz,
        wavelength_m: radar.wave_speed_mps() / frequency_hz,
        velocity_of,
    };
    let camera = options.camera;
    // The directions of S1 eq 4 from each column's and row's sine and
    // cosine (the products `DVec3::from_az_el` forms, so the same values
    // as `Camera::direction`).
    let columns: Vec<(f64, f64)> = (0..camera.pixels_az)
        .map(|n| libm::sincos(camera.azimuth_rad(n)))
        .collect();
    let rows: Vec<(f64, f64)> = (0..camera.pixels_el)
        .map(|n| libm::sincos(camera.elevation_rad(n)))
        .collect();
    // Rows written in place (each row is one chunk of the image).
    let mut pixels = vec![Pixel::default(); camera.len()];
    let row = |(n_el, out): (usize, &mut [Pixel])| -> Result<(), Error> {
        let (se, ce) = rows[n_el];
        for (n_az, p) in out.iter_mut().enumerate() {
            let (sa, ca) = columns[n_az];
            context.pixel_into(n_az, n_el, DVec3::new(ce * ca, ce * sa, se), p)?;
        }
        Ok(())
    };
    let width = camera.pixels_az.max(1);
    if options.parallel {
        pixels.par_chunks_mut(width).enumerate().try_for_each(row)?;
    } else {
        pixels.chunks_mut(width).enumerate().try_for_each(row)?;
    }
    Ok(Rendered { camera, pixels })
}
