//! CFAR detection on caller arrays: the kernels' [`Cfar1d`] and
//! [`Cfar2d`] configured from plain C structs, with the scratch lengths as
//! functions so C can size its buffers.
//!
//! Maps are row-major, `map[i0·n1 + i1]` (axis 1 contiguous); a 1-D
//! profile is axis 1 of a one-row map. Inputs are powers `|x|²`
//! (`BEATSIM_CFAR_SQUARE_LAW`) or envelopes `|x|` (`BEATSIM_CFAR_LINEAR`),
//! finite and ≥ 0; every level reported is a power.

use beatsim_kernels::cfar::{
    AxisWindow, Cfar1d, Cfar2d, CfarKind, Detection, Detections, EdgePolicy, InputLaw, MapShape,
};

use crate::ptr::{non_null, put, slice, slice_mut};
use crate::status::{
    BEATSIM_ERR_INVALID_VALUE, BEATSIM_ERR_TOO_LARGE, BEATSIM_OK, FfiError, guard,
};

/// Cell averaging: the mean of the training cells.
pub const BEATSIM_CFAR_CA: i32 = 0;
/// Greatest-of: the greater of the two half means (leading/lagging).
pub const BEATSIM_CFAR_GO: i32 = 1;
/// Smallest-of: the smaller of the two half means.
pub const BEATSIM_CFAR_SO: i32 = 2;
/// Order statistic: the `rank`-th smallest training cell.
pub const BEATSIM_CFAR_OS: i32 = 3;

/// Edge policy: indices wrap (e.g. the Doppler axis after an FFT).
pub const BEATSIM_EDGE_CYCLIC: i32 = 0;
/// Edge policy: the window is clipped to the map, the threshold factor
/// solved for the training cells that remain (the design false-alarm
/// probability holds at every cell).
pub const BEATSIM_EDGE_TRUNCATED: i32 = 1;
/// Edge policy: cells whose window does not fit are not tested.
pub const BEATSIM_EDGE_SKIP: i32 = 2;

/// Input law: cells hold powers `|x|²`.
pub const BEATSIM_CFAR_SQUARE_LAW: i32 = 0;
/// Input law: cells hold envelopes `|x|` (squared internally).
pub const BEATSIM_CFAR_LINEAR: i32 = 1;

/// Most detection records one `beatsim_cfar*_detect` call stores (it still
/// counts every detection); `beatsim_cfar*_detect_mask` has no limit.
pub const BEATSIM_CFAR_LIST_CAPACITY: usize = 256;

/// The window along one axis, in cells.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BeatsimCfarWindow {
    /// Guard cells on each side of the cell under test.
    pub guard: u32,
    /// Training cells on each side, beyond the guard cells.
    pub train: u32,
    /// One of the `BEATSIM_EDGE_*` policies.
    pub edge: i32,
}

/// A 1-D CFAR detector (a range profile, a Doppler spectrum).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeatsimCfar1d {
    /// One of `BEATSIM_CFAR_CA`, `_GO`, `_SO`, `_OS`.
    pub kind: i32,
    /// For `BEATSIM_CFAR_OS`: 1-based rank in the full window (1 to
    /// 2·train; typically 3/4 of it); ignored otherwise.
    pub rank: u32,
    /// The window.
    pub window: BeatsimCfarWindow,
    /// Design false-alarm probability, in (0, 1).
    pub false_alarm_probability: f64,
    /// `BEATSIM_CFAR_SQUARE_LAW` or `BEATSIM_CFAR_LINEAR`.
    pub input_law: i32,
    /// Independent looks summed in every cell (≥ 1; e.g. channels
    /// integrated non-coherently): the factor is solved for that law.
    pub looks: u32,
    /// Keep only detections that are the input's maximum over ±`peak_half`
    /// cells; 0 keeps all.
    pub peak_half: u32,
}

