//! A batched 2-D type-1 non-uniform FFT: the engine of the NUFFT method.
//!
//! It evaluates, for `k < K` (fast time) and `j < J` (slow time),
//!
//! `F[j][d][k] = Σ_t (k − k₀)^t · Σ_p S_p[d][t] · e^{j2π(x_p k + y_p j)}`,
//!
//! for `D` channels `d` and `T` Taylor terms `t` (the per-channel frequency
//! offsets of the factored decomposition, expanded around
//! `k₀ = (K − 1)/2`), with point frequencies `x_p, y_p` in cycles per sample.
//!
//! # Algorithm (Dutt–Rokhlin / Greengard–Lee, with Barnett's
//! "exponential of semicircle" kernel as in FINUFFT)
//! 1. Write `k = k' + K/2` with `k' ∈ [−K/2, K/2)` (likewise `j`), which
//!    folds `e^{jπxK}·e^{jπyJ}` into the strengths.
//! 2. **Spread** every point onto an oversampled periodic grid
//!    (`σ = 2`: `2K × 2J`) with the separable kernel
//!    `φ(z) = exp(β(√(1 − z²) − 1))`, `z = 2·offset/w` for `|offset| ≤ w/2`
//!    cells, one grid per channel and term, in f32.
//! 3. **FFT** each grid (rustfft, `e^{+j}` direction, unnormalised), keeping
//!    the `K × J` lowest frequencies; the fast-time FFTs run first, so the
//!    slow-time FFTs only see the `K` kept columns.
//! 4. **Deconvolve**: divide by the kernel's Fourier transform
//!    `φ̂(k) = (w/2)∫₋₁¹ φ(x) cos(πkwx/n) dx` (Gauss–Legendre, 2w + 16 nodes).
//!
//! The width `w = ⌈log₁₀(1/ε)⌉ + 1` and `β = 2.30·w` give a relative error
//! of about `ε` (Barnett, Magland & af Klinteberg 2019); the f32 arithmetic
//! adds ~10⁻⁷.

use std::sync::Arc;
use std::vec::Vec;

use num_complex::{Complex, Complex32};
use rustfft::{Fft, FftPlanner};
use wide::{CmpGt, f32x8, f64x4};

/// Kernel width (cells) and shape parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernel {
    /// Width `w` in grid cells (2 ..= 16).
    pub width: usize,
    /// Shape parameter `β`.
    pub beta: f64,
}

/// Measured relative RMS error of the f32 transform per kernel width
/// `w = 2 ..= 16` (random points and strengths, with the tuned `β` of
/// [`Kernel::with_width`]): close to `10^{−(w−1)}` until the f32 floor
/// (~1.5·10⁻⁷) takes over. Entry `w − 2`.
const MEASURED_ERROR: [f64; 15] = [
    5e-2, 6.8e-3, 7.9e-4, 8.9e-5, 1.07e-5, 1.16e-6, 1.9e-7, 1.4e-7, 1.4e-7, 1.4e-7, 1.4e-7, 1.4e-7,
    1.4e-7, 1.4e-7, 1.4e-7,
];

/// Safety factor on [`MEASURED_ERROR`] for the error estimate.
const ERROR_MARGIN: f64 = 1.25;

impl Kernel {
    /// The kernel of width `w` (clamped to 2 ..= 16) with its tuned shape
    /// `β = b(w)·w`, `b = 2.15, 2.20, 2.25` for `w = 3, 4, 5` and 2.30 from
    /// 6 on (FINUFFT's 2.30 is optimal for wide kernels; narrow ones gain
    /// ~30 % accuracy from a slightly smaller `β`).
    pub fn with_width(width: usize) -> Self {
        let w = width.clamp(2, 16);
        let b = match w {
            0..=3 => 2.15,
            4 => 2.20,
            5 => 2.25,
            _ => 2.30,
        };
        Kernel {
            width: w,
            beta: b * w as f64,
        }
    }

    /// The narrowest kernel whose error estimate meets `tolerance`, or
    /// `None` below the f32 floor.
    pub fn for_tolerance(tolerance: f64) -> Option<Self> {
        Self::for_tolerance_and_points(tolerance, 0)
    }

    /// As [`for_tolerance`](Self::for_tolerance) for `points` points
    /// ([`error_estimate_for`](Self::error_estimate_for)).
    pub fn for_tolerance_and_points(tolerance: f64, points: usize) -> Option<Self> {
        (2..=16)
            .map(Kernel::with_width)
            .find(|k| k.error_estimate_for(points) <= tolerance)
    }

