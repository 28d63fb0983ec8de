//! The backscatter of a pixel: the radar cross-section `σ` of the patch of
//! surface one pixel sees (S1 eq 3's `σ_pixel`).
//!
//! # From a reflectance to a cross-section
//! A surface of bidirectional reflectance `f` (sr⁻¹) scatters, from an
//! element `dA` lit at incidence `θ_i` and seen at `θ_s`, the bistatic
//! cross-section `dσ = 4π·f·cos θ_i·cos θ_s·dA`. A pixel of solid angle
//! `Ω` at unfolded distance `r` sees the patch `A = Ω·r²/cos θ_s` of a
//! face, so
//!
//! `σ_pixel = 4π·f·Ω·r²·cos θ_i`
//!
//! (monostatic: `θ_i = θ_s = θ`), and the received power `∝ σ/r⁴` sums
//! over the pixels of a face to a value independent of the pixel count.
//!
//! # Models ([`Shading`])
//! - [`Shading::Material`]: the diffuse part of the face's [`Material`],
//!   Lambertian (`f = ρ_d/π`) with the albedo `ρ_d = roughness·|Γ(0)|²`
//!   (the fraction of the reflected power the material scatters diffusely,
//!   [`crate::material`]): monostatic `σ = 4·ρ_d·Ω·r²·cos θ`; zero for an
//!   absorber and for a smooth face. The smooth part `1 − roughness` is a
//!   mirror: it returns to the radar only along the face's normal — the
//!   *glint*, added to the one pixel whose cell holds the direction of the
//!   normal from the radar ([`glint_sigma_m2`]) — and is otherwise seen as
//!   mirror images through the second bounce.
//! - [`Shading::Phong`]: the normalised modified Phong reflectance of
//!   optical renderers, `f = ρ_d/π + ρ_s·(n + 2)/(2π)·cosⁿ α`, `α` the angle
//!   between the incoming wave's mirror direction and the way out
//!   (monostatic `α = 2θ`; the lobe is zero for `α ≥ π/2`): a diffuse
//!   weight, a specular weight and a lobe width, the numbers S1's "Blender
//!   parameters" set per material. No glint is added.

use crate::error::Error;
use crate::material::Material;

/// How a face scatters back into a pixel (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Shading {
    /// Lambertian with the face material's diffuse albedo
    /// `roughness·|Γ(0)|²`, plus the glint of its smooth part.
    #[default]
    Material,
    /// Normalised modified Phong reflectance with explicit weights.
    Phong {
        /// Diffuse albedo `ρ_d` (≥ 0).
        diffuse_albedo: f64,
        /// Specular albedo `ρ_s` (≥ 0; `ρ_d + ρ_s ≤ 1` conserves energy).
        specular_albedo: f64,
        /// Lobe exponent `n` (≥ 0; larger is narrower).
        exponent: f64,
    },
}