/// A 2-D CFAR detector on a row-major map of `n0` rows of `n1` cells.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeatsimCfar2d {
    /// One of `BEATSIM_CFAR_CA`, `_GO`, `_SO`, `_OS`.
    pub kind: i32,
    /// For `BEATSIM_CFAR_OS`: 1-based rank among the N training cells,
    /// `N = (2(g0+t0)+1)(2(g1+t1)+1) − (2g0+1)(2g1+1)`; ignored otherwise.
    pub rank: u32,
    /// `windows[a]` along axis `a` (0: rows, 1: cells within a row).
    pub windows: [BeatsimCfarWindow; 2],
    /// Design false-alarm probability, in (0, 1).
    pub false_alarm_probability: f64,
    /// `BEATSIM_CFAR_SQUARE_LAW` or `BEATSIM_CFAR_LINEAR`.
    pub input_law: i32,
    /// Independent looks summed in every cell (≥ 1).
    pub looks: u32,
    /// Axis (0 or 1) along which GO and SO split the window into halves.
    pub split_axis: u32,
    /// Peak grouping half-widths per axis; `{0, 0}` keeps all detections.
    pub peak_half: [u32; 2],
}

/// One detected cell. 1-D detections have `i0 = 0` and the profile index in
/// `i1`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeatsimDetection {
    /// Row (axis 0).
    pub i0: usize,
    /// Cell within the row (axis 1).
    pub i1: usize,
    /// Power of the cell under test.
    pub cut_power: f32,
    /// Noise power estimate (unbiased in homogeneous noise).
    pub noise_power: f32,
    /// Threshold the cell exceeded.
    pub threshold_power: f32,
    /// `10·log10(cut_power / noise_power)`, dB ((signal + noise)/noise).
    pub snr_db: f32,
}

fn bad(name: &str, value: i32) -> FfiError {
    FfiError::new(
        BEATSIM_ERR_INVALID_VALUE,
        format!("{name} = {value} is not a valid value"),
    )
}

fn kind_of(kind: i32, rank: u32) -> Result<CfarKind, FfiError> {
    Ok(match kind {
        BEATSIM_CFAR_CA => CfarKind::CellAveraging,
        BEATSIM_CFAR_GO => CfarKind::GreatestOf,
        BEATSIM_CFAR_SO => CfarKind::SmallestOf,
        BEATSIM_CFAR_OS => CfarKind::OrderStatistic {
            rank: rank as usize,
        },
        other => return Err(bad("kind", other)),
    })
}

fn window_of(w: BeatsimCfarWindow) -> Result<AxisWindow, FfiError> {
    let edge = match w.edge {
        BEATSIM_EDGE_CYCLIC => EdgePolicy::Cyclic,
        BEATSIM_EDGE_TRUNCATED => EdgePolicy::Truncated,
        BEATSIM_EDGE_SKIP => EdgePolicy::Skip,
        other => return Err(bad("edge", other)),
    };
    Ok(AxisWindow::new(w.guard as usize, w.train as usize, edge))
}

fn law_of(law: i32) -> Result<InputLaw, FfiError> {
    match law {
        BEATSIM_CFAR_SQUARE_LAW => Ok(InputLaw::SquareLaw),
        BEATSIM_CFAR_LINEAR => Ok(InputLaw::Linear),
        other => Err(bad("input_law", other)),
    }
}

impl BeatsimCfar1d {
    fn detector(&self) -> Result<Cfar1d<'static>, FfiError> {
        let cfar = Cfar1d::new(
            kind_of(self.kind, self.rank)?,
            window_of(self.window)?,
            self.false_alarm_probability,
        )?;
        Ok(cfar
            .with_input_law(law_of(self.input_law)?)
            .with_looks(self.looks as usize)?
            .with_peak_grouping(self.peak_half as usize))
    }
}

