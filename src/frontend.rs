//! The RF front end: transmit power, receiver gain, noise figure, noise
//! temperature and load resistance.
//!
//! # Units (S2 eqs 2.6, 2.58, 2.67, 2.70 made consistent)
//! A baseband sample is a complex voltage `x` across the receiver load
//! `R_load`, so `|x|²/R_load` is a power in watts:
//! - a path received with power `P_r` has amplitude `√(P_r·R_load)` V
//!   (S2 eq 2.67), before receiver gain;
//! - thermal noise referred to the receiver input has power
//!   `k·T·F·fs` W in the complex sampling bandwidth fs (S2 eq 2.6 with the
//!   noise figure F folded in, eq 2.58 for T = 290 K), i.e. a complex
//!   Gaussian of variance `E|n|² = k·T·F·fs·R_load` V² (S2 eq 2.70 writes the
//!   same in dBm: `10^((N_T[dBm] − 30 + NF[dB])/10)·R`);
//! - the receiver's power gain `G` multiplies signal and noise powers alike,
//!   so amplitudes scale by `√G`.

use crate::constants::{BOLTZMANN_J_PER_K, STANDARD_TEMPERATURE_K};
use crate::error::{Error, finite, positive};

/// Front-end parameters as a user writes them; validated by [`FrontEnd::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontEndSpec {
    /// Power radiated by each transmitter while it is on, W.
    pub tx_power_w: f64,
    /// Receiver power gain from antenna port to ADC, dB.
    pub rx_gain_db: f64,
    /// Receiver noise figure, dB (≥ 0).
    pub noise_figure_db: f64,
    /// Noise reference temperature, K.
    pub noise_temperature_k: f64,
    /// Load resistance the sample voltages are referred to, Ω.
    pub load_resistance_ohm: f64,
}

impl Default for FrontEndSpec {
    /// 5 mW (the S2 robot radar's maximum), 0 dB gain, 12 dB noise figure
    /// (S2 eq 2.57), T₀ = 290 K, 50 Ω (S2).
    fn default() -> Self {
        FrontEndSpec {
            tx_power_w: 5e-3,
            rx_gain_db: 0.0,
            noise_figure_db: 12.0,
            noise_temperature_k: STANDARD_TEMPERATURE_K,
            load_resistance_ohm: 50.0,
        }
    }
}

/// A validated front end.
///
/// # Examples
/// ```
/// use beatsim::frontend::{FrontEnd, FrontEndSpec};
/// let fe = FrontEnd::new(FrontEndSpec::default()).unwrap();
/// // S2 eq 2.58: k·T0·fs at 1.28 MHz is -112.9 dBm; +12 dB noise figure.
/// let p = fe.noise_power_w(1.28e6);
/// assert!((10.0 * (p * 1e3).log10() - (-112.90 + 12.0)).abs() < 0.01);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontEnd {
    spec: FrontEndSpec,
}

/// Largest magnitude of a gain or noise figure, dB (10³⁰ as a power
/// ratio; f64 holds it and its square root with room to spare).
pub const MAX_DB: f64 = 300.0;

impl FrontEnd {
    /// Validates a specification.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for any non-finite field; [`Error::Negative`] for a
    /// negative transmit power; [`Error::OutOfRange`] for a noise figure
    /// outside 0 … [`MAX_DB`] or a receiver gain beyond ±[`MAX_DB`];
    /// [`Error::NotPositive`] for a non-positive temperature or load.
    pub fn new(spec: FrontEndSpec) -> Result<Self, Error> {
        crate::error::non_negative("tx_power_w", spec.tx_power_w)?;
        finite("rx_gain_db", spec.rx_gain_db)?;
        finite("noise_figure_db", spec.noise_figure_db)?;
        // Beyond ±300 dB the linear gains overflow or underflow f64.
        if spec.rx_gain_db.abs() > MAX_DB {
            return Err(Error::OutOfRange {
                parameter: "rx_gain_db",
                value: spec.rx_gain_db,
                min: -MAX_DB,
                max: MAX_DB,
            });
        }
        if !(0.0..=MAX_DB).contains(&spec.noise_figure_db) {
            return Err(Error::OutOfRange {
                parameter: "noise_figure_db",
                value: spec.noise_figure_db,
                min: 0.0,
                max: MAX_DB,
            });
        }
        positive("noise_temperature_k", spec.noise_temperature_k)?;
        positive("load_resistance_ohm", spec.load_resistance_ohm)?;
        Ok(FrontEnd { spec })
    }

    /// The specification.
    pub fn spec(&self) -> &FrontEndSpec {
        &self.spec
    }

    /// Transmit power per transmitter, W.
    pub fn tx_power_w(&self) -> f64 {
        self.spec.tx_power_w
    }

    /// Load resistance, Ω.
    pub fn load_resistance_ohm(&self) -> f64 {
        self.spec.load_resistance_ohm
    }