    /// The relative RMS error estimate of this kernel: the measured error
    /// times a safety factor of 1.25.
    pub fn error_estimate(&self) -> f64 {
        ERROR_MARGIN * MEASURED_ERROR[self.width.clamp(2, 16) - 2]
    }

    /// The estimate for `points` points: the f32 floor grows with the point
    /// count (measured 2.2·10⁻⁷ at 2 000 and 3.1·10⁻⁷ at 40 000 points on the
    /// S1 frame), modelled as `1.5·10⁻⁷ + 8·10⁻¹⁰·√P`.
    pub fn error_estimate_for(&self, points: usize) -> f64 {
        let floor = 1.5e-7 + 8e-10 * libm::sqrt(points as f64);
        ERROR_MARGIN * MEASURED_ERROR[self.width.clamp(2, 16) - 2].max(floor)
    }

    fn phi(&self, z: f64) -> f64 {
        if libm::fabs(z) >= 1.0 {
            0.0
        } else {
            libm::exp(self.beta * (libm::sqrt(1.0 - z * z) - 1.0))
        }
    }
}

/// Gauss–Legendre nodes and weights on `[0, 1]` (half of a symmetric rule
/// on `[−1, 1]` with `2n` nodes), by Newton iteration on `P_2n`.
fn gauss_legendre_half(n: usize) -> (Vec<f64>, Vec<f64>) {
    let m = 2 * n;
    let mut nodes = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = libm::cos(core::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5));
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=m {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = m as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if libm::fabs(dx) < 1e-16 {
                break;
            }
        }
        nodes.push(x);
        weights.push(2.0 / ((1.0 - x * x) * dp * dp));
    }
    (nodes, weights)
}

/// Reciprocal kernel transform `1/φ̂(k')` for `k' = k − K/2`, `k < K`, on a
/// grid of `n` cells.
fn deconvolution(kernel: &Kernel, len: usize, n: usize) -> Vec<f32> {
    let (nodes, weights) = gauss_legendre_half(kernel.width + 8);
    let half_w = kernel.width as f64 / 2.0;
    (0..len)
        .map(|k| {
            let kp = k as f64 - (len / 2) as f64;
            let mut sum = 0.0;
            for (x, wq) in nodes.iter().zip(&weights) {
                sum += wq
                    * kernel.phi(*x)
                    * libm::cos(core::f64::consts::PI * kp * kernel.width as f64 * x / n as f64);
            }
            // ∫₋₁¹ = 2∫₀¹; the integral over cells is (w/2)∫ dx.
            (1.0 / (2.0 * half_w * sum)) as f32
        })
        .collect()
}

/// A point: frequencies along fast and slow time, cycles per sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Fast-time frequency `x`, cycles/sample.
    pub fast: f64,
    /// Slow-time frequency `y`, cycles/chirp.
    pub slow: f64,
}

/// A planned transform of fixed shape.
pub struct Engine {
    k_len: usize,
    j_len: usize,
    channels: usize,
    terms: usize,
    kernel: Kernel,
    n_k: usize,
    n_j: usize,
    /// Row stride of the grids: `n_k` plus the padding cells.
    stride: usize,
    grid: Vec<Complex32>,
    /// Points with zero slow-time frequency (static paths) spread along fast
    /// time only, accumulated in f64: their sum is constant over slow time.
    line: Vec<Complex<f64>>,
    line_buffer: Vec<Complex32>,
    /// Whether any point went to the line in this execution.
    line_used: bool,
    fft_k: Arc<dyn Fft<f32>>,
    fft_j: Arc<dyn Fft<f32>>,
    scratch: Vec<Complex32>,
    column: Vec<Complex32>,
    deconv_k: Vec<f32>,
    deconv_j: Vec<f32>,
}

impl core::fmt::Debug for Engine {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Engine")
            .field("k_len", &self.k_len)
            .field("j_len", &self.j_len)
            .field("channels", &self.channels)
            .field("terms", &self.terms)
            .field("kernel", &self.kernel)
            .finish()
    }
}

/// Grid size along an axis: twice the output length, at least the kernel
/// width plus one, even.
fn grid_len(len: usize, width: usize) -> usize {
    (2 * len).max(2 * width).next_multiple_of(2)
}

