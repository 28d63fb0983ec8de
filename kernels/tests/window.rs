//! Windows against their closed forms and textbook figures of merit
//! (harris 1978, Nuttall 1981), Taylor and Dolph-Chebyshev against their
//! design sidelobe levels, the symmetric/periodic relation and the errors.

use beatsim_kernels::KernelError;
use beatsim_kernels::window::{Symmetry, Window, WindowMetrics};
use std::f64::consts::{PI, TAU};

const COSINE_WINDOWS: [(Window, &[f64]); 5] = [
    (Window::Hann, &[0.5, 0.5]),
    (Window::Hamming, &[0.54, 0.46]),
    (Window::Blackman, &[0.42, 0.5, 0.08]),
    (
        Window::BlackmanHarris,
        &[0.35875, 0.48829, 0.14128, 0.01168],
    ),
    (
        Window::Nuttall,
        &[0.3635819, 0.4891775, 0.1365995, 0.0106411],
    ),
];

fn window(w: Window, symmetry: Symmetry, n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n];
    w.fill(symmetry, &mut out).unwrap();
    out
}

/// Slow `|Σ w[n] e^{−j2πfn/N}|`, each phase from `sin_cos`.
fn dtft_abs(w: &[f64], f_bins: f64) -> f64 {
    let n = w.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (i, v) in w.iter().enumerate() {
        let (s, c) = (TAU * f_bins * i as f64 / n).sin_cos();
        re += v * c;
        im -= v * s;
    }
    re.hypot(im)
}

fn sinc(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        (PI * x).sin() / (PI * x)
    }
}

#[test]
fn cosine_windows_match_their_closed_forms() {
    for (w, a) in COSINE_WINDOWS {
        for n in [1usize, 2, 7, 64, 255] {
            for (symmetry, d) in [(Symmetry::Symmetric, n - 1), (Symmetry::Periodic, n)] {
                let got = window(w, symmetry, n);
                let mut got32 = vec![0.0_f32; n];
                w.fill(symmetry, &mut got32).unwrap();
                for (i, (&g, &g32)) in got.iter().zip(&got32).enumerate() {
                    let want: f64 = if d == 0 {
                        1.0
                    } else {
                        a.iter()
                            .enumerate()
                            .map(|(k, ak)| {
                                let s = if k % 2 == 0 { 1.0 } else { -1.0 };
                                s * ak * (TAU * (k * i) as f64 / d as f64).cos()
                            })
                            .sum()
                    };
                    assert!((g - want).abs() < 1e-15, "{w:?} {symmetry:?} {n} [{i}]");
                    // f32 is the f64 value rounded once.
                    assert_eq!(g32, g as f32, "{w:?} {symmetry:?} {n} [{i}]");
                }
            }
        }
    }
    assert_eq!(
        window(Window::Rectangular, Symmetry::Periodic, 9),
        vec![1.0; 9]
    );
}

#[test]
fn periodic_is_the_symmetric_window_one_longer_without_its_last_point() {
    let windows = [
        Window::Rectangular,
        Window::Hann,
        Window::Hamming,
        Window::Blackman,
        Window::BlackmanHarris,
        Window::Nuttall,
        Window::Taylor {
            nbar: 5,
            sidelobe_level_db: -35.0,
        },
        Window::Chebyshev {
            sidelobe_level_db: -70.0,
        },
    ];
    for w in windows {
        for n in [1usize, 2, 16, 33] {
            let p = window(w, Symmetry::Periodic, n);
            let s = window(w, Symmetry::Symmetric, n + 1);
            assert_eq!(p.as_slice(), &s[..n], "{w:?} n = {n}");
            // Symmetric windows are exactly symmetric.
            let s = window(w, Symmetry::Symmetric, n);
            let mut r = s.clone();
            r.reverse();
            assert_eq!(s, r, "{w:?} n = {n}");
        }
    }
}

