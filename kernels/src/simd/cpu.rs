//! Run-time detection of the x86-64 extensions the AVX2 backend needs, by
//! `CPUID` and `XGETBV` (no `std`: the kernels are `no_std`).

use core::sync::atomic::{AtomicU8, Ordering};

/// [`has_avx2_fma`]'s answer: 0 not yet known, 1 no, 2 yes.
static AVX2_FMA: AtomicU8 = AtomicU8::new(0);

/// Whether the CPU has AVX2 and FMA and the operating system saves the
/// 256-bit registers across context switches. Detected on the first call,
/// then cached.
#[inline]
pub(crate) fn has_avx2_fma() -> bool {
    match AVX2_FMA.load(Ordering::Relaxed) {
        0 => {
            let yes = detect_avx2_fma();
            AVX2_FMA.store(if yes { 2 } else { 1 }, Ordering::Relaxed);
            yes
        }
        known => known == 2,
    }
}

/// `CPUID` leaf 1, `ECX`: FMA.
const FMA: u32 = 1 << 12;
/// `CPUID` leaf 1, `ECX`: the OS enabled `XGETBV` and `XSAVE`.
const OSXSAVE: u32 = 1 << 27;
/// `CPUID` leaf 1, `ECX`: AVX.
const AVX: u32 = 1 << 28;
/// `CPUID` leaf 7 sub-leaf 0, `EBX`: AVX2.
const AVX2: u32 = 1 << 5;
/// `XCR0`: SSE (`XMM`) and AVX (`YMM` upper halves) state saved by the OS.
const XCR0_XMM_YMM: u64 = 0b110;

/// The detection itself (see [`has_avx2_fma`]).
#[allow(unused_unsafe)] // `__cpuid` is `unsafe` before Rust 1.89's stdarch
fn detect_avx2_fma() -> bool {
    use core::arch::x86_64::{__cpuid, __cpuid_count};
    // SAFETY: every x86-64 CPU has CPUID.
    let max_leaf = unsafe { __cpuid(0) }.eax;
    if max_leaf < 7 {
        return false;
    }
    // SAFETY: as above; leaf 1 exists (max_leaf ≥ 7).
    let ecx = unsafe { __cpuid(1) }.ecx;
    if ecx & (FMA | OSXSAVE | AVX) != FMA | OSXSAVE | AVX {
        return false;
    }
    // SAFETY: OSXSAVE is set, so XGETBV exists and is enabled.
    if unsafe { xcr0() } & XCR0_XMM_YMM != XCR0_XMM_YMM {
        return false;
    }
    // SAFETY: leaf 7 exists (max_leaf ≥ 7).
    let ebx = unsafe { __cpuid_count(7, 0) }.ebx;
    ebx & AVX2 != 0
}

/// The extended control register `XCR0`.
///
/// # Safety
/// The CPU must have `XGETBV` enabled (`CPUID` leaf 1 `ECX` bit 27).
#[target_feature(enable = "xsave")]
unsafe fn xcr0() -> u64 {
    // SAFETY: guaranteed by the caller.
    unsafe { core::arch::x86_64::_xgetbv(0) }
}