impl Shading {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::OutOfRange`] for a Phong weight or
    /// exponent that is not finite and non-negative, or weights summing
    /// above 1.
    pub fn validate(&self) -> Result<(), Error> {
        if let Shading::Phong {
            diffuse_albedo,
            specular_albedo,
            exponent,
        } = *self
        {
            for v in [diffuse_albedo, specular_albedo, exponent] {
                if !v.is_finite() {
                    return Err(Error::NotFinite {
                        what: "Phong shading parameter",
                    });
                }
                if v < 0.0 {
                    return Err(Error::OutOfRange {
                        what: "Phong shading parameter",
                        allowed: "non-negative",
                    });
                }
            }
            if diffuse_albedo + specular_albedo > 1.0 {
                return Err(Error::OutOfRange {
                    what: "Phong shading albedos",
                    allowed: "summing to at most 1",
                });
            }
        }
        Ok(())
    }

    /// The reflectance `f`, sr⁻¹, of a face of `material` for `cos_alpha`
    /// = `cos α` (the angle between the incoming wave's mirror direction
    /// and the way out; `cos 2θ` monostatic), `frequency_hz` for the
    /// material's Fresnel coefficients.
    pub fn reflectance_per_sr(
        &self,
        material: &Material,
        cos_alpha: f64,
        frequency_hz: f64,
    ) -> f64 {
        let pi = std::f64::consts::PI;
        match *self {
            Shading::Material => diffuse_albedo(material, frequency_hz) / pi,
            Shading::Phong {
                diffuse_albedo,
                specular_albedo,
                exponent,
            } => {
                // Zero lobe beyond α = π/2 (and for NaN).
                let lobe = if cos_alpha > 0.0 {
                    cos_alpha.min(1.0).powf(exponent)
                } else {
                    0.0
                };
                diffuse_albedo / pi + specular_albedo * (exponent + 2.0) / (2.0 * pi) * lobe
            }
        }
    }

    /// `σ_pixel = 4π·f·Ω·r²·cos θ_i`, m², for a pixel of solid angle
    /// `solid_angle_sr` at unfolded distance `distance_m` on a face lit at
    /// `cos_incidence` = `cos θ_i` (clamped into `[0, 1]`), `cos_alpha` as
    /// in [`reflectance_per_sr`](Self::reflectance_per_sr).
    pub fn pixel_sigma_m2(
        &self,
        material: &Material,
        cos_incidence: f64,
        cos_alpha: f64,
        solid_angle_sr: f64,
        distance_m: f64,
        frequency_hz: f64,
    ) -> f64 {
        let c = cos_incidence.clamp(0.0, 1.0);
        4.0 * std::f64::consts::PI
            * self.reflectance_per_sr(material, cos_alpha, frequency_hz)
            * solid_angle_sr
            * distance_m
            * distance_m
            * c
    }
}

/// The diffuse albedo of a material: `roughness·|Γ(0)|²` (normal-incidence
/// reflectance of its smooth boundary; 1 for a conductor, 0 for an
/// absorber).
pub fn diffuse_albedo(material: &Material, frequency_hz: f64) -> f64 {
    material.roughness() * material.fresnel(1.0, frequency_hz).te.norm_sqr()
}

/// The glint of a face's smooth part: the cross-section that makes the
/// bistatic radar equation over the pixel's legs (`l_tx`, `l_rx`, m) equal
/// to the mirror return over the unfolded specular length `L` (the image
/// method's `(λ/(4πL))²` Friis loss), times the smooth part's reflectance
/// `(1 − roughness)·|Γ(0)|²`: `σ = 4π·l_tx²·l_rx²/L²·(1 − roughness)·|Γ(0)|²`.
pub fn glint_sigma_m2(
    material: &Material,
    l_tx_m: f64,
    l_rx_m: f64,
    specular_length_m: f64,
    frequency_hz: f64,
) -> f64 {
    let smooth = (1.0 - material.roughness()) * material.fresnel(1.0, frequency_hz).te.norm_sqr();
    4.0 * std::f64::consts::PI * (l_tx_m * l_tx_m) * (l_rx_m * l_rx_m)
        / (specular_length_m * specular_length_m)
        * smooth
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lambertian_face_scatters_its_albedo_over_the_hemisphere() {
        // Bistatic f·cos θ_s integrated over the hemisphere is ρ_d: with
        // f = ρ_d/π, ∫ cos θ dΩ = π.
        let m = Material::dielectric(4.0, 0.0, 0.5).unwrap();
        let f = Shading::Material.reflectance_per_sr(&m, 0.3, 60e9);
        assert!((f * std::f64::consts::PI - 0.5 / 9.0).abs() < 1e-15);
        assert_eq!(
            Shading::Material.reflectance_per_sr(&Material::ABSORBER, 1.0, 60e9),
            0.0
        );
        assert_eq!(
            Shading::Material.reflectance_per_sr(&Material::METAL, 1.0, 60e9),
            0.0
        );
    }

    #[test]
    fn the_phong_lobe_is_normalised_at_normal_incidence() {
        // At θ = 0 the lobe (n + 2)/(2π)·cosⁿ α, α the angle from the
        // normal, integrates with cos α over the hemisphere to 1: midpoint
        // rule over α.
        let n = 12.0_f64;
        let steps = 200_000;
        let h = std::f64::consts::FRAC_PI_2 / steps as f64;
        let total: f64 = (0..steps)
            .map(|k| {
                let a = (k as f64 + 0.5) * h;
                (n + 2.0) / (2.0 * std::f64::consts::PI)
                    * a.cos().powf(n)
                    * a.cos()
                    * 2.0
                    * std::f64::consts::PI
                    * a.sin()
                    * h
            })
            .sum();
        assert!((total - 1.0).abs() < 1e-9, "{total}");
        let bad = Shading::Phong {
            diffuse_albedo: 0.7,
            specular_albedo: 0.5,
            exponent: 3.0,
        };
        assert!(bad.validate().is_err());
    }
}