    /// Receiver power gain as a linear factor.
    pub fn rx_power_gain(&self) -> f64 {
        libm::pow(10.0, self.spec.rx_gain_db / 10.0)
    }

    /// Receiver voltage gain `√G`.
    pub fn rx_voltage_gain(&self) -> f64 {
        libm::pow(10.0, self.spec.rx_gain_db / 20.0)
    }

    /// Noise factor F (linear).
    pub fn noise_factor(&self) -> f64 {
        libm::pow(10.0, self.spec.noise_figure_db / 10.0)
    }

    /// Input-referred noise power `k·T·F·B` in bandwidth `bandwidth_hz`, W.
    pub fn noise_power_w(&self, bandwidth_hz: f64) -> f64 {
        BOLTZMANN_J_PER_K * self.spec.noise_temperature_k * self.noise_factor() * bandwidth_hz
    }

    /// Variance `E|n|²` of the complex noise of one ADC sample at the ADC
    /// (after receiver gain), V², for complex sampling at `sample_rate_hz`.
    pub fn noise_variance_v2(&self, sample_rate_hz: f64) -> f64 {
        self.noise_power_w(sample_rate_hz) * self.spec.load_resistance_ohm * self.rx_power_gain()
    }

    /// Amplitude `√(P·R_load)` of a received power `power_w`, V, before
    /// receiver gain (S2 eq 2.67).
    pub fn amplitude_v(&self, power_w: f64) -> f64 {
        libm::sqrt(power_w * self.spec.load_resistance_ohm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn s2_eq_2_70_noise_voltage() {
        // V_noise = 10^((N_T − 30 + NF)/10)·R with N_T = 10 log10(k T0 fs·1000).
        let fe = FrontEnd::new(FrontEndSpec::default()).unwrap();
        let fs = 1.28e6;
        let nt_dbm = 10.0 * libm::log10(BOLTZMANN_J_PER_K * 290.0 * fs * 1e3);
        let v = libm::pow(10.0, (nt_dbm - 30.0 + 12.0) / 10.0) * 50.0;
        assert!((fe.noise_variance_v2(fs) / v - 1.0).abs() < 1e-12);
    }

    #[test]
    fn gain_scales_noise_variance() {
        let g = FrontEnd::new(FrontEndSpec {
            rx_gain_db: 30.0,
            ..FrontEndSpec::default()
        })
        .unwrap();
        let o = FrontEnd::new(FrontEndSpec::default()).unwrap();
        assert!((g.noise_variance_v2(1e6) / o.noise_variance_v2(1e6) - 1e3).abs() < 1e-9);
        assert!((g.rx_voltage_gain() - libm::sqrt(1e3)).abs() < 1e-12);
    }

    fn rejects(f: impl FnOnce(&mut FrontEndSpec)) -> Error {
        let mut s = FrontEndSpec::default();
        f(&mut s);
        FrontEnd::new(s).unwrap_err()
    }

    #[test]
    fn rejects_negative_tx_power() {
        assert!(matches!(
            rejects(|s| s.tx_power_w = -1.0),
            Error::Negative { .. }
        ));
    }

    #[test]
    fn rejects_negative_noise_figure() {
        assert!(matches!(
            rejects(|s| s.noise_figure_db = -3.0),
            Error::OutOfRange { .. }
        ));
    }

    #[test]
    fn rejects_zero_load_and_nan_gain() {
        assert!(matches!(
            rejects(|s| s.load_resistance_ohm = 0.0),
            Error::NotPositive { .. }
        ));
        assert!(matches!(
            rejects(|s| s.rx_gain_db = f64::NAN),
            Error::NotFinite { .. }
        ));
        assert!(matches!(
            rejects(|s| s.noise_temperature_k = -1.0),
            Error::NotPositive { .. }
        ));
    }
}

#[cfg(test)]
mod extreme_figures {
    use super::*;

    #[test]
    fn gains_whose_linear_value_overflows_are_refused() {
        // The fuzzer's reproducers (fuzz/crashes/radar_config/rx_power_gain,
        // noise_factor): 10^(G/10) overflowed to infinity.
        let ok = FrontEndSpec::default();
        assert!(FrontEnd::new(ok).is_ok());
        for (gain, nf) in [
            (4.5e157, ok.noise_figure_db),
            (ok.rx_gain_db, 2.6e151),
            (-301.0, 10.0),
        ] {
            let spec = FrontEndSpec {
                rx_gain_db: gain,
                noise_figure_db: nf,
                ..ok
            };
            assert!(
                matches!(FrontEnd::new(spec), Err(Error::OutOfRange { .. })),
                "{gain} {nf}"
            );
        }
        let edge = FrontEndSpec {
            rx_gain_db: MAX_DB,
            noise_figure_db: MAX_DB,
            ..ok
        };
        let fe = FrontEnd::new(edge).unwrap();
        assert!(fe.rx_voltage_gain().is_finite());
    }
}
