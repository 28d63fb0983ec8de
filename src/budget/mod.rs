//! Radar range equation and link budget (S2 section 2.4).
//!
//! In decibels the radar equation (S2 eq 2.45) reads (eq 2.47)
//!
//! ```text
//! SNR[dB] = P_T[dBm] + PL[dB] − N_F[dB] − N_T[dBm] + G_FFT[dB]
//! ```
//!
//! with the (negative) path loss PL = 10·log10(G_T G_R λ² σ / ((4π)³ r⁴))
//! of eq 2.5, which includes the antenna gains, the thermal noise
//! N_T = k·T·Δf (eqs 2.6, 2.58), the receiver noise figure N_F and the 2-D
//! FFT processing gain G_FFT = 10·log10(N_c N_s) (eq 2.48).
//!
//! Every function validates its input and returns a typed [`Error`]; none
//! panics. The [`LinkBudget`] evaluates the equation per target and
//! [`LinkBudgetTable`] prints the rows as S2 Table 2.2 does.
//!
//! # Examples
//! ```
//! use beatsim::budget::{self, SEED_NOISE_DENSITY_DBM_PER_HZ};
//! // S2 eq 2.52: the reflector at 10.10 m.
//! let pl = budget::path_loss_db_with_dbsm(0.0, 0.0, 5e-3, 24.3, 10.10).unwrap();
//! assert!((pl - -94.87).abs() < 0.01);
//! // Eq 2.58 and 2.59.
//! let nt = budget::thermal_noise_dbm(SEED_NOISE_DENSITY_DBM_PER_HZ, 1.28e6).unwrap();
//! assert!((nt - -112.93).abs() < 0.005);
//! let g = budget::fft_processing_gain_db(32, 256).unwrap();
//! assert!((g - 39.13).abs() < 0.005);
//! // Eq 2.61 with the seed's rounded G_FFT = 39 dB.
//! let pt = budget::min_tx_power_dbm(15.0, pl, 12.0, nt, 39.0).unwrap();
//! assert!((pt - -30.06).abs() < 0.01);
//! assert!((budget::w_from_dbm(pt).unwrap() - 0.99e-6).abs() < 0.01e-6);
//! ```

use core::f64::consts::PI;

use crate::constants::BOLTZMANN_J_PER_K;
use crate::error::{Error, finite, non_negative, nonzero, positive};

/// The thermal noise density k·T₀ the seed computes with, rounded to
/// −174 dBm/Hz (S2 eq 2.58). The exact value at T₀ = 290 K is
/// [`noise_density_dbm_per_hz`]`(290.0)` ≈ −173.975 dBm/Hz.
pub const SEED_NOISE_DENSITY_DBM_PER_HZ: f64 = -174.0;

/// Checks that a result is finite; an infinite one means the input decibel
/// value `parameter = value` was too large for an f64 ratio.
fn finite_result(parameter: &'static str, value_db: f64, result: f64) -> Result<f64, Error> {
    if result.is_finite() {
        Ok(result)
    } else {
        Err(Error::OutOfRange {
            parameter,
            value: value_db,
            min: f64::NEG_INFINITY,
            max: 10.0 * libm::log10(f64::MAX),
        })
    }
}

/// A power ratio in decibels, 10·log10(ratio).
///
/// # Errors
/// [`Error::NotFinite`] / [`Error::NotPositive`] (parameter `"ratio"`) for a
/// NaN, infinite, zero or negative ratio.
///
/// # Examples
/// ```
/// use beatsim::budget::{db, from_db};
/// assert!((db(100.0).unwrap() - 20.0).abs() < 1e-12);
/// assert!((from_db(-3.0).unwrap() - 0.501187).abs() < 1e-6);
/// assert!(db(0.0).is_err());
/// ```
pub fn db(ratio: f64) -> Result<f64, Error> {
    Ok(10.0 * libm::log10(positive("ratio", ratio)?))
}

/// The power ratio of a decibel value, 10^(x/10).
///
/// # Errors
/// - [`Error::NotFinite`] (parameter `"ratio_db"`) for NaN or infinity;
/// - [`Error::OutOfRange`] when the ratio overflows an f64 (x > 3082.5 dB).
pub fn from_db(ratio_db: f64) -> Result<f64, Error> {
    let x = finite("ratio_db", ratio_db)?;
    finite_result("ratio_db", x, libm::pow(10.0, x / 10.0))
}

