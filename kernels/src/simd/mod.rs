//! Backend selection: the **one** place that decides which implementation the
//! public kernels call.
//!
//! - [`scalar`]: plain `f32`/`u64` code, the reference. Chosen with the
//!   `scalar` feature.
//! - [`portable`]: 8-lane SIMD through `wide` (AVX2, AVX, SSE2, NEON on
//!   aarch64, or `wide`'s array fallback), bit-identical to [`scalar`].
//!   Chosen otherwise.
//!
//! Both modules are always compiled, so tests and benches can compare them in
//! one build (they are reachable as `beatsim_kernels::backends`, hidden from
//! the docs). Their functions take the same slices as the public API and
//! assume lengths were already checked (they work on the common length).

pub mod portable;
pub mod scalar;

#[cfg(feature = "scalar")]
pub(crate) use scalar as active;

#[cfg(not(feature = "scalar"))]
pub(crate) use portable as active;

/// Name of the backend the public kernels use: `"scalar"` with the `scalar`
/// feature, otherwise `"wide-"` followed by the instruction set `wide`
/// compiles to for this target (`avx2`, `avx`, `sse2`, `neon`, `simd128`, or
/// `fallback` for plain arrays, e.g. on the Cortex-M4F).
///
/// # Examples
/// ```
/// let b = beatsim_kernels::backend();
/// assert!(b == "scalar" || b.starts_with("wide-"));
/// ```
pub fn backend() -> &'static str {
    if cfg!(feature = "scalar") {
        "scalar"
    } else {
        portable_flavour()
    }
}

/// The instruction set `wide`'s 8-lane types use on this target.
pub(crate) fn portable_flavour() -> &'static str {
    if cfg!(target_feature = "avx2") {
        "wide-avx2"
    } else if cfg!(target_feature = "avx") {
        "wide-avx"
    } else if cfg!(target_feature = "sse2") {
        "wide-sse2"
    } else if cfg!(all(target_feature = "neon", target_arch = "aarch64")) {
        "wide-neon"
    } else if cfg!(target_feature = "simd128") {
        "wide-simd128"
    } else {
        "wide-fallback"
    }
}
