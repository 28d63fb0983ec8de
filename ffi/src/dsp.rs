//! Windows, FFTs and seeded noise on caller buffers: the kernels'
//! [`Window::fill`], [`fft_radix2`] and the core's [`NoiseSource`].

use beatsim::noise::NoiseSource;
use beatsim_kernels::fft::{Direction, fft_radix2};
use beatsim_kernels::window::{Symmetry, Window};

use crate::ptr::{complex_mut, slice_mut};
use crate::status::{BEATSIM_ERR_INVALID_VALUE, BEATSIM_OK, FfiError, guard};

/// Window: all ones.
pub const BEATSIM_WINDOW_RECTANGULAR: i32 = 0;
/// Window: Hann, `0.5 − 0.5 cos(2πn/D)`.
pub const BEATSIM_WINDOW_HANN: i32 = 1;
/// Window: Hamming, `0.54 − 0.46 cos(2πn/D)`.
pub const BEATSIM_WINDOW_HAMMING: i32 = 2;
/// Window: Blackman (0.42, 0.5, 0.08).
pub const BEATSIM_WINDOW_BLACKMAN: i32 = 3;
/// Window: 4-term Blackman-Harris, −92 dB sidelobes.
pub const BEATSIM_WINDOW_BLACKMAN_HARRIS: i32 = 4;
/// Window: Nuttall's minimum 4-term window, −98 dB sidelobes.
pub const BEATSIM_WINDOW_NUTTALL: i32 = 5;
/// Window: Taylor with `taylor_nbar` nearly equal sidelobes near
/// `sidelobe_level_db`.
pub const BEATSIM_WINDOW_TAYLOR: i32 = 6;
/// Window: Dolph-Chebyshev, every sidelobe at `sidelobe_level_db`.
pub const BEATSIM_WINDOW_CHEBYSHEV: i32 = 7;

/// Symmetric window (`w[n] = w[N−1−n]`, design length N): filter design.
pub const BEATSIM_SYMMETRIC: i32 = 0;
/// Periodic (DFT-even) window: the first N points of the symmetric window
/// of N + 1 points; for spectral analysis.
pub const BEATSIM_PERIODIC: i32 = 1;

/// Forward FFT, `X[k] = Σ x[n] e^{−j2πkn/N}`, unscaled.
pub const BEATSIM_FFT_FORWARD: i32 = 0;
/// Inverse FFT, `x[n] = (1/N) Σ X[k] e^{+j2πkn/N}`.
pub const BEATSIM_FFT_INVERSE: i32 = 1;

fn window_of(kind: i32, taylor_nbar: u32, sidelobe_level_db: f64) -> Result<Window, FfiError> {
    Ok(match kind {
        BEATSIM_WINDOW_RECTANGULAR => Window::Rectangular,
        BEATSIM_WINDOW_HANN => Window::Hann,
        BEATSIM_WINDOW_HAMMING => Window::Hamming,
        BEATSIM_WINDOW_BLACKMAN => Window::Blackman,
        BEATSIM_WINDOW_BLACKMAN_HARRIS => Window::BlackmanHarris,
        BEATSIM_WINDOW_NUTTALL => Window::Nuttall,
        BEATSIM_WINDOW_TAYLOR => Window::Taylor {
            nbar: taylor_nbar as usize,
            sidelobe_level_db,
        },
        BEATSIM_WINDOW_CHEBYSHEV => Window::Chebyshev { sidelobe_level_db },
        other => return Err(invalid("kind", other, "BEATSIM_WINDOW_*")),
    })
}

fn invalid(name: &str, value: i32, family: &str) -> FfiError {
    FfiError::new(
        BEATSIM_ERR_INVALID_VALUE,
        format!("{name} = {value} is none of the {family} values"),
    )
}