impl Engine {
    /// Plans a transform for `k_len × j_len` outputs, `channels` channels and
    /// `terms` Taylor terms with the given kernel.
    pub fn new(k_len: usize, j_len: usize, channels: usize, terms: usize, kernel: Kernel) -> Self {
        let n_k = grid_len(k_len, kernel.width);
        let n_j = grid_len(j_len, kernel.width);
        // Padding: whole 4-cell groups covering the kernel (the SIMD rows).
        let stride = n_k + 4 * kernel.width.div_ceil(4);
        let mut planner = FftPlanner::<f32>::new();
        let fft_k = planner.plan_fft_inverse(n_k);
        let fft_j = planner.plan_fft_inverse(n_j);
        let scratch_len = fft_k
            .get_inplace_scratch_len()
            .max(fft_j.get_inplace_scratch_len());
        Engine {
            k_len,
            j_len,
            channels,
            terms,
            kernel,
            n_k,
            n_j,
            stride,
            grid: std::vec![Complex32::new(0.0, 0.0); terms * channels * n_j * stride],
            line: std::vec![Complex::new(0.0, 0.0); terms * channels * stride],
            line_buffer: std::vec![Complex32::new(0.0, 0.0); n_k],
            line_used: false,
            fft_k,
            fft_j,
            scratch: std::vec![Complex32::new(0.0, 0.0); scratch_len],
            column: std::vec![Complex32::new(0.0, 0.0); n_j],
            deconv_k: deconvolution(&kernel, k_len, n_k),
            deconv_j: deconvolution(&kernel, j_len, n_j),
        }
    }

    /// The kernel in use.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Spreads the points and transforms; `strengths[(p·D + d)·T + t]`,
    /// `out[(j·D + d)·K + k]` is overwritten. Lengths must match the plan
    /// (checked by the caller).
    pub fn execute(&mut self, points: &[Point], strengths: &[Complex32], out: &mut [Complex32]) {
        self.grid.fill(Complex32::new(0.0, 0.0));
        self.line.fill(Complex::new(0.0, 0.0));
        self.line_used = false;
        let (d_len, t_len) = (self.channels, self.terms);
        let half_k = (self.k_len / 2) as f64;
        let half_j = (self.j_len / 2) as f64;
        let mut local = std::vec![Complex32::new(0.0, 0.0); d_len * t_len];
        for (p, point) in points.iter().enumerate() {
            let x = crate::turns::frac(point.fast);
            let y = crate::turns::frac(point.slow);
            // e^{j2π(x·K/2 + y·J/2)} from the index shift.
            let (s, c) = beatsim_kernels::sincos_turns_fixed(beatsim_kernels::turns_to_fixed32(
                x * half_k + y * half_j,
            ));
            let rot = Complex32::new(c, s);
            for (l, s) in local
                .iter_mut()
                .zip(&strengths[p * d_len * t_len..(p + 1) * d_len * t_len])
            {
                *l = s * rot;
            }
            if y == 0.0 {
                self.spread_line(x, &local);
            } else {
                self.spread(x, y, &local);
            }
        }
        self.transform(out);
        if self.line_used {
            self.transform_line(out);
        }
    }

    /// Adds one static point's strengths to the f64 line.
    fn spread_line(&mut self, x: f64, strengths: &[Complex32]) {
        self.line_used = true;
        let w = self.kernel.width;
        let (wk, k0) = weights(&self.kernel, x * self.n_k as f64);
        let k0 = k0.rem_euclid(self.n_k as i64) as usize;
        for (g, s) in strengths.iter().enumerate() {
            if s.re == 0.0 && s.im == 0.0 {
                continue;
            }
            let s = Complex::new(s.re as f64, s.im as f64);
            let row = &mut self.line[g * self.stride + k0..g * self.stride + k0 + w];
            for (cell, &wv) in row.iter_mut().zip(&wk[..w]) {
                *cell += s * wv as f64;
            }
        }
    }

