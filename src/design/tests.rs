extern crate std;
use super::*;
use std::format;

fn req() -> Requirements {
    Requirements::s2_section_2_3()
}

/// `|a − b| ≤ tol`.
fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn s2_eq_2_33_bandwidth_at_least_1_5_ghz() {
    let b = bounds(&req()).unwrap();
    assert!(near(b.min_bandwidth_hz, 1.5e9, 1e-3));
    assert_eq!(format!("{:.1}", b.min_bandwidth_hz / 1e9), "1.5");
}

#[test]
fn s2_eq_2_34_chirp_interval_at_most_250_us() {
    let b = bounds(&req()).unwrap();
    assert!(near(b.max_chirp_interval_s, 250e-6, 1e-15));
    assert_eq!(format!("{:.0}", b.max_chirp_interval_s * 1e6), "250");
}

#[test]
fn s2_eqs_2_35_2_36_chirps_between_22_73_and_45_45() {
    let cb = chirp_bounds(&req(), 2e9, 220e-6).unwrap();
    // Printed digits …
    assert_eq!(format!("{:.2}", cb.min_chirps), "22.73");
    assert_eq!(format!("{:.2}", cb.max_chirps), "45.45");
    // … and the exact values 250/11 and 500/11.
    assert!(near(cb.min_chirps, 250.0 / 11.0, 1e-10));
    assert!(near(cb.max_chirps, 500.0 / 11.0, 1e-10));
    assert_eq!(cb.min_chirp_count(), 23);
    assert_eq!(cb.max_chirp_count(), 45);
}

#[test]
fn s2_eq_2_37_chirp_duration_200_us() {
    let cb = chirp_bounds(&req(), 2e9, 220e-6).unwrap();
    assert!(near(cb.chirp_duration_s, 200e-6, 1e-15));
}

#[test]
fn s2_eq_2_38_samples_at_least_133() {
    let cb = chirp_bounds(&req(), 2e9, 220e-6).unwrap();
    // The seed prints 133 …
    assert_eq!(format!("{:.0}", cb.min_samples_per_chirp), "133");
    assert_eq!(libm::floor(cb.min_samples_per_chirp), 133.0);
    // … for the real bound 400/3 = 133.33, so the least integer is 134.
    assert!(near(cb.min_samples_per_chirp, 400.0 / 3.0, 1e-10));
    assert_eq!(cb.min_samples_count(), 134);
}

#[test]
fn s2_table_2_1_reproduced() {
    let d = design(&req(), &Choice::s2_table_2_1()).unwrap();
    let w = d.waveform();
    // Row 1: B, Tp, Np, Tc, Ns, fs.
    assert!(near(w.sampled_bandwidth_hz(), 2e9, 1e-3));
    assert!(near(w.ramp_bandwidth_hz(), 2e9, 1e-3));
    assert!(near(w.chirp_interval_s(), 220e-6, 0.0));
    assert_eq!(w.chirps_per_frame(), 32);
    assert!(near(d.chirp_duration_s(), 200e-6, 1e-15));
    assert_eq!(w.samples_per_chirp(), 256);
    assert!(near(d.sample_rate_hz(), 1.28e6, 1e-6));
    assert!(near(d.frame_period_s(), 32.0 * 220e-6, 1e-15));
    assert_eq!(w.adc_start_delay_s(), 0.0);
    // Row 2: fc, Δr, r_max, Δv, v_min, v_max, to the printed digits.
    assert_eq!(w.start_frequency_hz(), 60e9);
    assert_eq!(format!("{:.1}", d.range_resolution_m() * 100.0), "7.5");
    assert_eq!(format!("{:.1}", d.max_range_m()), "19.2");
    assert_eq!(format!("{:.3}", d.velocity_resolution_mps()), "0.355");
    assert_eq!(format!("{:.2}", d.min_velocity_mps()), "-5.68");
    assert_eq!(format!("{:.2}", d.max_velocity_mps()), "5.33");
    // Eqs 2.40–2.44 with their printed digits.
    assert!(near(d.range_resolution_m(), 0.075, 1e-12));
    assert!(near(d.max_range_last_bin_m(), 19.125, 1e-9));
    assert_eq!(format!("{:.4}", d.velocity_resolution_mps()), "0.3551");
    assert_eq!(format!("{:.4}", d.min_velocity_mps()), "-5.6818");
    // The seed's −5.6816 and 5.3265 are −16 and 15 times the rounded
    // 0.3551; the exact Δv = 0.35511 m/s gives −5.6818 and 5.3267.
    assert!(near(d.min_velocity_mps(), -16.0 * 0.3551, 5e-4));
    assert!(near(d.max_velocity_mps(), 15.0 * 0.3551, 5e-4));
    // Eq 2.26: Δr/(2 N Tp) = 0.075/(2·7.04 ms) = 5.33 m/s.
    assert!(near(
        d.range_migration_speed_limit_mps(),
        0.075 / (2.0 * 32.0 * 220e-6),
        1e-12
    ));
    // The achieved figures meet the requirements.
    assert!(d.range_resolution_m() <= 0.1);
    assert!(d.velocity_resolution_mps() <= 0.5);
    assert!(d.max_range_m() >= 10.0);
    assert!(d.velocity().nyquist_speed_mps() >= 5.0);
}

