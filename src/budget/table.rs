//! The link-budget table: per-target rows of S2 Table 2.2 and their printout.

use core::fmt;

use super::*;
use crate::error::{Error, buffer_len, finite};
use crate::waveform::Waveform;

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
