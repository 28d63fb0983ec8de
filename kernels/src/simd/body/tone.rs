//! Tone and trigonometry kernels on 8-lane vectors (`f32x8` / `i32x8` of
//! the including backend's `lanes` module: `wide`'s types in
//! [`crate::simd::portable`], AVX2 registers in `crate::simd::avx2`). Every
//! lane performs exactly the operations of [`crate::simd::scalar`], in the
//! same order and without fused multiply-add, so the results are
//! **bit-identical** to the scalar backend (the tests check this with `==`
//! on the bit patterns).
//!
//! # Tone accumulation layout
//! A tile is `TILE` = 16 consecutive output samples held as two pairs of
//! `f32x8` (real and imaginary parts); tones are processed in chunks of
//! `TONE_CHUNK` with an on-stack array of per-tone lane state, and for each
//! tile the loop over the chunk's tones runs inside, so the output is read
//! and written once per tile and chunk. (Measured: 16-sample tiles beat 8-
//! and 32-sample ones on SSE2 and AVX2; wider tiles spill registers.)
//!
//! Per tone the lane state is the exact 64-bit phase of 8 consecutive
//! samples, `Φ_j = ψ(k + j)`, and the exact block difference
//! `D_j = ψ(k + 8 + j) − ψ(k + j) = 8 p1 + p2 (16 (k + j) + 64)`, both as
//! hi/lo pairs of 32-bit lanes with explicit carry. From one block of 8 to the
//! next `Φ ← Φ + D` and `D ← D + 128 p2` (the second difference of `ψ` at a
//! stride of 8 samples is `2 · 8² · p2`). All of this is wrapping arithmetic
//! modulo `2⁶⁴`, so the lane phases equal the scalar recurrence exactly.
//! (Measured alternative: exact phases in two `u64x4` with the high words
//! gathered into an `i32x8` by a shuffle — 1 % faster on SSE2 but 8 % slower
//! on AVX2 than these 32-bit pairs, which map onto plain `i32x8`
//! arithmetic everywhere.)

use bytemuck::cast;
use num_complex::Complex32;

use super::lanes::{CmpGt, CmpLt, f32x8, i32x8};

use crate::coeffs::{COS, SIN};
use crate::simd::scalar::{ROUND_MAGIC, TWO_POW_23, TWO_POW_M32};
use crate::tone::QuadraticTone;

/// Lanes per vector.
const LANES: usize = 8;
/// Tones whose lane state is kept on the stack at once (16 × 256 bytes).
pub(crate) const TONE_CHUNK: usize = 16;
/// Vectors of 8 samples per output tile.
const TILE_VECS: usize = 2;
/// Samples per output tile.
pub(crate) const TILE: usize = TILE_VECS * LANES;

/// The first 8 values of `s` as a vector.
#[inline(always)]
pub(crate) fn load8(s: &[f32]) -> f32x8 {
    let mut a = [0.0_f32; LANES];
    a.copy_from_slice(&s[..LANES]);
    f32x8::from(a)
}

/// `v` into the first 8 values of `s`.
#[inline(always)]
pub(crate) fn store8(v: f32x8, s: &mut [f32]) {
    s[..LANES].copy_from_slice(&v.to_array());
}

/// Lane-wise [`crate::simd::scalar::sincos_reduced`].
#[inline(always)]
fn sincos_reduced(r: f32x8, quadrant_hi: i32x8) -> (f32x8, f32x8) {
    let [s0, s1, s2, s3] = SIN.map(f32x8::splat);
    let [c0, c1, c2, c3] = COS.map(f32x8::splat);
    let r2 = r * r;
    let r4 = r2 * r2;
    let s = r * (s0 + r2 * ((s1 + r2 * s2) + r4 * s3));
    let c = f32x8::splat(1.0) + (r2 * c0 + r4 * ((c1 + r2 * c2) + r4 * c3));
    let swap: f32x8 = cast((quadrant_hi << 1_u32) >> 31_u32);
    let d = (s ^ c) & swap;
    let sign = i32x8::splat(i32::MIN);
    let s_sign: f32x8 = cast(quadrant_hi & sign);
    let c_sign: f32x8 = cast((quadrant_hi + i32x8::splat(1 << 30)) & sign);
    (s ^ d ^ s_sign, c ^ d ^ c_sign)
}