impl BeatsimCfar2d {
    fn detector(&self) -> Result<Cfar2d<'static>, FfiError> {
        let windows = [window_of(self.windows[0])?, window_of(self.windows[1])?];
        let cfar = Cfar2d::new(
            kind_of(self.kind, self.rank)?,
            windows,
            self.false_alarm_probability,
        )?;
        Ok(cfar
            .with_input_law(law_of(self.input_law)?)
            .with_looks(self.looks as usize)?
            .with_split_axis(self.split_axis as usize)?
            .with_peak_grouping(self.peak_half.map(|h| h as usize)))
    }
}

fn shape(n0: usize, n1: usize) -> Result<(MapShape, usize), FfiError> {
    let shape = MapShape::new(n0, n1);
    let cells = shape.cells().ok_or_else(|| {
        FfiError::new(
            BEATSIM_ERR_TOO_LARGE,
            format!("a map of {n0} × {n1} cells overflows"),
        )
    })?;
    Ok((shape, cells))
}

/// Copies up to `capacity` records into `out`; returns (written, total).
///
/// # Safety
/// A non-null `out` must be valid for writing `capacity` records.
unsafe fn copy_detections<const D: usize>(
    found: &[Detection<D>],
    dropped: usize,
    out: *mut BeatsimDetection,
    capacity: usize,
) -> Result<(usize, usize), FfiError> {
    let written = found.len().min(capacity);
    if written > 0 {
        // SAFETY: the caller's contract.
        let out = unsafe { slice_mut("out", out, written) }?;
        for (slot, d) in out.iter_mut().zip(found) {
            let (i0, i1) = if D == 2 {
                (d.cell[0], d.cell[D - 1])
            } else {
                (0, d.cell[0])
            };
            *slot = BeatsimDetection {
                i0,
                i1,
                cut_power: d.cut_power,
                noise_power: d.noise_power,
                threshold_power: d.threshold_power,
                snr_db: d.snr_db,
            };
        }
    }
    Ok((written, found.len() + dropped))
}

/// Writes the length of the `double` scratch array that the 1-D functions
/// need for a profile of `len` cells into `*out` (it includes the edge
/// table of `beatsim_cfar1d_edge_table_len`).
///
/// Returns `BEATSIM_OK`; `BEATSIM_ERR_NULL_POINTER`;
/// `BEATSIM_ERR_INVALID_VALUE`, `BEATSIM_ERR_NOT_FINITE` or
/// `BEATSIM_ERR_INCONSISTENT` for an invalid detector (unknown kind, edge
/// or law; probability outside (0, 1); no training cells; OS rank out of
/// 1..=N; zero looks).
///
/// # Safety
/// A non-null `cfar` must point to an initialised `BeatsimCfar1d`; a
/// non-null `out` must be valid for writing one `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_cfar1d_scratch_len(
    cfar: *const BeatsimCfar1d,
    len: usize,
    out: *mut usize,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: the caller's contract.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, cfar.scratch_len(len)) };
        Ok(BEATSIM_OK)
    })
}

/// Writes the number of threshold factors of the clipped window shapes of
/// a truncated window into `*out` (0 for other edge policies): the part of
/// the scratch array that holds them.
///
/// Returns as `beatsim_cfar1d_scratch_len`.
///
/// # Safety
/// As `beatsim_cfar1d_scratch_len`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_cfar1d_edge_table_len(
    cfar: *const BeatsimCfar1d,
    out: *mut usize,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: the caller's contract.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, cfar.edge_table_len()) };
        Ok(BEATSIM_OK)
    })
}