/// A power in dBm, 10·log10(P / 1 mW) (S2 eq 2.60 inverted).
///
/// # Errors
/// [`Error::NotFinite`] / [`Error::NotPositive`] (parameter `"power_w"`) for a
/// NaN, infinite, zero or negative power.
///
/// # Examples
/// ```
/// use beatsim::budget::{dbm_from_w, w_from_dbm};
/// assert!((dbm_from_w(1e-3).unwrap() - 0.0).abs() < 1e-12);
/// assert!((w_from_dbm(30.0).unwrap() - 1.0).abs() < 1e-12);
/// ```
pub fn dbm_from_w(power_w: f64) -> Result<f64, Error> {
    Ok(10.0 * libm::log10(positive("power_w", power_w)? * 1e3))
}

/// A power in watts from dBm, 10^(P/10) · 1 mW (S2 eq 2.60).
///
/// # Errors
/// - [`Error::NotFinite`] (parameter `"power_dbm"`) for NaN or infinity;
/// - [`Error::OutOfRange`] when the power overflows an f64.
pub fn w_from_dbm(power_dbm: f64) -> Result<f64, Error> {
    let x = finite("power_dbm", power_dbm)?;
    finite_result("power_dbm", x, libm::pow(10.0, x / 10.0) * 1e-3)
}

/// Two-way path loss of the radar equation with linear gains and RCS,
/// 10·log10(G_T G_R λ² σ / ((4π)³ r⁴)), dB (S2 eq 2.5). Negative for any
/// realistic link, as the seed prints it.
///
/// # Errors
/// [`Error::NotFinite`] / [`Error::NotPositive`] for a NaN, infinite, zero
/// or negative `tx_gain`, `rx_gain`, `wavelength_m`, `rcs_m2` or `range_m`.
///
/// # Examples
/// ```
/// use beatsim::budget::{db, path_loss_db, path_loss_db_with_dbsm};
/// // S2 eq 2.49: trihedral of edge 0.2 m at λ = 5 mm, 268 m².
/// let lambda = 5e-3;
/// let rcs = 4.0 * core::f64::consts::PI * 0.2f64.powi(4) / (3.0 * lambda * lambda);
/// assert!((rcs - 268.08).abs() < 0.01);
/// let exact = path_loss_db(1.0, 1.0, lambda, rcs, 10.10).unwrap();
/// let seed = path_loss_db_with_dbsm(0.0, 0.0, lambda, 24.3, 10.10).unwrap();
/// assert!((seed - exact - (24.3 - db(rcs).unwrap())).abs() < 1e-9);
/// ```
pub fn path_loss_db(
    tx_gain: f64,
    rx_gain: f64,
    wavelength_m: f64,
    rcs_m2: f64,
    range_m: f64,
) -> Result<f64, Error> {
    let gt = positive("tx_gain", tx_gain)?;
    let gr = positive("rx_gain", rx_gain)?;
    let lambda = positive("wavelength_m", wavelength_m)?;
    let sigma = positive("rcs_m2", rcs_m2)?;
    let r = positive("range_m", range_m)?;
    // Sum of logarithms: r⁴ and (4π)³ stay far from over- and underflow.
    Ok(10.0 * libm::log10(gt)
        + 10.0 * libm::log10(gr)
        + 20.0 * libm::log10(lambda)
        + 10.0 * libm::log10(sigma)
        - 30.0 * libm::log10(4.0 * PI)
        - 40.0 * libm::log10(r))
}

/// [`path_loss_db`] with the gains in dBi and the RCS in dBsm, as the seed
/// adds them: 10·log10(λ²/((4π)³ r⁴)) + G_T + G_R + σ, dB (S2 eqs 2.52–2.56).
///
/// # Errors
/// - [`Error::NotFinite`] for a NaN or infinite argument;
/// - [`Error::NotPositive`] for a zero or negative `wavelength_m` or
///   `range_m`.
pub fn path_loss_db_with_dbsm(
    tx_gain_dbi: f64,
    rx_gain_dbi: f64,
    wavelength_m: f64,
    rcs_dbsm: f64,
    range_m: f64,
) -> Result<f64, Error> {
    let gt = finite("tx_gain_dbi", tx_gain_dbi)?;
    let gr = finite("rx_gain_dbi", rx_gain_dbi)?;
    let sigma = finite("rcs_dbsm", rcs_dbsm)?;
    let unit = path_loss_db(1.0, 1.0, wavelength_m, 1.0, range_m)?;
    Ok(unit + gt + gr + sigma)
}

