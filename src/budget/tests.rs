extern crate std;
use super::*;
use crate::geometry::Vec3;
use std::format;
use std::string::ToString;

/// S2 section 2.4: robot and the five trihedral reflectors, m.
const ROBOT: [f64; 3] = [3.0, -2.0, 0.5];
const REFLECTORS: [[f64; 3]; 5] = [
    [9.3, -9.3, 3.5],
    [0.7, 9.3, 3.5],
    [-9.3, -0.7, 3.5],
    [9.3, 9.3, 3.5],
    [-9.3, -9.3, 3.5],
];
/// S2 Table 2.2 as printed.
const RANGES_M: [f64; 5] = [10.10, 11.92, 12.73, 13.28, 14.61];
const PATH_LOSS_DB: [f64; 5] = [-94.87, -97.75, -98.89, -99.62, -101.28];
const MIN_TX_DBM: [f64; 5] = [-30.06, -27.18, -26.04, -25.31, -23.65];
const MIN_TX_UW: [f64; 5] = [0.99, 1.91, 2.49, 2.94, 4.32];

fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// Ranges from the coordinates (eq 2.51), m.
fn ranges_from_coordinates() -> [f64; 5] {
    let robot = Vec3::from_array(ROBOT);
    REFLECTORS.map(|p| Vec3::from_array(p).distance(robot))
}

fn targets(ranges: [f64; 5], rcs_dbsm: f64) -> [BudgetTarget; 5] {
    ranges.map(|range_m| BudgetTarget { range_m, rcs_dbsm })
}

fn rows(budget: &LinkBudget, ranges: [f64; 5], rcs_dbsm: f64) -> [LinkBudgetRow; 5] {
    let mut out = [LinkBudgetRow::default(); 5];
    budget
        .rows_into(&targets(ranges, rcs_dbsm), &mut out)
        .unwrap();
    out
}

#[test]
fn s2_eq_2_51_ranges_from_coordinates() {
    for (r, printed) in ranges_from_coordinates().iter().zip(RANGES_M) {
        assert_eq!(format!("{r:.2}"), format!("{printed:.2}"));
    }
}

/// S2 Table 2.2 to ±0.01 in every printed unit.
///
/// Seed roundings the test adopts (without them some entries miss):
/// c = 3·10⁸ m/s (λ = 5 mm), RCS = 24.3 dBsm (exact 24.2827), k·T₀ =
/// −174 dBm/Hz (exact −173.9752), G_FFT = 39 dB (exact 39.1339) and the
/// ranges rounded to the centimetre as eqs 2.52–2.56 write them.
/// The path losses and N_T are then carried unrounded; the seed also
/// rounds them to 0.01 before eqs 2.61–2.65. Largest deviations from the
/// print (python3, same chain): PL 0.0048 dB (13.28 m), P_T 0.0069 dB
/// (13.28 m: −25.3031 vs −25.31), P_T 0.0091 µW (2.9491 vs 2.94).
/// With the exact ranges 10.0985, 11.9155, 12.7271, 13.2808, 14.6144 m
/// instead, P_T at 14.61 m is −23.6398 dBm, 0.0102 off, so the range
/// rounding is needed for ±0.01.
///
/// Fully exact computation (exact ranges, trihedral RCS 4πa⁴/(3λ²),
/// −173.975 dBm/Hz, 39.134 dB; λ cancels between RCS and path loss, so
/// c = 3·10⁸ or 299 792 458 m/s give the same): PL −94.8845, −97.7588,
/// −98.9034, −99.6432, −101.3054 dB; N_T −112.9031 dBm; P_T −30.1525,
/// −27.2782, −26.1335, −25.3938, −23.7316 dBm = 0.9655, 1.8714, 2.4358,
/// 2.8882, 4.2349 µW — about 0.09 dB below the seed.
#[test]
fn s2_table_2_2_reproduced_to_a_hundredth() {
    let budget = LinkBudget::s2_table_2_2();
    assert!(near(budget.wavelength_m, 5e-3, 1e-15));
    let out = rows(&budget, RANGES_M, 24.3);
    for (i, row) in out.iter().enumerate() {
        assert_eq!(row.range_m, RANGES_M[i]);
        assert_eq!(row.rcs_dbsm, 24.3);
        assert!(near(row.path_loss_db, PATH_LOSS_DB[i], 0.01), "{row:?}");
        assert_eq!(row.gain_db, 0.0);
        assert_eq!(row.noise_figure_db, 12.0);
        // Eq 2.58 prints −112.93, the table −112.9.
        assert!(near(row.thermal_noise_dbm, -112.93, 0.01), "{row:?}");
        assert_eq!(row.processing_gain_db, 39.0);
        assert!(near(row.snr_db, 15.0, 1e-9), "{row:?}");
        assert!(near(row.min_tx_power_dbm, MIN_TX_DBM[i], 0.01), "{row:?}");
        assert!(
            near(row.min_tx_power_w * 1e6, MIN_TX_UW[i], 0.01),
            "{row:?}"
        );
    }
}

