//! Figures of merit of a window, measured from its coefficients.

use super::Sample;
use crate::error::KernelError;

/// Grid points per DFT bin on which the sidelobes are searched.
const OVERSAMPLE: usize = 32;
/// Golden-section steps refining the highest sidelobe (interval × 0.618⁴⁰).
const REFINE_STEPS: usize = 40;
/// The phasor recurrence of the DTFT is re-seeded every this many samples.
const RESEED: usize = 64;

/// Figures of merit of an `N`-point window `w` (harris 1978), with
/// `W(f) = Σ w[n] e^{−j2πfn/N}` its spectrum at `f` DFT bins:
///
/// - coherent gain `Σw / N` (1 for the rectangular window);
/// - equivalent noise bandwidth `N Σw² / (Σw)²`, bins;
/// - scalloping loss `−20 log₁₀ |W(½)/W(0)|`, dB (positive): the loss of a
///   tone halfway between two bins;
/// - peak sidelobe level `20 log₁₀ max |W(f)/W(0)|` over `f` beyond the
///   first null, dB (negative; −∞ when `|W|` has no minimum below Nyquist,
///   as for `N ≤ 2`).
///
/// The sidelobes are searched on a grid of 1/32 bin from the first null to
/// Nyquist (`|W(−f)| = |W(f)|` for real windows), and the highest is refined
/// by golden-section search, so the level is exact to ≈10⁻⁶ dB. The cost
/// is `O(N²)`; nothing allocates.
///
/// # Examples
/// ```
/// use beatsim_kernels::window::WindowMetrics;
/// let m = WindowMetrics::from_coefficients(&[1.0_f32; 64]).unwrap();
/// assert!((m.enbw_bins - 1.0).abs() < 1e-12);
/// assert!((m.scalloping_loss_db - 3.92).abs() < 0.01);
/// assert!((m.peak_sidelobe_db + 13.26).abs() < 0.01);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowMetrics {
    /// Coherent gain `Σw/N`.
    pub coherent_gain: f64,
    /// Equivalent noise bandwidth, DFT bins.
    pub enbw_bins: f64,
    /// Scalloping loss, dB (positive).
    pub scalloping_loss_db: f64,
    /// Peak sidelobe level, dB relative to the main-lobe peak (negative).
    pub peak_sidelobe_db: f64,
    /// Position of the first null (first minimum of `|W|`), bins: the
    /// main-lobe half width.
    pub first_null_bins: f64,
}

impl WindowMetrics {
    /// Measures the window `coefficients`.
    ///
    /// # Errors
    /// [`KernelError::ZeroLength`] for an empty slice;
    /// [`KernelError::OutOfDomain`] when the coefficients do not have a
    /// finite, nonzero sum (e.g. the symmetric Hann window of length 2).
    pub fn from_coefficients<T: Sample>(coefficients: &[T]) -> Result<Self, KernelError> {
        let n = coefficients.len();
        if n == 0 {
            return Err(KernelError::ZeroLength {
                parameter: "coefficients",
            });
        }
        let sum: f64 = coefficients.iter().map(|v| v.to_f64()).sum();
        let sum_sq: f64 = coefficients.iter().map(|v| v.to_f64() * v.to_f64()).sum();
        if !(sum.is_finite() && sum_sq.is_finite()) || sum == 0.0 {
            return Err(KernelError::OutOfDomain {
                parameter: "coefficients",
                requirement: "finite with a nonzero sum",
            });
        }
        let gain = |f_bins: f64| dtft_abs(coefficients, f_bins) / libm::fabs(sum);
        let nyquist = n as f64 / 2.0;
        let h = 1.0 / OVERSAMPLE as f64;
        let steps = n * OVERSAMPLE / 2; // grid points up to Nyquist
        // First null: the first grid point after which |W| grows again.
        let mut prev = 1.0;
        let mut null = None;
        for i in 1..=steps {
            let g = gain(i as f64 * h);
            if g > prev {
                null = Some(i - 1);
                break;
            }
            prev = g;
        }
        let (first_null_bins, peak_sidelobe_db) = match null {
            None => (nyquist, f64::NEG_INFINITY),
            Some(i0) => {
                let mut best = (0.0, i0);
                for i in i0..=steps {
                    let g = gain(i as f64 * h);
                    if g > best.0 {
                        best = (g, i);
                    }
                }
                let lo = ((best.1 as f64 - 1.0) * h).max(i0 as f64 * h);
                let hi = ((best.1 as f64 + 1.0) * h).min(nyquist);
                let peak = golden_max(&gain, lo, hi).max(best.0);
                (i0 as f64 * h, 20.0 * libm::log10(peak))
            }
        };
        Ok(WindowMetrics {
            coherent_gain: sum / n as f64,
            enbw_bins: n as f64 * sum_sq / (sum * sum),
            scalloping_loss_db: -20.0 * libm::log10(gain(0.5)),
            peak_sidelobe_db,
            first_null_bins,
        })
    }
}