/// Writes the `len` coefficients of a window into `out` (computed in
/// double precision, rounded once to float).
///
/// `kind` is a `BEATSIM_WINDOW_*` value and `symmetry` `BEATSIM_SYMMETRIC`
/// or `BEATSIM_PERIODIC`. `taylor_nbar` (1 to 64) is read by the Taylor
/// window only, `sidelobe_level_db` (dB below the main lobe, negative, in
/// [−300, 0)) by the Taylor and Chebyshev windows only.
///
/// Returns `BEATSIM_OK`; `BEATSIM_ERR_NULL_POINTER`;
/// `BEATSIM_ERR_ZERO_SIZE` for `len` 0; `BEATSIM_ERR_INVALID_VALUE` for
/// an unknown kind or symmetry or a parameter out of its domain;
/// `BEATSIM_ERR_NOT_FINITE` for a NaN sidelobe level.
///
/// # Safety
/// A non-null `out` must be valid for writing `len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_window(
    kind: i32,
    symmetry: i32,
    taylor_nbar: u32,
    sidelobe_level_db: f64,
    out: *mut f32,
    len: usize,
) -> i32 {
    guard(|| {
        let window = window_of(kind, taylor_nbar, sidelobe_level_db)?;
        let symmetry = match symmetry {
            BEATSIM_SYMMETRIC => Symmetry::Symmetric,
            BEATSIM_PERIODIC => Symmetry::Periodic,
            other => return Err(invalid("symmetry", other, "BEATSIM_SYMMETRIC/PERIODIC")),
        };
        // SAFETY: the caller's contract.
        let out = unsafe { slice_mut("out", out, len) }?;
        window.fill(symmetry, out)?;
        Ok(BEATSIM_OK)
    })
}

/// In-place FFT of `len` complex samples stored as `2·len` interleaved
/// floats (re, im). `direction` is `BEATSIM_FFT_FORWARD` (unscaled,
/// `e^{−j2πkn/N}`: a tone `e^{+j2πf₀n}` peaks at bin `f₀·N`) or
/// `BEATSIM_FFT_INVERSE` (scaled by 1/N). Lengths: powers of two from 1 to
/// 4096 (the allocation-free kernel every build has).
///
/// Returns `BEATSIM_OK`; `BEATSIM_ERR_NULL_POINTER`;
/// `BEATSIM_ERR_ZERO_SIZE`; `BEATSIM_ERR_UNSUPPORTED` for another length;
/// `BEATSIM_ERR_INVALID_VALUE` for an unknown direction.
///
/// # Safety
/// A non-null `data` must be valid for reading and writing `2·len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_fft(data: *mut f32, len: usize, direction: i32) -> i32 {
    guard(|| {
        let direction = match direction {
            BEATSIM_FFT_FORWARD => Direction::Forward,
            BEATSIM_FFT_INVERSE => Direction::Inverse,
            other => return Err(invalid("direction", other, "BEATSIM_FFT_*")),
        };
        // SAFETY: the caller's contract.
        let data = unsafe { complex_mut("data", data, len) }?;
        fft_radix2(data, direction)?;
        Ok(BEATSIM_OK)
    })
}

