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

/// [`PhaseConstants::pair`] with the constants computed on the spot.
#[cfg_attr(not(feature = "alloc"), allow(dead_code))]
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