/// Runs a 1-D CFAR over `len` cells of `profile`, storing the first
/// `min(capacity, BEATSIM_CFAR_LIST_CAPACITY)` detections in index order in
/// `out` (`NULL` allowed when `capacity` is 0). Writes the number stored
/// into `*written` and the number found into `*total` (both may be `NULL`).
/// `scratch` holds at least `beatsim_cfar1d_scratch_len` doubles.
///
/// Returns `BEATSIM_OK`; `BEATSIM_ERR_NULL_POINTER`;
/// `BEATSIM_ERR_ZERO_SIZE`; `BEATSIM_ERR_BUFFER_SIZE` for a short
/// scratch; `BEATSIM_ERR_INVALID_VALUE` for a NaN, infinite or negative
/// cell (the message gives its index) or an invalid detector;
/// `BEATSIM_ERR_INCONSISTENT` for a window longer than the profile.
///
/// # Safety
/// Non-null pointers must be valid: `cfar` for one `BeatsimCfar1d`,
/// `profile` for reading `len` floats, `scratch` for writing `scratch_len`
/// doubles, `out` for writing `capacity` records, `written`/`total` for one
/// `size_t` each.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn beatsim_cfar1d_detect(
    cfar: *const BeatsimCfar1d,
    profile: *const f32,
    len: usize,
    scratch: *mut f64,
    scratch_len: usize,
    out: *mut BeatsimDetection,
    capacity: usize,
    written: *mut usize,
    total: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract for every pointer.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        let profile = unsafe { slice("profile", profile, len) }?;
        let scratch = unsafe { slice_mut("scratch", scratch, scratch_len) }?;
        if capacity > 0 {
            non_null("out", out)?;
        }
        let mut found = Box::new(Detections::<1, BEATSIM_CFAR_LIST_CAPACITY>::new());
        cfar.detect(profile, scratch, &mut found)?;
        // SAFETY: the caller's contract.
        let (w, t) = unsafe { copy_detections(found.as_slice(), found.dropped(), out, capacity) }?;
        write_counts(written, w, total, t);
        Ok(BEATSIM_OK)
    })
}

fn write_counts(written: *mut usize, w: usize, total: *mut usize, t: usize) {
    for (ptr, value) in [(written, w), (total, t)] {
        if !ptr.is_null() {
            // SAFETY: non-null; the exported functions' contract.
            unsafe { put(ptr, value) };
        }
    }
}

/// Writes 1 into `mask[i]` for every detected cell of the `len`-cell
/// `profile` and 0 elsewhere (`mask` holds `len` bytes), and the number of
/// detections into `*count` (may be `NULL`). Errors as
/// `beatsim_cfar1d_detect`; on error `mask` holds zeros.
///
/// # Safety
/// As `beatsim_cfar1d_detect`, with `mask` valid for writing `len` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_cfar1d_detect_mask(
    cfar: *const BeatsimCfar1d,
    profile: *const f32,
    len: usize,
    scratch: *mut f64,
    scratch_len: usize,
    mask: *mut u8,
    count: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract for every pointer.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        let profile = unsafe { slice("profile", profile, len) }?;
        let scratch = unsafe { slice_mut("scratch", scratch, scratch_len) }?;
        let mask = unsafe { bool_mask(mask, len) }?;
        let n = cfar.detect_mask(profile, scratch, mask)?;
        write_counts(count, n, core::ptr::null_mut(), 0);
        Ok(BEATSIM_OK)
    })
}

/// `len` bytes at `mask`, zeroed, as `bool`s (0 is `false`).
///
/// # Safety
/// A non-null `mask` must be valid for writing `len` bytes.
unsafe fn bool_mask<'a>(mask: *mut u8, len: usize) -> Result<&'a mut [bool], FfiError> {
    // SAFETY: the caller's contract.
    let bytes = unsafe { slice_mut("mask", mask, len) }?;
    bytes.fill(0);
    // SAFETY: every byte is 0, a valid `bool`, and `bool` has the size and
    // alignment of `u8`.
    Ok(unsafe { core::slice::from_raw_parts_mut(bytes.as_mut_ptr().cast::<bool>(), len) })
}

