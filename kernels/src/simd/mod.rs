//! Backend selection: the **one** place that decides which implementation the
//! public kernels call.
//!
//! - [`scalar`]: plain `f32`/`u32`/`u64` code, the reference. Chosen with the
//!   `scalar` feature.
//! - [`portable`]: 8-lane SIMD through `wide` (AVX2, AVX, SSE2, NEON on
//!   aarch64, WebAssembly `simd128`), bit-identical to [`scalar`]. Chosen
//!   otherwise.
//!
//! On a target where `wide` has no vector registers (e.g. the Cortex-M4F,
//! `thumbv7em-none-eabihf`) its 8-lane types are plain arrays, which an
//! in-order core with 32 single-precision registers runs no faster than the
//! scalar code, and which nothing would test. There `portable` **is**
//! `scalar` (a re-export): the MCU runs exactly the code that CI tests with
//! the `scalar` feature, and the SIMD modules are not compiled at all.
//!
//! Both modules are otherwise always compiled, so tests and benches can
//! compare them in one build (they are reachable as
//! `beatsim_kernels::backends`, hidden from the docs). Their functions take
//! the same slices as the public API and assume lengths were already checked
//! (they work on the common length).

#[cfg(any(
    target_feature = "sse2",
    all(target_feature = "neon", target_arch = "aarch64"),
    target_feature = "simd128"
))]
pub mod portable;
/// `wide` has no vector registers on this target: see the module docs.
#[cfg(not(any(
    target_feature = "sse2",
    all(target_feature = "neon", target_arch = "aarch64"),
    target_feature = "simd128"
)))]
pub use scalar as portable;
pub mod scalar;

#[cfg(feature = "scalar")]
pub(crate) use scalar as active;

#[cfg(not(feature = "scalar"))]
pub(crate) use portable as active;

/// Name of the backend the public kernels use: `"scalar"` with the `scalar`
/// feature or on a target without SIMD (see the module docs), otherwise
/// `"wide-"` followed by the instruction set `wide` compiles to for this
/// target (`avx2`, `avx`, `sse2`, `neon` or `simd128`).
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
        // `portable` is the scalar backend here.
        "scalar"
    }
}
