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
use core::fmt;

use crate::constants::BOLTZMANN_J_PER_K;
use crate::error::{Error, buffer_len, finite, non_negative, nonzero, positive};
use crate::waveform::Waveform;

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

/// A point target of the link budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BudgetTarget {
    /// Range from the radar, m.
    pub range_m: f64,
    /// Radar cross-section, dBsm.
    pub rcs_dbsm: f64,
}

/// The radar-side terms of a link budget (S2 section 2.4). Targets are
/// evaluated with [`LinkBudget::row`].
///
/// The struct is plain data; every method validates it first
/// ([`LinkBudget::validate`]).
///
/// # Examples
/// ```
/// use beatsim::budget::{BudgetTarget, LinkBudget, LinkBudgetRow, LinkBudgetTable};
/// let budget = LinkBudget::s2_table_2_2();
/// let targets = [
///     BudgetTarget { range_m: 10.10, rcs_dbsm: 24.3 },
///     BudgetTarget { range_m: 14.61, rcs_dbsm: 24.3 },
/// ];
/// let mut rows = [LinkBudgetRow::default(); 2];
/// budget.rows_into(&targets, &mut rows).unwrap();
/// assert!((rows[1].min_tx_power_dbm - -23.65).abs() < 0.01);
/// // Transmitting that power reaches the target at 14.61 m and no farther.
/// let r = budget.max_range_m(rows[1].min_tx_power_dbm, 24.3).unwrap();
/// assert!((r - 14.61).abs() < 1e-9);
/// # #[cfg(feature = "std")] {
/// let table = LinkBudgetTable::new(&rows).to_string();
/// assert!(table.contains("-94.87") && table.contains("-101.28"));
/// # }
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkBudget {
    /// SNR the minimal TX power of each row must reach, dB.
    pub target_snr_db: f64,
    /// Transmit power the rows' [`snr_db`](LinkBudgetRow::snr_db) refers to,
    /// dBm; `None` evaluates the SNR at each row's minimal TX power, i.e.
    /// reports the target SNR (the seed's "Target SNR" row).
    pub tx_power_dbm: Option<f64>,
    /// Transmit antenna gain G_T, dBi.
    pub tx_gain_dbi: f64,
    /// Receive antenna gain G_R, dBi.
    pub rx_gain_dbi: f64,
    /// Wavelength λ, m.
    pub wavelength_m: f64,
    /// Receiver noise figure N_F ≥ 0, dB.
    pub noise_figure_db: f64,
    /// Thermal noise density k·T, dBm/Hz.
    pub noise_density_dbm_per_hz: f64,
    /// Noise bandwidth Δf, Hz (the ADC sample rate in S2 eq 2.58).
    pub noise_bandwidth_hz: f64,
    /// Processing gain G_FFT, dB.
    pub processing_gain_db: f64,
}

impl LinkBudget {
    /// The budget of S2 Table 2.2 with the seed's roundings: target SNR
    /// 15 dB, 0 dBi antennas, λ = c/f = 3·10⁸/60·10⁹ = 5 mm, N_F = 12 dB,
    /// −174 dBm/Hz over Δf = 1.28 MHz and G_FFT = 39 dB (not 39.13).
    pub fn s2_table_2_2() -> Self {
        LinkBudget {
            target_snr_db: 15.0,
            tx_power_dbm: None,
            tx_gain_dbi: 0.0,
            rx_gain_dbi: 0.0,
            wavelength_m: crate::constants::SEED_SPEED_OF_LIGHT_MPS / 60e9,
            noise_figure_db: 12.0,
            noise_density_dbm_per_hz: SEED_NOISE_DENSITY_DBM_PER_HZ,
            noise_bandwidth_hz: 1.28e6,
            processing_gain_db: 39.0,
        }
    }

