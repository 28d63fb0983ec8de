//! Thermal receiver noise: complex white Gaussian noise of variance
//! `k·T·F·fs·R_load·G` per ADC sample (see [`crate::frontend`]), from a
//! seeded ChaCha8 generator (`rand_chacha`), so that the same seed and frame
//! give bit-identical noise on every run.
//!
//! Noise is added to the **raw** cube, per receiver, chirp and sample; the
//! virtual channels decoded from one receiver therefore carry that
//! receiver's noise (TDM picks its chirps, CDM combines them). For FDM every
//! dechirp stream gets independent noise: the streams' IF bands map to
//! disjoint RF bands when the carrier step is at least the sampled bandwidth.

use num_complex::{Complex, Complex32};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};

use crate::config::RadarConfig;
use crate::error::{Error, buffer_len, non_negative};

/// A deterministic source of complex Gaussian samples.
///
/// # Examples
/// ```
/// use beatsim::noise::NoiseSource;
/// use num_complex::{Complex, Complex32};
/// let mut a = [Complex::new(0.0, 0.0); 4];
/// let mut b = a;
/// NoiseSource::new(7, 0).add_complex_gaussian(2.0, &mut a).unwrap();
/// NoiseSource::new(7, 0).add_complex_gaussian(2.0, &mut b).unwrap();
/// assert_eq!(a, b);
/// ```
#[derive(Clone, Debug)]
pub struct NoiseSource {
    rng: ChaCha8Rng,
}

impl NoiseSource {
    /// A source for `seed`; `stream` (e.g. the frame index) selects an
    /// independent ChaCha stream, so frames can be generated in any order.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        NoiseSource { rng }
    }

    /// Adds `CN(0, variance_v2)` noise to an f32 cube through the
    /// vectorized kernel ([`beatsim_kernels::noise`]): eight xoshiro128+
    /// lanes seeded from this source's ChaCha8 stream draw two words per
    /// sample, polar Box–Muller in turns. A different (faster) stream of
    /// deviates than [`add_complex_gaussian`](Self::add_complex_gaussian),
    /// equally deterministic.
    ///
    /// # Errors
    /// [`Error::NotFinite`] / [`Error::Negative`] for a bad variance.
    pub fn add_complex_gaussian_f32(
        &mut self,
        variance_v2: f64,
        out: &mut [Complex32],
    ) -> Result<(), Error> {
        let sigma = libm::sqrt(non_negative("noise variance", variance_v2)?) as f32;
        // ChaCha8 seeds the kernel's eight xoshiro128+ lanes, which draw
        // the two words of every sample.
        let mut seed = [0u32; 32];
        self.rng.fill_bytes(bytemuck::cast_slice_mut(&mut seed));
        let mut lanes = beatsim_kernels::noise::NoiseLanes::from_seed_words(seed);
        beatsim_kernels::noise::add_complex_gaussian_lanes(&mut lanes, sigma, out)?;
        Ok(())
    }

    /// One standard normal deviate.
    pub fn standard_normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    /// Adds circular complex Gaussian noise `CN(0, variance_v2)` to `out`
    /// (each of I and Q has variance `variance_v2 / 2`).
    ///
    /// # Errors
    /// [`Error::NotFinite`] / [`Error::Negative`] for a bad variance.
    pub fn add_complex_gaussian(
        &mut self,
        variance_v2: f64,
        out: &mut [Complex<f64>],
    ) -> Result<(), Error> {
        let sigma = libm::sqrt(non_negative("noise variance", variance_v2)? / 2.0);
        for x in out.iter_mut() {
            let re = self.standard_normal();
            let im = self.standard_normal();
            *x += Complex::new(sigma * re, sigma * im);
        }
        Ok(())
    }
}

/// Adds the front end's thermal noise to a raw cube of `config`'s raw shape,
/// for frame `frame` of a run with seed `seed`.
///
/// # Errors
/// [`Error::BufferSize`] when `raw` does not match [`RadarConfig::raw_shape`].
pub fn add_thermal_noise(
    config: &RadarConfig,
    seed: u64,
    frame: u64,
    raw: &mut [Complex<f64>],
) -> Result<(), Error> {
    buffer_len("raw cube", config.raw_shape().len(), raw.len())?;
    let variance = config
        .front_end()
        .noise_variance_v2(config.waveform().sample_rate_hz());
    NoiseSource::new(seed, frame).add_complex_gaussian(variance, raw)
}

/// Adds the front end's thermal noise to an f32 raw cube (the vectorized
/// generator; see [`NoiseSource::add_complex_gaussian_f32`]).
///
/// # Errors
/// [`Error::BufferSize`] when `raw` does not match [`RadarConfig::raw_shape`].
pub fn add_thermal_noise_f32(
    config: &RadarConfig,
    seed: u64,
    frame: u64,
    raw: &mut [Complex32],
) -> Result<(), Error> {
    buffer_len("raw cube", config.raw_shape().len(), raw.len())?;
    let variance = config
        .front_end()
        .noise_variance_v2(config.waveform().sample_rate_hz());
    NoiseSource::new(seed, frame).add_complex_gaussian_f32(variance, raw)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn different_streams_differ() {
        let mut a = [Complex::new(0.0, 0.0); 8];
        let mut b = a;
        NoiseSource::new(1, 0)
            .add_complex_gaussian(1.0, &mut a)
            .unwrap();
        NoiseSource::new(1, 1)
            .add_complex_gaussian(1.0, &mut b)
            .unwrap();
        assert_ne!(a, b);
    }

    #[test]
    fn sample_variance_matches_within_statistics() {
        // 2·10⁵ complex samples: the estimate of E|n|² has relative standard
        // deviation 1/√N ≈ 0.22 %; allow 5σ = 1.1 %.
        const N: usize = 200_000;
        let mut src = NoiseSource::new(42, 3);
        let mut acc = 0.0;
        let mut mean = Complex::new(0.0, 0.0);
        let mut buf = [Complex::new(0.0, 0.0); 1000];
        for _ in 0..N / 1000 {
            buf.fill(Complex::new(0.0, 0.0));
            src.add_complex_gaussian(3.0, &mut buf).unwrap();
            for x in &buf {
                acc += x.norm_sqr();
                mean += *x;
            }
        }
        let var = acc / N as f64;
        assert!(
            (var / 3.0 - 1.0).abs() < 5.0 / libm::sqrt(N as f64),
            "{var}"
        );
        // Zero mean: |mean| has standard deviation √(3/N).
        assert!((mean / N as f64).norm() < 5.0 * libm::sqrt(3.0 / N as f64));
    }

    #[test]
    fn rejects_negative_variance() {
        let mut buf = [Complex::new(0.0, 0.0); 1];
        assert!(
            NoiseSource::new(0, 0)
                .add_complex_gaussian(-1.0, &mut buf)
                .is_err()
        );
        assert!(
            NoiseSource::new(0, 0)
                .add_complex_gaussian(f64::NAN, &mut buf)
                .is_err()
        );
    }
}
