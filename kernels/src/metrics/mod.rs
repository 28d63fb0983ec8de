//! Image similarity metrics for comparing radar images (range-Doppler,
//! range-time, Doppler-time maps), S3 eqs 13–16: NMSE, SSIM (global and
//! windowed), NCC and mutual information.
//!
//! Images are row-major slices of `f32` or `f64` with a width and a height
//! ([`Image`]); every sum is accumulated in f64. Nothing allocates: the
//! histogram of [`mutual_information`] is a caller buffer.
//!
//! | metric | definition | identical images |
//! |---|---|---|
//! | [`nmse`] (eq 13) | `‖x̃ − x‖² / ‖x‖²`, x the reference (measured) image | 0 |
//! | [`ssim_global`] (eq 14) | `(2μ_x̃μ_x + C₁)(2σ_x̃x + C₂) / ((μ_x̃² + μ_x² + C₁)(σ_x̃² + σ_x² + C₂))` over the whole image | 1 |
//! | [`ssim_windowed`] | mean of the same over 11 × 11 Gaussian windows (σ = 1.5), Wang et al. 2004 | 1 |
//! | [`ncc`] (eq 15) | `Σ x̃∘x / (‖x̃‖ ‖x‖)` | 1 |
//! | [`ncc_zero_mean`] | the same after subtracting each image's mean (Pearson) | 1 |
//! | [`mutual_information`] (eq 16) | `Σ p(x, y) log(p(x, y)/(p(x)p(y)))` over a joint histogram | the binned entropy |
//!
//! Moments are population moments (`1/N`, window weights summing to 1).
//!
//! # Histogram binning
//! [`entropy`] and [`mutual_information`] bin each image on its own range:
//! `B` equal-width bins over `[min, max]` of that image, pixel `v` in bin
//! `⌊(v − min)/(max − min)·B⌋`, the maximum in the last bin; a flat image
//! puts every pixel in bin 0. Probabilities are relative frequencies
//! `count/N` (S3: "the frequency of occurrence of the pixel value"); the
//! logarithm is natural (nats) or base 2 (bits), [`LogBase`].
//!
//! The plug-in estimate is biased upwards: for independent images `2N·MI`
//! (in nats) is asymptotically χ² with `(B − 1)²` degrees of freedom (the
//! G-test statistic), so `E[MI] ≈ (B − 1)²/(2N)` nats with standard
//! deviation `√2·(B − 1)/(2N)` (N pixels, expected counts per cell `N/B²`
//! large).

mod info;
mod ssim;

pub use info::{LogBase, entropy, mutual_information, mutual_information_counts_len};
pub use ssim::{
    SSIM_WINDOW, SSIM_WINDOW_SIGMA, SsimConstants, ssim_global, ssim_windowed, ssim_windowed_map,
};

use core::fmt;

/// What was wrong with the input of a metric.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{Image, MetricError};
/// let err = Image::new(&[1.0_f64, 2.0, 3.0], 2, 2).unwrap_err();
/// assert_eq!(err, MetricError::LengthMismatch { expected: 4, actual: 3 });
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MetricError {
    /// Width or height is zero.
    Empty,
    /// The pixel slice does not hold `width·height` pixels.
    LengthMismatch {
        /// `width·height`.
        expected: usize,
        /// Pixels given.
        actual: usize,
    },
    /// The two images differ in size.
    SizeMismatch {
        /// Size of the first image, `(width, height)`.
        first: (usize, usize),
        /// Size of the second image.
        second: (usize, usize),
    },
    /// A pixel is NaN or infinite.
    NotFinite {
        /// Index of the first such pixel.
        index: usize,
    },
    /// The image is smaller than the metric's window.
    TooSmall {
        /// Size given, `(width, height)`.
        size: (usize, usize),
        /// Smallest admissible width and height.
        min: usize,
    },
    /// The metric's denominator is zero (e.g. an all-zero reference in
    /// NMSE, a zero image in NCC, flat images in SSIM without constants).
    Degenerate {
        /// Which quantity is zero.
        what: &'static str,
    },
    /// A parameter is NaN, infinite, negative or zero where it must not be.
    BadParameter {
        /// Name of the parameter.
        parameter: &'static str,
    },
    /// A caller buffer has the wrong length.
    BufferSize {
        /// Required length.
        expected: usize,
        /// Length given.
        actual: usize,
    },
}

