//! Per-path screening with the configuration's constants computed once:
//! the [effect bounds](crate::effects::EffectBounds) and the beat-frequency
//! band of each path (for the Nyquist check), and the fused
//! validate-bound-screen pass every synthesis method runs first.

use core::f64::consts::TAU;

use crate::array::{MAX_RX, MAX_TX};
use crate::config::RadarConfig;
use crate::effects::{EffectBounds, Effects};
use crate::error::Error;
use crate::geometry::Vec3;
use crate::mimo::MimoScheme;
use crate::path::{Path, plane_wave_offset_m};

/// Positions relative to the first, padded with zeros.
fn relative<const N: usize>(positions: &[Vec3]) -> [Vec3; N] {
    let mut out = [Vec3::ZERO; N];
    if let Some(first) = positions.first() {
        for (o, p) in out.iter_mut().zip(positions) {
            *o = *p - *first;
        }
    }
    out
}
use crate::reference::{OutOfBand, SynthesisOptions};

/// The configuration constants of [`EffectBounds::for_path`] and of the beat
/// band.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Screen<'a> {
    config: &'a RadarConfig,
    /// `2/c`, s/m: every delay is a length times it (multiplied, not divided).
    two_over_c: f64,
    mu: f64,
    f0: f64,
    f_max: f64,
    f_span: f64,
    t_fast: f64,
    t_last: f64,
    t_adc: f64,
    slot_shift: f64,
    fs: f64,
    /// Element positions relative to element 0 of their side (the first
    /// `num_tx` / `num_rx` entries), for the plane-wave offsets.
    rel_tx: [Vec3; MAX_TX],
    rel_rx: [Vec3; MAX_RX],
    num_tx: usize,
    num_rx: usize,
}

impl<'a> Screen<'a> {
    pub(crate) fn new(config: &'a RadarConfig) -> Self {
        let w = config.waveform();
        let num_tx = config.array().num_tx();
        let f_span = config.mimo().carrier_offset_hz(num_tx - 1).max(0.0);
        Screen {
            config,
            two_over_c: 2.0 / w.wave_speed_mps(),
            mu: w.slope_hz_per_s(),
            f0: w.start_frequency_hz(),
            f_max: w.start_frequency_hz() + f_span,
            f_span,
            t_fast: w.last_sample_time_s(),
            t_last: config.last_chirp_start_s(),
            t_adc: w.adc_start_delay_s(),
            slot_shift: if config.mimo() == MimoScheme::Tdm {
                (num_tx as f64 - 1.0) * w.chirp_interval_s()
            } else {
                0.0
            },
            fs: w.sample_rate_hz(),
            rel_tx: relative(config.array().tx_positions_m()),
            rel_rx: relative(config.array().rx_positions_m()),
            num_tx,
            num_rx: config.array().num_rx(),
        }
    }

