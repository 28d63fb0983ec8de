//! Checked conversions of C pointer + length pairs into slices and of C
//! out-pointers into writes: null pointers and zero lengths become errors,
//! never undefined behaviour.

use num_complex::Complex32;

use crate::status::{BEATSIM_ERR_BUFFER_SIZE, BEATSIM_ERR_ZERO_SIZE, FfiError};

/// `len` elements at `ptr` as a shared slice.
///
/// # Safety
/// A non-null `ptr` must point to `len` initialised, aligned `T` that are
/// not written during the returned borrow.
pub(crate) unsafe fn slice<'a, T>(
    name: &str,
    ptr: *const T,
    len: usize,
) -> Result<&'a [T], FfiError> {
    if ptr.is_null() {
        return Err(FfiError::null(name));
    }
    if len == 0 {
        return Err(zero(name));
    }
    // SAFETY: non-null, and the caller's contract for the length.
    Ok(unsafe { core::slice::from_raw_parts(ptr, len) })
}

/// `len` elements at `ptr` as a mutable slice.
///
/// # Safety
/// A non-null `ptr` must point to `len` initialised, aligned `T` that
/// nothing else accesses during the returned borrow.
pub(crate) unsafe fn slice_mut<'a, T>(
    name: &str,
    ptr: *mut T,
    len: usize,
) -> Result<&'a mut [T], FfiError> {
    if ptr.is_null() {
        return Err(FfiError::null(name));
    }
    if len == 0 {
        return Err(zero(name));
    }
    // SAFETY: non-null, and the caller's contract for the length.
    Ok(unsafe { core::slice::from_raw_parts_mut(ptr, len) })
}

/// `len` complex samples stored as `2·len` interleaved floats (re, im) at
/// `ptr`: `Complex32` is `#[repr(C)] { re: f32, im: f32 }`, so the layouts
/// agree.
///
/// # Safety
/// As [`slice_mut`] for `2·len` floats.
pub(crate) unsafe fn complex_mut<'a>(
    name: &str,
    ptr: *mut f32,
    len: usize,
) -> Result<&'a mut [Complex32], FfiError> {
    if len.checked_mul(2).is_none() {
        return Err(FfiError::new(
            BEATSIM_ERR_BUFFER_SIZE,
            format!("{name}: {len} complex samples overflow the address space"),
        ));
    }
    // SAFETY: the caller's contract; same size and alignment as 2 floats.
    unsafe { slice_mut(name, ptr.cast::<Complex32>(), len) }
}

/// The referent of a non-null pointer.
///
/// # Safety
/// A non-null `ptr` must point to an initialised, aligned `T`.
pub(crate) unsafe fn get<'a, T>(name: &str, ptr: *const T) -> Result<&'a T, FfiError> {
    // SAFETY: the caller's contract.
    unsafe { ptr.as_ref() }.ok_or_else(|| FfiError::null(name))
}

/// Fails unless `ptr` is non-null (an out-pointer checked before any work).
pub(crate) fn non_null<T>(name: &str, ptr: *mut T) -> Result<(), FfiError> {
    if ptr.is_null() {
        Err(FfiError::null(name))
    } else {
        Ok(())
    }
}

/// Writes `value` through an out-pointer checked by [`non_null`].
///
/// # Safety
/// `ptr` must be valid for a write of an aligned `T`.
pub(crate) unsafe fn put<T>(ptr: *mut T, value: T) {
    // SAFETY: the caller's contract.
    unsafe { ptr.write(value) }
}

fn zero(name: &str) -> FfiError {
    FfiError::new(
        BEATSIM_ERR_ZERO_SIZE,
        format!("{name} has a length of zero"),
    )
}