/// harris 1978 Table I (DFT-even windows) and Nuttall 1981 (minimum
/// 4-term: −98.1 dB); ENBW also from the closed form `(a₀² + ½Σaₖ²)/a₀²`,
/// scalloping loss from the continuous-aperture spectrum
/// `a₀ sinc f + ½ Σ aₖ (sinc(f − k) + sinc(f + k))` at `f = ½`.
/// At N = 1024 the finite-length corrections are below 0.02 dB.
#[test]
fn figures_of_merit_match_the_textbook_tables() {
    // (window, coefficients, PSL dB, PSL tolerance, ENBW bins, SL dB)
    type Row = (Window, &'static [f64], f64, f64, f64, f64);
    let table: [Row; 6] = [
        (Window::Rectangular, &[1.0], -13.26, 0.01, 1.0, 3.92),
        (Window::Hann, &[0.5, 0.5], -31.5, 0.05, 1.5, 1.42),
        (Window::Hamming, &[0.54, 0.46], -42.7, 0.05, 1.3628, 1.75),
        (
            Window::Blackman,
            &[0.42, 0.5, 0.08],
            -58.1,
            0.05,
            1.7268,
            1.10,
        ),
        (
            Window::BlackmanHarris,
            &[0.35875, 0.48829, 0.14128, 0.01168],
            -92.0,
            0.05,
            2.0044,
            0.83,
        ),
        (
            Window::Nuttall,
            &[0.3635819, 0.4891775, 0.1365995, 0.0106411],
            -98.1,
            0.1,
            1.9761,
            0.85,
        ),
    ];
    for (w, a, psl, psl_tol, enbw, sl) in table {
        let m = w.metrics(Symmetry::Periodic, &mut [0.0; 1024]).unwrap();
        assert!(
            (m.peak_sidelobe_db - psl).abs() < psl_tol,
            "{w:?}: PSL {}",
            m.peak_sidelobe_db
        );
        assert!((m.enbw_bins - enbw).abs() < 1e-4, "{w:?}: {}", m.enbw_bins);
        assert!(
            (m.scalloping_loss_db - sl).abs() < 0.006,
            "{w:?}: SL {}",
            m.scalloping_loss_db
        );
        assert!((m.coherent_gain - a[0]).abs() < 1e-12, "{w:?}");
        let sum_sq = a[0] * a[0] + 0.5 * a[1..].iter().map(|x| x * x).sum::<f64>();
        assert!(
            (m.enbw_bins - sum_sq / (a[0] * a[0])).abs() < 1e-12,
            "{w:?}"
        );
        let half = a[0] * sinc(0.5)
            + a[1..]
                .iter()
                .enumerate()
                .map(|(k, ak)| 0.5 * ak * (sinc(0.5 - (k + 1) as f64) + sinc(0.5 + (k + 1) as f64)))
                .sum::<f64>();
        let sl_closed = -20.0 * (half.abs() / a[0]).log10();
        assert!(
            (m.scalloping_loss_db - sl_closed).abs() < 2e-3,
            "{w:?}: {} vs {sl_closed}",
            m.scalloping_loss_db
        );
        // The main lobe of a K-term window ends at K bins.
        assert_eq!(m.first_null_bins, a.len() as f64, "{w:?}");
    }
}

#[test]
fn metrics_agree_with_a_slow_dtft() {
    let w = window(Window::Hamming, Symmetry::Symmetric, 100);
    let m = WindowMetrics::from_coefficients(&w).unwrap();
    let dc = dtft_abs(&w, 0.0);
    let sl = -20.0 * (dtft_abs(&w, 0.5) / dc).log10();
    assert!((m.scalloping_loss_db - sl).abs() < 1e-9);
    // The highest sidelobe on a 1/1000-bin grid from the null to Nyquist.
    let grid_max = (0..=48_000)
        .map(|i| dtft_abs(&w, m.first_null_bins + i as f64 * 1e-3))
        .fold(0.0, f64::max);
    let psl = 20.0 * (grid_max / dc).log10();
    assert!(
        m.peak_sidelobe_db >= psl - 1e-9,
        "{} < {psl}",
        m.peak_sidelobe_db
    );
    assert!(
        m.peak_sidelobe_db - psl < 1e-3,
        "{} vs {psl}",
        m.peak_sidelobe_db
    );
}

/// Local maxima of `|W|` beyond the first null, in dB re the main lobe,
/// each refined on a 1/4000-bin grid.
fn sidelobe_peaks_db(w: &[f64]) -> Vec<f64> {
    let m = WindowMetrics::from_coefficients(w).unwrap();
    let dc = dtft_abs(w, 0.0);
    let h = 1.0 / 16.0;
    let nyquist = w.len() as f64 / 2.0;
    let samples: Vec<f64> = (0..)
        .map(|i| m.first_null_bins + i as f64 * h)
        .take_while(|&f| f <= nyquist)
        .collect();
    let mags: Vec<f64> = samples.iter().map(|&f| dtft_abs(w, f)).collect();
    let mut peaks = Vec::new();
    for i in 1..mags.len() - 1 {
        if mags[i] >= mags[i - 1] && mags[i] > mags[i + 1] {
            let best = (0..=500)
                .map(|j| dtft_abs(w, samples[i] - h + j as f64 * h / 250.0))
                .fold(0.0, f64::max);
            peaks.push(20.0 * (best / dc).log10());
        }
    }
    peaks
}

#[test]
fn chebyshev_sidelobes_all_sit_at_the_design_level() {
    for (n, sll) in [(31usize, -30.0), (64, -50.0), (128, -80.0), (100, -100.0)] {
        let w = window(
            Window::Chebyshev {
                sidelobe_level_db: sll,
            },
            Symmetry::Symmetric,
            n,
        );
        let m = WindowMetrics::from_coefficients(&w).unwrap();
        assert!(
            (m.peak_sidelobe_db - sll).abs() < 1e-3,
            "{n}: {}",
            m.peak_sidelobe_db
        );
        let peaks = sidelobe_peaks_db(&w);
        // N − 1 zeros of T_{N−1}(β cos(ω/2)) on the circle: ⌊(N − 2)/2⌋
        // sidelobes between the first null and Nyquist.
        assert!(peaks.len() >= (n - 2) / 2 - 1, "{n}: {} peaks", peaks.len());
        for p in peaks {
            assert!((p - sll).abs() < 1e-3, "{n}, {sll} dB: sidelobe at {p}");
        }
    }
}

/// The DTFT of the Dolph-Chebyshev window is `T_{N−1}(β cos(πf/N))` up to
/// scale at every frequency, not only at the DFT samples it was built from.
#[test]
fn chebyshev_spectrum_is_the_chebyshev_polynomial() {
    let (n, sll) = (40usize, -60.0_f64);
    let w = window(
        Window::Chebyshev {
            sidelobe_level_db: sll,
        },
        Symmetry::Symmetric,
        n,
    );
    let r = 10f64.powf(-sll / 20.0);
    let order = (n - 1) as f64;
    let beta = (r.acosh() / order).cosh();
    let t = |x: f64| {
        if x.abs() <= 1.0 {
            (order * x.acos()).cos()
        } else {
            x.signum().powi(n as i32 - 1) * (order * x.abs().acosh()).cosh()
        }
    };
    let dc = dtft_abs(&w, 0.0);
    for i in 0..200 {
        let f = i as f64 * 0.1037;
        let want = t(beta * (PI * f / n as f64).cos()).abs() / r;
        assert!((dtft_abs(&w, f) / dc - want).abs() < 1e-10, "f = {f}");
    }
}

#[test]
fn taylor_sidelobes_approach_the_design_level() {
    // n̄ well above 2A² + ½ (A = acosh(R)/π), where Taylor's pattern holds
    // its first n̄ − 1 sidelobes close to the design level.
    for (nbar, sll) in [(10usize, -30.0), (12, -40.0), (20, -60.0)] {
        for n in [256usize, 1024] {
            let w = Window::Taylor {
                nbar,
                sidelobe_level_db: sll,
            };
            let m = w.metrics(Symmetry::Symmetric, &mut vec![0.0; n]).unwrap();
            assert!(
                (m.peak_sidelobe_db - sll).abs() < 0.1,
                "n̄ {nbar}, {sll} dB, N {n}: {}",
                m.peak_sidelobe_db
            );
        }
    }
}

/// The symmetric Taylor window is `1 + 2 Σ F_m cos(2πm(n − c)/N)`: its DFT
/// at integer bins is `N·F_m` for `0 < |m| < n̄` and exactly 0 beyond.
#[test]
fn taylor_spectrum_at_integer_bins_has_n_bar_terms() {
    let (n, nbar) = (128usize, 6usize);
    let w = window(
        Window::Taylor {
            nbar,
            sidelobe_level_db: -40.0,
        },
        Symmetry::Symmetric,
        n,
    );
    let dc = dtft_abs(&w, 0.0);
    // F_m from Taylor's formula (A = acosh(R)/π, σ² = n̄²/(A² + (n̄ − ½)²)).
    let a2 = (100.0f64.acosh() / PI).powi(2);
    let nb = nbar as f64;
    let sigma2 = nb * nb / (a2 + (nb - 0.5).powi(2));
    for k in 1..nbar {
        let m = k as f64;
        let num: f64 = (1..nbar)
            .map(|i| 1.0 - m * m / (sigma2 * (a2 + (i as f64 - 0.5).powi(2))))
            .product();
        let den: f64 = (1..nbar)
            .filter(|&i| i != k)
            .map(|i| 1.0 - (m / i as f64).powi(2))
            .product();
        let f_m = (num / (2.0 * den)).abs();
        let rel = dtft_abs(&w, m) / dc;
        assert!((rel - f_m).abs() < 1e-12, "bin {k}: {rel} vs {f_m}");
    }
    for k in nbar..n / 2 {
        assert!(dtft_abs(&w, k as f64) / dc < 1e-14, "bin {k}");
    }
    // n̄ = 1 is the rectangular window.
    let rect = window(
        Window::Taylor {
            nbar: 1,
            sidelobe_level_db: -40.0,
        },
        Symmetry::Symmetric,
        n,
    );
    assert!(rect.iter().all(|&v| (v - 1.0).abs() < 1e-15));
    // Peak 1 at the centre of an odd window.
    let odd = window(
        Window::Taylor {
            nbar,
            sidelobe_level_db: -40.0,
        },
        Symmetry::Symmetric,
        65,
    );
    assert!((odd[32] - 1.0).abs() < 1e-15);
}

#[test]
fn bad_parameters_are_typed_errors() {
    let mut empty: [f64; 0] = [];
    assert_eq!(
        Window::Hann.fill(Symmetry::Symmetric, &mut empty),
        Err(KernelError::ZeroLength {
            parameter: "window"
        })
    );
    let mut out = [0.0_f32; 8];
    for sll in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            Window::Chebyshev {
                sidelobe_level_db: sll
            }
            .fill(Symmetry::Symmetric, &mut out),
            Err(KernelError::NotFinite {
                parameter: "sidelobe_level_db"
            })
        );
    }
    for sll in [0.0, 20.0, -300.5] {
        for w in [
            Window::Chebyshev {
                sidelobe_level_db: sll,
            },
            Window::Taylor {
                nbar: 4,
                sidelobe_level_db: sll,
            },
        ] {
            assert!(
                matches!(
                    w.fill(Symmetry::Periodic, &mut out),
                    Err(KernelError::OutOfDomain {
                        parameter: "sidelobe_level_db",
                        ..
                    })
                ),
                "{w:?}"
            );
        }
    }
    for nbar in [0, 65] {
        assert!(matches!(
            Window::Taylor {
                nbar,
                sidelobe_level_db: -30.0
            }
            .fill(Symmetry::Symmetric, &mut out),
            Err(KernelError::OutOfDomain {
                parameter: "nbar",
                ..
            })
        ));
    }
    // The symmetric Hann window of 2 points is [0, 0]: no figures of merit.
    assert!(matches!(
        Window::Hann.metrics(Symmetry::Symmetric, &mut [0.0; 2]),
        Err(KernelError::OutOfDomain { .. })
    ));
    assert!(matches!(
        WindowMetrics::from_coefficients(&[f64::NAN, 1.0]),
        Err(KernelError::OutOfDomain { .. })
    ));
    assert_eq!(
        WindowMetrics::from_coefficients::<f32>(&[]),
        Err(KernelError::ZeroLength {
            parameter: "coefficients"
        })
    );
}