/// The seed's arithmetic chain, rounding PL and N_T to 0.01 before
/// eq 2.47 and P_T before eq 2.60, prints every digit of eqs 2.61–2.65.
#[test]
fn s2_eqs_2_61_to_2_65_with_the_seed_rounding_chain_print_every_digit() {
    let round2 = |x: f64| libm::round(x * 100.0) / 100.0;
    let nt = round2(thermal_noise_dbm(SEED_NOISE_DENSITY_DBM_PER_HZ, 1.28e6).unwrap());
    assert_eq!(nt, -112.93);
    for i in 0..5 {
        let pl = round2(path_loss_db_with_dbsm(0.0, 0.0, 5e-3, 24.3, RANGES_M[i]).unwrap());
        assert_eq!(format!("{pl:.2}"), format!("{:.2}", PATH_LOSS_DB[i]));
        let pt = round2(min_tx_power_dbm(15.0, pl, 12.0, nt, 39.0).unwrap());
        assert_eq!(format!("{pt:.2}"), format!("{:.2}", MIN_TX_DBM[i]));
        let uw = w_from_dbm(pt).unwrap() * 1e6;
        assert_eq!(format!("{uw:.2}"), format!("{:.2}", MIN_TX_UW[i]));
    }
}

#[test]
fn s2_exact_link_budget_matches_independent_computation() {
    // Figures from the python3 computation quoted above, ±0.0005.
    let lambda = 5e-3;
    let rcs_m2 = 4.0 * PI * libm::pow(0.2, 4.0) / (3.0 * lambda * lambda);
    let rcs_dbsm = db(rcs_m2).unwrap();
    assert!(near(rcs_m2, 268.0826, 5e-4));
    assert!(near(rcs_dbsm, 24.2827, 5e-4));
    let budget = LinkBudget {
        noise_density_dbm_per_hz: noise_density_dbm_per_hz(290.0).unwrap(),
        processing_gain_db: fft_processing_gain_db(32, 256).unwrap(),
        ..LinkBudget::s2_table_2_2()
    };
    let pl = [-94.8845, -97.7588, -98.9034, -99.6432, -101.3054];
    let pt = [-30.1525, -27.2782, -26.1335, -25.3938, -23.7316];
    let uw = [0.9655, 1.8714, 2.4358, 2.8882, 4.2349];
    let out = rows(&budget, ranges_from_coordinates(), rcs_dbsm);
    for i in 0..5 {
        assert!(near(out[i].path_loss_db, pl[i], 5e-4), "{:?}", out[i]);
        assert!(near(out[i].thermal_noise_dbm, -112.9031, 5e-4));
        assert!(near(out[i].min_tx_power_dbm, pt[i], 5e-4), "{:?}", out[i]);
        assert!(
            near(out[i].min_tx_power_w * 1e6, uw[i], 5e-4),
            "{:?}",
            out[i]
        );
    }
    // The linear-input path loss agrees with the dB one.
    let linear = path_loss_db(1.0, 1.0, lambda, rcs_m2, out[0].range_m).unwrap();
    assert!(near(linear, out[0].path_loss_db, 1e-9));
}

