//! Second-order effects of the beat-signal model, their switches, and the
//! bound on the phase error each one causes when switched off.
//!
//! The exact dechirped phase of a path (see [`crate::reference`]) is
//! `ψ = f_m·τ(t) + μ·t̃·τ(t) − ½·μ·τ(t)²` (turns), with `τ(t) = 2·(R(t) + δ)/c`
//! the pair's round-trip delay, `t̃` the time since ramp start and `δ` the
//! pair's half-path offset. The seeds' models (S1 eq 21, S2 eq 2.66) drop
//! some terms; each is a switch here:
//!
//! | effect | term kept when on | bound on the phase error when off |
//! |---|---|---|
//! | range–Doppler coupling | motion within the chirp, `τ` grows by `2v·t̃/c` in every term | `2π[(f + μ t̃ + μ τ)·δτ + ½ μ δτ²]`, δτ = 2\|v\|t̃_max/c |
//! | residual video phase | `−½ μ τ²` (S1 Appendix A) | `π μ τ_max²` |
//! | range migration | the beat frequency follows `R(t_chirp)` across the frame | `2π μ (t̃_max + τ_max)·2\|v\|T_last/c` |
//! | TDM slot timing | Tx `m` radiates `m·Tp` after its block starts | `2π (2\|v\|(M−1)Tp/c)(f + μ(t̃_max + τ_max))` |
//! | aperture delay | the pair offset `δ` shifts the beat frequency, not only the carrier phase | `2π μ (t̃_max + τ_max)·2\|δ\|_max/c` |
//!
//! `f` is the highest carrier, `t̃_max` the last sample time after ramp start,
//! `T_last` the start of the last chirp, `τ_max` the largest delay over the
//! frame. Each bound includes its cross terms with the others, so the error
//! with several effects off is at most the sum of their bounds. The phase
//! error `ε` of a path changes its samples by at most `|e^{jε} − 1| ≤ ε`
//! relative to its amplitude, so the bounds are also relative-error bounds
//! per path.

use crate::config::RadarConfig;
use crate::error::{Error, positive};
use crate::mimo::MimoScheme;
use crate::path::Path;

/// Which second-order effects the synthesizer models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Effects {
    /// Motion during the chirp (Doppler in fast time and the quadratic
    /// `2μv t̃²/c` term).
    pub range_doppler_coupling: bool,
    /// The residual video phase `−½ μ τ²`.
    pub residual_video_phase: bool,
    /// Beat frequency following the range from chirp to chirp.
    pub range_migration: bool,
    /// TDM transmit slots at their real times.
    pub tdm_slot_timing: bool,
    /// Per-element path offsets in the beat frequency (wideband array).
    pub aperture_delay: bool,
}

impl Effects {
    /// Every effect on: the exact model.
    pub const ALL: Effects = Effects {
        range_doppler_coupling: true,
        residual_video_phase: true,
        range_migration: true,
        tdm_slot_timing: true,
        aperture_delay: true,
    };

    /// Every effect off: S2 eq 2.66 / S1 eq 21 (plus the exact carrier phase
    /// across the array).
    pub const NONE: Effects = Effects {
        range_doppler_coupling: false,
        residual_video_phase: false,
        range_migration: false,
        tdm_slot_timing: false,
        aperture_delay: false,
    };

    /// True when no effect couples fast time, slow time and the array, so
    /// the phase is separable: linear in sample, chirp and element.
    pub fn is_separable(&self) -> bool {
        !(self.range_doppler_coupling
            || self.residual_video_phase
            || self.range_migration
            || self.aperture_delay)
    }
}

/// How faithfully to synthesize.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fidelity {
    /// Every effect on.
    Exact,
    /// The given effects.
    Custom(Effects),
    /// Model only what the scene needs: switch effects off, smallest bound
    /// first, while the sum of the bounds of the switched-off effects stays
    /// within `tolerance` (radians of phase, equivalently relative error per
    /// path). An effect whose bound alone exceeds the tolerance is always on.
    Auto {
        /// Phase-error tolerance, rad (> 0).
        tolerance: f64,
    },
}

/// The phase-error bound of each effect, rad, maximised over the paths of a
/// frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct EffectBounds {
    /// Bound for switching range–Doppler coupling off.
    pub range_doppler_coupling_rad: f64,
    /// Bound for dropping the residual video phase.
    pub residual_video_phase_rad: f64,
    /// Bound for ignoring range migration.
    pub range_migration_rad: f64,
    /// Bound for treating TDM slots as simultaneous.
    pub tdm_slot_timing_rad: f64,
    /// Bound for keeping the pair offsets out of the beat frequency.
    pub aperture_delay_rad: f64,
}

impl EffectBounds {
    /// Bounds for `paths` synthesized with `config`.
    ///
    /// # Errors
    /// As [`Path::validate`] for an invalid path.
    pub fn compute(config: &RadarConfig, paths: &[Path]) -> Result<Self, Error> {
        let mut b = EffectBounds::default();
        for p in paths {
            p.validate()?;
            let one = Self::for_path(config, p);
            b.range_doppler_coupling_rad = b
                .range_doppler_coupling_rad
                .max(one.range_doppler_coupling_rad);
            b.residual_video_phase_rad =
                b.residual_video_phase_rad.max(one.residual_video_phase_rad);
            b.range_migration_rad = b.range_migration_rad.max(one.range_migration_rad);
            b.tdm_slot_timing_rad = b.tdm_slot_timing_rad.max(one.tdm_slot_timing_rad);
            b.aperture_delay_rad = b.aperture_delay_rad.max(one.aperture_delay_rad);
        }
        Ok(b)
    }

