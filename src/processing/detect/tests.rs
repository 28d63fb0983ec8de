//! The interpolation's bias for the map windows (measured on noiseless
//! tones, the figures quoted in the module docs), cyclic Doppler and
//! non-cyclic range neighbours, the fallbacks and the typed errors.
extern crate std;
use std::vec;
use std::vec::Vec;

use super::*;
use crate::processing::{Symmetry, Window};

/// Power of the `len`-point DFT of a windowed tone at `bin + offset` in
/// bins `bin − 1`, `bin`, `bin + 1` (only the distance to the tone matters).
fn lobe(window: &[f64], len: usize, offset: f64) -> [f32; 3] {
    core::array::from_fn(|m| {
        let distance = offset - (m as f64 - 1.0);
        let (mut re, mut im) = (0.0, 0.0);
        for (n, w) in window.iter().enumerate() {
            let (s, c) = libm::sincos(core::f64::consts::TAU * distance * n as f64 / len as f64);
            re += w * c;
            im += w * s;
        }
        (re * re + im * im) as f32
    })
}

/// Largest |interpolated − true| offset over true offsets in [−½, ½] (step
/// 1/200 bin) and the offset where it occurs.
fn worst_bias(window: Window, samples: usize, fft_len: usize) -> (f64, f64) {
    let mut w = vec![0.0_f64; samples];
    window.fill(Symmetry::Symmetric, &mut w).unwrap();
    let mut worst = (0.0, 0.0);
    for k in -100..=100 {
        let truth = k as f64 / 200.0;
        let [a, b, c] = lobe(&w, fft_len, truth);
        let err = (log_parabolic_offset(a, b, c) - truth).abs();
        if err > worst.0 {
            worst = (err, truth);
        }
    }
    worst
}

/// The figures of the module docs: symmetric Hann below 0.0161 bin
/// unpadded (0.0136 at 16 points, 0.0158 at 256, rising to the periodic
/// window's 0.0160), below 0.0033 bin with 2× padding, worst near ±0.29 bin,
/// exact at 0 and ±½; rectangular up to 0.17 bin.
#[test]
fn log_parabola_bias_for_hann_and_rectangular_windows() {
    for samples in [16, 32, 64, 128, 256, 1024] {
        let (err, at) = worst_bias(Window::Hann, samples, samples);
        std::println!("Hann {samples}: worst bias {err:.5} bin at {at:+.3}");
        assert!(err < 0.0161, "Hann {samples}: {err} at {at}");
        assert!(
            (at.abs() - 0.29).abs() < 0.02,
            "Hann {samples}: worst at {at}"
        );
        let (err, at) = worst_bias(Window::Hann, samples, 2 * samples);
        std::println!("Hann {samples}, 2× padded: worst bias {err:.5} bin at {at:+.3}");
        assert!(err < 0.0033, "Hann {samples} padded: {err} at {at}");
        let (err, _) = worst_bias(Window::Rectangular, samples, samples);
        std::println!("rectangular {samples}: worst bias {err:.4} bin");
        assert!(err > 0.15 && err < 0.175, "rectangular {samples}: {err}");
    }
    let mut w = vec![0.0_f64; 64];
    Window::Hann.fill(Symmetry::Symmetric, &mut w).unwrap();
    for truth in [0.0, 0.5, -0.5] {
        let [a, b, c] = lobe(&w, 64, truth);
        assert!((log_parabolic_offset(a, b, c) - truth).abs() < 1e-5);
    }
}

const RANGE: LinearAxis = LinearAxis {
    first: 0.0,
    step: 0.25,
    len: 32,
};
const VELOCITY: LinearAxis = LinearAxis {
    first: -4.0,
    step: 0.5,
    len: 16,
};

/// A separable point-target map: Hann lobes of a 32-point range and a
/// 16-point Doppler transform at fractional positions `(d, r)` in bins,
/// both wrapping around their axes (as an FFT does), on a floor of 10⁻⁶.
fn point_map(d: f64, r: f64) -> Vec<f32> {
    let lobe_along = |len: usize, at: f64| -> Vec<f64> {
        let mut w = vec![0.0_f64; len];
        Window::Hann.fill(Symmetry::Symmetric, &mut w).unwrap();
        (0..len)
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (n, wn) in w.iter().enumerate() {
                    let turns = (at - k as f64) * n as f64 / len as f64;
                    let (s, c) = libm::sincos(core::f64::consts::TAU * turns);
                    re += wn * c;
                    im += wn * s;
                }
                re * re + im * im
            })
            .collect()
    };
    let (pd, pr) = (lobe_along(VELOCITY.len, d), lobe_along(RANGE.len, r));
    let peak = pd.iter().cloned().fold(0.0, f64::max) * pr.iter().cloned().fold(0.0, f64::max);
    pd.iter()
        .flat_map(|a| pr.iter().map(move |b| (a * b / peak + 1e-6) as f32))
        .collect()
}

fn hit(d: usize, r: usize) -> Detection<2> {
    Detection {
        cell: [d, r],
        cut_power: 1.0,
        noise_power: 1e-6,
        threshold_power: 1e-5,
        snr_db: 60.0,
    }
}