    /// The exact budget of a waveform: its wavelength λ₀, noise bandwidth fs,
    /// processing gain 10·log10(L·Ns), 0 dBi antennas and no set TX power.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN or infinite `target_snr_db` or
    /// `noise_density_dbm_per_hz`, [`Error::Negative`] for a negative
    /// `noise_figure_db`.
    pub fn from_waveform(
        waveform: &Waveform,
        target_snr_db: f64,
        noise_figure_db: f64,
        noise_density_dbm_per_hz: f64,
    ) -> Result<Self, Error> {
        let budget = LinkBudget {
            target_snr_db,
            tx_power_dbm: None,
            tx_gain_dbi: 0.0,
            rx_gain_dbi: 0.0,
            wavelength_m: waveform.wavelength_m(),
            noise_figure_db,
            noise_density_dbm_per_hz,
            noise_bandwidth_hz: waveform.sample_rate_hz(),
            processing_gain_db: fft_processing_gain_db(
                waveform.chirps_per_frame(),
                waveform.samples_per_chirp(),
            )?,
        };
        budget.validate()?;
        Ok(budget)
    }

    /// Checks every field.
    ///
    /// # Errors
    /// - [`Error::NotFinite`] for a NaN or infinite field (or TX power);
    /// - [`Error::NotPositive`] for a zero or negative wavelength or noise
    ///   bandwidth;
    /// - [`Error::Negative`] for a negative noise figure.
    pub fn validate(&self) -> Result<(), Error> {
        finite("target_snr_db", self.target_snr_db)?;
        if let Some(pt) = self.tx_power_dbm {
            finite("tx_power_dbm", pt)?;
        }
        finite("tx_gain_dbi", self.tx_gain_dbi)?;
        finite("rx_gain_dbi", self.rx_gain_dbi)?;
        positive("wavelength_m", self.wavelength_m)?;
        non_negative("noise_figure_db", self.noise_figure_db)?;
        finite("noise_density_dbm_per_hz", self.noise_density_dbm_per_hz)?;
        positive("noise_bandwidth_hz", self.noise_bandwidth_hz)?;
        finite("processing_gain_db", self.processing_gain_db)?;
        Ok(())
    }

    /// Thermal noise power N_T over the noise bandwidth, dBm (eq 2.58).
    ///
    /// # Errors
    /// Any error of [`validate`](Self::validate).
    pub fn thermal_noise_dbm(&self) -> Result<f64, Error> {
        self.validate()?;
        thermal_noise_dbm(self.noise_density_dbm_per_hz, self.noise_bandwidth_hz)
    }

    /// The budget of one target.
    ///
    /// # Errors
    /// - any error of [`validate`](Self::validate);
    /// - [`Error::NotFinite`] / [`Error::NotPositive`] for a bad target
    ///   range, [`Error::NotFinite`] for a bad RCS;
    /// - [`Error::OutOfRange`] if the minimal TX power overflows watts.
    pub fn row(&self, target: &BudgetTarget) -> Result<LinkBudgetRow, Error> {
        let nt = self.thermal_noise_dbm()?;
        let pl = path_loss_db_with_dbsm(
            self.tx_gain_dbi,
            self.rx_gain_dbi,
            self.wavelength_m,
            target.rcs_dbsm,
            target.range_m,
        )?;
        let min_pt = min_tx_power_dbm(
            self.target_snr_db,
            pl,
            self.noise_figure_db,
            nt,
            self.processing_gain_db,
        )?;
        let tx_power_dbm = self.tx_power_dbm.unwrap_or(min_pt);
        Ok(LinkBudgetRow {
            range_m: target.range_m,
            rcs_dbsm: target.rcs_dbsm,
            path_loss_db: pl,
            gain_db: self.tx_gain_dbi + self.rx_gain_dbi,
            noise_figure_db: self.noise_figure_db,
            thermal_noise_dbm: nt,
            processing_gain_db: self.processing_gain_db,
            tx_power_dbm,
            snr_db: snr_db(
                tx_power_dbm,
                pl,
                self.noise_figure_db,
                nt,
                self.processing_gain_db,
            )?,
            min_tx_power_dbm: min_pt,
            min_tx_power_w: w_from_dbm(min_pt)?,
        })
    }

    /// One row per target, written into `out`.
    ///
    /// # Errors
    /// - [`Error::BufferSize`] when `out` and `targets` differ in length;
    /// - any error of [`row`](Self::row) (the first failing target's).
    pub fn rows_into(
        &self,
        targets: &[BudgetTarget],
        out: &mut [LinkBudgetRow],
    ) -> Result<(), Error> {
        buffer_len("out", targets.len(), out.len())?;
        for (t, o) in targets.iter().zip(out.iter_mut()) {
            *o = self.row(t)?;
        }
        Ok(())
    }

