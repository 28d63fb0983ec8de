//! The phase of a path through one Tx–Rx pair as exact polynomials in the
//! effective chirp time, shared by the factored and NUFFT methods.

use super::frac;
use crate::config::RadarConfig;
use crate::effects::Effects;
use crate::path::Path;

/// The phase of one path through one pair as exact polynomials in the
/// effective chirp time `t`: row constant
/// `p₀(t) = frac(c₀ + c₁t) + r₀ + r₁t + r₂t²`, and the rate offset from the
/// shared vector.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct PairPhase {
    pub(crate) carrier0: f64,
    pub(crate) carrier1: f64,
    pub(crate) rest0: f64,
    pub(crate) rest1: f64,
    pub(crate) rest2: f64,
    pub(crate) rate_offset: f64,
}

/// Doubles per [`PairPhase`] in the f64 scratch.
pub(crate) const PAIR_PHASE_LEN: usize = 6;

/// The configuration- and effect-dependent constants of [`rate_terms`],
/// computed once per synthesis call.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PhaseConstants {
    inv_c: f64,
    mu: f64,
    f0: f64,
    carrier_step_hz: f64,
    ta: f64,
    ts: f64,
    rvp: f64,
    mig: f64,
    cpl: f64,
    ap: f64,
}

impl PhaseConstants {
    pub(crate) fn new(config: &RadarConfig, effects: Effects) -> Self {
        let w = config.waveform();
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        PhaseConstants {
            inv_c: 1.0 / w.wave_speed_mps(),
            mu: w.slope_hz_per_s(),
            f0: w.start_frequency_hz(),
            carrier_step_hz: config.mimo().carrier_offset_hz(1),
            ta: w.adc_start_delay_s(),
            ts: w.sample_interval_s(),
            rvp: flag(effects.residual_video_phase),
            mig: flag(effects.range_migration),
            cpl: flag(effects.range_doppler_coupling),
            ap: flag(effects.aperture_delay),
        }
    }

    /// Rate `p₁(t) = q₀ + q₁t`, curvature `p₂` and phase polynomials of
    /// `path` through a pair of Tx `tx` and half-path offset `delta`,
    /// derived from the same delays as [`PairDelays`](crate::reference).
    #[inline]
    pub(crate) fn pair(&self, path: &Path, tx: usize, delta: f64) -> (f64, f64, f64, PairPhase) {
        let k = self;
        let f = k.f0 + tx as f64 * k.carrier_step_hz;
        let v = path.range_rate_mps;
        let two_over_c = 2.0 * k.inv_c;
        let g = k.cpl * v * two_over_c;
        let b0 = (path.range_m + k.ap * delta) * two_over_c;
        let b1 = k.mig * v * two_over_c;
        let a2 = k.mu * g - k.rvp * 0.5 * k.mu * g * g;
        let slope = k.mu * (1.0 - k.rvp * g);
        let q0 = (f * g + slope * b0 + 2.0 * a2 * k.ta) * k.ts;
        let q1 = slope * b1 * k.ts;
        let phase = PairPhase {
            carrier0: f * (path.range_m + delta) * two_over_c,
            carrier1: f * v * two_over_c,
            rest0: -k.rvp * 0.5 * k.mu * b0 * b0 + (f * g + slope * b0) * k.ta + a2 * k.ta * k.ta,
            rest1: -k.rvp * k.mu * b0 * b1 + slope * b1 * k.ta,
            rest2: -k.rvp * 0.5 * k.mu * b1 * b1,
            rate_offset: 0.0,
        };
        (q0, q1, a2 * k.ts * k.ts, phase)
    }
}

/// The phase of one path through Tx `m` at effective chirp time `t` as
/// exact polynomials in the half-path offset `δ` of the pair:
/// row constant `p₀ ≡ θ₀ + θ₁δ + θ₂δ²` (mod 1 turn) and rate
/// `p₁ = q₀ + q₁δ` (turns/sample), equal to [`PhaseConstants::pair`] at
/// `δ` followed by [`PairPhase::constant_turns`]`(t)`. The large carrier term
/// `f·2R/c` is reduced inside `θ₀`, so every coefficient is of order one
/// turn (per metre for `θ₁`).
#[cfg_attr(not(feature = "std"), allow(dead_code))]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct OffsetPolynomial {
    pub(crate) theta0: f64,
    pub(crate) theta1: f64,
    pub(crate) theta2: f64,
    pub(crate) q0: f64,
    pub(crate) q1: f64,
    /// The slow-time rate `f·2v/c` (turns/s).
    pub(crate) carrier1: f64,
}