/// Lane-wise [`crate::simd::scalar::sincos_turns`].
#[inline(always)]
fn sincos_turns_v(x: f32x8) -> (f32x8, f32x8) {
    let sign = x & f32x8::splat(-0.0);
    let ax = x ^ sign;
    let p23 = f32x8::splat(TWO_POW_23);
    let small = ax.cmp_lt(p23);
    let rounded = small.blend((ax + p23) - p23, ax);
    let xr = (ax - rounded) ^ sign;
    let magic = f32x8::splat(ROUND_MAGIC);
    let t = f32x8::splat(4.0) * xr + magic;
    let q = t - magic;
    let r = xr - f32x8::splat(0.25) * q;
    let t: i32x8 = cast(t);
    sincos_reduced(r, t << 30_u32)
}

/// Lane-wise [`crate::simd::scalar::sincos_turns_u32`] on the high phase words.
#[inline(always)]
fn sincos_turns_i32(h: i32x8) -> (f32x8, f32x8) {
    let quadrant_hi = (h + i32x8::splat(1 << 29)) & i32x8::splat(0xc000_0000_u32 as i32);
    let residual = h - quadrant_hi;
    let r = residual.round_float() * TWO_POW_M32;
    sincos_reduced(r, quadrant_hi)
}

/// Slice form of `sincos_turns` over the common length of the three slices.
///
/// # Examples
/// ```
/// let (mut s, mut c) = ([0.0_f32; 9], [0.0_f32; 9]);
/// beatsim_kernels::backends::portable::sincos_turns_slice(&[0.25; 9], &mut s, &mut c);
/// assert!(s.iter().all(|&s| (s - 1.0).abs() < 1e-7));
/// ```
#[inline(always)]
pub fn sincos_turns_slice(x: &[f32], sin: &mut [f32], cos: &mut [f32]) {
    let n = x.len().min(sin.len()).min(cos.len());
    let (x, sin, cos) = (&x[..n], &mut sin[..n], &mut cos[..n]);
    let mut xs = x.chunks_exact(LANES);
    let mut ss = sin.chunks_exact_mut(LANES);
    let mut cs = cos.chunks_exact_mut(LANES);
    for ((xb, sb), cb) in (&mut xs).zip(&mut ss).zip(&mut cs) {
        let mut lanes = [0.0_f32; LANES];
        lanes.copy_from_slice(xb);
        let (s, c) = sincos_turns_v(f32x8::new(lanes));
        sb.copy_from_slice(s.as_array_ref());
        cb.copy_from_slice(c.as_array_ref());
    }
    let (xb, sb, cb) = (xs.remainder(), ss.into_remainder(), cs.into_remainder());
    if !xb.is_empty() {
        let mut lanes = [0.0_f32; LANES];
        lanes[..xb.len()].copy_from_slice(xb);
        let (s, c) = sincos_turns_v(f32x8::new(lanes));
        sb.copy_from_slice(&s.as_array_ref()[..sb.len()]);
        cb.copy_from_slice(&c.as_array_ref()[..cb.len()]);
    }
}

/// Slice form of `sincos_turns_u32` (32-bit fixed-point turns) over the
/// common length of the three slices.
///
/// # Examples
/// ```
/// let (mut s, mut c) = ([0.0_f32; 9], [0.0_f32; 9]);
/// beatsim_kernels::backends::portable::sincos_turns_fixed_slice(&[1 << 30; 9], &mut s, &mut c);
/// assert!(s.iter().all(|&s| (s - 1.0).abs() < 1e-7));
/// ```
#[inline(always)]
pub fn sincos_turns_fixed_slice(h: &[u32], sin: &mut [f32], cos: &mut [f32]) {
    let n = h.len().min(sin.len()).min(cos.len());
    let (h, sin, cos) = (&h[..n], &mut sin[..n], &mut cos[..n]);
    let mut hs = h.chunks_exact(LANES);
    let mut ss = sin.chunks_exact_mut(LANES);
    let mut cs = cos.chunks_exact_mut(LANES);
    for ((hb, sb), cb) in (&mut hs).zip(&mut ss).zip(&mut cs) {
        let mut lanes = [0_i32; LANES];
        for (l, v) in lanes.iter_mut().zip(hb) {
            *l = *v as i32;
        }
        let (s, c) = sincos_turns_i32(i32x8::new(lanes));
        sb.copy_from_slice(s.as_array_ref());
        cb.copy_from_slice(c.as_array_ref());
    }
    let (hb, sb, cb) = (hs.remainder(), ss.into_remainder(), cs.into_remainder());
    if !hb.is_empty() {
        let mut lanes = [0_i32; LANES];
        for (l, v) in lanes.iter_mut().zip(hb) {
            *l = *v as i32;
        }
        let (s, c) = sincos_turns_i32(i32x8::new(lanes));
        sb.copy_from_slice(&s.as_array_ref()[..sb.len()]);
        cb.copy_from_slice(&c.as_array_ref()[..cb.len()]);
    }
}

