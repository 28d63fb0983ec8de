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

/// Rate `p₁(t) = q₀ + q₁t`, curvature `p₂` and phase polynomials of a pair,
/// derived from the same delays as [`PairDelays`](crate::reference).
pub(crate) fn rate_terms(
    config: &RadarConfig,
    effects: Effects,
    path: &Path,
    tx: usize,
    delta: f64,
) -> (f64, f64, f64, PairPhase) {
    let w = config.waveform();
    let c = w.wave_speed_mps();
    let mu = w.slope_hz_per_s();
    let f = w.start_frequency_hz() + config.mimo().carrier_offset_hz(tx);
    let v = path.range_rate_mps;
    let (ta, ts) = (w.adc_start_delay_s(), w.sample_interval_s());
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let (rvp, mig) = (
        flag(effects.residual_video_phase),
        flag(effects.range_migration),
    );
    let g = flag(effects.range_doppler_coupling) * 2.0 * v / c;
    let delta_beat = flag(effects.aperture_delay) * delta;
    let b0 = 2.0 * (path.range_m + delta_beat) / c;
    let b1 = mig * 2.0 * v / c;
    let a2 = mu * g - rvp * 0.5 * mu * g * g;
    let slope = mu * (1.0 - rvp * g);
    let q0 = (f * g + slope * b0 + 2.0 * a2 * ta) * ts;
    let q1 = slope * b1 * ts;
    let phase = PairPhase {
        carrier0: 2.0 * f * (path.range_m + delta) / c,
        carrier1: 2.0 * f * v / c,
        rest0: -rvp * 0.5 * mu * b0 * b0 + (f * g + slope * b0) * ta + a2 * ta * ta,
        rest1: -rvp * mu * b0 * b1 + slope * b1 * ta,
        rest2: -rvp * 0.5 * mu * b1 * b1,
        rate_offset: 0.0,
    };
    (q0, q1, a2 * ts * ts, phase)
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