    /// One row per target.
    ///
    /// # Errors
    /// Any error of [`row`](Self::row) (the first failing target's).
    #[cfg(feature = "alloc")]
    pub fn rows(&self, targets: &[BudgetTarget]) -> Result<alloc::vec::Vec<LinkBudgetRow>, Error> {
        targets.iter().map(|t| self.row(t)).collect()
    }

    /// The largest range at which a target of `rcs_dbsm` reaches the target
    /// SNR when transmitting `tx_power_dbm`: the radar equation inverted
    /// with its r⁴ law, m.
    ///
    /// # Errors
    /// - any error of [`validate`](Self::validate);
    /// - [`Error::NotFinite`] for a NaN or infinite `tx_power_dbm` or
    ///   `rcs_dbsm`;
    /// - [`Error::OutOfRange`] if the range overflows an f64.
    pub fn max_range_m(&self, tx_power_dbm: f64, rcs_dbsm: f64) -> Result<f64, Error> {
        let nt = self.thermal_noise_dbm()?;
        let pl = max_path_loss_db(
            tx_power_dbm,
            self.target_snr_db,
            self.noise_figure_db,
            nt,
            self.processing_gain_db,
        )?;
        range_for_path_loss_m(
            pl,
            self.tx_gain_dbi,
            self.rx_gain_dbi,
            self.wavelength_m,
            rcs_dbsm,
        )
    }
}

/// The link budget of one target: one column of S2 Table 2.2.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkBudgetRow {
    /// Range, m.
    pub range_m: f64,
    /// Radar cross-section, dBsm.
    pub rcs_dbsm: f64,
    /// Path loss of eq 2.5, dB; it includes [`gain_db`](Self::gain_db) and
    /// the RCS.
    pub path_loss_db: f64,
    /// Antenna gain G_T·G_R, dB (already part of the path loss).
    pub gain_db: f64,
    /// Receiver noise figure N_F, dB.
    pub noise_figure_db: f64,
    /// Thermal noise power N_T, dBm.
    pub thermal_noise_dbm: f64,
    /// Processing gain G_FFT, dB.
    pub processing_gain_db: f64,
    /// Transmit power [`snr_db`](Self::snr_db) refers to, dBm: the budget's
    /// TX power, or the minimal one when the budget sets none.
    pub tx_power_dbm: f64,
    /// SNR at [`tx_power_dbm`](Self::tx_power_dbm), dB.
    pub snr_db: f64,
    /// Minimal TX power reaching the budget's target SNR, dBm.
    pub min_tx_power_dbm: f64,
    /// Minimal TX power reaching the budget's target SNR, W.
    pub min_tx_power_w: f64,
}

/// Prints link-budget rows as S2 Table 2.2: one line per quantity, one
/// column per target. The formatter's precision sets the decimals
/// (default 2); its width, if given, the column width (default 9).
///
/// # Examples
/// ```
/// use beatsim::budget::{BudgetTarget, LinkBudget, LinkBudgetTable};
/// let row = LinkBudget::s2_table_2_2()
///     .row(&BudgetTarget { range_m: 12.73, rcs_dbsm: 24.3 })
///     .unwrap();
/// # #[cfg(feature = "std")] {
/// let text = format!("{}", LinkBudgetTable::new(&[row]));
/// assert!(text.contains("-98.89") && text.contains("-26.04") && text.contains("2.49"));
/// # }
/// ```
#[derive(Clone, Copy, Debug)]
pub struct LinkBudgetTable<'a> {
    rows: &'a [LinkBudgetRow],
}

impl<'a> LinkBudgetTable<'a> {
    /// A table of `rows`.
    pub fn new(rows: &'a [LinkBudgetRow]) -> Self {
        LinkBudgetTable { rows }
    }
}

