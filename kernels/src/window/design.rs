//! Taylor and Dolph-Chebyshev windows (parameters already validated).

use super::{MAX_TAYLOR_NBAR, Sample, cos_turns_ratio};

/// Linear amplitude ratio `R = 10^(−SLL/20) > 1` of a sidelobe level in dB.
fn amplitude_ratio(sidelobe_level_db: f64) -> f64 {
    libm::pow(10.0, -sidelobe_level_db / 20.0)
}

/// Taylor window of design length `design_len`, first `out.len()` points.
pub(super) fn taylor<T: Sample>(
    nbar: usize,
    sidelobe_level_db: f64,
    design_len: usize,
    out: &mut [T],
) {
    let a = libm::acosh(amplitude_ratio(sidelobe_level_db)) / core::f64::consts::PI;
    let a2 = a * a;
    let nb = nbar as f64;
    let sigma2 = nb * nb / (a2 + (nb - 0.5) * (nb - 0.5));
    // F_m for m = 1…n̄−1 (n̄ ≤ MAX_TAYLOR_NBAR, checked by the caller).
    let mut f = [0.0_f64; MAX_TAYLOR_NBAR];
    for (m, fm) in f.iter_mut().enumerate().take(nbar).skip(1) {
        let mf = m as f64;
        let mut num = 1.0;
        let mut den = 1.0;
        for i in 1..nbar {
            let h = i as f64 - 0.5;
            num *= 1.0 - mf * mf / (sigma2 * (a2 + h * h));
            if i != m {
                let r = mf / i as f64;
                den *= 1.0 - r * r;
            }
        }
        let sign = if m % 2 == 1 { 1.0 } else { -1.0 };
        *fm = sign * num / (2.0 * den);
    }
    let f = &f[..nbar];
    // Normalized by the value at the aperture centre.
    let centre = 1.0 + 2.0 * f.iter().sum::<f64>();
    // x_n = (n − (M−1)/2)/M: the angle 2πm·x_n in turns is m·|2n − M + 1|/(2M).
    let two_m = 2 * design_len as u64;
    for (n, o) in out.iter_mut().enumerate() {
        let offset = (2 * n as i64 - design_len as i64 + 1).unsigned_abs();
        let mut sum = 1.0;
        for (m, fm) in f.iter().enumerate().skip(1) {
            sum += 2.0 * fm * cos_turns_ratio(m as u64 * offset, two_m);
        }
        *o = T::from_f64(sum / centre);
    }
}

/// Chebyshev polynomial `T_order(x)` for `x ≥ 0`.
fn chebyshev_poly(order: f64, x: f64) -> f64 {
    if x <= 1.0 {
        libm::cos(order * libm::acos(x))
    } else {
        libm::cosh(order * libm::acosh(x))
    }
}

/// Block size of the inverse DFT (stack buffers of this many f64).
const BLOCK: usize = 64;

/// Dolph-Chebyshev window of design length `design_len`, first `out.len()`
/// points, normalized to a peak of 1.
///
/// With `c = (M−1)/2` the zero-phase window is
/// `w[n] = (1/M)[W₀ + 2 Σ_{k=1}^{⌊(M−1)/2⌋} W_k cos(2πk(n − c)/M)]`: the
/// frequency samples satisfy `W_{M−k} e^{j2π(M−k)(n−c)/M} = W_k e^{−j2πk(n−c)/M}`
/// for either parity of `M` (and `W_{M/2} = T_{M−1}(0) = 0` for even `M`).
pub(super) fn chebyshev<T: Sample>(sidelobe_level_db: f64, design_len: usize, out: &mut [T]) {
    let m = design_len;
    if m == 1 {
        out.fill(T::from_f64(1.0));
        return;
    }
    let order = (m - 1) as f64;
    let beta = libm::cosh(libm::acosh(amplitude_ratio(sidelobe_level_db)) / order);
    let k_max = (m - 1) / 2;
    let two_m = 2 * m as u64;
    let w_k = |k: usize| chebyshev_poly(order, beta * cos_turns_ratio(k as u64, two_m));
    let half = m.div_ceil(2); // samples n < half; the rest mirror them
    let mut peak = 0.0_f64;
    let mut acc = [0.0_f64; BLOCK];
    let mut wk = [0.0_f64; BLOCK];
    for n0 in (0..half).step_by(BLOCK) {
        let n_end = (n0 + BLOCK).min(half);
        let acc = &mut acc[..n_end - n0];
        acc.fill(w_k(0));
        for k0 in (1..=k_max).step_by(BLOCK) {
            let k_end = (k0 + BLOCK).min(k_max + 1);
            for (k, v) in (k0..k_end).zip(wk.iter_mut()) {
                *v = 2.0 * w_k(k);
            }
            for (n, a) in (n0..n_end).zip(acc.iter_mut()) {
                // 2π k (n − c)/M in turns: k·|2n − M + 1| / (2M).
                let offset = (2 * n as i64 - m as i64 + 1).unsigned_abs();
                for (k, v) in (k0..k_end).zip(wk.iter()) {
                    *a += v * cos_turns_ratio(k as u64 * offset, two_m);
                }
            }
        }
        for (n, a) in (n0..n_end).zip(acc.iter()) {
            let value = a / m as f64;
            peak = peak.max(libm::fabs(value));
            for idx in [n, m - 1 - n] {
                if let Some(o) = out.get_mut(idx) {
                    *o = T::from_f64(value);
                }
            }
        }
    }
    for o in out.iter_mut() {
        *o = T::from_f64(o.to_f64() / peak);
    }
}