#[test]
fn interior_target_is_refined_on_both_axes() {
    let axes = RangeDopplerAxes::new(RANGE, VELOCITY);
    let map = point_map(9.2, 17.7);
    let p = locate(&hit(9, 18), &map, &axes).unwrap();
    assert!((p.doppler_offset_bins - 0.2).abs() < 0.0161, "{p:?}");
    assert!((p.range_offset_bins + 0.3).abs() < 0.0161, "{p:?}");
    assert_eq!((p.range_m, p.radial_velocity_mps), (4.5, 0.5));
    assert!((p.refined_range_m - 17.7 * 0.25).abs() < 0.0161 * 0.25);
    assert!((p.refined_radial_velocity_mps - (9.2 - 8.0) * 0.5).abs() < 0.0161 * 0.5);
    assert_eq!((p.power, p.noise_power, p.snr_db), (1.0, 1e-6, 60.0));
}

/// A target 0.3 bin below Doppler index 0 peaks at index 0; its lower
/// neighbour is the last row. Without the wrap the offset falls back to 0.
#[test]
fn doppler_neighbours_wrap_and_range_neighbours_do_not() {
    let mut axes = RangeDopplerAxes::new(RANGE, VELOCITY);
    let map = point_map(-0.3, 10.0);
    let p = locate(&hit(0, 10), &map, &axes).unwrap();
    assert!((p.doppler_offset_bins + 0.3).abs() < 0.0161, "{p:?}");
    assert!((p.refined_radial_velocity_mps - (-4.0 - 0.15)).abs() < 0.0161 * 0.5);
    let map = point_map(15.4, 10.0);
    let p = locate(&hit(15, 10), &map, &axes).unwrap();
    assert!((p.doppler_offset_bins - 0.4).abs() < 0.0161, "{p:?}");
    axes.doppler_cyclic = false;
    let p = locate(&hit(0, 10), &point_map(-0.3, 10.0), &axes).unwrap();
    assert_eq!(p.doppler_offset_bins, 0.0);
    // Range edges: no neighbour on one side, offset 0, bin value kept.
    let axes = RangeDopplerAxes::new(RANGE, VELOCITY);
    for (r, at) in [(0, 0.2), (31, 30.8)] {
        let p = locate(&hit(5, r), &point_map(5.0, at), &axes).unwrap();
        assert_eq!(p.range_offset_bins, 0.0);
        assert_eq!(p.refined_range_m, p.range_m);
        assert!(p.doppler_offset_bins.abs() < 1e-6);
    }
}

#[test]
fn flat_zero_and_non_finite_neighbours_fall_back_to_the_bin() {
    assert_eq!(log_parabolic_offset(2.0, 2.0, 2.0), 0.0);
    assert_eq!(log_parabolic_offset(0.0, 2.0, 1.0), 0.0);
    assert_eq!(log_parabolic_offset(1.0, 2.0, -1.0), 0.0);
    assert_eq!(log_parabolic_offset(1.0, f32::INFINITY, 1.0), 0.0);
    assert_eq!(log_parabolic_offset(1.0, 2.0, f32::NAN), 0.0);
    // A minimum rather than a maximum is not concave.
    assert_eq!(log_parabolic_offset(3.0, 1.0, 3.0), 0.0);
    // A monotone run clamps to the half bin on the stronger side.
    assert_eq!(log_parabolic_offset(1.0, 2.0, 3.9), 0.5);
    assert_eq!(log_parabolic_offset(3.9, 2.0, 1.0), -0.5);
    let axes = RangeDopplerAxes::new(RANGE, VELOCITY);
    let mut map = vec![1.0_f32; 16 * 32];
    map[3 * 32 + 4] = 10.0;
    map[3 * 32 + 5] = f32::NAN;
    map[2 * 32 + 4] = 0.0;
    let p = locate(&hit(3, 4), &map, &axes).unwrap();
    assert_eq!((p.range_offset_bins, p.doppler_offset_bins), (0.0, 0.0));
}

#[test]
fn bad_inputs_are_typed_errors() {
    let axes = RangeDopplerAxes::new(RANGE, VELOCITY);
    let map = vec![1.0_f32; 16 * 32];
    assert_eq!(
        locate(&hit(0, 0), &map[1..], &axes),
        Err(Error::BufferSize {
            parameter: "power map",
            expected: 512,
            actual: 511
        })
    );
    assert_eq!(
        locate(&hit(16, 0), &map, &axes),
        Err(Error::OutOfRange {
            parameter: "doppler_bin",
            value: 16.0,
            min: 0.0,
            max: 15.0
        })
    );
    assert!(matches!(
        locate(&hit(0, 32), &map, &axes),
        Err(Error::OutOfRange {
            parameter: "range_bin",
            ..
        })
    ));
    let mut bad = axes;
    bad.range.step = f64::NAN;
    assert_eq!(
        locate(&hit(0, 0), &map, &bad),
        Err(Error::NotFinite {
            parameter: "range axis"
        })
    );
    let mut empty = axes;
    empty.velocity.len = 0;
    assert_eq!(
        locate(&hit(0, 0), &[], &empty),
        Err(Error::ZeroCount {
            parameter: "velocity axis"
        })
    );
    let mut huge = axes;
    huge.range.len = usize::MAX;
    assert!(matches!(
        locate(&hit(0, 0), &map, &huge),
        Err(Error::Inconsistent { .. })
    ));
}