/// A 64-bit value per lane as high word and low word; the low word is kept
/// with its top bit flipped (`lo ^ 2³¹`), so that the carry of an addition is
/// a *signed* comparison, which every SIMD instruction set has.
#[derive(Clone, Copy)]
struct Wide64 {
    hi: i32x8,
    lo_biased: i32x8,
}

impl Wide64 {
    #[inline(always)]
    fn from_u64(v: [u64; LANES]) -> Self {
        let mut hi = [0_i32; LANES];
        let mut lo = [0_i32; LANES];
        for j in 0..LANES {
            hi[j] = (v[j] >> 32) as u32 as i32;
            lo[j] = (v[j] as u32 ^ 0x8000_0000) as i32;
        }
        Self {
            hi: i32x8::new(hi),
            lo_biased: i32x8::new(lo),
        }
    }

    /// Low word without the bias.
    #[inline(always)]
    fn lo(self) -> i32x8 {
        self.lo_biased ^ i32x8::splat(i32::MIN)
    }

    /// `self + (hi, lo)` modulo 2⁶⁴ lane-wise, `lo` unbiased.
    #[inline(always)]
    fn add(self, hi: i32x8, lo: i32x8) -> Self {
        let lo_biased = self.lo_biased + lo;
        // Unsigned overflow of the low word ⇔ the biased word decreased
        // (signed); the mask is −1 there, so subtracting it adds the carry.
        let carry = self.lo_biased.cmp_gt(lo_biased);
        Self {
            hi: self.hi + hi - carry,
            lo_biased,
        }
    }
}

/// Running state of one tone over blocks of 8 samples.
#[derive(Clone, Copy)]
struct ToneLanes {
    /// Phases of the current tile's samples.
    phase: Wide64,
    /// Phase increments from this tile to the next.
    step: Wide64,
    /// Increment of `step` per tile, `128 p2`, split into words (unbiased).
    step_step_hi: i32x8,
    step_step_lo: i32x8,
    amp_re: f32x8,
    amp_im: f32x8,
}

impl ToneLanes {
    const ZERO: Self = Self {
        phase: Wide64 {
            hi: i32x8::ZERO,
            lo_biased: i32x8::ZERO,
        },
        step: Wide64 {
            hi: i32x8::ZERO,
            lo_biased: i32x8::ZERO,
        },
        step_step_hi: i32x8::ZERO,
        step_step_lo: i32x8::ZERO,
        amp_re: f32x8::ZERO,
        amp_im: f32x8::ZERO,
    };

    #[inline(always)]
    fn new(tone: &QuadraticTone, first_sample: u64) -> Self {
        let mut phase = [0_u64; LANES];
        let mut step = [0_u64; LANES];
        for (j, (p, d)) in phase.iter_mut().zip(step.iter_mut()).enumerate() {
            let k = first_sample.wrapping_add(j as u64);
            *p = tone.phase_at(k);
            *d = tone.phase_at(k.wrapping_add(LANES as u64)).wrapping_sub(*p);
        }
        let ss = tone.curvature.wrapping_mul(2 * (LANES * LANES) as u64);
        Self {
            phase: Wide64::from_u64(phase),
            step: Wide64::from_u64(step),
            step_step_hi: i32x8::splat((ss >> 32) as u32 as i32),
            step_step_lo: i32x8::splat(ss as u32 as i32),
            amp_re: f32x8::splat(tone.amplitude.re),
            amp_im: f32x8::splat(tone.amplitude.im),
        }
    }

    /// Adds this tone's contribution to a tile of `TILE_VECS` vectors and
    /// advances by as many blocks of 8 samples.
    #[inline(always)]
    fn accumulate(&mut self, re: &mut [f32x8; TILE_VECS], im: &mut [f32x8; TILE_VECS]) {
        for (re, im) in re.iter_mut().zip(im.iter_mut()) {
            let (s, c) = sincos_turns_i32(self.phase.hi);
            *re += self.amp_re * c - self.amp_im * s;
            *im += self.amp_re * s + self.amp_im * c;
            self.phase = self.phase.add(self.step.hi, self.step.lo());
            self.step = self.step.add(self.step_step_hi, self.step_step_lo);
        }
    }
}

/// Runs all `state` tones over one tile of at most `TILE` samples.
#[inline(always)]
fn tile(state: &mut [ToneLanes], block: &mut [Complex32]) {
    let mut re = [0.0_f32; TILE];
    let mut im = [0.0_f32; TILE];
    for (j, z) in block.iter().enumerate() {
        re[j] = z.re;
        im[j] = z.im;
    }
    let mut vre: [f32x8; TILE_VECS] = cast(re);
    let mut vim: [f32x8; TILE_VECS] = cast(im);
    for st in state.iter_mut() {
        st.accumulate(&mut vre, &mut vim);
    }
    let re: [f32; TILE] = cast(vre);
    let im: [f32; TILE] = cast(vim);
    for (j, z) in block.iter_mut().enumerate() {
        *z = Complex32::new(re[j], im[j]);
    }
}