#[cfg_attr(not(feature = "std"), allow(dead_code))]
impl PhaseConstants {
    /// [`OffsetPolynomial`] of `path` through Tx `tx` at chirp time `t`.
    ///
    /// With `b₀(δ) = B₀ + B₁δ` (`B₀ = 2R/c`, `B₁ = 2·ap/c`) every term of
    /// [`PhaseConstants::pair`] is a polynomial of degree ≤ 2 in `δ`; the
    /// coefficients below are those of its row constant and rate.
    #[cfg(test)]
    pub(crate) fn offset_polynomial(&self, path: &Path, tx: usize, t: f64) -> OffsetPolynomial {
        self.offset_terms(path, tx).at(t)
    }
}

/// The slot-time-free part of [`OffsetPolynomial`] of one path through the
/// transmitters of one carrier: [`OffsetTerms::at`] finishes it for a slot
/// time `t` with a handful of operations (TDM gives every transmitter the
/// same carrier and its own slot time).
#[cfg_attr(not(feature = "std"), allow(dead_code))]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct OffsetTerms {
    carrier0: f64,
    carrier1: f64,
    rest0: f64,
    rest1: f64,
    rest2: f64,
    theta1_0: f64,
    theta1_t: f64,
    theta2: f64,
    q0: f64,
    q1: f64,
}

#[cfg_attr(not(feature = "std"), allow(dead_code))]
impl PhaseConstants {
    /// True when every transmitter has the same carrier (all but FDM).
    pub(crate) fn single_carrier(&self) -> bool {
        self.carrier_step_hz == 0.0
    }

    /// [`OffsetTerms`] of `path` through Tx `tx`: the terms of
    /// [`offset_polynomial`](Self::offset_polynomial) that do not depend on
    /// the slot time.
    #[cfg(test)]
    pub(crate) fn offset_terms(&self, path: &Path, tx: usize) -> OffsetTerms {
        self.offset_terms_of(path.range_m, path.range_rate_mps, tx)
    }

    /// True when none of the four effects that enter [`OffsetTerms`] is on
    /// (residual video phase, range migration, coupling, aperture delay).
    pub(crate) fn is_plain(&self) -> bool {
        self.rvp == 0.0 && self.mig == 0.0 && self.cpl == 0.0 && self.ap == 0.0
    }

    /// [`offset_terms_of`](Self::offset_terms_of) when
    /// [`is_plain`](Self::is_plain): the terms the switched-off effects
    /// multiply by zero left out (the same values, up to the sign of zeros).
    #[inline(always)]
    pub(crate) fn plain_offset_terms_of(&self, range_m: f64, v: f64, tx: usize) -> OffsetTerms {
        let k = self;
        let f = k.f0 + tx as f64 * k.carrier_step_hz;
        let two_over_c = 2.0 * k.inv_c;
        let big_b0 = range_m * two_over_c;
        let slope_b0 = k.mu * big_b0;
        OffsetTerms {
            carrier0: f * big_b0,
            carrier1: f * v * two_over_c,
            rest0: slope_b0 * k.ta,
            rest1: 0.0,
            rest2: 0.0,
            theta1_0: f * two_over_c,
            theta1_t: 0.0,
            theta2: 0.0,
            q0: slope_b0 * k.ts,
            q1: 0.0,
        }
    }

    /// [`offset_terms`](Self::offset_terms) of a path of range `range_m`
    /// and range rate `v` (branch-free: vectorizes over paths).
    #[inline(always)]
    pub(crate) fn offset_terms_of(&self, range_m: f64, v: f64, tx: usize) -> OffsetTerms {
        let k = self;
        let f = k.f0 + tx as f64 * k.carrier_step_hz;
        let two_over_c = 2.0 * k.inv_c;
        let g = k.cpl * v * two_over_c;
        let big_b0 = range_m * two_over_c;
        let big_b1 = k.ap * two_over_c;
        let b1 = k.mig * v * two_over_c;
        let a2 = k.mu * g - k.rvp * 0.5 * k.mu * g * g;
        let slope = k.mu * (1.0 - k.rvp * g);
        OffsetTerms {
            carrier0: f * big_b0,
            carrier1: f * v * two_over_c,
            rest0: -k.rvp * 0.5 * k.mu * big_b0 * big_b0
                + (f * g + slope * big_b0) * k.ta
                + a2 * k.ta * k.ta,
            rest1: -k.rvp * k.mu * big_b0 * b1 + slope * b1 * k.ta,
            rest2: -k.rvp * 0.5 * k.mu * b1 * b1,
            theta1_0: f * two_over_c - k.rvp * k.mu * big_b0 * big_b1 + slope * big_b1 * k.ta,
            theta1_t: k.rvp * k.mu * big_b1 * b1,
            theta2: -k.rvp * 0.5 * k.mu * big_b1 * big_b1,
            q0: (f * g + slope * big_b0 + 2.0 * a2 * k.ta) * k.ts,
            q1: slope * big_b1 * k.ts,
        }
    }
}