    /// Bounds for one (valid) path.
    pub fn for_path(config: &RadarConfig, path: &Path) -> Self {
        use core::f64::consts::TAU;
        let w = config.waveform();
        let array = config.array();
        let c = w.wave_speed_mps();
        let mu = w.slope_hz_per_s();
        let num_tx = array.num_tx();
        let f_max = w.start_frequency_hz() + config.mimo().carrier_offset_hz(num_tx - 1).max(0.0);
        let t_fast = w.last_sample_time_s();
        let t_last = config.last_chirp_start_s();
        let speed = libm::fabs(path.range_rate_mps);
        let (d_lo, d_hi) = path.half_path_offset_range(array);
        let delta_max = libm::fabs(d_lo).max(libm::fabs(d_hi));
        let range_max = path.range_m + speed * (t_last + t_fast);
        let tau_max = 2.0 * (range_max + delta_max) / c;
        let dtau = 2.0 * speed * t_fast / c;
        let slot_shift = if config.mimo() == MimoScheme::Tdm {
            (num_tx as f64 - 1.0) * w.chirp_interval_s()
        } else {
            0.0
        };
        EffectBounds {
            range_doppler_coupling_rad: TAU
                * ((f_max + mu * t_fast + mu * tau_max) * dtau + 0.5 * mu * dtau * dtau),
            residual_video_phase_rad: 0.5 * TAU * mu * tau_max * tau_max,
            range_migration_rad: TAU * mu * (t_fast + tau_max) * 2.0 * speed * t_last / c,
            tdm_slot_timing_rad: TAU
                * (2.0 * speed * slot_shift / c)
                * (f_max + mu * (t_fast + tau_max)),
            aperture_delay_rad: TAU * mu * (t_fast + tau_max) * 2.0 * delta_max / c,
        }
    }

    /// The bound of the effects switched off in `effects`, rad.
    pub fn error_bound_rad(&self, effects: Effects) -> f64 {
        let mut sum = 0.0;
        for (on, bound) in self.pairs(effects) {
            if !on {
                sum += bound;
            }
        }
        sum
    }

    fn pairs(&self, e: Effects) -> [(bool, f64); 5] {
        [
            (e.range_doppler_coupling, self.range_doppler_coupling_rad),
            (e.residual_video_phase, self.residual_video_phase_rad),
            (e.range_migration, self.range_migration_rad),
            (e.tdm_slot_timing, self.tdm_slot_timing_rad),
            (e.aperture_delay, self.aperture_delay_rad),
        ]
    }

    /// The effects [`Fidelity::Auto`] keeps for `tolerance`.
    pub fn auto(&self, tolerance: f64) -> Effects {
        let mut order = self.pairs(Effects::ALL).map(|(_, b)| b);
        let mut index = [0usize, 1, 2, 3, 4];
        // Insertion sort of the five effect indices by bound, ascending.
        for i in 1..5 {
            let mut j = i;
            while j > 0 && order[j - 1] > order[j] {
                order.swap(j - 1, j);
                index.swap(j - 1, j);
                j -= 1;
            }
        }
        let mut on = [true; 5];
        let mut spent = 0.0;
        for (k, &i) in index.iter().enumerate() {
            if spent + order[k] <= tolerance {
                spent += order[k];
                on[i] = false;
            } else {
                break;
            }
        }
        Effects {
            range_doppler_coupling: on[0],
            residual_video_phase: on[1],
            range_migration: on[2],
            tdm_slot_timing: on[3],
            aperture_delay: on[4],
        }
    }
}

impl Fidelity {
    /// The effects this fidelity setting selects for `paths`, and the bound
    /// on the phase error of the switched-off effects (rad).
    ///
    /// # Errors
    /// [`Error::NotPositive`] / [`Error::NotFinite`] for a bad Auto tolerance;
    /// as [`Path::validate`] for an invalid path.
    pub fn resolve(&self, config: &RadarConfig, paths: &[Path]) -> Result<(Effects, f64), Error> {
        let bounds = EffectBounds::compute(config, paths)?;
        let effects = match *self {
            Fidelity::Exact => Effects::ALL,
            Fidelity::Custom(e) => e,
            Fidelity::Auto { tolerance } => bounds.auto(positive("tolerance", tolerance)?),
        };
        Ok((effects, bounds.error_bound_rad(effects)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_switches_off_smallest_bounds_within_budget() {
        let b = EffectBounds {
            range_doppler_coupling_rad: 1e-2,
            residual_video_phase_rad: 1e-9,
            range_migration_rad: 4e-6,
            tdm_slot_timing_rad: 0.0,
            aperture_delay_rad: 5e-6,
        };
        let e = b.auto(1e-5);
        assert!(
            !e.residual_video_phase
                && !e.tdm_slot_timing
                && !e.range_migration
                && !e.aperture_delay
        );
        assert!(e.range_doppler_coupling);
        assert!(b.error_bound_rad(e) <= 1e-5);
        // A tighter budget keeps the aperture delay on: 1e-9 + 4e-6 + 5e-6 > 8e-6.
        let e = b.auto(8e-6);
        assert!(e.aperture_delay && !e.range_migration);
        assert_eq!(b.error_bound_rad(Effects::ALL), 0.0);
    }

    #[test]
    fn separable_only_without_coupling_terms() {
        assert!(Effects::NONE.is_separable());
        assert!(
            Effects {
                tdm_slot_timing: true,
                ..Effects::NONE
            }
            .is_separable()
        );
        assert!(!Effects::ALL.is_separable());
    }
}
