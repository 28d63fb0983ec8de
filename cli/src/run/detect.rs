//! Detection on the power range-Doppler map with the kernels' CFAR
//! family ([`beatsim_kernels::cfar`]): CA, GO, SO or OS over a 2-D window of
//! the scenario's guard and training cells, the Doppler axis cyclic and the
//! range axis truncated at the map's ends (the threshold factor re-solved
//! for the cells that remain, so `P_fa` holds everywhere), peaks grouped to
//! the maxima of their 3 × 3 neighbourhood, and each peak refined by a
//! parabola through the log powers of its neighbours.

use beatsim_kernels::cfar::{AxisWindow, Cfar2d, CfarKind, Detections, EdgePolicy, MapShape};
use serde::Serialize;

use crate::error::CliError;

/// One detection.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Detection {
    /// Frame index.
    pub frame: u64,
    /// Range bin of the peak cell.
    pub range_bin: usize,
    /// Doppler bin of the peak cell (fftshifted: zero velocity at N/2).
    pub doppler_bin: usize,
    /// Interpolated range, m.
    pub range_m: f64,
    /// Interpolated radial velocity, m/s.
    pub radial_velocity_mps: f64,
    /// Azimuth, degrees, where the array resolves it.
    pub azimuth_deg: Option<f64>,
    /// Peak power over the CFAR's noise estimate, dB.
    pub snr_db: f64,
    /// Peak power, dB (V² summed over virtual channels).
    pub power_db: f64,
}

/// CFAR parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CfarParams {
    /// The detector.
    pub kind: CfarKind,
    /// Guard cells each side, `[range, doppler]`.
    pub guard: [usize; 2],
    /// Training cells each side, `[range, doppler]`.
    pub training: [usize; 2],
    /// False-alarm probability per cell.
    pub pfa: f64,
}

/// Training cells of the full 2-D window:
/// `(2(g_r+t_r)+1)(2(g_d+t_d)+1) − (2g_r+1)(2g_d+1)`.
pub fn training_cells(guard: [usize; 2], training: [usize; 2]) -> usize {
    let side = |g: usize, t: usize| 2 * (g + t) + 1;
    side(guard[0], training[0]) * side(guard[1], training[1])
        - (2 * guard[0] + 1) * (2 * guard[1] + 1)
}

/// A detected peak cell: `(doppler bin, range bin, power, noise estimate)`.
pub type Peak = (usize, usize, f32, f64);

/// Most detections kept per frame; more are counted as dropped.
pub const MAX_DETECTIONS: usize = 2048;

/// CFAR over `power[d·nr + r]` (`nd` Doppler rows, `nr` range bins),
/// keeping the detected cells that are maxima of their 3 × 3 neighbourhood;
/// also returns how many detections did not fit [`MAX_DETECTIONS`].
///
/// # Errors
/// [`CliError::Run`] if the kernel rejects the window or the map.
pub fn cfar_peaks(
    power: &[f32],
    nd: usize,
    nr: usize,
    p: CfarParams,
) -> Result<(Vec<Peak>, usize), CliError> {
    let windows = [
        AxisWindow::new(p.guard[1], p.training[1], EdgePolicy::Cyclic),
        AxisWindow::new(p.guard[0], p.training[0], EdgePolicy::Truncated),
    ];
    let cfar = Cfar2d::new(p.kind, windows, p.pfa)
        .map_err(|e| CliError::run("CFAR", e))?
        .with_peak_grouping([1, 1]);
    let shape = MapShape::new(nd, nr);
    let mut scratch = vec![0.0f64; cfar.scratch_len(shape)];
    let mut hits = Box::new(Detections::<2, MAX_DETECTIONS>::new());
    cfar.detect(power, shape, &mut scratch, &mut hits)
        .map_err(|e| CliError::run("CFAR", e))?;
    let peaks = hits
        .as_slice()
        .iter()
        .map(|d| (d.cell[0], d.cell[1], d.cut_power, d.noise_power as f64))
        .collect();
    Ok((peaks, hits.dropped()))
}

/// Offset in `[−½, ½]` of the vertex of the parabola through
/// `(−1, l), (0, c), (1, r)`, fitted to the logarithms of three powers.
pub fn parabolic_offset(l: f32, c: f32, r: f32) -> f64 {
    let (l, c, r) = (
        (l.max(f32::MIN_POSITIVE) as f64).ln(),
        (c.max(f32::MIN_POSITIVE) as f64).ln(),
        (r.max(f32::MIN_POSITIVE) as f64).ln(),
    );
    let den = l - 2.0 * c + r;
    if den >= 0.0 || !den.is_finite() {
        return 0.0;
    }
    (0.5 * (l - r) / den).clamp(-0.5, 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_strong_cell_is_found_and_flat_noise_is_not() {
        let (nd, nr) = (16, 64);
        let mut power = vec![1.0f32; nd * nr];
        let p = CfarParams {
            kind: CfarKind::CellAveraging,
            guard: [1, 1],
            training: [4, 2],
            pfa: 1e-4,
        };
        assert!(cfar_peaks(&power, nd, nr, p).unwrap().0.is_empty());
        power[5 * nr + 20] = 1e4;
        power[5 * nr + 21] = 1e2;
        let (peaks, dropped) = cfar_peaks(&power, nd, nr, p).unwrap();
        assert_eq!((peaks.len(), dropped), (1, 0));
        assert_eq!((peaks[0].0, peaks[0].1), (5, 20));
        assert!((peaks[0].3 - 1.0).abs() < 1e-9);
        assert_eq!(training_cells([1, 1], [4, 2]), 11 * 7 - 9);
    }

    #[test]
    fn parabolic_offset_recovers_a_gaussian_peak_exactly() {
        // A Gaussian is a parabola in log power: the vertex is exact.
        let g = |x: f64| (-(x - 0.3) * (x - 0.3)).exp() as f32;
        assert!((parabolic_offset(g(-1.0), g(0.0), g(1.0)) - 0.3).abs() < 1e-6);
        assert_eq!(parabolic_offset(1.0, 1.0, 1.0), 0.0);
    }
}