#[test]
fn s2_eq_2_58_thermal_noise_seed_and_exact() {
    let seed = thermal_noise_dbm(SEED_NOISE_DENSITY_DBM_PER_HZ, 1.28e6).unwrap();
    assert_eq!(format!("{seed:.2}"), "-112.93");
    let n0 = noise_density_dbm_per_hz(crate::constants::STANDARD_TEMPERATURE_K).unwrap();
    assert_eq!(format!("{n0:.2}"), "-173.98");
    let exact = thermal_noise_dbm(n0, 1.28e6).unwrap();
    assert_eq!(format!("{exact:.2}"), "-112.90");
    assert!(near(exact, -112.9031, 5e-4));
}

#[test]
fn s2_eq_2_59_fft_gain_printed_39_exact_39_13() {
    let g = fft_processing_gain_db(32, 256).unwrap();
    assert_eq!(format!("{g:.0}"), "39");
    assert_eq!(format!("{g:.2}"), "39.13");
    assert!(near(g, 10.0 * libm::log10(8192.0), 1e-12));
}

#[test]
fn s2_eq_2_49_trihedral_rcs_prints_24_3_dbsm() {
    let lambda = 5e-3;
    let rcs = 4.0 * PI * libm::pow(0.2, 4.0) / (3.0 * lambda * lambda);
    assert_eq!(format!("{rcs:.0}"), "268");
    assert_eq!(format!("{:.1}", db(rcs).unwrap()), "24.3");
}

#[test]
fn path_loss_follows_the_r4_law() {
    let a = path_loss_db(1.0, 1.0, 5e-3, 1.0, 10.0).unwrap();
    let b = path_loss_db(1.0, 1.0, 5e-3, 1.0, 20.0).unwrap();
    assert!(near(a - b, 40.0 * libm::log10(2.0), 1e-12));
    // 10·log10(λ²/(4π)³) − 40 dB at 10 m, λ = 5 mm: −46.02 − 32.98 − 40.
    assert!(near(a, -119.0, 0.01));
    // Gains enter linearly in dB.
    let g = path_loss_db(10.0, 100.0, 5e-3, 1.0, 10.0).unwrap();
    assert!(near(g - a, 30.0, 1e-12));
}

#[test]
fn max_range_round_trips_the_min_tx_power() {
    for budget in [
        LinkBudget::s2_table_2_2(),
        LinkBudget {
            tx_gain_dbi: 10.0,
            rx_gain_dbi: 8.0,
            noise_figure_db: 15.0,
            ..LinkBudget::s2_table_2_2()
        },
    ] {
        for r in [0.5, 10.10, 14.61, 150.0] {
            let row = budget
                .row(&BudgetTarget {
                    range_m: r,
                    rcs_dbsm: 24.3,
                })
                .unwrap();
            let back = budget.max_range_m(row.min_tx_power_dbm, 24.3).unwrap();
            assert!(near(back, r, 1e-9 * r), "{r} -> {back}");
            // r⁴ law: 40·log10(2) = 12.04 dB more power doubles the range.
            let far = budget
                .max_range_m(row.min_tx_power_dbm + 40.0 * libm::log10(2.0), 24.3)
                .unwrap();
            assert!(near(far, 2.0 * r, 1e-9 * r));
        }
    }
}

#[test]
fn tx_power_budget_reports_the_reached_snr() {
    let budget = LinkBudget {
        tx_power_dbm: Some(-20.0),
        ..LinkBudget::s2_table_2_2()
    };
    let row = budget
        .row(&BudgetTarget {
            range_m: 14.61,
            rcs_dbsm: 24.3,
        })
        .unwrap();
    assert_eq!(row.tx_power_dbm, -20.0);
    // 3.65 dB above the −23.65 dBm minimum.
    assert!(near(
        row.snr_db,
        15.0 + (-20.0 - row.min_tx_power_dbm),
        1e-9
    ));
    assert!(near(row.snr_db, 18.65, 0.01));
}

