//! The run's plots: the range-Doppler map of frame 0 (`rdm.png`), its
//! range-angle map (`ram.png`) and the time-Doppler map over the frames
//! (`microdoppler.png`), each with its dB reference on the colour bar and,
//! for the range axes, the crop stated in the axis label.

use beatsim::processing::maps::power_to_db;
use beatsim::processing::microdoppler::TimeVelocityAxes;

use super::angle;
use crate::error::CliError;
use crate::plot::{self, Heatmap};
use crate::scenario::Resolved;

/// Colour-bar label of the maps: power of the FFT outputs, whose unit is
/// the cube's volts.
pub const DB_REFERENCE: &str = "dB re 1 V^2";

/// The range axis shown: bins up to 1.5 times the farthest target or
/// detection of frame 0, at least a fifth of the map.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeCrop {
    /// Range bins shown (from bin 0).
    pub shown: usize,
    /// Range bins of the map.
    pub total: usize,
    /// Range of the last bin shown and of the map's last bin, m.
    pub shown_m: f64,
    /// The map's last range, m.
    pub total_m: f64,
}

impl RangeCrop {
    /// The crop of `range_axis_m` for a farthest range of `farthest_m`.
    pub fn new(range_axis_m: &[f64], farthest_m: f64) -> RangeCrop {
        let total = range_axis_m.len();
        let step = range_axis_m.get(1).copied().unwrap_or(1.0) - range_axis_m[0];
        let shown = ((1.5 * farthest_m / step).ceil() as usize + 1)
            .max(total / 5)
            .clamp(2, total);
        RangeCrop {
            shown,
            total,
            shown_m: range_axis_m[shown - 1],
            total_m: range_axis_m[total - 1],
        }
    }

    /// The axis label: `range (m)`, with the crop when the map is cropped.
    pub fn label(&self) -> String {
        if self.shown < self.total {
            format!(
                "range (m), cropped to 0-{:.1} of {:.1} m (1.5 x farthest target)",
                self.shown_m, self.total_m
            )
        } else {
            "range (m)".into()
        }
    }

    /// The label for a vertical axis (fits its 490 pixels): the shown and
    /// total ranges without the reason.
    pub fn short_label(&self) -> String {
        if self.shown < self.total {
            format!(
                "range (m), 0-{:.1} of {:.1} m shown",
                self.shown_m, self.total_m
            )
        } else {
            "range (m)".into()
        }
    }
}

/// The first frame's range-Doppler map in dB with its axes.
pub struct FirstMap {
    /// `[Doppler bin][range bin]`, dB.
    pub db: Vec<f32>,
    /// Range of each bin, m.
    pub range_axis_m: Vec<f64>,
    /// Velocity of each bin, m/s.
    pub velocity_axis_mps: Vec<f64>,
}

/// PNG bytes of `h`.
fn png(h: &Heatmap<'_>) -> Result<Vec<u8>, CliError> {
    plot::png::encode(&h.render()).map_err(CliError::Run)
}

/// `rdm.png`: frame 0's range-Doppler map, cropped as `crop`.
///
/// # Errors
/// [`CliError::Run`] if encoding fails.
pub fn range_doppler(r: &Resolved, map: &FirstMap, crop: &RangeCrop) -> Result<Vec<u8>, CliError> {
    let nr_all = map.range_axis_m.len();
    let shown = crop.shown;
    let db: Vec<f32> = map
        .db
        .chunks_exact(nr_all)
        .flat_map(|row| row[..shown].iter().copied())
        .collect();
    let (lo, hi) = plot::db_range(&db, 60.0);
    let range_axis = &map.range_axis_m[..shown];
    let vel_axis = &map.velocity_axis_mps;
    png(&Heatmap {
        title: format!("{}: range-Doppler map, frame 0", r.name),
        x_label: crop.label(),
        y_label: "radial velocity (m/s)".into(),
        colorbar_label: DB_REFERENCE.into(),
        x: (range_axis[0], range_axis[shown - 1]),
        y: (vel_axis[0], vel_axis[vel_axis.len() - 1]),
        cols: shown,
        rows: vel_axis.len(),
        values_db: &db,
        db_range: (lo, hi),
    })
}