#[cfg_attr(not(feature = "std"), allow(dead_code))]
impl OffsetTerms {
    /// The [`OffsetPolynomial`] at slot time `t`.
    #[cfg(test)]
    pub(crate) fn at(&self, t: f64) -> OffsetPolynomial {
        self.at_with(t, frac)
    }

    /// The carrier phase `c₀ + c₁t` at slot time `t`, turns (unreduced).
    #[inline(always)]
    pub(crate) fn carrier_phase_turns(&self, t: f64) -> f64 {
        self.carrier0 + self.carrier1 * t
    }

    /// [`at`](Self::at) with the carrier phase `c₀ + c₁t` reduced by
    /// `reduce` (the branch-free [`frac`] of a caller that checked its
    /// range, which vectorizes).
    #[inline(always)]
    pub(crate) fn at_with(&self, t: f64, reduce: impl Fn(f64) -> f64) -> OffsetPolynomial {
        OffsetPolynomial {
            theta0: reduce(self.carrier_phase_turns(t))
                + self.rest0
                + t * (self.rest1 + t * self.rest2),
            theta1: self.theta1_0 - t * self.theta1_t,
            theta2: self.theta2,
            q0: self.q0,
            q1: self.q1,
            carrier1: self.carrier1,
        }
    }
}

/// [`PhaseConstants::pair`] with the constants computed on the spot.
#[cfg_attr(not(feature = "std"), allow(dead_code))]
pub(crate) fn rate_terms(
    config: &RadarConfig,
    effects: Effects,
    path: &Path,
    tx: usize,
    delta: f64,
) -> (f64, f64, f64, PairPhase) {
    PhaseConstants::new(config, effects).pair(path, tx, delta)
}

impl PairPhase {
    pub(crate) fn store(&self, out: &mut [f64]) {
        out[..PAIR_PHASE_LEN].copy_from_slice(&[
            self.carrier0,
            self.carrier1,
            self.rest0,
            self.rest1,
            self.rest2,
            self.rate_offset,
        ]);
    }

    pub(crate) fn load(s: &[f64]) -> Self {
        PairPhase {
            carrier0: s[0],
            carrier1: s[1],
            rest0: s[2],
            rest1: s[3],
            rest2: s[4],
            rate_offset: s[5],
        }
    }

    /// The row constant `p₀` at effective chirp time `t`, turns.
    pub(crate) fn constant_turns(&self, t: f64) -> f64 {
        frac(self.carrier0 + self.carrier1 * t) + self.rest0 + t * (self.rest1 + t * self.rest2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{AntennaArray, FrontEnd, FrontEndSpec, MimoScheme, Waveform, WaveformSpec};

    #[test]
    fn offset_polynomial_equals_the_pair_phase() {
        let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
        let config = RadarConfig::new(
            w,
            AntennaArray::ula(3, 1, 3.9e-3).unwrap(),
            MimoScheme::Fdm {
                carrier_step_hz: 3.0e6,
            },
            FrontEnd::new(FrontEndSpec::default()).unwrap(),
        )
        .unwrap();
        let mut worst: f64 = 0.0;
        for (i, effects) in [Effects::ALL, Effects::NONE].into_iter().enumerate() {
            let constants = PhaseConstants::new(&config, effects);
            for j in 0..200 {
                let u = (j as f64 + 0.5) / 200.0;
                let path = Path::far_field(
                    0.5 + 240.0 * u,
                    -30.0 + 60.0 * (1.0 - u),
                    num_complex::Complex::new(1e-3, 0.0),
                    crate::geometry::Vec3::X,
                )
                .unwrap();
                let tx = j % 3;
                let t = 1e-4 * (j % 7) as f64 * i as f64;
                let poly = constants.offset_polynomial(&path, tx, t);
                for delta in [-0.03, -1e-3, 0.0, 2e-3, 0.05] {
                    let (q0, _, _, phase) = constants.pair(&path, tx, delta);
                    let want = phase.constant_turns(t);
                    let got = poly.theta0 + poly.theta1 * delta + poly.theta2 * delta * delta;
                    worst = worst.max(libm::fabs(frac(want - got)));
                    let rate = poly.q0 + poly.q1 * delta;
                    assert!(libm::fabs(rate - q0) <= 1e-12 * libm::fabs(q0).max(1e-3));
                    assert_eq!(poly.carrier1, phase.carrier1);
                }
            }
        }
        assert!(worst < 1e-9, "worst phase difference {worst:e} turns");
    }
}
