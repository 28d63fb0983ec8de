//! AVX2 + FMA backend (x86-64), chosen at run time.
//!
//! The kernel bodies of `simd/body/` compiled on the 8-lane types of
//! `avx2/lanes.rs` (one AVX2 register each) inside entry points built with
//! `#[target_feature(enable = "avx2,fma")]`, so the crate gets AVX2 and FMA
//! without being compiled for them (`wide`, which picks its representation
//! by compile-time target features, gives SSE2 on the x86-64 baseline).
//!
//! Each entry point checks [`supported`] (a cached load after the first
//! call) and panics without AVX2 and FMA; the dispatch in `simd::active`
//! only calls them where [`supported`] holds. The tone, trigonometry,
//! spreading and noise kernels are bit-identical to [`super::scalar`]; the
//! factored, oscillator and resonator kernels use FMA.

mod kernels;

/// The name [`crate::backend`] reports for this backend.
pub const NAME: &str = "x86-avx2-fma";

/// Whether this CPU (and operating system) runs the AVX2 + FMA backend.
///
/// # Examples
/// ```
/// let _ = beatsim_kernels::backends::avx2::supported();
/// ```
pub fn supported() -> bool {
    super::cpu::has_avx2_fma()
}

super::with_entry_points!(avx2_entry_points);

/// This backend's multiply-adds (in the factored, oscillator and resonator
/// kernels) round once.
pub const FUSED: bool = kernels::resonator::FUSED;

/// See [`crate::resonator::sum_depth`] (the kernel bodies' grouping).
pub fn resonator_sum_depth(count: usize) -> usize {
    kernels::resonator::sum_depth(count)
}