#[test]
fn choice_exactly_at_the_bounds_is_accepted() {
    let c = Choice {
        bandwidth_hz: 1.5e9,
        chirp_interval_s: 250e-6,
        chirps: 20,
        samples_per_chirp: 100,
    };
    // Tp = 250 µs: 20 ≤ N ≤ 40; B = 1.5 GHz: Ns ≥ 100.
    let d = design(&req(), &c).unwrap();
    assert!(near(d.range_resolution_m(), 0.1, 1e-12));
    assert!(near(d.velocity_resolution_mps(), 0.5, 1e-12));
    assert!(near(d.max_range_m(), 10.0, 1e-9));
}

fn bad_requirement(f: impl FnOnce(&mut Requirements)) -> Error {
    let mut r = req();
    f(&mut r);
    bounds(&r).unwrap_err()
}

#[test]
fn nan_range_resolution_is_not_finite() {
    assert_eq!(
        bad_requirement(|r| r.range_resolution_m = f64::NAN),
        Error::NotFinite {
            parameter: "range_resolution_m"
        }
    );
}

#[test]
fn infinite_carrier_is_not_finite() {
    assert_eq!(
        bad_requirement(|r| r.carrier_frequency_hz = f64::INFINITY),
        Error::NotFinite {
            parameter: "carrier_frequency_hz"
        }
    );
}

#[test]
fn negative_velocity_resolution_is_not_positive() {
    assert_eq!(
        bad_requirement(|r| r.velocity_resolution_mps = -0.5),
        Error::NotPositive {
            parameter: "velocity_resolution_mps",
            value: -0.5
        }
    );
}

#[test]
fn negative_max_range_is_not_positive() {
    assert_eq!(
        bad_requirement(|r| r.max_range_m = -10.0),
        Error::NotPositive {
            parameter: "max_range_m",
            value: -10.0
        }
    );
}

#[test]
fn zero_max_speed_is_not_positive() {
    assert_eq!(
        bad_requirement(|r| r.max_speed_mps = 0.0),
        Error::NotPositive {
            parameter: "max_speed_mps",
            value: 0.0
        }
    );
}

#[test]
fn zero_wave_speed_is_not_positive() {
    assert_eq!(
        bad_requirement(|r| r.wave_speed_mps = 0.0),
        Error::NotPositive {
            parameter: "wave_speed_mps",
            value: 0.0
        }
    );
}

