//! Velocity by frame differencing (S1 eq 5) and the pixel-migration filter
//! (S1 section II-C, Fig. 3).
//!
//! # Differencing
//! The range of each echo of a pixel in two consecutive frames gives the
//! range rate `(R_n − R_{n−1})/T_frame`, m/s (the core's sign: positive
//! receding). S1 eq 5 prints `V = −2(R_n − R_{n−1})/T_frame` with `R` the
//! one-way distance of its eq 2; the sign makes S1's `V` positive when
//! approaching, and its beat-signal model (eq 21, Doppler term
//! `−2f_l·V/c`) is right when `V = −dR/dt`: the factor 2 in eq 5 doubles
//! the speed, which is what S1's corridor comparison then calibrates away
//! ("we reduce the Blender frame rate in (5) by a factor of two, i.e.,
//! calibrated velocity in simulation is halved"). It is not applied here.
//! Where the previous frame has no echo in the pixel, its range counts as
//! zero (S1's footnote 1 sets the distance of an empty pixel to zero), so
//! the difference is a migration outlier.
//!
//! # Pixel migration
//! A pixel does not follow a material point: at a moving target's edge it
//! sees the target in one frame and the background in the next, and the
//! difference is a range jump over one frame interval (S1 Fig. 3 a). S1
//! removes rates above a threshold (6 m/s, above a walking human's
//! micro-Doppler). It says the large velocities are "filtered out" and
//! keeps every pixel in its signal sum (eq 21 sums all `N_az·N_el`
//! pixels; empty values are zeros); the literal reading is that a
//! filtered pixel keeps its strength and gets velocity zero
//! ([`MigrationAction::ZeroVelocity`], the default). Dropping the pixel
//! instead ([`MigrationAction::Drop`]) avoids the static echo that leaves
//! at the edge's range.

use crate::error::Error;

use super::Rendered;

/// Differenced range rates of one pixel's echoes, m/s (`None`: no echo in
/// the current frame, or removed by the filter).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelRates {
    /// The first hit's rate.
    pub first: Option<f64>,
    /// The mirror echo's rate.
    pub second: Option<f64>,
}

/// What the migration filter does with a rate above its threshold.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MigrationAction {
    /// The rate becomes 0 (the echo stays, static).
    #[default]
    ZeroVelocity,
    /// The echo is removed.
    Drop,
}

/// The pixel-migration filter: rates with `|rate| > threshold_mps` are
/// outliers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MigrationFilter {
    /// The threshold, m/s (≥ 0; `+∞` keeps everything).
    pub threshold_mps: f64,
    /// What happens to an outlier.
    pub action: MigrationAction,
}

impl Default for MigrationFilter {
    /// S1's 6 m/s, velocity zeroed.
    fn default() -> Self {
        MigrationFilter {
            threshold_mps: 6.0,
            action: MigrationAction::ZeroVelocity,
        }
    }
}

impl MigrationFilter {
    /// Checks the threshold.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for NaN, [`Error::OutOfRange`] for a negative
    /// threshold.
    pub fn validate(&self) -> Result<(), Error> {
        if self.threshold_mps.is_nan() {
            return Err(Error::NotFinite {
                what: "migration threshold_mps",
            });
        }
        if self.threshold_mps < 0.0 {
            return Err(Error::OutOfRange {
                what: "migration threshold_mps",
                allowed: "non-negative",
            });
        }
        Ok(())
    }

    /// One rate through the filter.
    pub fn rate(&self, rate_mps: Option<f64>) -> Option<f64> {
        match rate_mps {
            Some(r) if r.abs() > self.threshold_mps => match self.action {
                MigrationAction::ZeroVelocity => Some(0.0),
                MigrationAction::Drop => None,
            },
            other => other,
        }
    }

    /// Every pixel's rates through the filter.
    pub fn apply(&self, rates: &[PixelRates]) -> Vec<PixelRates> {
        rates
            .iter()
            .map(|r| PixelRates {
                first: self.rate(r.first),
                second: self.rate(r.second),
            })
            .collect()
    }
}

/// Range rates by differencing the echoes' ranges of `previous` and
/// `current` over `frame_interval_s` (see the [module docs](self)), in the
/// pixel order of `current`.
///
/// # Errors
/// [`Error::NotFinite`] or [`Error::OutOfRange`] for a non-positive
/// interval; [`Error::OutOfRange`] when the frames have different cameras.
pub fn differenced_velocity(
    previous: &Rendered,
    current: &Rendered,
    frame_interval_s: f64,
) -> Result<Vec<PixelRates>, Error> {
    if !frame_interval_s.is_finite() {
        return Err(Error::NotFinite {
            what: "frame_interval_s",
        });
    }
    if frame_interval_s <= 0.0 {
        return Err(Error::OutOfRange {
            what: "frame_interval_s",
            allowed: "positive",
        });
    }
    if previous.camera != current.camera || previous.pixels.len() != current.pixels.len() {
        return Err(Error::OutOfRange {
            what: "differenced frames",
            allowed: "rendered with the same camera",
        });
    }
    let rate = |now: Option<f64>, before: Option<f64>| {
        now.map(|r| (r - before.unwrap_or(0.0)) / frame_interval_s)
    };
    Ok(current
        .pixels
        .iter()
        .zip(&previous.pixels)
        .map(|(c, p)| PixelRates {
            first: rate(c.first.map(|e| e.range_m), p.first.map(|e| e.range_m)),
            second: rate(c.second.map(|e| e.range_m), p.second.map(|e| e.range_m)),
        })
        .collect())
}