/// The range at which the path loss ([`path_loss_db_with_dbsm`]) equals
/// `path_loss_db`: r = (G_T G_R λ² σ / ((4π)³ 10^(PL/10)))^(1/4), m — the
/// r⁴ law of eq 2.5 inverted.
///
/// # Errors
/// - [`Error::NotFinite`] for a NaN or infinite argument;
/// - [`Error::NotPositive`] for a zero or negative `wavelength_m`;
/// - [`Error::OutOfRange`] (parameter `"path_loss_db"`) when the range
///   overflows an f64 or underflows to zero (|PL| beyond ~12 000 dB).
///
/// # Examples
/// ```
/// use beatsim::budget::{path_loss_db_with_dbsm, range_for_path_loss_m};
/// let pl = path_loss_db_with_dbsm(3.0, 3.0, 5e-3, 24.3, 14.61).unwrap();
/// let r = range_for_path_loss_m(pl, 3.0, 3.0, 5e-3, 24.3).unwrap();
/// assert!((r - 14.61).abs() < 1e-9);
/// ```
pub fn range_for_path_loss_m(
    path_loss_db: f64,
    tx_gain_dbi: f64,
    rx_gain_dbi: f64,
    wavelength_m: f64,
    rcs_dbsm: f64,
) -> Result<f64, Error> {
    let pl = finite("path_loss_db", path_loss_db)?;
    // Path loss of the same link at 1 m; PL falls by 40 dB per decade.
    let at_1m = path_loss_db_with_dbsm(tx_gain_dbi, rx_gain_dbi, wavelength_m, rcs_dbsm, 1.0)?;
    // The range is a finite, positive f64 only for PL within these bounds.
    let min = at_1m - 40.0 * libm::log10(f64::MAX);
    let max = at_1m - 40.0 * libm::log10(f64::MIN_POSITIVE);
    let r = libm::pow(10.0, (at_1m - pl) / 40.0);
    if r.is_finite() && r > 0.0 {
        Ok(r)
    } else {
        Err(Error::OutOfRange {
            parameter: "path_loss_db",
            value: pl,
            min,
            max,
        })
    }
}

/// Thermal noise power N_T = density + 10·log10(Δf / 1 Hz), dBm (S2 eq 2.58).
///
/// # Errors
/// - [`Error::NotFinite`] for a NaN or infinite density or bandwidth;
/// - [`Error::NotPositive`] for a zero or negative `bandwidth_hz`.
///
/// # Examples
/// ```
/// use beatsim::budget::{noise_density_dbm_per_hz, thermal_noise_dbm};
/// let n0 = noise_density_dbm_per_hz(290.0).unwrap();
/// assert!((n0 - -173.975).abs() < 1e-3);
/// let nt = thermal_noise_dbm(n0, 1.28e6).unwrap();
/// assert!((nt - -112.90).abs() < 0.005);
/// ```
pub fn thermal_noise_dbm(noise_density_dbm_per_hz: f64, bandwidth_hz: f64) -> Result<f64, Error> {
    let n0 = finite("noise_density_dbm_per_hz", noise_density_dbm_per_hz)?;
    let bw = positive("bandwidth_hz", bandwidth_hz)?;
    Ok(n0 + 10.0 * libm::log10(bw))
}

/// Exact thermal noise density 10·log10(k·T / 1 mW), dBm/Hz
/// (≈ −173.975 at T₀ = 290 K; the seed rounds it to
/// [`SEED_NOISE_DENSITY_DBM_PER_HZ`]).
///
/// # Errors
/// [`Error::NotFinite`] / [`Error::NotPositive`] (parameter
/// `"temperature_k"`) for a NaN, infinite, zero or negative temperature.
pub fn noise_density_dbm_per_hz(temperature_k: f64) -> Result<f64, Error> {
    let t = positive("temperature_k", temperature_k)?;
    Ok(10.0 * libm::log10(BOLTZMANN_J_PER_K * t * 1e3))
}

/// Coherent processing gain of the 2-D (range × Doppler) FFT,
/// 10·log10(N_c N_s), dB (S2 eq 2.48): 39.13 dB for 32 × 256, which the
/// seed rounds to 39 dB (eq 2.59).
///
/// # Errors
/// [`Error::ZeroCount`] for zero `chirps` or `samples`.
///
/// # Examples
/// ```
/// use beatsim::budget::fft_processing_gain_db;
/// assert!((fft_processing_gain_db(32, 256).unwrap() - 39.1339).abs() < 1e-4);
/// assert!(fft_processing_gain_db(0, 256).is_err());
/// ```
pub fn fft_processing_gain_db(chirps: usize, samples: usize) -> Result<f64, Error> {
    let nc = nonzero("chirps", chirps)? as f64;
    let ns = nonzero("samples", samples)? as f64;
    Ok(10.0 * libm::log10(nc) + 10.0 * libm::log10(ns))
}