/// Writes the threshold power of every tested cell of the `len`-cell
/// `profile` into `threshold` (`len` floats; NaN where `BEATSIM_EDGE_SKIP`
/// does not test) and the number of tested cells into `*tested` (may be
/// `NULL`). A cell is a detection (before peak grouping) where its power
/// exceeds this value. Errors as `beatsim_cfar1d_detect`.
///
/// # Safety
/// As `beatsim_cfar1d_detect`, with `threshold` valid for writing `len`
/// floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_cfar1d_threshold(
    cfar: *const BeatsimCfar1d,
    profile: *const f32,
    len: usize,
    scratch: *mut f64,
    scratch_len: usize,
    threshold: *mut f32,
    tested: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract for every pointer.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        let profile = unsafe { slice("profile", profile, len) }?;
        let scratch = unsafe { slice_mut("scratch", scratch, scratch_len) }?;
        let threshold = unsafe { slice_mut("threshold", threshold, len) }?;
        let n = cfar.threshold_map(profile, scratch, threshold)?;
        write_counts(tested, n, core::ptr::null_mut(), 0);
        Ok(BEATSIM_OK)
    })
}

/// Writes the length of the `double` scratch array the 2-D functions need
/// for a map of `n0 × n1` cells into `*out` (edge tables included).
///
/// Returns as `beatsim_cfar1d_scratch_len`, and `BEATSIM_ERR_TOO_LARGE`
/// when `n0·n1` overflows.
///
/// # Safety
/// A non-null `cfar` must point to an initialised `BeatsimCfar2d`; a
/// non-null `out` must be valid for writing one `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_cfar2d_scratch_len(
    cfar: *const BeatsimCfar2d,
    n0: usize,
    n1: usize,
    out: *mut usize,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: the caller's contract.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        let (shape, _) = shape(n0, n1)?;
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, cfar.scratch_len(shape)) };
        Ok(BEATSIM_OK)
    })
}

/// Writes the number of edge-table entries of the 2-D detector into `*out`:
/// `4·s0·s1` with `s = 2(guard + train) + 1` on truncated axes and 1 on
/// the others, 0 without truncated axes.
///
/// # Safety
/// As `beatsim_cfar2d_scratch_len`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn beatsim_cfar2d_edge_table_len(
    cfar: *const BeatsimCfar2d,
    out: *mut usize,
) -> i32 {
    guard(|| {
        non_null("out", out)?;
        // SAFETY: the caller's contract.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        // SAFETY: checked non-null; the caller's contract.
        unsafe { put(out, cfar.edge_table_len()) };
        Ok(BEATSIM_OK)
    })
}

/// Runs a 2-D CFAR over the row-major `n0 × n1` map (`map[i0·n1 + i1]`),
/// storing the first `min(capacity, BEATSIM_CFAR_LIST_CAPACITY)`
/// detections in raster order in `out`; `*written` and `*total` (may be
/// `NULL`) as `beatsim_cfar1d_detect`, whose errors apply, plus
/// `BEATSIM_ERR_TOO_LARGE` when `n0·n1` overflows.
///
/// # Safety
/// As `beatsim_cfar1d_detect` with `map` valid for reading `n0·n1` floats.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn beatsim_cfar2d_detect(
    cfar: *const BeatsimCfar2d,
    map: *const f32,
    n0: usize,
    n1: usize,
    scratch: *mut f64,
    scratch_len: usize,
    out: *mut BeatsimDetection,
    capacity: usize,
    written: *mut usize,
    total: *mut usize,
) -> i32 {
    guard(|| {
        let (map_shape, cells) = shape(n0, n1)?;
        // SAFETY: the caller's contract for every pointer.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        let map = unsafe { slice("map", map, cells) }?;
        let scratch = unsafe { slice_mut("scratch", scratch, scratch_len) }?;
        if capacity > 0 {
            non_null("out", out)?;
        }
        let mut found = Box::new(Detections::<2, BEATSIM_CFAR_LIST_CAPACITY>::new());
        cfar.detect(map, map_shape, scratch, &mut found)?;
        // SAFETY: the caller's contract.
        let (w, t) = unsafe { copy_detections(found.as_slice(), found.dropped(), out, capacity) }?;
        write_counts(written, w, total, t);
        Ok(BEATSIM_OK)
    })
}

