//! Structural similarity: the global form (S3 eq 14) and the standard
//! windowed form (Wang, Bovik, Sheikh, Simoncelli 2004).

use super::{Image, MetricError, Pixel, mean, same_size};

/// Side of the windowed SSIM's Gaussian window, pixels.
pub const SSIM_WINDOW: usize = 11;
/// Standard deviation of the windowed SSIM's Gaussian window, pixels.
pub const SSIM_WINDOW_SIGMA: f64 = 1.5;

/// The stabilising constants `C₁ = (K₁L)²`, `C₂ = (K₂L)²`.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::SsimConstants;
/// let c = SsimConstants::wang2004(255.0).unwrap();
/// assert!((c.c1() - 6.5025).abs() < 1e-12 && (c.c2() - 58.5225).abs() < 1e-12);
/// assert_eq!(SsimConstants::NONE.c1(), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SsimConstants {
    k1: f64,
    k2: f64,
    dynamic_range: f64,
}

impl SsimConstants {
    /// No constants: S3 eq 14 exactly as printed (`C₁ = C₂ = 0`); flat
    /// images then have a zero denominator.
    pub const NONE: SsimConstants = SsimConstants {
        k1: 0.0,
        k2: 0.0,
        dynamic_range: 0.0,
    };

    /// Constants `K₁`, `K₂` and the dynamic range `L` of the pixel values
    /// (max − min that the image format can hold, e.g. 255, or the span of
    /// a dB map).
    ///
    /// # Errors
    /// [`MetricError::BadParameter`] for a negative or non-finite value.
    pub fn new(k1: f64, k2: f64, dynamic_range: f64) -> Result<Self, MetricError> {
        for (parameter, v) in [("k1", k1), ("k2", k2), ("dynamic_range", dynamic_range)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(MetricError::BadParameter { parameter });
            }
        }
        Ok(SsimConstants {
            k1,
            k2,
            dynamic_range,
        })
    }

    /// Wang et al. 2004: `K₁ = 0.01`, `K₂ = 0.03`.
    ///
    /// # Errors
    /// [`MetricError::BadParameter`] for a negative or non-finite range.
    pub fn wang2004(dynamic_range: f64) -> Result<Self, MetricError> {
        SsimConstants::new(0.01, 0.03, dynamic_range)
    }

    /// `C₁ = (K₁L)²`.
    pub fn c1(&self) -> f64 {
        let x = self.k1 * self.dynamic_range;
        x * x
    }

    /// `C₂ = (K₂L)²`.
    pub fn c2(&self) -> f64 {
        let x = self.k2 * self.dynamic_range;
        x * x
    }
}

/// SSIM from the five moments.
fn formula(stats: [f64; 5], constants: &SsimConstants) -> Result<f64, MetricError> {
    let [ma, mb, va, vb, cov] = stats;
    let (c1, c2) = (constants.c1(), constants.c2());
    let den = (ma * ma + mb * mb + c1) * (va + vb + c2);
    if den == 0.0 {
        return Err(MetricError::Degenerate {
            what: "SSIM denominator (flat images without constants)",
        });
    }
    Ok((2.0 * ma * mb + c1) * (2.0 * cov + c2) / den)
}

/// Global SSIM, S3 eq 14 with Wang's stabilising constants:
/// `SSIM = (2μ_aμ_b + C₁)(2σ_ab + C₂) / ((μ_a² + μ_b² + C₁)(σ_a² + σ_b² + C₂))`
/// with the means, variances and covariance of the whole images
/// (population moments, `1/N`). [`SsimConstants::NONE`] gives eq 14 as
/// printed. Symmetric; 1 for identical images; for `b = s·a` (s > 0) and
/// no constants it is `(2s/(1 + s²))²`.
///
/// # Errors
/// [`MetricError::SizeMismatch`]; [`MetricError::Degenerate`] for a zero
/// denominator (only possible when `C₁` or `C₂` is 0).
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{ssim_global, Image, SsimConstants};
/// let a = [1.0, 2.0, 3.0, 4.0];
/// let b = [2.0, 4.0, 6.0, 8.0];
/// let (a, b) = (Image::new(&a, 2, 2).unwrap(), Image::new(&b, 2, 2).unwrap());
/// let s = ssim_global(a, b, SsimConstants::NONE).unwrap();
/// assert!((s - 0.64).abs() < 1e-15); // (2·2/(1 + 4))²
/// ```
pub fn ssim_global<T: Pixel>(
    a: Image<'_, T>,
    b: Image<'_, T>,
    constants: SsimConstants,
) -> Result<f64, MetricError> {
    same_size(&a, &b)?;
    let (ma, mb) = (mean(&a), mean(&b));
    let (mut va, mut vb, mut cov) = (0.0, 0.0, 0.0);
    for (x, y) in a.values().zip(b.values()) {
        let (x, y) = (x - ma, y - mb);
        va += x * x;
        vb += y * y;
        cov += x * y;
    }
    let n = a.len() as f64;
    formula([ma, mb, va / n, vb / n, cov / n], &constants)
}

/// The normalised 11 × 11 Gaussian window, `w[j·11 + i]`.
fn gaussian_window() -> [f64; SSIM_WINDOW * SSIM_WINDOW] {
    let mut w = [0.0; SSIM_WINDOW * SSIM_WINDOW];
    let half = (SSIM_WINDOW / 2) as f64;
    let mut sum = 0.0;
    for (k, x) in w.iter_mut().enumerate() {
        let (i, j) = (
            (k % SSIM_WINDOW) as f64 - half,
            (k / SSIM_WINDOW) as f64 - half,
        );
        *x = libm::exp(-(i * i + j * j) / (2.0 * SSIM_WINDOW_SIGMA * SSIM_WINDOW_SIGMA));
        sum += *x;
    }
    for x in w.iter_mut() {
        *x /= sum;
    }
    w
}

