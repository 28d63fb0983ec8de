//! Portable SIMD backend on `wide` (8 lanes of `f32` / `i32` / `u32`).
//!
//! `wide` maps `f32x8`/`i32x8` onto the instruction set the crate is
//! compiled for: AVX2 (+ FMA) when built with those target features, two
//! SSE2 registers on the x86-64 baseline, NEON on aarch64, WebAssembly
//! `simd128`. The kernel bodies are those of `simd/body/` (shared with the
//! AVX2 backend), compiled here on `wide`'s types; the tone, trigonometry,
//! spreading and noise kernels are bit-identical to [`super::scalar`].

mod kernels;

/// Whether this backend's multiply-adds (in the factored, oscillator and
/// resonator kernels) round once: where the target has AVX and FMA.
pub const FUSED: bool = kernels::resonator::FUSED;

/// See [`crate::resonator::sum_depth`] (the kernel bodies' grouping).
pub fn resonator_sum_depth(count: usize) -> usize {
    kernels::resonator::sum_depth(count)
}

super::with_entry_points!(portable_entry_points);
