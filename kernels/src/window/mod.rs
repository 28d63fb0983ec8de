//! Spectral windows written into caller slices, and their figures of merit.
//!
//! | window | coefficients `w[n]`, `n = 0…M−1`, `D = M − 1` |
//! |---|---|
//! | rectangular | 1 |
//! | Hann | `0.5 − 0.5 cos(2πn/D)` |
//! | Hamming | `0.54 − 0.46 cos(2πn/D)` |
//! | Blackman | `0.42 − 0.5 cos(2πn/D) + 0.08 cos(4πn/D)` |
//! | Blackman-Harris (4-term, −92 dB) | `Σₖ (−1)ᵏ aₖ cos(2πkn/D)`, a = 0.35875, 0.48829, 0.14128, 0.01168 |
//! | Nuttall (minimum 4-term) | same form, a = 0.3635819, 0.4891775, 0.1365995, 0.0106411 |
//! | Taylor (n̄, SLL) | `1 + 2 Σ_{m<n̄} F_m cos(2πm(n − D/2)/M)`, see [`Window::Taylor`] |
//! | Dolph-Chebyshev (SLL) | inverse DFT of `T_{M−1}(β cos(πk/M))`, see [`Window::Chebyshev`] |
//!
//! `M` is the **design length**: the window length `N` for the
//! [symmetric](Symmetry::Symmetric) form and `N + 1` for the
//! [periodic](Symmetry::Periodic) (DFT-even) form, whose `N` values are the
//! first `N` of the symmetric window of length `N + 1`. Use the symmetric
//! form for filter design and the periodic one for spectral analysis, where
//! it is the form the textbook figures (harris 1978) refer to.
//!
//! Coefficients are computed in `f64` (angles reduced exactly with integer
//! arithmetic, so symmetric windows are exactly symmetric) and rounded once
//! to the output type, [`f32`] or [`f64`]. Nothing allocates.
//!
//! [`WindowMetrics`] measures coherent gain, equivalent noise bandwidth,
//! scalloping loss and peak sidelobe level from the coefficients.

mod design;
mod metrics;

pub use metrics::WindowMetrics;
pub(crate) use metrics::golden_section_max;

use crate::error::KernelError;

/// The windows this module computes.
///
/// Sidelobe levels are given in dB relative to the main-lobe peak, so they
/// are negative (e.g. `-40.0`); they must lie in `[-300, 0)` dB.
///
/// # Examples
/// ```
/// use beatsim_kernels::window::{Symmetry, Window};
/// let mut w = [0.0_f32; 5];
/// Window::Hann.fill(Symmetry::Symmetric, &mut w).unwrap();
/// assert_eq!(w, [0.0, 0.5, 1.0, 0.5, 0.0]);
/// ```
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Window {
    /// All ones.
    #[default]
    Rectangular,
    /// Raised cosine `0.5 − 0.5 cos`.
    Hann,
    /// `0.54 − 0.46 cos` (first sidelobe cancelled).
    Hamming,
    /// The classic 3-term Blackman window (0.42, 0.5, 0.08).
    Blackman,
    /// harris' 4-term Blackman-Harris window, −92 dB sidelobes.
    BlackmanHarris,
    /// Nuttall's minimum 4-term window (−98 dB sidelobes), as MATLAB's
    /// `nuttallwin` and SciPy's `nuttall`.
    Nuttall,
    /// Taylor window: the first `nbar − 1` sidelobes near
    /// `sidelobe_level_db`, the rest decaying like those of a rectangular
    /// window. With `A = acosh(10^(−SLL/20))/π` and
    /// `σ² = n̄²/(A² + (n̄ − ½)²)`,
    /// `F_m = (−1)^{m+1} Π_{i<n̄} (1 − m²/(σ²(A² + (i − ½)²))) / (2 Π_{i<n̄, i≠m} (1 − m²/i²))`;
    /// the result is divided by its value at the aperture centre,
    /// `1 + 2 Σ F_m`. `nbar = 1` is the rectangular window.
    Taylor {
        /// Number of nearly equal sidelobes plus one, 1 ≤ n̄ ≤
        /// [`MAX_TAYLOR_NBAR`].
        nbar: usize,
        /// Design sidelobe level, dB (negative).
        sidelobe_level_db: f64,
    },
    /// Dolph-Chebyshev window: every sidelobe exactly at
    /// `sidelobe_level_db`, the narrowest main lobe for that level. Computed
    /// by a direct inverse DFT (`O(M²)`, fine up to a few thousand points)
    /// of the frequency samples `W_k = T_{M−1}(β cos(πk/M))`,
    /// `β = cosh(acosh(10^(−SLL/20))/(M − 1))`, normalized to a peak of 1.
    /// Only the symmetric form is equiripple: the periodic form is the
    /// symmetric window of `N + 1` points truncated, with sidelobes up to a
    /// few dB above the design level.
    Chebyshev {
        /// Sidelobe level, dB (negative).
        sidelobe_level_db: f64,
    },
}