#[test]
fn snr_and_min_tx_power_are_inverse() {
    let pt = min_tx_power_dbm(15.0, -94.87, 12.0, -112.93, 39.0).unwrap();
    assert!(near(pt, -30.06, 1e-9));
    assert!(near(
        snr_db(pt, -94.87, 12.0, -112.93, 39.0).unwrap(),
        15.0,
        1e-9
    ));
    let pl = max_path_loss_db(pt, 15.0, 12.0, -112.93, 39.0).unwrap();
    assert!(near(pl, -94.87, 1e-9));
}

#[test]
fn from_waveform_uses_the_exact_s2_radar() {
    let w = crate::Waveform::new(crate::WaveformSpec::s2_table_2_1()).unwrap();
    let b = LinkBudget::from_waveform(&w, 15.0, 12.0, SEED_NOISE_DENSITY_DBM_PER_HZ).unwrap();
    assert!(near(b.processing_gain_db, 39.1339, 1e-4));
    assert!(near(b.noise_bandwidth_hz, 1.28e6, 1e-6));
    assert!(near(b.wavelength_m, 5e-3, 1e-15));
    // G_FFT 0.134 dB above the seed's 39 dB lowers P_T by as much.
    let row = b
        .row(&BudgetTarget {
            range_m: 10.10,
            rcs_dbsm: 24.3,
        })
        .unwrap();
    assert!(near(row.min_tx_power_dbm, -30.06 - 0.1339, 0.01));
}

#[test]
fn db_helpers_round_trip() {
    for x in [1e-12, 0.5, 1.0, 268.08, 1e9] {
        assert!(near(from_db(db(x).unwrap()).unwrap(), x, 1e-12 * x));
        assert!(near(
            w_from_dbm(dbm_from_w(x).unwrap()).unwrap(),
            x,
            1e-12 * x
        ));
    }
    assert!(near(dbm_from_w(0.99e-6).unwrap(), -30.04, 0.005));
    assert!(near(w_from_dbm(-23.65).unwrap(), 4.315e-6, 5e-10));
}

#[test]
fn table_prints_like_s2_table_2_2() {
    let out = rows(&LinkBudget::s2_table_2_2(), RANGES_M, 24.3);
    let text = LinkBudgetTable::new(&out).to_string();
    let lines: std::vec::Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 11);
    assert!(lines[0].starts_with("Range (m)"));
    assert!(lines[0].ends_with("10.10     11.92     12.73     13.28     14.61"));
    assert!(lines[2].ends_with("-94.87    -97.75    -98.89    -99.62   -101.28"));
    // Unrounded chain: −25.3031 and −23.6450 print as −25.30 and −23.64
    // where the seed's rounded chain prints −25.31 and −23.65 (both
    // within ±0.01), and 2.9491 µW as 2.95 for the seed's 2.94.
    assert!(lines[9].starts_with("Minimal required TX power (dBm)"));
    assert!(lines[9].ends_with("-30.06    -27.18    -26.04    -25.30    -23.64"));
    assert!(lines[10].ends_with("0.99      1.91      2.49      2.95      4.32"));
    // Precision and width come from the formatter.
    let wide = format!("{:12.3}", LinkBudgetTable::new(&out[..1]));
    assert!(wide.lines().nth(2).unwrap().ends_with("     -94.870"));
}

#[test]
fn nan_range_is_not_finite() {
    assert_eq!(
        path_loss_db(1.0, 1.0, 5e-3, 1.0, f64::NAN),
        Err(Error::NotFinite {
            parameter: "range_m"
        })
    );
}

#[test]
fn zero_and_negative_range_are_not_positive() {
    assert_eq!(
        path_loss_db(1.0, 1.0, 5e-3, 1.0, 0.0),
        Err(Error::NotPositive {
            parameter: "range_m",
            value: 0.0
        })
    );
    let row = LinkBudget::s2_table_2_2().row(&BudgetTarget {
        range_m: -1.0,
        rcs_dbsm: 24.3,
    });
    assert_eq!(
        row,
        Err(Error::NotPositive {
            parameter: "range_m",
            value: -1.0
        })
    );
}