/// Adds circular complex Gaussian noise `CN(0, variance_v2)` (each of re
/// and im of variance `variance_v2 / 2`, V²) to `len` complex samples
/// stored as `2·len` interleaved floats. The samples are those of the
/// core's f32 noise generator for `seed` and stream `stream` (e.g. a frame
/// index), started afresh by every call: the same arguments give the same
/// noise, bit for bit, on every platform.
///
/// Returns `BEATSIM_OK`; `BEATSIM_ERR_NULL_POINTER`;
/// `BEATSIM_ERR_ZERO_SIZE`; `BEATSIM_ERR_NOT_FINITE` /
/// `BEATSIM_ERR_INVALID_VALUE` for a NaN, infinite or negative variance.
///
/// # Safety
/// A non-null `data` must be valid for reading and writing `2·len` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_add_noise(
    seed: u64,
    stream: u64,
    variance_v2: f64,
    data: *mut f32,
    len: usize,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract.
        let data = unsafe { complex_mut("data", data, len) }?;
        NoiseSource::new(seed, stream).add_complex_gaussian_f32(variance_v2, data)?;
        Ok(BEATSIM_OK)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::status::{BEATSIM_ERR_NOT_FINITE, BEATSIM_ERR_UNSUPPORTED, BEATSIM_ERR_ZERO_SIZE};

    #[test]
    fn hann_window_matches_its_formula() {
        let mut w = [0.0_f32; 5];
        // SAFETY: a buffer of the length passed.
        let code = unsafe {
            beatsim_window(
                BEATSIM_WINDOW_HANN,
                BEATSIM_SYMMETRIC,
                0,
                0.0,
                w.as_mut_ptr(),
                5,
            )
        };
        assert_eq!(code, BEATSIM_OK);
        assert_eq!(w, [0.0, 0.5, 1.0, 0.5, 0.0]);
        // SAFETY: as above.
        unsafe {
            assert_eq!(
                beatsim_window(9, 0, 0, 0.0, w.as_mut_ptr(), 5),
                BEATSIM_ERR_INVALID_VALUE
            );
            assert_eq!(
                beatsim_window(BEATSIM_WINDOW_HANN, 0, 0, 0.0, w.as_mut_ptr(), 0),
                BEATSIM_ERR_ZERO_SIZE
            );
            let cheb = beatsim_window(BEATSIM_WINDOW_CHEBYSHEV, 0, 0, f64::NAN, w.as_mut_ptr(), 5);
            assert_eq!(cheb, BEATSIM_ERR_NOT_FINITE);
        }
    }

    #[test]
    fn fft_of_a_tone_peaks_at_its_bin() {
        let n = 64;
        let mut x: Vec<f32> = (0..n)
            .flat_map(|k| {
                let phase = core::f64::consts::TAU * 5.0 * k as f64 / n as f64;
                [phase.cos() as f32, phase.sin() as f32]
            })
            .collect();
        // SAFETY: 2·n floats.
        assert_eq!(
            unsafe { beatsim_fft(x.as_mut_ptr(), n, BEATSIM_FFT_FORWARD) },
            BEATSIM_OK
        );
        let power = |k: usize| x[2 * k].powi(2) + x[2 * k + 1].powi(2);
        assert!((power(5).sqrt() - n as f32).abs() < 1e-3);
        assert!((0..n).filter(|&k| k != 5).all(|k| power(k).sqrt() < 1e-3));
        // SAFETY: 2·n floats, fewer used.
        assert_eq!(
            unsafe { beatsim_fft(x.as_mut_ptr(), 48, BEATSIM_FFT_FORWARD) },
            BEATSIM_ERR_UNSUPPORTED
        );
    }

    #[test]
    fn noise_has_the_variance_and_repeats_for_a_seed() {
        let n = 1 << 14;
        let (mut a, mut b) = (vec![0.0_f32; 2 * n], vec![0.0_f32; 2 * n]);
        // SAFETY: 2·n floats each.
        unsafe {
            assert_eq!(beatsim_add_noise(11, 2, 4.0, a.as_mut_ptr(), n), BEATSIM_OK);
            assert_eq!(beatsim_add_noise(11, 2, 4.0, b.as_mut_ptr(), n), BEATSIM_OK);
            assert_eq!(
                beatsim_add_noise(11, 2, -1.0, b.as_mut_ptr(), n),
                BEATSIM_ERR_INVALID_VALUE
            );
        }
        assert_eq!(a, b);
        let mean_power = a.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>() / n as f64;
        // E|z|² = 4; the mean of 2¹⁴ exponentials has a relative spread of 1/128.
        assert!((mean_power - 4.0).abs() < 4.0 * 4.0 / 128.0, "{mean_power}");
    }
}