/// `out[k] += Σ amplitude · e^{j2πψ(first_sample + k)}`; see
/// [`crate::accumulate_tones_from`].
///
/// # Examples
/// ```
/// use beatsim_kernels::{QuadraticTone, backends::portable};
/// use num_complex::Complex32;
///
/// let tone = QuadraticTone::from_turns(0.0, 0.25, 0.0, Complex32::new(1.0, 0.0));
/// let mut out = [Complex32::new(0.0, 0.0); 2];
/// portable::accumulate_tones_from(&[tone], 1, &mut out);
/// assert!((out[0].im - 1.0).abs() < 1e-7); // ψ(1) = 1/4 turn
/// assert!((out[1].re + 1.0).abs() < 1e-7); // ψ(2) = 1/2 turn
/// ```
#[inline(always)]
pub fn accumulate_tones_from(tones: &[QuadraticTone], first_sample: u64, out: &mut [Complex32]) {
    let mut state = [ToneLanes::ZERO; TONE_CHUNK];
    for chunk in tones.chunks(TONE_CHUNK) {
        for (st, tone) in state.iter_mut().zip(chunk) {
            *st = ToneLanes::new(tone, first_sample);
        }
        let state = &mut state[..chunk.len()];
        for block in out.chunks_mut(TILE) {
            tile(state, block);
        }
    }
}

/// See [`crate::factored::tones_to_tiled`]; lengths already checked. Each
/// tone's 8-sample blocks are its tiles, written in
/// place with the operations of `ToneLanes::accumulate` on zeros, so the
/// values equal [`crate::simd::scalar::tones_to_tiled`] bit for bit. Two tones
/// are evaluated side by side (independent dependency chains).
#[inline(always)]
pub fn tones_to_tiled(tones: &[QuadraticTone], samples: usize, re: &mut [f32], im: &mut [f32]) {
    let count = tones.len();
    let mut pairs = tones.chunks_exact(2);
    let mut p = 0;
    for two in &mut pairs {
        let mut st = [ToneLanes::new(&two[0], 0), ToneLanes::new(&two[1], 0)];
        for t in 0..crate::factored::tiles(samples) {
            for (i, st) in st.iter_mut().enumerate() {
                let (zr, zi) = st.next_tile();
                write_tile(
                    zr,
                    zi,
                    (t * count + p + i) * LANES,
                    samples - t * LANES,
                    re,
                    im,
                );
            }
        }
        p += 2;
    }
    for tone in pairs.remainder() {
        let mut st = ToneLanes::new(tone, 0);
        for t in 0..crate::factored::tiles(samples) {
            let (zr, zi) = st.next_tile();
            write_tile(zr, zi, (t * count + p) * LANES, samples - t * LANES, re, im);
        }
    }
}

/// Stores one tile at plane index `at`; `lanes` (≥ 1) valid samples, the
/// padding lanes of a last partial tile set to 0.
#[inline(always)]
fn write_tile(zr: f32x8, zi: f32x8, at: usize, lanes: usize, re: &mut [f32], im: &mut [f32]) {
    if lanes >= LANES {
        re[at..at + LANES].copy_from_slice(zr.as_array_ref());
        im[at..at + LANES].copy_from_slice(zi.as_array_ref());
    } else {
        let (mut r, mut i) = (*zr.as_array_ref(), *zi.as_array_ref());
        r[lanes..].fill(0.0);
        i[lanes..].fill(0.0);
        re[at..at + LANES].copy_from_slice(&r);
        im[at..at + LANES].copy_from_slice(&i);
    }
}

impl ToneLanes {
    /// The tone's values on the current 8 samples (as [`Self::accumulate`]
    /// adds them to zeros), then advances by 8 samples.
    #[inline(always)]
    fn next_tile(&mut self) -> (f32x8, f32x8) {
        let (s, c) = sincos_turns_i32(self.phase.hi);
        let zr = f32x8::ZERO + (self.amp_re * c - self.amp_im * s);
        let zi = f32x8::ZERO + (self.amp_re * s + self.amp_im * c);
        self.phase = self.phase.add(self.step.hi, self.step.lo());
        self.step = self.step.add(self.step_step_hi, self.step_step_lo);
        (zr, zi)
    }
}
