//! Histogram entropy and mutual information (S3 eq 16); binning and bias
//! are described in the [`metrics`](crate::metrics#histogram-binning) docs.

use super::{Image, MetricError, Pixel, same_size};

/// Unit of the logarithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LogBase {
    /// Natural logarithm: nats (the default).
    #[default]
    Nats,
    /// Base-2 logarithm: bits.
    Bits,
}

impl LogBase {
    fn ln_scale(self) -> f64 {
        match self {
            LogBase::Nats => 1.0,
            LogBase::Bits => core::f64::consts::LOG2_E,
        }
    }
}

/// Length of the counts buffer [`mutual_information`] needs for `bins`
/// bins: `B² + 2B` (joint histogram, then the two marginals).
pub const fn mutual_information_counts_len(bins: usize) -> usize {
    bins * bins + 2 * bins
}

fn range<T: Pixel>(a: &Image<'_, T>) -> (f64, f64) {
    a.values()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

/// Bin index of `v` among `bins` equal-width bins over `[lo, hi]`.
fn bin(v: f64, lo: f64, hi: f64, bins: usize) -> usize {
    if hi <= lo {
        return 0;
    }
    let k = ((v - lo) / (hi - lo) * bins as f64) as usize;
    k.min(bins - 1)
}

fn check_bins(bins: usize, counts: &[usize], needed: usize) -> Result<(), MetricError> {
    if bins == 0 {
        return Err(MetricError::BadParameter { parameter: "bins" });
    }
    if counts.len() != needed {
        return Err(MetricError::BufferSize {
            expected: needed,
            actual: counts.len(),
        });
    }
    Ok(())
}

/// Entropy `H = −Σ p log p` of an image's `bins`-bin histogram (binning as
/// in [the module docs](crate::metrics#histogram-binning)); `counts` holds `bins` elements and receives
/// the histogram.
///
/// # Errors
/// [`MetricError::BadParameter`] for `bins = 0`, [`MetricError::BufferSize`]
/// for a wrong `counts` length.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{entropy, Image, LogBase};
/// let px = [0.0, 1.0, 2.0, 3.0];
/// let img = Image::new(&px, 4, 1).unwrap();
/// let mut counts = [0usize; 4];
/// // Four equally likely bins: 2 bits.
/// assert!((entropy(img, 4, LogBase::Bits, &mut counts).unwrap() - 2.0).abs() < 1e-15);
/// ```
pub fn entropy<T: Pixel>(
    image: Image<'_, T>,
    bins: usize,
    base: LogBase,
    counts: &mut [usize],
) -> Result<f64, MetricError> {
    check_bins(bins, counts, bins)?;
    counts.fill(0);
    let (lo, hi) = range(&image);
    for v in image.values() {
        counts[bin(v, lo, hi, bins)] += 1;
    }
    let n = image.len() as f64;
    let mut h = 0.0;
    for &c in counts.iter() {
        if c > 0 {
            let p = c as f64 / n;
            h -= p * libm::log(p);
        }
    }
    Ok(h * base.ln_scale())
}

/// Mutual information, S3 eq 16:
/// `MI = Σ_{x,y} p(x, y) log(p(x, y) / (p(x) p(y)))` over the joint
/// `bins × bins` histogram of the pixel pairs (binning as in
/// [the module docs](crate::metrics#histogram-binning)), empty cells contributing 0. Symmetric; 0 for
/// independent histograms; `MI(a, a)` is the binned [`entropy`] of `a`.
///
/// `counts` holds [`mutual_information_counts_len`]`(bins)` elements and
/// receives the joint histogram `counts[i_a·B + i_b]` followed by the
/// marginals of `a` and of `b`.
///
/// # Errors
/// [`MetricError::SizeMismatch`]; [`MetricError::BadParameter`] for
/// `bins = 0`; [`MetricError::BufferSize`] for a wrong `counts` length.
///
/// # Examples
/// ```
/// use beatsim_kernels::metrics::{mutual_information, mutual_information_counts_len, Image, LogBase};
/// let a = [0.0_f32, 0.0, 1.0, 1.0];
/// let b = [5.0_f32, 5.0, 7.0, 7.0];
/// let (a, b) = (Image::new(&a, 2, 2).unwrap(), Image::new(&b, 2, 2).unwrap());
/// let mut counts = [0usize; mutual_information_counts_len(2)];
/// // b is a function of a: MI = H(a) = 1 bit.
/// let mi = mutual_information(a, b, 2, LogBase::Bits, &mut counts).unwrap();
/// assert!((mi - 1.0).abs() < 1e-15);
/// ```
pub fn mutual_information<T: Pixel>(
    a: Image<'_, T>,
    b: Image<'_, T>,
    bins: usize,
    base: LogBase,
    counts: &mut [usize],
) -> Result<f64, MetricError> {
    same_size(&a, &b)?;
    check_bins(bins, counts, mutual_information_counts_len(bins))?;
    counts.fill(0);
    let ((la, ha), (lb, hb)) = (range(&a), range(&b));
    let (joint, marginals) = counts.split_at_mut(bins * bins);
    let (pa, pb) = marginals.split_at_mut(bins);
    for (x, y) in a.values().zip(b.values()) {
        let (i, j) = (bin(x, la, ha, bins), bin(y, lb, hb, bins));
        joint[i * bins + j] += 1;
        pa[i] += 1;
        pb[j] += 1;
    }
    let n = a.len() as f64;
    let mut mi = 0.0;
    for i in 0..bins {
        for j in 0..bins {
            let c = joint[i * bins + j];
            if c > 0 {
                // p(x,y)/(p(x)p(y)) = c·N/(n_x·n_y).
                let ratio = c as f64 * n / (pa[i] as f64 * pb[j] as f64);
                mi += c as f64 / n * libm::log(ratio);
            }
        }
    }
    Ok(mi * base.ln_scale())
}
