//! Test helpers: a seeded PRNG and slow `f64` references.
#![allow(dead_code)]

use num_complex::{Complex32, Complex64};

/// splitmix64: tiny, deterministic, good enough to spread test inputs.
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// `u = 2⁻²⁴`, unit roundoff of `f32`.
pub const U: f64 = 5.960_464_477_539_063e-8;
/// Per-component bound of `sincos_turns` asserted by the tests.
pub const SINCOS_BOUND: f64 = 8.0e-8;

/// `x − round(x)` in `f64`, in [−1/2, 1/2].
pub fn centred(x: f64) -> f64 {
    x - x.round()
}

/// Fractional part of `p · n` (signed, in (−1, 1)) for an `f64` `p` and an
/// integer `n < 2⁷⁰`, computed exactly and rounded once to `f64`.
pub fn frac_mul(p: f64, n: u128) -> f64 {
    if p == 0.0 || n == 0 {
        return 0.0;
    }
    let bits = p.to_bits();
    let sign = if bits >> 63 == 1 { -1.0 } else { 1.0 };
    let exp_field = ((bits >> 52) & 0x7ff) as i32;
    let (mant, exp) = if exp_field == 0 {
        (bits & ((1 << 52) - 1), -1074)
    } else {
        ((bits & ((1 << 52) - 1)) | (1 << 52), exp_field - 1075)
    };
    // |p| = mant · 2^exp, |p·n| = mant·n · 2^exp with mant·n < 2^123.
    let prod = mant as u128 * n;
    if exp >= 0 {
        return 0.0; // an integer
    }
    let shift = (-exp) as u32;
    let f = if shift >= 128 {
        prod as f64 * 2.0_f64.powi(exp)
    } else {
        let low = prod & ((1u128 << shift) - 1);
        low as f64 * 2.0_f64.powi(exp)
    };
    sign * f
}

/// Exact phase `p0 + p1 k + p2 k²` of the `f64` coefficients, modulo 1,
/// centred in [−1/2, 1/2] (error ~1e−16 turn).
pub fn exact_phase(p0: f64, p1: f64, p2: f64, k: u64) -> f64 {
    let k = k as u128;
    centred(frac_mul(p0, 1) + frac_mul(p1, k) + frac_mul(p2, k * k))
}

/// A tone described by its `f64` coefficients (the reference's view).
#[derive(Clone, Copy, Debug)]
pub struct RefTone {
    pub p0: f64,
    pub p1: f64,
    pub p2: f64,
    pub amp: Complex32,
}

impl RefTone {
    pub fn kernel(&self) -> beatsim_kernels::QuadraticTone {
        beatsim_kernels::QuadraticTone::from_turns(self.p0, self.p1, self.p2, self.amp)
    }

    pub fn value(&self, k: u64) -> Complex64 {
        let psi = exact_phase(self.p0, self.p1, self.p2, k);
        let a = Complex64::new(self.amp.re as f64, self.amp.im as f64);
        a * Complex64::from_polar(1.0, core::f64::consts::TAU * psi)
    }
}

/// The documented error bound of one output sample at absolute index `k`,
/// for `out` starting from `init` and the tones added in order.
pub fn tone_bound(tones: &[RefTone], k: u64, init: Complex64) -> f64 {
    let kf = k as f64;
    let phase_turns =
        2.0_f64.powi(-65) * (1.0 + kf + kf * kf) + 2.0_f64.powi(-32) + 2.0_f64.powi(-28);
    let per_unit = core::f64::consts::TAU * phase_turns
        + core::f64::consts::SQRT_2 * SINCOS_BOUND
        + 5.0_f64.sqrt() * U;
    let mut partial = init;
    let mut bound = 0.0;
    for t in tones {
        let a = (t.amp.re as f64).hypot(t.amp.im as f64);
        partial += t.value(k);
        // the addition into out rounds each component: ≤ u·(|re| + |im|)
        bound += a * per_unit + U * (partial.re.abs() + partial.im.abs());
    }
    bound
}

pub fn c64(z: Complex32) -> Complex64 {
    Complex64::new(z.re as f64, z.im as f64)
}

/// Random plausible tone: phase anywhere in ±2e5 turns, rate in ±1/2,
/// curvature up to 1e−4 turn/sample², amplitude magnitude in [0.01, 1).
pub fn random_tone(rng: &mut SplitMix64) -> RefTone {
    let mag = rng.range(0.01, 1.0);
    let arg = rng.range(0.0, core::f64::consts::TAU);
    RefTone {
        p0: rng.range(-2.0e5, 2.0e5),
        p1: rng.range(-0.5, 0.5),
        p2: rng.range(-1.0e-4, 1.0e-4),
        amp: Complex32::new((mag * arg.cos()) as f32, (mag * arg.sin()) as f32),
    }
}

/// Every SIMD backend this CPU runs, as `(name, that backend's version of
/// the kernel at the given path)`: `portable`, and `avx2` where the CPU has
/// AVX2 and FMA. The caller names the element type (a fn pointer).
#[macro_export]
macro_rules! simd_backends {
    ($($path:ident)::+) => {{
        #[allow(unused_mut)]
        let mut v = vec![(
            "portable",
            beatsim_kernels::backends::portable::$($path)::+ as _,
        )];
        #[cfg(target_arch = "x86_64")]
        if beatsim_kernels::backends::avx2::supported() {
            v.push(("avx2", beatsim_kernels::backends::avx2::$($path)::+ as _));
        }
        v
    }};
}