impl fmt::Display for MetricError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            MetricError::Empty => write!(f, "image has zero width or height"),
            MetricError::LengthMismatch { expected, actual } => {
                write!(f, "image holds {actual} pixels, width·height = {expected}")
            }
            MetricError::SizeMismatch { first, second } => write!(
                f,
                "image sizes differ: {}×{} vs {}×{}",
                first.0, first.1, second.0, second.1
            ),
            MetricError::NotFinite { index } => write!(f, "pixel {index} is NaN or infinite"),
            MetricError::TooSmall { size, min } => write!(
                f,
                "image {}×{} is smaller than the {min}×{min} window",
                size.0, size.1
            ),
            MetricError::Degenerate { what } => write!(f, "degenerate input: {what} is zero"),
            MetricError::BadParameter { parameter } => write!(f, "bad parameter `{parameter}`"),
            MetricError::BufferSize { expected, actual } => {
                write!(f, "buffer holds {actual} elements, {expected} are required")
            }
        }
    }
}

impl core::error::Error for MetricError {}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A pixel type: `f32` or `f64`.
pub trait Pixel: Copy + sealed::Sealed {
    /// The value as f64.
    fn to_f64(self) -> f64;
}

impl Pixel for f32 {
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

impl Pixel for f64 {
    fn to_f64(self) -> f64 {
        self
    }
}

/// A validated, borrowed, row-major image: `pixels[y·width + x]`, every
/// pixel finite.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::Image;
/// let px = [0.0_f32, 1.0, 2.0, 3.0, 4.0, 5.0];
/// let img = Image::new(&px, 3, 2).unwrap();
/// assert_eq!(img.get(2, 1), Some(5.0));
/// assert_eq!(img.get(3, 0), None);
/// assert!(Image::new(&[f32::NAN], 1, 1).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Image<'a, T: Pixel> {
    pixels: &'a [T],
    width: usize,
    height: usize,
}

impl<'a, T: Pixel> Image<'a, T> {
    /// Wraps `pixels` as a `width × height` image.
    ///
    /// # Errors
    /// [`MetricError::Empty`] for a zero dimension,
    /// [`MetricError::LengthMismatch`] unless `pixels.len() = width·height`,
    /// [`MetricError::NotFinite`] for a NaN or infinite pixel.
    pub fn new(pixels: &'a [T], width: usize, height: usize) -> Result<Self, MetricError> {
        if width == 0 || height == 0 {
            return Err(MetricError::Empty);
        }
        let expected = width
            .checked_mul(height)
            .ok_or(MetricError::LengthMismatch {
                expected: usize::MAX,
                actual: pixels.len(),
            })?;
        if pixels.len() != expected {
            return Err(MetricError::LengthMismatch {
                expected,
                actual: pixels.len(),
            });
        }
        if let Some(index) = pixels.iter().position(|p| !p.to_f64().is_finite()) {
            return Err(MetricError::NotFinite { index });
        }
        Ok(Image {
            pixels,
            width,
            height,
        })
    }

    /// Width (pixels per row).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height (rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixels, row-major.
    pub fn pixels(&self) -> &'a [T] {
        self.pixels
    }

    /// Pixel `(x, y)` as f64 (column `x`, row `y`); `None` outside the image.
    pub fn get(&self, x: usize, y: usize) -> Option<f64> {
        if x < self.width && y < self.height {
            Some(self.pixels[y * self.width + x].to_f64())
        } else {
            None
        }
    }

    /// Number of pixels.
    pub fn len(&self) -> usize {
        self.pixels.len()
    }

    /// Always false: a valid image has at least one pixel.
    pub fn is_empty(&self) -> bool {
        self.pixels.is_empty()
    }

    fn values(&self) -> impl Iterator<Item = f64> + 'a {
        self.pixels.iter().map(|p| p.to_f64())
    }
}

fn same_size<T: Pixel>(a: &Image<'_, T>, b: &Image<'_, T>) -> Result<(), MetricError> {
    if a.width == b.width && a.height == b.height {
        Ok(())
    } else {
        Err(MetricError::SizeMismatch {
            first: (a.width, a.height),
            second: (b.width, b.height),
        })
    }
}

fn mean(a: &Image<'_, impl Pixel>) -> f64 {
    a.values().sum::<f64>() / a.len() as f64
}