/// Validates the receiver-side terms shared by eq 2.47 and its inversions.
fn receiver_terms(
    path_loss_db: f64,
    noise_figure_db: f64,
    thermal_noise_dbm: f64,
    processing_gain_db: f64,
) -> Result<(), Error> {
    finite("path_loss_db", path_loss_db)?;
    non_negative("noise_figure_db", noise_figure_db)?;
    finite("thermal_noise_dbm", thermal_noise_dbm)?;
    finite("processing_gain_db", processing_gain_db)?;
    Ok(())
}

/// Signal-to-noise ratio after the 2-D FFT,
/// SNR = P_T + PL − N_F − N_T + G_FFT, dB (S2 eqs 2.45, 2.47).
///
/// `path_loss_db` is the (negative) path loss of [`path_loss_db`] including
/// the antenna gains.
///
/// # Errors
/// - [`Error::NotFinite`] for a NaN or infinite argument;
/// - [`Error::Negative`] for a negative `noise_figure_db` (F ≥ 1).
///
/// # Examples
/// ```
/// use beatsim::budget::{min_tx_power_dbm, snr_db};
/// let pt = min_tx_power_dbm(15.0, -101.28, 12.0, -112.93, 39.0).unwrap();
/// assert!((pt - -23.65).abs() < 1e-9);
/// assert!((snr_db(pt, -101.28, 12.0, -112.93, 39.0).unwrap() - 15.0).abs() < 1e-9);
/// ```
pub fn snr_db(
    tx_power_dbm: f64,
    path_loss_db: f64,
    noise_figure_db: f64,
    thermal_noise_dbm: f64,
    processing_gain_db: f64,
) -> Result<f64, Error> {
    let pt = finite("tx_power_dbm", tx_power_dbm)?;
    receiver_terms(
        path_loss_db,
        noise_figure_db,
        thermal_noise_dbm,
        processing_gain_db,
    )?;
    Ok(pt + path_loss_db - noise_figure_db - thermal_noise_dbm + processing_gain_db)
}

/// The smallest transmit power reaching `target_snr_db`: eq 2.47 solved for
/// P_T = SNR − PL + N_F + N_T − G_FFT, dBm (S2 eqs 2.61–2.65).
///
/// # Errors
/// As [`snr_db`], with `target_snr_db` in place of `tx_power_dbm`.
pub fn min_tx_power_dbm(
    target_snr_db: f64,
    path_loss_db: f64,
    noise_figure_db: f64,
    thermal_noise_dbm: f64,
    processing_gain_db: f64,
) -> Result<f64, Error> {
    let snr = finite("target_snr_db", target_snr_db)?;
    receiver_terms(
        path_loss_db,
        noise_figure_db,
        thermal_noise_dbm,
        processing_gain_db,
    )?;
    Ok(snr - path_loss_db + noise_figure_db + thermal_noise_dbm - processing_gain_db)
}

/// The most negative path loss at which `tx_power_dbm` still reaches
/// `target_snr_db`: eq 2.47 solved for PL = SNR − P_T + N_F + N_T − G_FFT, dB.
///
/// # Errors
/// - [`Error::NotFinite`] for a NaN or infinite argument;
/// - [`Error::Negative`] for a negative `noise_figure_db`.
pub fn max_path_loss_db(
    tx_power_dbm: f64,
    target_snr_db: f64,
    noise_figure_db: f64,
    thermal_noise_dbm: f64,
    processing_gain_db: f64,
) -> Result<f64, Error> {
    let pt = finite("tx_power_dbm", tx_power_dbm)?;
    let snr = finite("target_snr_db", target_snr_db)?;
    receiver_terms(0.0, noise_figure_db, thermal_noise_dbm, processing_gain_db)?;
    Ok(snr - pt + noise_figure_db + thermal_noise_dbm - processing_gain_db)
}

mod table;
pub use table::{BudgetTarget, LinkBudget, LinkBudgetRow, LinkBudgetTable};

#[cfg(test)]
mod tests;