#[test]
fn zero_wavelength_is_not_positive() {
    assert_eq!(
        path_loss_db_with_dbsm(0.0, 0.0, 0.0, 24.3, 10.0),
        Err(Error::NotPositive {
            parameter: "wavelength_m",
            value: 0.0
        })
    );
    let b = LinkBudget {
        wavelength_m: 0.0,
        ..LinkBudget::s2_table_2_2()
    };
    assert!(matches!(
        b.validate(),
        Err(Error::NotPositive {
            parameter: "wavelength_m",
            ..
        })
    ));
}

#[test]
fn negative_rcs_is_not_positive() {
    assert_eq!(
        path_loss_db(1.0, 1.0, 5e-3, -268.0, 10.0),
        Err(Error::NotPositive {
            parameter: "rcs_m2",
            value: -268.0
        })
    );
}

#[test]
fn nan_rcs_dbsm_is_not_finite() {
    assert_eq!(
        path_loss_db_with_dbsm(0.0, 0.0, 5e-3, f64::NAN, 10.0),
        Err(Error::NotFinite {
            parameter: "rcs_dbsm"
        })
    );
}

#[test]
fn zero_counts_are_rejected() {
    assert_eq!(
        fft_processing_gain_db(0, 256),
        Err(Error::ZeroCount {
            parameter: "chirps"
        })
    );
    assert_eq!(
        fft_processing_gain_db(32, 0),
        Err(Error::ZeroCount {
            parameter: "samples"
        })
    );
}

#[test]
fn bad_db_inputs_are_typed_errors() {
    assert_eq!(
        db(-1.0),
        Err(Error::NotPositive {
            parameter: "ratio",
            value: -1.0
        })
    );
    assert_eq!(
        from_db(f64::NAN),
        Err(Error::NotFinite {
            parameter: "ratio_db"
        })
    );
    assert!(matches!(
        from_db(4000.0),
        Err(Error::OutOfRange {
            parameter: "ratio_db",
            ..
        })
    ));
    assert_eq!(
        dbm_from_w(0.0),
        Err(Error::NotPositive {
            parameter: "power_w",
            value: 0.0
        })
    );
    assert!(w_from_dbm(f64::INFINITY).is_err());
    assert!(noise_density_dbm_per_hz(0.0).is_err());
    assert!(noise_density_dbm_per_hz(f64::NAN).is_err());
    assert!(thermal_noise_dbm(-174.0, 0.0).is_err());
    assert!(thermal_noise_dbm(f64::NAN, 1e6).is_err());
}

#[test]
fn bad_radar_equation_inputs_are_typed_errors() {
    assert_eq!(
        snr_db(f64::NAN, -94.87, 12.0, -112.93, 39.0),
        Err(Error::NotFinite {
            parameter: "tx_power_dbm"
        })
    );
    assert_eq!(
        min_tx_power_dbm(15.0, -94.87, -1.0, -112.93, 39.0),
        Err(Error::Negative {
            parameter: "noise_figure_db",
            value: -1.0
        })
    );
    assert!(min_tx_power_dbm(15.0, f64::NEG_INFINITY, 12.0, -112.93, 39.0).is_err());
    let b = LinkBudget {
        tx_power_dbm: Some(f64::NAN),
        ..LinkBudget::s2_table_2_2()
    };
    assert_eq!(
        b.validate(),
        Err(Error::NotFinite {
            parameter: "tx_power_dbm"
        })
    );
    let mut out = [LinkBudgetRow::default(); 2];
    assert!(matches!(
        LinkBudget::s2_table_2_2().rows_into(&targets(RANGES_M, 24.3), &mut out),
        Err(Error::BufferSize {
            expected: 5,
            actual: 2,
            ..
        })
    ));
    assert!(
        LinkBudget::s2_table_2_2()
            .max_range_m(f64::NAN, 24.3)
            .is_err()
    );
    assert!(matches!(
        range_for_path_loss_m(-1e5, 0.0, 0.0, 5e-3, 24.3),
        Err(Error::OutOfRange {
            parameter: "path_loss_db",
            ..
        })
    ));
    assert!(matches!(
        range_for_path_loss_m(1e5, 0.0, 0.0, 5e-3, 24.3),
        Err(Error::OutOfRange {
            parameter: "path_loss_db",
            ..
        })
    ));
}