    /// FFTs the line, deconvolves along fast time and adds it to every
    /// slow-time index of `out`.
    fn transform_line(&mut self, out: &mut [Complex32]) {
        let (n_k, stride, k_len) = (self.n_k, self.stride, self.k_len);
        let (d_len, t_len) = (self.channels, self.terms);
        let k_centre = 0.5 * (k_len as f32 - 1.0);
        for g in 0..d_len * t_len {
            let (d, t) = (g / t_len, g % t_len);
            let row = &mut self.line[g * stride..(g + 1) * stride];
            let (body, pad) = row.split_at_mut(n_k);
            for (b, p) in body.iter_mut().zip(pad.iter()) {
                *b += *p;
            }
            for (o, b) in self.line_buffer.iter_mut().zip(body.iter()) {
                *o = Complex32::new(b.re as f32, b.im as f32);
            }
            self.fft_k
                .process_with_scratch(&mut self.line_buffer, &mut self.scratch);
            for k in 0..k_len {
                let kp = k as i64 - (k_len / 2) as i64;
                let monomial = (0..t).fold(1.0_f32, |m, _| m * (k as f32 - k_centre));
                let v = self.line_buffer[kp.rem_euclid(n_k as i64) as usize]
                    * (self.deconv_k[k] * monomial);
                for j in 0..self.j_len {
                    out[(j * d_len + d) * k_len + k] += v;
                }
            }
        }
    }

    /// Adds one point's strengths to every grid.
    fn spread(&mut self, x: f64, y: f64, strengths: &[Complex32]) {
        let w = self.kernel.width;
        let (wk, k0) = weights(&self.kernel, x * self.n_k as f64);
        let (wj, j0) = weights(&self.kernel, y * self.n_j as f64);
        let k0 = k0.rem_euclid(self.n_k as i64) as usize;
        let j0 = j0.rem_euclid(self.n_j as i64) as usize;
        // Interleaved weights (wk0, wk0, wk1, wk1, …) for complex rows.
        let mut wk2 = [0.0_f32; 32];
        for (i, v) in wk[..w].iter().enumerate() {
            wk2[2 * i] = *v;
            wk2[2 * i + 1] = *v;
        }
        let vecs = (2 * w).div_ceil(8);
        let wkv: [f32x8; 4] = core::array::from_fn(|i| {
            f32x8::from(<[f32; 8]>::try_from(&wk2[8 * i..8 * i + 8]).unwrap_or([0.0; 8]))
        });
        let plane = self.n_j * self.stride;
        for (g, s) in strengths.iter().enumerate() {
            if s.re == 0.0 && s.im == 0.0 {
                continue;
            }
            let grid = &mut self.grid[g * plane..(g + 1) * plane];
            for (u, &wu) in wj[..w].iter().enumerate() {
                let row = (j0 + u) % self.n_j;
                let t = *s * wu;
                let tv = f32x8::from([t.re, t.im, t.re, t.im, t.re, t.im, t.re, t.im]);
                let cells = &mut grid[row * self.stride + k0..row * self.stride + k0 + vecs * 4];
                let flat: &mut [f32] = bytemuck_cast(cells);
                for (i, chunk) in flat.chunks_exact_mut(8).enumerate() {
                    let mut a = [0.0_f32; 8];
                    a.copy_from_slice(chunk);
                    let r = tv.mul_add(wkv[i], f32x8::from(a));
                    chunk.copy_from_slice(&r.to_array());
                }
            }
        }
    }

    /// Folds the padding, FFTs, deconvolves and writes `out`.
    fn transform(&mut self, out: &mut [Complex32]) {
        let (n_k, n_j, stride) = (self.n_k, self.n_j, self.stride);
        let (k_len, j_len) = (self.k_len, self.j_len);
        let (d_len, t_len) = (self.channels, self.terms);
        let plane = n_j * stride;
        out.fill(Complex32::new(0.0, 0.0));
        let k_centre = 0.5 * (k_len as f32 - 1.0);
        for g in 0..d_len * t_len {
            let (d, t) = (g / t_len, g % t_len);
            let grid = &mut self.grid[g * plane..(g + 1) * plane];
            // Fold the padding cells back and FFT every row along fast time.
            for row in grid.chunks_exact_mut(stride) {
                let (body, pad) = row.split_at_mut(n_k);
                for (b, p) in body.iter_mut().zip(pad.iter_mut()) {
                    *b += *p;
                }
                self.fft_k.process_with_scratch(body, &mut self.scratch);
            }
            // FFT the kept columns along slow time and deconvolve.
            for k in 0..k_len {
                let kp = k as i64 - (k_len / 2) as i64;
                let col = kp.rem_euclid(n_k as i64) as usize;
                for (u, c) in self.column.iter_mut().enumerate() {
                    *c = grid[u * stride + col];
                }
                self.fft_j
                    .process_with_scratch(&mut self.column, &mut self.scratch);
                let monomial = (0..t).fold(1.0_f32, |m, _| m * (k as f32 - k_centre));
                for j in 0..j_len {
                    let jp = j as i64 - (j_len / 2) as i64;
                    let v = self.column[jp.rem_euclid(n_j as i64) as usize];
                    out[(j * d_len + d) * k_len + k] +=
                        v * (self.deconv_k[k] * self.deconv_j[j] * monomial);
                }
            }
        }
    }
}