    /// The path's [half-path offset range](Path::half_path_offset_range)
    /// (the same values; plane-wave paths from the relative positions
    /// computed once).
    #[inline(always)]
    pub(crate) fn offsets(&self, path: &Path) -> (f64, f64) {
        let side = |relative: &[Vec3], u: Vec3| {
            relative
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
                    let d = plane_wave_offset_m(u, *r);
                    (a.min(d), b.max(d))
                })
        };
        match path.plane_wave_directions() {
            Some((departure, arrival)) => {
                let (t_lo, t_hi) = side(&self.rel_tx[..self.num_tx], departure);
                let (r_lo, r_hi) = side(&self.rel_rx[..self.num_rx], arrival);
                (t_lo + r_lo, t_hi + r_hi)
            }
            None => path.half_path_offset_range(self.config.array()),
        }
    }

    /// [`EffectBounds::for_path`] with the offset range given.
    #[inline(always)]
    pub(crate) fn bounds(&self, path: &Path, (d_lo, d_hi): (f64, f64)) -> EffectBounds {
        let (two_over_c, mu, t_fast, t_last, f_max) = (
            self.two_over_c,
            self.mu,
            self.t_fast,
            self.t_last,
            self.f_max,
        );
        let speed = libm::fabs(path.range_rate_mps);
        let delta_max = libm::fabs(d_lo).max(libm::fabs(d_hi));
        let range_max = path.range_m + speed * (t_last + t_fast);
        let tau_max = (range_max + delta_max) * two_over_c;
        let dtau = speed * t_fast * two_over_c;
        EffectBounds {
            range_doppler_coupling_rad: TAU
                * ((f_max + mu * t_fast + mu * tau_max) * dtau + 0.5 * mu * dtau * dtau),
            residual_video_phase_rad: 0.5 * TAU * mu * tau_max * tau_max,
            range_migration_rad: TAU * mu * (t_fast + tau_max) * speed * t_last * two_over_c,
            tdm_slot_timing_rad: TAU
                * (speed * self.slot_shift * two_over_c)
                * (f_max + mu * (t_fast + tau_max)),
            aperture_delay_rad: TAU * mu * (t_fast + tau_max) * delta_max * two_over_c,
        }
    }

    /// Extreme beat frequencies of a path over the frame, Hz, across all
    /// pairs.
    ///
    /// The instantaneous beat frequency `dψ/dt̃ = fγ + μ(1 − γ)τ + μt̃γ`
    /// (γ = 2v/c, `τ = 2(R₀ + v(t_chirp + t̃) + δ)/c`) is affine in the chirp
    /// time, the fast time, the pair offset `δ` and the carrier `f`, so its
    /// extremes over their ranges are the value at one corner plus the
    /// signed spans (taken independently; for FDM this may widen the band by
    /// the carrier spread times 2v/c, tens of hertz).
    #[inline(always)]
    pub(crate) fn band_hz(&self, path: &Path, (d_lo, d_hi): (f64, f64)) -> (f64, f64) {
        let (two_over_c, mu, t_adc) = (self.two_over_c, self.mu, self.t_adc);
        let v = path.range_rate_mps;
        let gamma = v * two_over_c;
        let slope = mu * (1.0 - gamma);
        let corner = self.f0 * gamma
            + slope * (path.range_m + v * t_adc + d_lo) * two_over_c
            + mu * t_adc * gamma;
        // (coefficient, span) of every variable from the corner.
        let spans = [
            (slope * gamma, self.t_last),
            (slope * gamma + mu * gamma, self.t_fast - t_adc),
            (slope * two_over_c, d_hi - d_lo),
            (gamma, self.f_span),
        ];
        let (mut lo, mut hi) = (corner, corner);
        for (coefficient, span) in spans {
            let d = coefficient * span;
            if d < 0.0 {
                lo += d;
            } else {
                hi += d;
            }
        }
        (lo, hi)
    }

    /// True when the path's beat frequency stays inside the ADC band
    /// `[0, fs)` over the whole frame; otherwise also the extreme frequency,
    /// Hz.
    #[inline(always)]
    pub(crate) fn in_band(&self, path: &Path, offsets: (f64, f64)) -> (bool, f64) {
        let (lo, hi) = self.band_hz(path, offsets);
        (lo >= 0.0 && hi < self.fs, if lo < 0.0 { lo } else { hi })
    }

    /// The sample rate, Hz.
    pub(crate) fn sample_rate_hz(&self) -> f64 {
        self.fs
    }
}

/// [`Fidelity::resolve`](crate::Fidelity::resolve) and the Nyquist screen
/// in one pass over the paths (each path's offset range is found once):
/// returns the effects, their error bound (rad) and the number of paths
/// [`OutOfBand::Skip`] drops. Errors come in the same order as from
/// resolving first and screening after.
///
/// # Errors
/// As [`Path::validate`]; as `Fidelity::resolve` for a bad tolerance;
/// [`Error::BeatFrequencyOutOfBand`] under [`OutOfBand::Reject`].
pub(crate) fn prepare(
    config: &RadarConfig,
    paths: &[Path],
    options: SynthesisOptions,
) -> Result<(Effects, f64, usize), Error> {
    let screen = Screen::new(config);
    let mut bounds = EffectBounds::default();
    let mut first_out: Option<(usize, f64)> = None;
    let mut outside = 0;
    for (i, p) in paths.iter().enumerate() {
        p.validate()?;
        let offsets = screen.offsets(p);
        bounds.include(&screen.bounds(p, offsets));
        let (inside, extreme) = screen.in_band(p, offsets);
        if !inside {
            outside += 1;
            first_out.get_or_insert((i, extreme));
        }
    }
    let (effects, error_bound_rad) = options.fidelity.select(&bounds)?;
    match (options.out_of_band, first_out) {
        (OutOfBand::Reject, Some((path, beat_frequency_hz))) => {
            Err(Error::BeatFrequencyOutOfBand {
                path,
                beat_frequency_hz,
                sample_rate_hz: screen.sample_rate_hz(),
            })
        }
        (OutOfBand::Skip, _) => Ok((effects, error_bound_rad, outside)),
        _ => Ok((effects, error_bound_rad, 0)),
    }
}