/// Symmetric (filter design) or periodic (DFT-even, spectral analysis) form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Symmetry {
    /// `w[n] = w[N − 1 − n]`: the design length is `N`.
    #[default]
    Symmetric,
    /// The first `N` points of the symmetric window of length `N + 1`.
    Periodic,
}

/// Output sample types of the windows: [`f32`] and [`f64`] (sealed).
pub trait Sample: Copy + sealed::Sealed {
    /// Rounds an `f64` to this type.
    fn from_f64(value: f64) -> Self;
    /// Widens this value to `f64`.
    fn to_f64(self) -> f64;
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

impl Sample for f32 {
    fn from_f64(value: f64) -> Self {
        value as f32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

impl Sample for f64 {
    fn from_f64(value: f64) -> Self {
        value
    }
    fn to_f64(self) -> f64 {
        self
    }
}

const HANN: [f64; 2] = [0.5, 0.5];
const HAMMING: [f64; 2] = [0.54, 0.46];
const BLACKMAN: [f64; 3] = [0.42, 0.5, 0.08];
const BLACKMAN_HARRIS: [f64; 4] = [0.35875, 0.48829, 0.14128, 0.01168];
const NUTTALL: [f64; 4] = [0.3635819, 0.4891775, 0.1365995, 0.0106411];

/// Largest Taylor `n̄` accepted (typical designs use 3 to 10).
pub const MAX_TAYLOR_NBAR: usize = 64;

/// Lowest admissible sidelobe level, dB (f64 cannot resolve much below it).
pub const MIN_SIDELOBE_LEVEL_DB: f64 = -300.0;

impl Window {
    /// Writes the window of length `out.len()` into `out`.
    ///
    /// # Errors
    /// - [`KernelError::ZeroLength`] for an empty `out`;
    /// - [`KernelError::NotFinite`] for a NaN or infinite sidelobe level;
    /// - [`KernelError::OutOfDomain`] for a sidelobe level outside
    ///   `[-300, 0)` dB, or a Taylor `nbar` of 0 or above [`MAX_TAYLOR_NBAR`].
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::window::{Symmetry, Window};
    /// // Periodic Hann of 4 = symmetric Hann of 5 without its last point.
    /// let mut w = [0.0_f64; 4];
    /// Window::Hann.fill(Symmetry::Periodic, &mut w).unwrap();
    /// assert!((w[1] - 0.5).abs() < 1e-15 && (w[2] - 1.0).abs() < 1e-15);
    /// let mut c = [0.0_f64; 16];
    /// Window::Chebyshev { sidelobe_level_db: -50.0 }
    ///     .fill(Symmetry::Symmetric, &mut c)
    ///     .unwrap();
    /// assert!((c[7] - 1.0).abs() < 1e-12 && (c[0] - c[15]).abs() < 1e-12);
    /// ```
    pub fn fill<T: Sample>(&self, symmetry: Symmetry, out: &mut [T]) -> Result<(), KernelError> {
        self.validate(out.len())?;
        let design_len = match symmetry {
            Symmetry::Symmetric => out.len(),
            Symmetry::Periodic => out.len() + 1,
        };
        match *self {
            Window::Rectangular => out.fill(T::from_f64(1.0)),
            Window::Hann => cosine_sum(&HANN, design_len, out),
            Window::Hamming => cosine_sum(&HAMMING, design_len, out),
            Window::Blackman => cosine_sum(&BLACKMAN, design_len, out),
            Window::BlackmanHarris => cosine_sum(&BLACKMAN_HARRIS, design_len, out),
            Window::Nuttall => cosine_sum(&NUTTALL, design_len, out),
            Window::Taylor {
                nbar,
                sidelobe_level_db,
            } => design::taylor(nbar, sidelobe_level_db, design_len, out),
            Window::Chebyshev { sidelobe_level_db } => {
                design::chebyshev(sidelobe_level_db, design_len, out)
            }
        }
        Ok(())
    }

    /// Fills `scratch` with the window (as [`fill`](Self::fill)) and
    /// measures it: the figures of merit of this window at length
    /// `scratch.len()`.
    ///
    /// # Errors
    /// As [`fill`](Self::fill) and [`WindowMetrics::from_coefficients`].
    ///
    /// # Examples
    /// ```
    /// use beatsim_kernels::window::{Symmetry, Window};
    /// let m = Window::Hann.metrics(Symmetry::Periodic, &mut [0.0; 256]).unwrap();
    /// assert!((m.enbw_bins - 1.5).abs() < 1e-12);
    /// assert!((m.peak_sidelobe_db + 31.47).abs() < 0.01);
    /// ```
    pub fn metrics(
        &self,
        symmetry: Symmetry,
        scratch: &mut [f64],
    ) -> Result<WindowMetrics, KernelError> {
        self.fill(symmetry, scratch)?;
        WindowMetrics::from_coefficients(scratch)
    }

    /// Checks the parameters for a window of `len` points.
    fn validate(&self, len: usize) -> Result<(), KernelError> {
        if len == 0 {
            return Err(KernelError::ZeroLength {
                parameter: "window",
            });
        }
        match *self {
            Window::Taylor {
                nbar,
                sidelobe_level_db,
            } => {
                check_sidelobe_level(sidelobe_level_db)?;
                if nbar == 0 || nbar > MAX_TAYLOR_NBAR {
                    return Err(KernelError::OutOfDomain {
                        parameter: "nbar",
                        requirement: "between 1 and 64",
                    });
                }
                Ok(())
            }
            Window::Chebyshev { sidelobe_level_db } => check_sidelobe_level(sidelobe_level_db),
            _ => Ok(()),
        }
    }
}

fn check_sidelobe_level(level_db: f64) -> Result<(), KernelError> {
    if !level_db.is_finite() {
        return Err(KernelError::NotFinite {
            parameter: "sidelobe_level_db",
        });
    }
    if (MIN_SIDELOBE_LEVEL_DB..0.0).contains(&level_db) {
        Ok(())
    } else {
        Err(KernelError::OutOfDomain {
            parameter: "sidelobe_level_db",
            requirement: "in [-300, 0) dB",
        })
    }
}

/// `cos(2π·num/den)` for integers, reduced exactly to `[0, ½]` turn first so
/// that `num` and `den − num` give bit-identical results.
pub(crate) fn cos_turns_ratio(num: u64, den: u64) -> f64 {
    let r = num % den;
    let r = r.min(den - r);
    libm::cos(core::f64::consts::TAU * (r as f64 / den as f64))
}

/// Generalized cosine window `Σₖ (−1)ᵏ aₖ cos(2πkn/(M − 1))`.
fn cosine_sum<T: Sample>(a: &[f64], design_len: usize, out: &mut [T]) {
    if design_len == 1 {
        out.fill(T::from_f64(1.0));
        return;
    }
    let den = (design_len - 1) as u64;
    for (n, o) in out.iter_mut().enumerate() {
        let mut sum = 0.0;
        for (k, &ak) in a.iter().enumerate() {
            let c = cos_turns_ratio(k as u64 * n as u64, den);
            sum += if k % 2 == 0 { ak * c } else { -ak * c };
        }
        *o = T::from_f64(sum);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn length_one_is_one_for_every_window() {
        for w in [
            Window::Rectangular,
            Window::Hann,
            Window::Nuttall,
            Window::Taylor {
                nbar: 1,
                sidelobe_level_db: -30.0,
            },
            Window::Chebyshev {
                sidelobe_level_db: -30.0,
            },
        ] {
            let mut out = [0.0_f64; 1];
            w.fill(Symmetry::Symmetric, &mut out).unwrap();
            assert_eq!(out, [1.0], "{w:?}");
        }
    }

    #[test]
    fn cos_turns_ratio_is_exactly_symmetric() {
        for den in [7u64, 64, 255] {
            for num in 0..den {
                assert_eq!(cos_turns_ratio(num, den), cos_turns_ratio(den - num, den));
            }
        }
    }
}
