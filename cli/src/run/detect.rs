//! Detection on the power range-Doppler map: a two-dimensional
//! cell-averaging CFAR with the scenario's guard and training cells, local
//! maxima, and parabolic interpolation of each peak.
//!
//! This is the CLI's own CA-CFAR, kept until the kernels' CFAR family
//! (`beatsim_kernels::cfar`) is available on the main branch, which will
//! replace it. For `N` training cells with exponentially distributed noise
//! power (square-law detector), the threshold factor
//! `α = N·(P_fa^(−1/N) − 1)` (S2 eq 4.5) on the training mean gives the
//! false-alarm probability `P_fa` per cell. The Doppler axis is cyclic; at
//! the range edges only the cells inside the map train (N shrinks and α is
//! recomputed).

use serde::Serialize;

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
    /// Guard cells each side, `[range, doppler]`.
    pub guard: [usize; 2],
    /// Training cells each side, `[range, doppler]`.
    pub training: [usize; 2],
    /// False-alarm probability per cell.
    pub pfa: f64,
}

/// The CA-CFAR threshold factor `α = N(P_fa^(−1/N) − 1)` for `n` training
/// cells (S2 eq 4.5).
pub fn ca_alpha(n: usize, pfa: f64) -> f64 {
    let n = n as f64;
    n * (pfa.powf(-1.0 / n) - 1.0)
}

/// A detected peak cell: `(doppler bin, range bin, power, noise estimate)`.
pub type Peak = (usize, usize, f32, f64);

/// CA-CFAR over `power[d·nr + r]` (`nd` Doppler rows, `nr` range bins),
/// keeping the detected cells that are maxima of their 3 × 3 neighbourhood.
pub fn ca_cfar_peaks(power: &[f32], nd: usize, nr: usize, p: CfarParams) -> Vec<Peak> {
    let [gr, gd] = p.guard;
    let [tr, td] = p.training;
    let (wr, wd) = (gr + tr, gd + td);
    // Prefix sums along range per Doppler row: sum of [a, b) = s[b] − s[a].
    let mut prefix = vec![0.0f64; nd * (nr + 1)];
    for d in 0..nd {
        let row = &power[d * nr..(d + 1) * nr];
        let s = &mut prefix[d * (nr + 1)..(d + 1) * (nr + 1)];
        for (i, &v) in row.iter().enumerate() {
            s[i + 1] = s[i] + v as f64;
        }
    }
    let span = |d: usize, a: usize, b: usize| prefix[d * (nr + 1) + b] - prefix[d * (nr + 1) + a];
    let at = |d: usize, r: usize| power[d * nr + r];
    let mut peaks = Vec::new();
    for d in 0..nd {
        for r in 0..nr {
            let (lo, hi) = (r.saturating_sub(wr), (r + wr + 1).min(nr));
            let (glo, ghi) = (r.saturating_sub(gr), (r + gr + 1).min(nr));
            let mut sum = 0.0;
            let mut n = 0usize;
            for k in 0..=2 * wd {
                let dd = (d + nd + k - wd) % nd;
                sum += span(dd, lo, hi);
                n += hi - lo;
                if k >= td && k <= td + 2 * gd {
                    sum -= span(dd, glo, ghi);
                    n -= ghi - glo;
                }
            }
            if n == 0 {
                continue;
            }
            let noise = sum / n as f64;
            let v = at(d, r);
            if (v as f64) <= ca_alpha(n, p.pfa) * noise {
                continue;
            }
            // Local maximum of the 3 × 3 neighbourhood (Doppler cyclic).
            let mut is_max = true;
            for dd in [nd - 1, 0, 1] {
                for dr in [-1i64, 0, 1] {
                    let rr = r as i64 + dr;
                    if (dd == 0 && dr == 0) || rr < 0 || rr >= nr as i64 {
                        continue;
                    }
                    let w = at((d + dd) % nd, rr as usize);
                    // Ties go to the lower index, so a flat top yields one peak.
                    if w > v || (w == v && ((d + dd) % nd, rr as usize) < (d, r)) {
                        is_max = false;
                    }
                }
            }
            if is_max {
                peaks.push((d, r, v, noise));
            }
        }
    }
    peaks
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
    fn alpha_gives_the_false_alarm_probability_of_eq_4_5() {
        // P_fa = (1 + α/N)^(−N) for CA-CFAR on exponential noise.
        for n in [8, 32, 200] {
            let a = ca_alpha(n, 1e-6);
            let pfa = (1.0 + a / n as f64).powf(-(n as f64));
            assert!((pfa / 1e-6 - 1.0).abs() < 1e-9, "{n}: {pfa}");
        }
    }

    #[test]
    fn a_single_strong_cell_is_found_and_flat_noise_is_not() {
        let (nd, nr) = (16, 64);
        let mut power = vec![1.0f32; nd * nr];
        let p = CfarParams {
            guard: [1, 1],
            training: [4, 2],
            pfa: 1e-4,
        };
        assert!(ca_cfar_peaks(&power, nd, nr, p).is_empty());
        power[5 * nr + 20] = 1e4;
        power[5 * nr + 21] = 1e2;
        let peaks = ca_cfar_peaks(&power, nd, nr, p);
        assert_eq!(peaks.len(), 1);
        assert_eq!((peaks[0].0, peaks[0].1), (5, 20));
        assert!((peaks[0].3 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn parabolic_offset_recovers_a_gaussian_peak_exactly() {
        // A Gaussian is a parabola in log power: the vertex is exact.
        let g = |x: f64| (-(x - 0.3) * (x - 0.3)).exp() as f32;
        assert!((parabolic_offset(g(-1.0), g(0.0), g(1.0)) - 0.3).abs() < 1e-6);
        assert_eq!(parabolic_offset(1.0, 1.0, 1.0), 0.0);
    }
}