/// Kernel weights of the `w` cells around position `tau` (grid units), and
/// the first cell's index: `φ(z) = exp(β(√(1 − z²) − 1))` evaluated in
/// 4-lane f64 (`wide`'s polynomial exp, ~1e-15 relative), rounded to f32.
fn weights(kernel: &Kernel, tau: f64) -> ([f32; 16], i64) {
    let w = kernel.width;
    let first = libm::ceil(tau - w as f64 / 2.0) as i64;
    let offset = first as f64 - tau;
    let scale = 2.0 / w as f64;
    let beta = f64x4::splat(kernel.beta);
    let one = f64x4::splat(1.0);
    let mut out = [0.0_f32; 16];
    for (quarter, chunk) in out.chunks_exact_mut(4).enumerate().take(w.div_ceil(4)) {
        let lanes: [f64; 4] = core::array::from_fn(|i| ((quarter * 4 + i) as f64 + offset) * scale);
        let z = f64x4::from(lanes);
        let inside = one - z * z;
        let phi = (beta * (inside.max(f64x4::ZERO).sqrt() - one)).exp();
        let phi = inside
            .cmp_gt(f64x4::ZERO)
            .blend(phi, f64x4::ZERO)
            .to_array();
        for (o, v) in chunk.iter_mut().zip(phi) {
            *o = v as f32;
        }
    }
    for o in out[w..].iter_mut() {
        *o = 0.0;
    }
    (out, first)
}

/// Views complex values as their interleaved floats.
fn bytemuck_cast(cells: &mut [Complex32]) -> &mut [f32] {
    bytemuck::cast_slice_mut(cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;

    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn direct(
        points: &[Point],
        s: &[Complex32],
        k_len: usize,
        j_len: usize,
        d_len: usize,
        t_len: usize,
    ) -> Vec<Complex64> {
        let mut out = std::vec![Complex64::new(0.0, 0.0); j_len * d_len * k_len];
        let k0 = 0.5 * (k_len as f64 - 1.0);
        for (p, pt) in points.iter().enumerate() {
            for j in 0..j_len {
                for k in 0..k_len {
                    let ph = Complex64::from_polar(
                        1.0,
                        core::f64::consts::TAU * (pt.fast * k as f64 + pt.slow * j as f64),
                    );
                    for d in 0..d_len {
                        let mut m = 1.0;
                        for t in 0..t_len {
                            let st = s[(p * d_len + d) * t_len + t];
                            out[(j * d_len + d) * k_len + k] +=
                                ph * Complex64::new(st.re as f64, st.im as f64) * m;
                            m *= k as f64 - k0;
                        }
                    }
                }
            }
        }
        out
    }

    #[test]
    fn matches_the_direct_sum_within_its_error_estimate() {
        let (k_len, j_len, d_len, t_len) = (64, 32, 3, 2);
        let mut st = 5u64;
        let points: Vec<Point> = (0..200)
            .map(|_| Point {
                fast: lcg(&mut st) * 0.7,
                slow: lcg(&mut st) * 3.0,
            })
            .collect();
        let s: Vec<Complex32> = (0..200 * d_len * t_len)
            .map(|i| {
                Complex32::new(lcg(&mut st) as f32, lcg(&mut st) as f32)
                    * if i % 2 == 1 { 1e-3 } else { 1.0 }
            })
            .collect();
        let want = direct(&points, &s, k_len, j_len, d_len, t_len);
        for tol in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6] {
            let kernel = Kernel::for_tolerance(tol).unwrap();
            let mut e = Engine::new(k_len, j_len, d_len, t_len, kernel);
            let mut out = std::vec![Complex32::new(0.0, 0.0); want.len()];
            e.execute(&points, &s, &mut out);
            let (mut num, mut den) = (0.0, 0.0);
            for (a, b) in out.iter().zip(&want) {
                num += (Complex64::new(a.re as f64, a.im as f64) - b).norm_sqr();
                den += b.norm_sqr();
            }
            let rel = libm::sqrt(num / den);
            assert!(
                rel <= kernel.error_estimate() && rel <= tol,
                "tol {tol} (w {}): relative RMS error {rel}",
                kernel.width
            );
        }
        assert!(Kernel::for_tolerance(1e-8).is_none());
    }
}