impl fmt::Display for LinkBudgetTable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const LABEL: usize = 34;
        let decimals = f.precision().unwrap_or(2);
        let width = f.width().unwrap_or(9);
        type Field = fn(&LinkBudgetRow) -> f64;
        let lines: [(&str, Field); 11] = [
            ("Range (m)", |r| r.range_m),
            ("RCS (dBsm)", |r| r.rcs_dbsm),
            ("Path loss (dB)", |r| r.path_loss_db),
            ("Antenna gain G_T·G_R (dB)", |r| r.gain_db),
            ("Noise figure N_F (dB)", |r| r.noise_figure_db),
            ("Thermal noise power N_T (dBm)", |r| r.thermal_noise_dbm),
            ("2D FFT gain G_FFT (dB)", |r| r.processing_gain_db),
            ("SNR (dB)", |r| r.snr_db),
            ("TX power for SNR (dBm)", |r| r.tx_power_dbm),
            ("Minimal required TX power (dBm)", |r| r.min_tx_power_dbm),
            ("Minimal required TX power (µW)", |r| {
                r.min_tx_power_w * 1e6
            }),
        ];
        for (label, field) in lines {
            write!(f, "{label:<LABEL$}")?;
            for row in self.rows {
                write!(f, " {:>width$.decimals$}", field(row))?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::geometry::Vec3;
    use std::format;
    use std::string::ToString;

    /// S2 section 2.4: robot and the five trihedral reflectors, m.
    const ROBOT: [f64; 3] = [3.0, -2.0, 0.5];
    const REFLECTORS: [[f64; 3]; 5] = [
        [9.3, -9.3, 3.5],
        [0.7, 9.3, 3.5],
        [-9.3, -0.7, 3.5],
        [9.3, 9.3, 3.5],
        [-9.3, -9.3, 3.5],
    ];
    /// S2 Table 2.2 as printed.
    const RANGES_M: [f64; 5] = [10.10, 11.92, 12.73, 13.28, 14.61];
    const PATH_LOSS_DB: [f64; 5] = [-94.87, -97.75, -98.89, -99.62, -101.28];
    const MIN_TX_DBM: [f64; 5] = [-30.06, -27.18, -26.04, -25.31, -23.65];
    const MIN_TX_UW: [f64; 5] = [0.99, 1.91, 2.49, 2.94, 4.32];

    fn near(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// Ranges from the coordinates (eq 2.51), m.
    fn ranges_from_coordinates() -> [f64; 5] {
        let robot = Vec3::from_array(ROBOT);
        REFLECTORS.map(|p| Vec3::from_array(p).distance(robot))
    }

    fn targets(ranges: [f64; 5], rcs_dbsm: f64) -> [BudgetTarget; 5] {
        ranges.map(|range_m| BudgetTarget { range_m, rcs_dbsm })
    }

    fn rows(budget: &LinkBudget, ranges: [f64; 5], rcs_dbsm: f64) -> [LinkBudgetRow; 5] {
        let mut out = [LinkBudgetRow::default(); 5];
        budget
            .rows_into(&targets(ranges, rcs_dbsm), &mut out)
            .unwrap();
        out
    }

    #[test]
    fn s2_eq_2_51_ranges_from_coordinates() {
        for (r, printed) in ranges_from_coordinates().iter().zip(RANGES_M) {
            assert_eq!(format!("{r:.2}"), format!("{printed:.2}"));
        }
    }

    /// S2 Table 2.2 to ±0.01 in every printed unit.
    ///
    /// Seed roundings the test adopts (without them some entries miss):
    /// c = 3·10⁸ m/s (λ = 5 mm), RCS = 24.3 dBsm (exact 24.2827), k·T₀ =
    /// −174 dBm/Hz (exact −173.9752), G_FFT = 39 dB (exact 39.1339) and the
    /// ranges rounded to the centimetre as eqs 2.52–2.56 write them.
    /// The path losses and N_T are then carried unrounded; the seed also
    /// rounds them to 0.01 before eqs 2.61–2.65. Largest deviations from the
    /// print (python3, same chain): PL 0.0048 dB (13.28 m), P_T 0.0069 dB
    /// (13.28 m: −25.3031 vs −25.31), P_T 0.0091 µW (2.9491 vs 2.94).
    /// With the exact ranges 10.0985, 11.9155, 12.7271, 13.2808, 14.6144 m
    /// instead, P_T at 14.61 m is −23.6398 dBm, 0.0102 off, so the range
    /// rounding is needed for ±0.01.
    ///
    /// Fully exact computation (exact ranges, trihedral RCS 4πa⁴/(3λ²),
    /// −173.975 dBm/Hz, 39.134 dB; λ cancels between RCS and path loss, so
    /// c = 3·10⁸ or 299 792 458 m/s give the same): PL −94.8845, −97.7588,
    /// −98.9034, −99.6432, −101.3054 dB; N_T −112.9031 dBm; P_T −30.1525,
    /// −27.2782, −26.1335, −25.3938, −23.7316 dBm = 0.9655, 1.8714, 2.4358,
    /// 2.8882, 4.2349 µW — about 0.09 dB below the seed.
    #[test]
    fn s2_table_2_2_reproduced_to_a_hundredth() {
        let budget = LinkBudget::s2_table_2_2();
        assert!(near(budget.wavelength_m, 5e-3, 1e-15));
        let out = rows(&budget, RANGES_M, 24.3);
        for (i, row) in out.iter().enumerate() {
            assert_eq!(row.range_m, RANGES_M[i]);
            assert_eq!(row.rcs_dbsm, 24.3);
            assert!(near(row.path_loss_db, PATH_LOSS_DB[i], 0.01), "{row:?}");
            assert_eq!(row.gain_db, 0.0);
            assert_eq!(row.noise_figure_db, 12.0);
            // Eq 2.58 prints −112.93, the table −112.9.
            assert!(near(row.thermal_noise_dbm, -112.93, 0.01), "{row:?}");
            assert_eq!(row.processing_gain_db, 39.0);
            assert!(near(row.snr_db, 15.0, 1e-9), "{row:?}");
            assert!(near(row.min_tx_power_dbm, MIN_TX_DBM[i], 0.01), "{row:?}");
            assert!(
                near(row.min_tx_power_w * 1e6, MIN_TX_UW[i], 0.01),
                "{row:?}"
            );
        }
    }

    /// The seed's arithmetic chain, rounding PL and N_T to 0.01 before
    /// eq 2.47 and P_T before eq 2.60, prints every digit of eqs 2.61–2.65.
    #[test]
    fn s2_eqs_2_61_to_2_65_with_the_seed_rounding_chain_print_every_digit() {
        let round2 = |x: f64| libm::round(x * 100.0) / 100.0;
        let nt = round2(thermal_noise_dbm(SEED_NOISE_DENSITY_DBM_PER_HZ, 1.28e6).unwrap());
        assert_eq!(nt, -112.93);
        for i in 0..5 {
            let pl = round2(path_loss_db_with_dbsm(0.0, 0.0, 5e-3, 24.3, RANGES_M[i]).unwrap());
            assert_eq!(format!("{pl:.2}"), format!("{:.2}", PATH_LOSS_DB[i]));
            let pt = round2(min_tx_power_dbm(15.0, pl, 12.0, nt, 39.0).unwrap());
            assert_eq!(format!("{pt:.2}"), format!("{:.2}", MIN_TX_DBM[i]));
            let uw = w_from_dbm(pt).unwrap() * 1e6;
            assert_eq!(format!("{uw:.2}"), format!("{:.2}", MIN_TX_UW[i]));
        }
    }

    #[test]
    fn s2_exact_link_budget_matches_independent_computation() {
        // Figures from the python3 computation quoted above, ±0.0005.
        let lambda = 5e-3;
        let rcs_m2 = 4.0 * PI * libm::pow(0.2, 4.0) / (3.0 * lambda * lambda);
        let rcs_dbsm = db(rcs_m2).unwrap();
        assert!(near(rcs_m2, 268.0826, 5e-4));
        assert!(near(rcs_dbsm, 24.2827, 5e-4));
        let budget = LinkBudget {
            noise_density_dbm_per_hz: noise_density_dbm_per_hz(290.0).unwrap(),
            processing_gain_db: fft_processing_gain_db(32, 256).unwrap(),
            ..LinkBudget::s2_table_2_2()
        };
        let pl = [-94.8845, -97.7588, -98.9034, -99.6432, -101.3054];
        let pt = [-30.1525, -27.2782, -26.1335, -25.3938, -23.7316];
        let uw = [0.9655, 1.8714, 2.4358, 2.8882, 4.2349];
        let out = rows(&budget, ranges_from_coordinates(), rcs_dbsm);
        for i in 0..5 {
            assert!(near(out[i].path_loss_db, pl[i], 5e-4), "{:?}", out[i]);
            assert!(near(out[i].thermal_noise_dbm, -112.9031, 5e-4));
            assert!(near(out[i].min_tx_power_dbm, pt[i], 5e-4), "{:?}", out[i]);
            assert!(
                near(out[i].min_tx_power_w * 1e6, uw[i], 5e-4),
                "{:?}",
                out[i]
            );
        }
        // The linear-input path loss agrees with the dB one.
        let linear = path_loss_db(1.0, 1.0, lambda, rcs_m2, out[0].range_m).unwrap();
        assert!(near(linear, out[0].path_loss_db, 1e-9));
    }

    #[test]
    fn s2_eq_2_58_thermal_noise_seed_and_exact() {
        let seed = thermal_noise_dbm(SEED_NOISE_DENSITY_DBM_PER_HZ, 1.28e6).unwrap();
        assert_eq!(format!("{seed:.2}"), "-112.93");
        let n0 = noise_density_dbm_per_hz(crate::constants::STANDARD_TEMPERATURE_K).unwrap();
        assert_eq!(format!("{n0:.2}"), "-173.98");
        let exact = thermal_noise_dbm(n0, 1.28e6).unwrap();
        assert_eq!(format!("{exact:.2}"), "-112.90");
        assert!(near(exact, -112.9031, 5e-4));
    }

    #[test]
    fn s2_eq_2_59_fft_gain_printed_39_exact_39_13() {
        let g = fft_processing_gain_db(32, 256).unwrap();
        assert_eq!(format!("{g:.0}"), "39");
        assert_eq!(format!("{g:.2}"), "39.13");
        assert!(near(g, 10.0 * libm::log10(8192.0), 1e-12));
    }

    #[test]
    fn s2_eq_2_49_trihedral_rcs_prints_24_3_dbsm() {
        let lambda = 5e-3;
        let rcs = 4.0 * PI * libm::pow(0.2, 4.0) / (3.0 * lambda * lambda);
        assert_eq!(format!("{rcs:.0}"), "268");
        assert_eq!(format!("{:.1}", db(rcs).unwrap()), "24.3");
    }

    #[test]
    fn path_loss_follows_the_r4_law() {
        let a = path_loss_db(1.0, 1.0, 5e-3, 1.0, 10.0).unwrap();
        let b = path_loss_db(1.0, 1.0, 5e-3, 1.0, 20.0).unwrap();
        assert!(near(a - b, 40.0 * libm::log10(2.0), 1e-12));
        // 10·log10(λ²/(4π)³) − 40 dB at 10 m, λ = 5 mm: −46.02 − 32.98 − 40.
        assert!(near(a, -119.0, 0.01));
        // Gains enter linearly in dB.
        let g = path_loss_db(10.0, 100.0, 5e-3, 1.0, 10.0).unwrap();
        assert!(near(g - a, 30.0, 1e-12));
    }

    #[test]
    fn max_range_round_trips_the_min_tx_power() {
        for budget in [
            LinkBudget::s2_table_2_2(),
            LinkBudget {
                tx_gain_dbi: 10.0,
                rx_gain_dbi: 8.0,
                noise_figure_db: 15.0,
                ..LinkBudget::s2_table_2_2()
            },
        ] {
            for r in [0.5, 10.10, 14.61, 150.0] {
                let row = budget
                    .row(&BudgetTarget {
                        range_m: r,
                        rcs_dbsm: 24.3,
                    })
                    .unwrap();
                let back = budget.max_range_m(row.min_tx_power_dbm, 24.3).unwrap();
                assert!(near(back, r, 1e-9 * r), "{r} -> {back}");
                // r⁴ law: 40·log10(2) = 12.04 dB more power doubles the range.
                let far = budget
                    .max_range_m(row.min_tx_power_dbm + 40.0 * libm::log10(2.0), 24.3)
                    .unwrap();
                assert!(near(far, 2.0 * r, 1e-9 * r));
            }
        }
    }

    #[test]
    fn tx_power_budget_reports_the_reached_snr() {
        let budget = LinkBudget {
            tx_power_dbm: Some(-20.0),
            ..LinkBudget::s2_table_2_2()
        };
        let row = budget
            .row(&BudgetTarget {
                range_m: 14.61,
                rcs_dbsm: 24.3,
            })
            .unwrap();
        assert_eq!(row.tx_power_dbm, -20.0);
        // 3.65 dB above the −23.65 dBm minimum.
        assert!(near(
            row.snr_db,
            15.0 + (-20.0 - row.min_tx_power_dbm),
            1e-9
        ));
        assert!(near(row.snr_db, 18.65, 0.01));
    }

    #[test]
    fn snr_and_min_tx_power_are_inverse() {
        let pt = min_tx_power_dbm(15.0, -94.87, 12.0, -112.93, 39.0).unwrap();
        assert!(near(pt, -30.06, 1e-9));
        assert!(near(
            snr_db(pt, -94.87, 12.0, -112.93, 39.0).unwrap(),
            15.0,
            1e-9
        ));
        let pl = max_path_loss_db(pt, 15.0, 12.0, -112.93, 39.0).unwrap();
        assert!(near(pl, -94.87, 1e-9));
    }

    #[test]
    fn from_waveform_uses_the_exact_s2_radar() {
        let w = Waveform::new(crate::WaveformSpec::s2_table_2_1()).unwrap();
        let b = LinkBudget::from_waveform(&w, 15.0, 12.0, SEED_NOISE_DENSITY_DBM_PER_HZ).unwrap();
        assert!(near(b.processing_gain_db, 39.1339, 1e-4));
        assert!(near(b.noise_bandwidth_hz, 1.28e6, 1e-6));
        assert!(near(b.wavelength_m, 5e-3, 1e-15));
        // G_FFT 0.134 dB above the seed's 39 dB lowers P_T by as much.
        let row = b
            .row(&BudgetTarget {
                range_m: 10.10,
                rcs_dbsm: 24.3,
            })
            .unwrap();
        assert!(near(row.min_tx_power_dbm, -30.06 - 0.1339, 0.01));
    }

    #[test]
    fn db_helpers_round_trip() {
        for x in [1e-12, 0.5, 1.0, 268.08, 1e9] {
            assert!(near(from_db(db(x).unwrap()).unwrap(), x, 1e-12 * x));
            assert!(near(
                w_from_dbm(dbm_from_w(x).unwrap()).unwrap(),
                x,
                1e-12 * x
            ));
        }
        assert!(near(dbm_from_w(0.99e-6).unwrap(), -30.04, 0.005));
        assert!(near(w_from_dbm(-23.65).unwrap(), 4.315e-6, 5e-10));
    }

    #[test]
    fn table_prints_like_s2_table_2_2() {
        let out = rows(&LinkBudget::s2_table_2_2(), RANGES_M, 24.3);
        let text = LinkBudgetTable::new(&out).to_string();
        let lines: std::vec::Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 11);
        assert!(lines[0].starts_with("Range (m)"));
        assert!(lines[0].ends_with("10.10     11.92     12.73     13.28     14.61"));
        assert!(lines[2].ends_with("-94.87    -97.75    -98.89    -99.62   -101.28"));
        // Unrounded chain: −25.3031 and −23.6450 print as −25.30 and −23.64
        // where the seed's rounded chain prints −25.31 and −23.65 (both
        // within ±0.01), and 2.9491 µW as 2.95 for the seed's 2.94.
        assert!(lines[9].starts_with("Minimal required TX power (dBm)"));
        assert!(lines[9].ends_with("-30.06    -27.18    -26.04    -25.30    -23.64"));
        assert!(lines[10].ends_with("0.99      1.91      2.49      2.95      4.32"));
        // Precision and width come from the formatter.
        let wide = format!("{:12.3}", LinkBudgetTable::new(&out[..1]));
        assert!(wide.lines().nth(2).unwrap().ends_with("     -94.870"));
    }

    #[test]
    fn nan_range_is_not_finite() {
        assert_eq!(
            path_loss_db(1.0, 1.0, 5e-3, 1.0, f64::NAN),
            Err(Error::NotFinite {
                parameter: "range_m"
            })
        );
    }

    #[test]
    fn zero_and_negative_range_are_not_positive() {
        assert_eq!(
            path_loss_db(1.0, 1.0, 5e-3, 1.0, 0.0),
            Err(Error::NotPositive {
                parameter: "range_m",
                value: 0.0
            })
        );
        let row = LinkBudget::s2_table_2_2().row(&BudgetTarget {
            range_m: -1.0,
            rcs_dbsm: 24.3,
        });
        assert_eq!(
            row,
            Err(Error::NotPositive {
                parameter: "range_m",
                value: -1.0
            })
        );
    }

    #[test]
    fn zero_wavelength_is_not_positive() {
        assert_eq!(
            path_loss_db_with_dbsm(0.0, 0.0, 0.0, 24.3, 10.0),
            Err(Error::NotPositive {
                parameter: "wavelength_m",
                value: 0.0
            })
        );
        let b = LinkBudget {
            wavelength_m: 0.0,
            ..LinkBudget::s2_table_2_2()
        };
        assert!(matches!(
            b.validate(),
            Err(Error::NotPositive {
                parameter: "wavelength_m",
                ..
            })
        ));
    }

    #[test]
    fn negative_rcs_is_not_positive() {
        assert_eq!(
            path_loss_db(1.0, 1.0, 5e-3, -268.0, 10.0),
            Err(Error::NotPositive {
                parameter: "rcs_m2",
                value: -268.0
            })
        );
    }

    #[test]
    fn nan_rcs_dbsm_is_not_finite() {
        assert_eq!(
            path_loss_db_with_dbsm(0.0, 0.0, 5e-3, f64::NAN, 10.0),
            Err(Error::NotFinite {
                parameter: "rcs_dbsm"
            })
        );
    }

    #[test]
    fn zero_counts_are_rejected() {
        assert_eq!(
            fft_processing_gain_db(0, 256),
            Err(Error::ZeroCount {
                parameter: "chirps"
            })
        );
        assert_eq!(
            fft_processing_gain_db(32, 0),
            Err(Error::ZeroCount {
                parameter: "samples"
            })
        );
    }

    #[test]
    fn bad_db_inputs_are_typed_errors() {
        assert_eq!(
            db(-1.0),
            Err(Error::NotPositive {
                parameter: "ratio",
                value: -1.0
            })
        );
        assert_eq!(
            from_db(f64::NAN),
            Err(Error::NotFinite {
                parameter: "ratio_db"
            })
        );
        assert!(matches!(
            from_db(4000.0),
            Err(Error::OutOfRange {
                parameter: "ratio_db",
                ..
            })
        ));
        assert_eq!(
            dbm_from_w(0.0),
            Err(Error::NotPositive {
                parameter: "power_w",
                value: 0.0
            })
        );
        assert!(w_from_dbm(f64::INFINITY).is_err());
        assert!(noise_density_dbm_per_hz(0.0).is_err());
        assert!(noise_density_dbm_per_hz(f64::NAN).is_err());
        assert!(thermal_noise_dbm(-174.0, 0.0).is_err());
        assert!(thermal_noise_dbm(f64::NAN, 1e6).is_err());
    }

    #[test]
    fn bad_radar_equation_inputs_are_typed_errors() {
        assert_eq!(
            snr_db(f64::NAN, -94.87, 12.0, -112.93, 39.0),
            Err(Error::NotFinite {
                parameter: "tx_power_dbm"
            })
        );
        assert_eq!(
            min_tx_power_dbm(15.0, -94.87, -1.0, -112.93, 39.0),
            Err(Error::Negative {
                parameter: "noise_figure_db",
                value: -1.0
            })
        );
        assert!(min_tx_power_dbm(15.0, f64::NEG_INFINITY, 12.0, -112.93, 39.0).is_err());
        let b = LinkBudget {
            tx_power_dbm: Some(f64::NAN),
            ..LinkBudget::s2_table_2_2()
        };
        assert_eq!(
            b.validate(),
            Err(Error::NotFinite {
                parameter: "tx_power_dbm"
            })
        );
        let mut out = [LinkBudgetRow::default(); 2];
        assert!(matches!(
            LinkBudget::s2_table_2_2().rows_into(&targets(RANGES_M, 24.3), &mut out),
            Err(Error::BufferSize {
                expected: 5,
                actual: 2,
                ..
            })
        ));
        assert!(
            LinkBudget::s2_table_2_2()
                .max_range_m(f64::NAN, 24.3)
                .is_err()
        );
        assert!(matches!(
            range_for_path_loss_m(-1e5, 0.0, 0.0, 5e-3, 24.3),
            Err(Error::OutOfRange {
                parameter: "path_loss_db",
                ..
            })
        ));
        assert!(matches!(
            range_for_path_loss_m(1e5, 0.0, 0.0, 5e-3, 24.3),
            Err(Error::OutOfRange {
                parameter: "path_loss_db",
                ..
            })
        ));
    }
}