/// `|Σ w[n] e^{−j2π f n/N}|` by a phasor recurrence, re-seeded from libm
/// every [`RESEED`] samples (relative error ≈ 10⁻¹⁴).
fn dtft_abs<T: Sample>(w: &[T], f_bins: f64) -> f64 {
    let theta = -core::f64::consts::TAU * f_bins / w.len() as f64;
    let (step_im, step_re) = libm::sincos(theta);
    let (mut re, mut im) = (0.0, 0.0);
    for (block, chunk) in w.chunks(RESEED).enumerate() {
        let (mut p_im, mut p_re) = libm::sincos(theta * (block * RESEED) as f64);
        for v in chunk {
            let v = v.to_f64();
            re += v * p_re;
            im += v * p_im;
            let next_re = p_re * step_re - p_im * step_im;
            p_im = p_re * step_im + p_im * step_re;
            p_re = next_re;
        }
    }
    libm::sqrt(re * re + im * im)
}

/// Maximum of a function unimodal on `[lo, hi]`, by golden-section search.
fn golden_max(f: &impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    golden_section_max(f, lo, hi, REFINE_STEPS).1
}

/// `(x, f(x))` at the larger of the two inner points after `steps`
/// golden-section steps on a function unimodal on `[lo, hi]` (the interval
/// shrinks by 0.618 a step); the value is the larger of the two values.
pub(crate) fn golden_section_max(
    f: &impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    steps: usize,
) -> (f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let mut x1 = hi - INV_PHI * (hi - lo);
    let mut x2 = lo + INV_PHI * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..steps {
        if f1 < f2 {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + INV_PHI * (hi - lo);
            f2 = f(x2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - INV_PHI * (hi - lo);
            f1 = f(x1);
        }
    }
    (if f1 >= f2 { x1 } else { x2 }, f1.max(f2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dtft_of_a_rectangle_is_the_dirichlet_kernel() {
        let w = [1.0_f64; 100];
        for f in [0.25, 0.5, 1.5, 7.3] {
            let want = libm::fabs(
                libm::sin(core::f64::consts::PI * f) / libm::sin(core::f64::consts::PI * f / 100.0),
            );
            assert!((dtft_abs(&w, f) - want).abs() < 1e-11 * 100.0, "f = {f}");
        }
    }

    #[test]
    fn golden_section_finds_a_parabola_peak() {
        let m = golden_max(&|x: f64| 1.0 - (x - 0.3) * (x - 0.3), 0.0, 1.0);
        assert!((m - 1.0).abs() < 1e-15);
    }

    #[test]
    fn short_windows_have_no_sidelobes() {
        let m = WindowMetrics::from_coefficients(&[1.0_f64, 1.0]).unwrap();
        assert_eq!(m.peak_sidelobe_db, f64::NEG_INFINITY);
        assert_eq!(m.first_null_bins, 1.0);
    }
}