/// `ram.png`: the range-angle map of frame 0's virtual cube.
///
/// # Errors
/// As [`angle::range_angle`]; [`CliError::Run`] if encoding fails.
pub fn range_angle(
    r: &Resolved,
    first_virtual: &[num_complex::Complex32],
    map: &FirstMap,
    crop: &RangeCrop,
) -> Result<Vec<u8>, CliError> {
    let p = &r.processing;
    let ram = angle::range_angle(
        &r.config,
        first_virtual,
        p.range_window,
        p.range_fft_len,
        p.capon_loading,
    )?;
    let naz = ram.azimuth_deg.len();
    // Rows = range bins, columns = azimuths; in dB.
    let db: Vec<f32> = ram
        .power
        .iter()
        .map(|v| (10.0 * v.max(1e-300).log10()) as f32)
        .collect();
    let (lo, hi) = plot::db_range(&db, 50.0);
    let range_axis = &map.range_axis_m[..crop.shown];
    png(&Heatmap {
        title: format!(
            "{}: range-angle map ({}), frame 0",
            r.name,
            if p.capon_loading.is_some() {
                "Capon"
            } else {
                "Bartlett"
            }
        ),
        x_label: "azimuth (deg, + = left)".into(),
        y_label: crop.short_label(),
        colorbar_label: DB_REFERENCE.into(),
        x: (ram.azimuth_deg[0], ram.azimuth_deg[naz - 1]),
        y: (range_axis[0], range_axis[crop.shown - 1]),
        cols: naz,
        rows: crop.shown,
        values_db: &db,
        db_range: (lo, hi),
    })
}

/// `microdoppler.png`: `columns` (`[frame][velocity bin]` power, one
/// column per frame as [`beatsim::processing::microdoppler::time_doppler_frame`]
/// gives it) against time.
///
/// # Errors
/// [`CliError::Run`] if encoding fails.
pub fn time_doppler(
    r: &Resolved,
    axes: &TimeVelocityAxes,
    columns: &[f32],
) -> Result<Vec<u8>, CliError> {
    let (frames, nd) = (axes.time.len, axes.velocity.len);
    let mut column_db = columns.to_vec();
    power_to_db(&mut column_db);
    // Rows = velocity bins, columns = frames.
    let mut db = vec![0.0f32; nd * frames];
    for f in 0..frames {
        for d in 0..nd {
            db[d * frames + f] = column_db[f * nd + d];
        }
    }
    let (lo, hi) = plot::db_range(&db, 50.0);
    let (time, vel) = (axes.time, axes.velocity);
    png(&Heatmap {
        title: format!("{}: time-Doppler map at the strongest range bin", r.name),
        x_label: "time (s)".into(),
        y_label: "radial velocity (m/s)".into(),
        colorbar_label: DB_REFERENCE.into(),
        x: (
            time.first_s,
            time.first_s + (frames - 1) as f64 * time.frame_period_s,
        ),
        y: (vel.value(0), vel.value(nd - 1)),
        cols: frames,
        rows: nd,
        values_db: &db,
        db_range: (lo, hi),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crop_is_one_and_a_half_times_the_farthest_range_and_says_so() {
        let axis: Vec<f64> = (0..100).map(|i| 0.5 * i as f64).collect();
        // 10 m at 0.5 m per bin: 30 bins to 15 m, plus bin 0.
        let c = RangeCrop::new(&axis, 10.0);
        assert_eq!((c.shown, c.total), (31, 100));
        assert_eq!(
            c.label(),
            "range (m), cropped to 0-15.0 of 49.5 m (1.5 x farthest target)"
        );
        assert_eq!(c.short_label(), "range (m), 0-15.0 of 49.5 m shown");
        // Beyond the map: no crop, no note.
        let c = RangeCrop::new(&axis, 40.0);
        assert_eq!(c.shown, 100);
        assert_eq!(c.label(), "range (m)");
        assert_eq!(c.short_label(), "range (m)");
    }

    #[test]
    fn crop_labels_fit_their_axes_up_to_100_km() {
        use crate::plot::canvas::Canvas;
        let axis: Vec<f64> = (0..65536).map(|i| 1.5 * i as f64).collect();
        let c = RangeCrop::new(&axis, 60_000.0);
        assert!(c.shown < c.total);
        // The x label spans the 960-pixel canvas, the y label the
        // 490-pixel plot height (text at scale 2).
        assert!(
            Canvas::text_width(&c.label(), 2) <= 960 - 20,
            "{}",
            c.label()
        );
        assert!(
            Canvas::text_width(&c.short_label(), 2) <= 490,
            "{}",
            c.short_label()
        );
    }
}