#[test]
fn beta_below_one_is_out_of_range() {
    assert_eq!(
        bad_requirement(|r| r.interval_to_duration_ratio = 0.9),
        Error::OutOfRange {
            parameter: "interval_to_duration_ratio",
            value: 0.9,
            min: 1.0,
            max: f64::INFINITY
        }
    );
}

#[test]
fn beta_of_one_is_accepted() {
    let mut r = req();
    r.interval_to_duration_ratio = 1.0;
    let d = design(&r, &Choice::s2_table_2_1()).unwrap();
    assert_eq!(d.waveform().idle_time_s(), 0.0);
}

#[test]
fn infeasible_requirements_are_inconsistent() {
    // λ v_max = 0.005 · 5 = 0.025 > Δr Δv = 0.1 · 0.2 = 0.02.
    assert!(matches!(
        bad_requirement(|r| r.velocity_resolution_mps = 0.2),
        Error::Inconsistent { .. }
    ));
}

fn bad_choice(f: impl FnOnce(&mut Choice)) -> Error {
    let mut c = Choice::s2_table_2_1();
    f(&mut c);
    design(&req(), &c).unwrap_err()
}

fn out_of_range(e: Error) -> (&'static str, f64, f64, f64) {
    match e {
        Error::OutOfRange {
            parameter,
            value,
            min,
            max,
        } => (parameter, value, min, max),
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

#[test]
fn sixteen_chirps_are_too_few() {
    let (p, v, min, max) = out_of_range(bad_choice(|c| c.chirps = 16));
    assert_eq!((p, v), ("chirps", 16.0));
    assert!(near(min, 250.0 / 11.0, 1e-10));
    assert!(near(max, 500.0 / 11.0, 1e-10));
}

#[test]
fn sixty_four_chirps_are_too_many() {
    let (p, v, min, max) = out_of_range(bad_choice(|c| c.chirps = 64));
    assert_eq!((p, v), ("chirps", 64.0));
    assert!(near(min, 250.0 / 11.0, 1e-10));
    assert!(near(max, 500.0 / 11.0, 1e-10));
}

#[test]
fn chirp_interval_of_300_us_is_too_long() {
    let (p, v, min, max) = out_of_range(bad_choice(|c| c.chirp_interval_s = 300e-6));
    assert_eq!((p, v, min), ("chirp_interval_s", 300e-6, 0.0));
    assert!(near(max, 250e-6, 1e-15));
}

#[test]
fn bandwidth_of_1_ghz_is_too_small() {
    let (p, v, min, max) = out_of_range(bad_choice(|c| c.bandwidth_hz = 1e9));
    assert_eq!((p, v, max), ("bandwidth_hz", 1e9, f64::INFINITY));
    assert!(near(min, 1.5e9, 1e-3));
}

#[test]
fn one_hundred_twenty_eight_samples_are_too_few() {
    let (p, v, min, max) = out_of_range(bad_choice(|c| c.samples_per_chirp = 128));
    assert_eq!((p, v, max), ("samples_per_chirp", 128.0, f64::INFINITY));
    assert!(near(min, 400.0 / 3.0, 1e-10));
}

#[test]
fn zero_chirps_and_zero_samples_are_zero_counts() {
    assert_eq!(
        bad_choice(|c| c.chirps = 0),
        Error::ZeroCount {
            parameter: "chirps"
        }
    );
    assert_eq!(
        bad_choice(|c| c.samples_per_chirp = 0),
        Error::ZeroCount {
            parameter: "samples_per_chirp"
        }
    );
}

#[test]
fn nan_bandwidth_is_not_finite() {
    assert_eq!(
        bad_choice(|c| c.bandwidth_hz = f64::NAN),
        Error::NotFinite {
            parameter: "bandwidth_hz"
        }
    );
}

#[test]
fn negative_chirp_interval_is_not_positive() {
    assert_eq!(
        bad_choice(|c| c.chirp_interval_s = -220e-6),
        Error::NotPositive {
            parameter: "chirp_interval_s",
            value: -220e-6
        }
    );
}