/// Size of the windowed SSIM map, `(width − 10, height − 10)`.
fn map_size<T: Pixel>(a: &Image<'_, T>) -> Result<(usize, usize), MetricError> {
    if a.width < SSIM_WINDOW || a.height < SSIM_WINDOW {
        return Err(MetricError::TooSmall {
            size: (a.width, a.height),
            min: SSIM_WINDOW,
        });
    }
    Ok((a.width - SSIM_WINDOW + 1, a.height - SSIM_WINDOW + 1))
}

/// Windowed SSIM map into `out` (`(width − 10)·(height − 10)` values,
/// row-major, one per window position fully inside the image); returns its
/// mean, the mean SSIM of [`ssim_windowed`].
///
/// # Errors
/// As [`ssim_windowed`]; [`MetricError::BufferSize`] for a wrong `out`.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{ssim_windowed_map, Image, SsimConstants};
/// let a = [1.0_f32; 12 * 11];
/// let b = [3.0_f32; 12 * 11];
/// let (a, b) = (Image::new(&a, 12, 11).unwrap(), Image::new(&b, 12, 11).unwrap());
/// let c = SsimConstants::wang2004(1.0).unwrap();
/// let mut map = [0.0; 2]; // (12 − 10) × (11 − 10) window positions
/// let mean = ssim_windowed_map(a, b, c, &mut map).unwrap();
/// // Flat images: (2·1·3 + C₁)/(1 + 9 + C₁).
/// assert!((mean - (6.0 + 1e-4) / (10.0 + 1e-4)).abs() < 1e-6);
/// ```
pub fn ssim_windowed_map<T: Pixel>(
    a: Image<'_, T>,
    b: Image<'_, T>,
    constants: SsimConstants,
    out: &mut [f64],
) -> Result<f64, MetricError> {
    same_size(&a, &b)?;
    let (mw, mh) = map_size(&a)?;
    if out.len() != mw * mh {
        return Err(MetricError::BufferSize {
            expected: mw * mh,
            actual: out.len(),
        });
    }
    let w = gaussian_window();
    let mut sum = 0.0;
    for y in 0..mh {
        for x in 0..mw {
            let s = window_ssim(&a, &b, &w, x, y, &constants)?;
            out[y * mw + x] = s;
            sum += s;
        }
    }
    Ok(sum / (mw * mh) as f64)
}

/// Mean SSIM over 11 × 11 Gaussian windows (σ = 1.5, weights summing to
/// 1), the standard form of Wang et al. 2004: at each window position fully
/// inside the image the local weighted means `μ = Σ w x`, variances
/// `σ² = Σ w (x − μ)²` and covariance `σ_ab = Σ w (a − μ_a)(b − μ_b)` enter
/// the SSIM formula; the result is the mean over the
/// `(width − 10)·(height − 10)` positions. Use
/// [`SsimConstants::wang2004`]`(L)` with the pixels' dynamic range `L` for
/// the standard index. No downsampling is applied. Each position is
/// evaluated directly (two passes over its window, no cancellation);
/// nothing allocates.
///
/// # Errors
/// [`MetricError::SizeMismatch`]; [`MetricError::TooSmall`] below 11 × 11;
/// [`MetricError::Degenerate`] for a zero denominator (flat windows with
/// zero constants).
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{ssim_windowed, Image, SsimConstants};
/// let a: Vec<f64> = (0..16 * 16).map(|k| ((k * 37) % 101) as f64).collect();
/// let img = Image::new(&a, 16, 16).unwrap();
/// let c = SsimConstants::wang2004(100.0).unwrap();
/// assert!((ssim_windowed(img, img, c).unwrap() - 1.0).abs() < 1e-15);
/// ```
pub fn ssim_windowed<T: Pixel>(
    a: Image<'_, T>,
    b: Image<'_, T>,
    constants: SsimConstants,
) -> Result<f64, MetricError> {
    same_size(&a, &b)?;
    let (mw, mh) = map_size(&a)?;
    let w = gaussian_window();
    let mut sum = 0.0;
    for y in 0..mh {
        for x in 0..mw {
            sum += window_ssim(&a, &b, &w, x, y, &constants)?;
        }
    }
    Ok(sum / (mw * mh) as f64)
}

/// SSIM of the window whose top-left pixel is `(x0, y0)`.
fn window_ssim<T: Pixel>(
    a: &Image<'_, T>,
    b: &Image<'_, T>,
    w: &[f64; SSIM_WINDOW * SSIM_WINDOW],
    x0: usize,
    y0: usize,
    constants: &SsimConstants,
) -> Result<f64, MetricError> {
    let (pa, pb, width) = (a.pixels, b.pixels, a.width);
    let at = |p: &[T], k: usize| {
        let (i, j) = (k % SSIM_WINDOW, k / SSIM_WINDOW);
        p[(y0 + j) * width + x0 + i].to_f64()
    };
    let (mut ma, mut mb) = (0.0, 0.0);
    for (k, wk) in w.iter().enumerate() {
        ma += wk * at(pa, k);
        mb += wk * at(pb, k);
    }
    let (mut va, mut vb, mut cov) = (0.0, 0.0, 0.0);
    for (k, wk) in w.iter().enumerate() {
        let (da, db) = (at(pa, k) - ma, at(pb, k) - mb);
        va += wk * da * da;
        vb += wk * db * db;
        cov += wk * da * db;
    }
    formula([ma, mb, va, vb, cov], constants)
}
