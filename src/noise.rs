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
    /// The f32 kernel's lanes, seeded from `rng` on first use.
    lanes: Option<beatsim_kernels::noise::NoiseLanes>,
    /// Words of a block split across calls: `(radius, phase)` pairs
    /// interleaved, `leftover_len` pairs from `leftover_start`.
    leftover: [u32; 16],
    leftover_start: usize,
    leftover_len: usize,
}

impl NoiseSource {
    /// A source for `seed`; `stream` (e.g. the frame index) selects an
    /// independent ChaCha stream, so frames can be generated in any order.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        NoiseSource {
            rng,
            lanes: None,
            leftover: [0; 16],
            leftover_start: 0,
            leftover_len: 0,
        }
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
        use beatsim_kernels::noise::{
            NoiseLanes, add_complex_gaussian, add_complex_gaussian_lanes,
        };
        // ChaCha8 seeds the kernel's eight xoshiro128+ lanes once; they then
        // draw the two words of every sample. The stream is the same however
        // the samples are split across calls: a block of 8 cut by the end of
        // one call is finished from its saved words by the next.
        let rng = &mut self.rng;
        let lanes = self.lanes.get_or_insert_with(|| {
            let mut seed = [0u32; 32];
            rng.fill_bytes(bytemuck::cast_slice_mut(&mut seed));
            NoiseLanes::from_seed_words(seed)
        });
        let first = self.leftover_len.min(out.len());
        let (head, rest) = out.split_at_mut(first);
        let words = &self.leftover[2 * self.leftover_start..2 * (self.leftover_start + first)];
        add_complex_gaussian(words, sigma, head)?;
        self.leftover_start += first;
        self.leftover_len -= first;
        let whole = rest.len() / 8 * 8;
        let (body, tail) = rest.split_at_mut(whole);
        add_complex_gaussian_lanes(lanes, sigma, body)?;
        if !tail.is_empty() {
            let [radius, phase] = lanes.next_block_words();
            for i in 0..8 {
                self.leftover[2 * i] = radius[i];
                self.leftover[2 * i + 1] = phase[i];
            }
            add_complex_gaussian(&self.leftover[..2 * tail.len()], sigma, tail)?;
            self.leftover_start = tail.len();
            self.leftover_len = 8 - tail.len();
        }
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
    fn f32_noise_does_not_depend_on_how_the_samples_are_split() {
        let mut whole = [Complex32::new(0.0, 0.0); 61];
        NoiseSource::new(5, 1)
            .add_complex_gaussian_f32(2.0, &mut whole)
            .unwrap();
        let mut pieces = [Complex32::new(0.0, 0.0); 61];
        let mut src = NoiseSource::new(5, 1);
        let mut start = 0;
        for len in [3, 13, 0, 8, 1, 7, 29] {
            src.add_complex_gaussian_f32(2.0, &mut pieces[start..start + len])
                .unwrap();
            start += len;
        }
        assert_eq!(start, 61);
        let bits = |v: &[Complex32]| {
            v.iter()
                .map(|z| (z.re.to_bits(), z.im.to_bits()))
                .collect::<std::vec::Vec<_>>()
        };
        assert_eq!(bits(&whole), bits(&pieces));
    }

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