/// Writes 1 into `mask[i0·n1 + i1]` for every detected cell of the map and
/// 0 elsewhere (`n0·n1` bytes), and the number of detections into `*count`
/// (may be `NULL`). Errors as `beatsim_cfar2d_detect`.
///
/// # Safety
/// As `beatsim_cfar2d_detect`, with `mask` valid for writing `n0·n1` bytes.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn beatsim_cfar2d_detect_mask(
    cfar: *const BeatsimCfar2d,
    map: *const f32,
    n0: usize,
    n1: usize,
    scratch: *mut f64,
    scratch_len: usize,
    mask: *mut u8,
    count: *mut usize,
) -> i32 {
    guard(|| {
        let (map_shape, cells) = shape(n0, n1)?;
        // SAFETY: the caller's contract for every pointer.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        let map = unsafe { slice("map", map, cells) }?;
        let scratch = unsafe { slice_mut("scratch", scratch, scratch_len) }?;
        let mask = unsafe { bool_mask(mask, cells) }?;
        let n = cfar.detect_mask(map, map_shape, scratch, mask)?;
        write_counts(count, n, core::ptr::null_mut(), 0);
        Ok(BEATSIM_OK)
    })
}

/// Writes the threshold power of every tested cell of the map into
/// `threshold` (`n0·n1` floats, NaN where not tested) and the number of
/// tested cells into `*tested` (may be `NULL`). Errors as
/// `beatsim_cfar2d_detect`.
///
/// # Safety
/// As `beatsim_cfar2d_detect`, with `threshold` valid for writing `n0·n1`
/// floats.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn beatsim_cfar2d_threshold(
    cfar: *const BeatsimCfar2d,
    map: *const f32,
    n0: usize,
    n1: usize,
    scratch: *mut f64,
    scratch_len: usize,
    threshold: *mut f32,
    tested: *mut usize,
) -> i32 {
    guard(|| {
        let (map_shape, cells) = shape(n0, n1)?;
        // SAFETY: the caller's contract for every pointer.
        let cfar = unsafe { crate::ptr::get("cfar", cfar) }?.detector()?;
        let map = unsafe { slice("map", map, cells) }?;
        let scratch = unsafe { slice_mut("scratch", scratch, scratch_len) }?;
        let threshold = unsafe { slice_mut("threshold", threshold, cells) }?;
        let n = cfar.threshold_map(map, map_shape, scratch, threshold)?;
        write_counts(tested, n, core::ptr::null_mut(), 0);
        Ok(BEATSIM_OK)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::status::{BEATSIM_ERR_BUFFER_SIZE, BEATSIM_ERR_NULL_POINTER};

    fn ca1d() -> BeatsimCfar1d {
        BeatsimCfar1d {
            kind: BEATSIM_CFAR_CA,
            window: BeatsimCfarWindow {
                guard: 1,
                train: 8,
                edge: BEATSIM_EDGE_TRUNCATED,
            },
            false_alarm_probability: 1e-3,
            looks: 1,
            ..Default::default()
        }
    }

    #[test]
    fn one_dimensional_detection_equals_the_kernel() {
        let spec = ca1d();
        let mut profile = [1.0_f32; 64];
        profile[20] = 1000.0;
        profile[41] = 500.0;
        let mut len = 0;
        // SAFETY: valid pointers throughout.
        unsafe {
            assert_eq!(beatsim_cfar1d_scratch_len(&spec, 64, &mut len), BEATSIM_OK);
            let kernel = spec.detector().unwrap();
            assert_eq!(len, kernel.scratch_len(64));
            let mut table = 0;
            assert_eq!(beatsim_cfar1d_edge_table_len(&spec, &mut table), BEATSIM_OK);
            assert_eq!(table, kernel.edge_table_len());
            let mut scratch = vec![0.0; len];
            let mut out = [BeatsimDetection::default(); 4];
            let (mut w, mut t) = (0, 0);
            let code = beatsim_cfar1d_detect(
                &spec,
                profile.as_ptr(),
                64,
                scratch.as_mut_ptr(),
                len,
                out.as_mut_ptr(),
                1,
                &mut w,
                &mut t,
            );
            assert_eq!((code, w, t), (BEATSIM_OK, 1, 2));
            assert_eq!((out[0].i0, out[0].i1, out[0].cut_power), (0, 20, 1000.0));
            let mut mask = [7_u8; 64];
            let mut n = 0;
            let code = beatsim_cfar1d_detect_mask(
                &spec,
                profile.as_ptr(),
                64,
                scratch.as_mut_ptr(),
                len,
                mask.as_mut_ptr(),
                &mut n,
            );
            assert_eq!((code, n), (BEATSIM_OK, 2));
            assert!(
                mask.iter()
                    .enumerate()
                    .all(|(i, &m)| m == u8::from(i == 20 || i == 41))
            );
            let mut thr = [0.0_f32; 64];
            let code = beatsim_cfar1d_threshold(
                &spec,
                profile.as_ptr(),
                64,
                scratch.as_mut_ptr(),
                len,
                thr.as_mut_ptr(),
                &mut n,
            );
            assert_eq!((code, n), (BEATSIM_OK, 64));
            assert!(thr[20] < 1000.0 && thr[41] < 500.0 && thr[30] > 1.0);
            let code = beatsim_cfar1d_detect(
                &spec,
                profile.as_ptr(),
                64,
                scratch.as_mut_ptr(),
                len - 1,
                out.as_mut_ptr(),
                4,
                &mut w,
                &mut t,
            );
            assert_eq!(code, BEATSIM_ERR_BUFFER_SIZE);
            profile[3] = f32::NAN;
            let code = beatsim_cfar1d_detect(
                &spec,
                profile.as_ptr(),
                64,
                scratch.as_mut_ptr(),
                len,
                out.as_mut_ptr(),
                4,
                &mut w,
                &mut t,
            );
            assert_eq!(code, BEATSIM_ERR_INVALID_VALUE);
            let code = beatsim_cfar1d_detect(
                &spec,
                core::ptr::null(),
                64,
                scratch.as_mut_ptr(),
                len,
                out.as_mut_ptr(),
                4,
                &mut w,
                &mut t,
            );
            assert_eq!(code, BEATSIM_ERR_NULL_POINTER);
        }
    }

    #[test]
    fn two_dimensional_detection_finds_the_targets() {
        let w = BeatsimCfarWindow {
            guard: 1,
            train: 3,
            edge: BEATSIM_EDGE_CYCLIC,
        };
        let spec = BeatsimCfar2d {
            kind: BEATSIM_CFAR_OS,
            rank: 54,
            windows: [w, w],
            false_alarm_probability: 1e-3,
            looks: 1,
            split_axis: 1,
            ..Default::default()
        };
        let (n0, n1) = (16, 24);
        let mut map = vec![1.0_f32; n0 * n1];
        map[3 * n1 + 4] = 80.0;
        map[11 * n1 + 20] = 90.0;
        let mut len = 0;
        // SAFETY: valid pointers throughout.
        unsafe {
            assert_eq!(
                beatsim_cfar2d_scratch_len(&spec, n0, n1, &mut len),
                BEATSIM_OK
            );
            let mut scratch = vec![0.0; len];
            let mut out = [BeatsimDetection::default(); 4];
            let (mut wr, mut t) = (0, 0);
            let code = beatsim_cfar2d_detect(
                &spec,
                map.as_ptr(),
                n0,
                n1,
                scratch.as_mut_ptr(),
                len,
                out.as_mut_ptr(),
                4,
                &mut wr,
                &mut t,
            );
            assert_eq!((code, wr, t), (BEATSIM_OK, 2, 2));
            assert_eq!(
                [(out[0].i0, out[0].i1), (out[1].i0, out[1].i1)],
                [(3, 4), (11, 20)]
            );
            let code = beatsim_cfar2d_scratch_len(&spec, usize::MAX, 2, &mut len);
            assert_eq!(code, BEATSIM_ERR_TOO_LARGE);
        }
    }
}