/// Normalised mean square error, S3 eq 13:
/// `NMSE = ‖x̃ − x‖₂² / ‖x‖₂² = Σ(x̃ᵢ − xᵢ)² / Σxᵢ²`, normalised by the
/// energy of the **reference** image `x` (S3: the measured image χ; the
/// estimate x̃ is the simulated χ̃). Not symmetric. A scaled copy `x̃ = s·x`
/// gives `(s − 1)²`.
///
/// # Errors
/// [`MetricError::SizeMismatch`]; [`MetricError::Degenerate`] for an
/// all-zero reference.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{nmse, Image};
/// let x = [1.0, 2.0, 3.0, 4.0];
/// let y = [2.0, 4.0, 6.0, 8.0];
/// let (x, y) = (Image::new(&x, 2, 2).unwrap(), Image::new(&y, 2, 2).unwrap());
/// assert_eq!(nmse(y, x).unwrap(), 1.0); // (2 − 1)²
/// ```
pub fn nmse<T: Pixel>(estimate: Image<'_, T>, reference: Image<'_, T>) -> Result<f64, MetricError> {
    same_size(&estimate, &reference)?;
    let (mut err, mut energy) = (0.0, 0.0);
    for (e, r) in estimate.values().zip(reference.values()) {
        err += (e - r) * (e - r);
        energy += r * r;
    }
    if energy == 0.0 {
        return Err(MetricError::Degenerate {
            what: "reference energy",
        });
    }
    Ok(err / energy)
}

/// Normalised cross-correlation, S3 eq 15 as derived:
/// `NCC = Σᵢ x̃ᵢxᵢ / (‖x̃‖₂ ‖x‖₂)`, the Hadamard product `x̃∘x` summed over
/// the pixels over the product of the Frobenius norms. In `[−1, 1]`
/// (Cauchy–Schwarz); 1 for any positive multiple, −1 for any negative one.
///
/// *Seed correction:* the extracted eq 15 reads `‖x∘x̃‖₂² / (‖x‖₂² ‖x̃‖₂²)`,
/// which is `Σx⁴/(Σx²)²` for identical images (`1/N` for a flat one) and
/// can never be negative; the inner-product form is the one for which S3's
/// NCC ≈ 1 for matching images holds. No mean is removed (eq 15 has none);
/// [`ncc_zero_mean`] is the mean-removed (Pearson) variant.
///
/// # Errors
/// [`MetricError::SizeMismatch`]; [`MetricError::Degenerate`] when an
/// image is all zero.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{ncc, Image};
/// let x = [1.0_f32, 2.0, 3.0];
/// let y = [-2.0_f32, -4.0, -6.0];
/// let (x, y) = (Image::new(&x, 3, 1).unwrap(), Image::new(&y, 3, 1).unwrap());
/// assert!((ncc(x, y).unwrap() + 1.0).abs() < 1e-15);
/// ```
pub fn ncc<T: Pixel>(a: Image<'_, T>, b: Image<'_, T>) -> Result<f64, MetricError> {
    same_size(&a, &b)?;
    correlation(&a, &b, 0.0, 0.0)
}

/// Zero-mean normalised cross-correlation (Pearson correlation of the
/// pixels): `Σ(x̃ᵢ − μ_x̃)(xᵢ − μ_x) / √(Σ(x̃ᵢ − μ_x̃)² Σ(xᵢ − μ_x)²)`;
/// invariant to gain and offset, −1 for `x̃ = c − s·x` (s > 0).
///
/// # Errors
/// [`MetricError::SizeMismatch`]; [`MetricError::Degenerate`] when an
/// image is flat.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{ncc, ncc_zero_mean, Image};
/// let x = [1.0, 2.0, 3.0];
/// let y = [9.0, 8.0, 7.0]; // 10 − x: inverted, but positive
/// let (x, y) = (Image::new(&x, 3, 1).unwrap(), Image::new(&y, 3, 1).unwrap());
/// assert!((ncc_zero_mean(x, y).unwrap() + 1.0).abs() < 1e-15);
/// assert!(ncc(x, y).unwrap() > 0.0);
/// ```
pub fn ncc_zero_mean<T: Pixel>(a: Image<'_, T>, b: Image<'_, T>) -> Result<f64, MetricError> {
    same_size(&a, &b)?;
    correlation(&a, &b, mean(&a), mean(&b))
}

fn correlation<T: Pixel>(
    a: &Image<'_, T>,
    b: &Image<'_, T>,
    mean_a: f64,
    mean_b: f64,
) -> Result<f64, MetricError> {
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.values().zip(b.values()) {
        let (x, y) = (x - mean_a, y - mean_b);
        ab += x * y;
        aa += x * x;
        bb += y * y;
    }
    if aa == 0.0 || bb == 0.0 {
        return Err(MetricError::Degenerate { what: "image norm" });
    }
    // Clamp the rounding excursions of |r| past 1.
    Ok((ab / (libm::sqrt(aa) * libm::sqrt(bb))).clamp(-1.0, 1.0))
}
