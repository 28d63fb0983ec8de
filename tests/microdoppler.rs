//! Micro-Doppler products against the physics: a target at constant
//! velocity draws a straight line in range-time and a constant line in
//! Doppler-time; a swinging scatterer's Doppler trace follows its velocity;
//! the S1 time-Doppler column is the range-Doppler map's cut; CPI maps
//! match the single-frame map; axes and every rejected input.

mod common;

use beatsim::mimo::{TdmCompensation, decode};
use beatsim::processing::maps::{
    MapOptions, RangeDopplerMap, range_axis, velocity_axis, velocity_axis_for,
};
use beatsim::processing::microdoppler::{
    self as md, CpiOptions, CpiSpec, CpiWork, FrameLayout, RangeBins, RangeDopplerSequence,
    RangeSelection, RangeTimeMap, RangeTimeOptions, RangeTimeSpec, SlidingWindow, Spectrogram,
    SpectrogramOptions, SpectrogramSpec, SpectrogramWork, TimeDopplerMap, TimeDopplerOptions,
    TimeDopplerPick, TimeDopplerSpec, TimeDopplerWork,
};
use beatsim::processing::{FftPlan, Window};
use beatsim::reference::SynthesisOptions;
use beatsim::synth::synthesize_raw_f32;
use beatsim::{
    AntennaArray, Complex, CubeShape, Error, FrontEnd, FrontEndSpec, MimoScheme, Path, RadarConfig,
    Sweep, Vec3, Waveform, WaveformSpec, constants::SPEED_OF_LIGHT_MPS,
};
use num_complex::Complex32;

const ZERO: Complex32 = Complex32::new(0.0, 0.0);

/// The small 77 GHz radar of `common::small_radar` (Tp = 40 µs, 30 MHz/µs,
/// 10 MHz, TDM ULA) with a chosen frame period; `None` chirps continuously
/// (frame period = L·Tp).
fn radar(samples: usize, chirps: usize, tx: usize, rx: usize, frame_s: Option<f64>) -> RadarConfig {
    let tp = 40e-6;
    let spec = WaveformSpec {
        start_frequency_hz: 77e9,
        sweep: Sweep::Slope { hz_per_s: 30e12 },
        chirp_duration_s: 30e-6,
        chirp_interval_s: tp,
        adc_start_delay_s: 4e-6,
        sample_rate_hz: 10e6,
        samples_per_chirp: samples,
        chirps_per_frame: chirps,
        frame_period_s: frame_s.unwrap_or(chirps as f64 * tp),
        wave_speed_mps: SPEED_OF_LIGHT_MPS,
    };
    let w = Waveform::new(spec).unwrap();
    let a = AntennaArray::ula(tx, rx, w.wavelength_m()).unwrap();
    let fe = FrontEnd::new(FrontEndSpec::default()).unwrap();
    RadarConfig::new(w, a, MimoScheme::Tdm, fe).unwrap()
}

/// A point target on boresight (no per-channel aperture offsets).
fn target(range_m: f64, rate_mps: f64, amplitude: f64) -> Path {
    Path::far_field(range_m, rate_mps, Complex::new(amplitude, 0.0), Vec3::X).unwrap()
}

/// Decoded virtual cubes of `n` frames, `[frame][chirp][channel][sample]`;
/// frame `f` is synthesized from `paths(f)`, the path state at its start.
fn synth_frames(cfg: &RadarConfig, n: usize, paths: impl Fn(usize) -> Vec<Path>) -> Vec<Complex32> {
    let (a, w) = (cfg.array(), cfg.waveform());
    let mut raw = vec![ZERO; cfg.raw_shape().len()];
    let frame_len = cfg.virtual_shape().len();
    let mut out = vec![ZERO; n * frame_len];
    for (f, frame) in out.chunks_exact_mut(frame_len).enumerate() {
        synthesize_raw_f32(cfg, &paths(f), SynthesisOptions::default(), &mut raw).unwrap();
        decode(
            cfg.mimo(),
            a.num_tx(),
            a.num_rx(),
            w.chirps_per_frame(),
            w.samples_per_chirp(),
            &raw,
            frame,
            TdmCompensation::None,
            w.wavelength_m(),
            w.chirp_interval_s(),
        )
        .unwrap();
    }
    out
}

/// Frames of one target at constant range rate: range advanced by
/// `v·T_F` per frame.
fn constant_velocity(cfg: &RadarConfig, n: usize, r0: f64, v: f64) -> Vec<Complex32> {
    let tf = cfg.waveform().frame_period_s();
    synth_frames(cfg, n, |f| vec![target(r0 + v * f as f64 * tf, v, 1e-3)])
}

/// Where a moving target's range peak sits relative to its range at the
/// chirp start: the beat frequency at the middle `t̃_c` of the ADC window
/// is `2μR(t̃_c)/c + 2v f(t̃_c)/c`, i.e. `v·(t̃_c + f_c/μ)` further out
/// (range migration during the chirp and range–Doppler coupling).
fn coupling_m(cfg: &RadarConfig, v: f64) -> f64 {
    let w = cfg.waveform();
    let mid_adc_s = 0.5 * (w.adc_start_delay_s() + w.last_sample_time_s());
    v * (mid_adc_s + w.centre_frequency_hz() / w.slope_hz_per_s())
}

/// Slow-time frequency `2v f_c/c` read on the λ₀ axis, aliased.
fn apparent_velocity(cfg: &RadarConfig, v: f64) -> f64 {
    let w = cfg.waveform();
    cfg.velocity()
        .alias_mps(v * w.centre_frequency_hz() / w.start_frequency_hz())
}

/// Least-squares line `y = a + b·x`: (b, a).
fn fit_line(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let b = sxy / sxx;
    (b, my - b * mx)
}

#[test]
fn constant_velocity_is_a_straight_line_in_range_time() {
    // TDM 2×4 virtual cubes, frames 40 ms apart (gaps between frames).
    let cfg = common::small_radar(64, 32, 2, 4, MimoScheme::Tdm);
    let layout = FrameLayout::virtual_frames(&cfg);
    let n_frames = 40;
    let nr = 512; // ×8 zero padding
    let dr = cfg.waveform().range_resolution_m();
    for (r0, v) in [(35.0, -8.0), (10.0, 6.0)] {
        let frames = constant_velocity(&cfg, n_frames, r0, v);
        let opts = RangeTimeOptions {
            range_fft_len: Some(nr),
            ..RangeTimeOptions::default()
        };
        let map = RangeTimeMap::compute(&layout, &frames, &opts).unwrap();
        assert_eq!(map.rows(), n_frames * layout.shape().chirps);
        let step = map.axes.range.step;
        let t: Vec<f64> = (0..map.rows()).map(|i| map.axes.time.value(i)).collect();
        let r: Vec<f64> = (0..map.rows())
            .map(|i| map.peak_range_m(i).unwrap())
            .collect();
        // Every row at the target's range at that chirp, within half a bin;
        // a row's channels come from the M TDM slots, on average
        // (M − 1)·Tp/2 after the row's time.
        let slots_s = 0.5 * cfg.waveform().chirp_interval_s();
        let mut worst_truth = 0.0_f64;
        for (ti, ri) in t.iter().zip(&r) {
            let truth = r0 + v * (ti + slots_s) + coupling_m(&cfg, v);
            worst_truth = worst_truth.max((ri - truth).abs());
        }
        let (slope, intercept) = fit_line(&t, &r);
        let worst_fit = t
            .iter()
            .zip(&r)
            .map(|(ti, ri)| (ri - (intercept + slope * ti)).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "range-time v {v}: slope {slope:.4} m/s, worst residual {worst_fit:.4} m, \
             worst vs truth {worst_truth:.4} m (bin {step:.4} m, Δr {dr:.4} m)"
        );
        // The target sweeps ~50 bins, so some rows sit within 10⁻⁴ bin of
        // a midpoint between grid points, where rounding may pick either
        // neighbour: 10⁻³ of a bin of slack.
        assert!(
            worst_truth <= (0.5 + 1e-3) * step,
            "v {v}: {worst_truth} m off"
        );
        // The rows of a frame share one quantization error (the target
        // moves ≤ 10 mm per frame), so the fit sees ~40 errors of ±step/2:
        // slope error ~ (step/√12)/(σ_t·√40) ≈ 0.01 m/s.
        assert!((slope - v).abs() < 0.03, "slope {slope} vs {v}");
        // Residuals about the fit: the grid's ±step/2 plus the fit's own
        // error, within half a range-resolution bin.
        assert!(worst_fit <= dr / 2.0, "residual {worst_fit}");
    }
}

#[test]
fn range_time_rows_average_chirps_and_match_frame_by_frame_calls() {
    let cfg = common::small_radar(64, 32, 1, 2, MimoScheme::Tdm);
    let layout = FrameLayout::virtual_frames(&cfg);
    let frames = constant_velocity(&cfg, 3, 12.0, 4.0);
    let every = RangeTimeMap::compute(&layout, &frames, &RangeTimeOptions::default()).unwrap();
    let g = 8;
    let opts = RangeTimeOptions {
        chirps_per_row: g,
        ..RangeTimeOptions::default()
    };
    let grouped = RangeTimeMap::compute(&layout, &frames, &opts).unwrap();
    let nr = every.axes.range.len;
    assert_eq!(grouped.rows(), every.rows() / g);
    for j in 0..grouped.rows() {
        // Row j is the mean of chirp rows j·g … j·g + g − 1, timed at their centre.
        for b in 0..nr {
            let mean: f32 = (0..g)
                .map(|i| every.row(j * g + i).unwrap()[b])
                .sum::<f32>()
                / g as f32;
            let got = grouped.row(j).unwrap()[b];
            assert!(
                (got - mean).abs() <= 1e-5 * mean.abs().max(1e-12),
                "{got} vs {mean}"
            );
        }
        let centre = 0.5 * (every.axes.time.value(j * g) + every.axes.time.value(j * g + g - 1));
        assert!((grouped.axes.time.value(j) - centre).abs() < 1e-15);
    }
    // One frame at a time: the same rows.
    let n = layout.frame_len();
    for f in 0..3 {
        let one = RangeTimeMap::compute(&layout, &frames[f * n..(f + 1) * n], &opts).unwrap();
        let rows = one.power.len();
        assert_eq!(one.power, grouped.power[f * rows..(f + 1) * rows]);
    }
}

#[test]
fn constant_velocity_is_a_constant_line_in_doppler_time() {
    // Continuous chirping, TDM 2×4: 32 virtual chirps per frame, 64-chirp
    // windows straddle frame boundaries.
    let cfg = radar(64, 64, 2, 4, None);
    let layout = FrameLayout::virtual_frames(&cfg);
    assert!(layout.is_continuous());
    let n_frames = 16;
    for (r0, v) in [(20.0, -5.0), (8.0, 7.0)] {
        let frames = constant_velocity(&cfg, n_frames, r0, v);
        let expected = apparent_velocity(&cfg, v);
        // Lengths other than powers of two need `std`'s FFT plans.
        let fft_lens: &[usize] = if cfg!(feature = "std") {
            &[128, 125]
        } else {
            &[128]
        };
        for &fft_len in fft_lens {
            let opts = SpectrogramOptions {
                window_len: Some(64),
                hop: Some(16),
                fft_len: Some(fft_len),
                range: RangeSelection::Gate {
                    min_m: r0 - 1.5,
                    max_m: r0 + 1.5,
                },
                ..SpectrogramOptions::default()
            };
            let s = Spectrogram::compute(&layout, &frames, &opts).unwrap();
            assert_eq!(s.columns(), (n_frames * 32 - 64) / 16 + 1);
            let dv = s.axes.velocity.step;
            let worst = (0..s.columns())
                .map(|k| (s.peak_velocity_mps(k).unwrap() - expected).abs())
                .fold(0.0, f64::max);
            eprintln!("Doppler-time v {v}, N {fft_len}: worst {worst:.4} m/s (bin {dv:.4})");
            assert!(
                worst <= dv / 2.0,
                "v {v}, N {fft_len}: {worst} > {}",
                dv / 2.0
            );
        }
    }
}

#[test]
fn with_gaps_the_spectrogram_windows_stay_inside_each_frame() {
    // Frames 40 ms apart, 64 chirps of 40 µs each: 3 windows of 32 per frame.
    let cfg = radar(64, 64, 1, 4, Some(40e-3));
    let layout = FrameLayout::virtual_frames(&cfg);
    assert!(!layout.is_continuous());
    let (r0, v) = (12.0, -4.2);
    let n_frames = 5;
    let frames = constant_velocity(&cfg, n_frames, r0, v);
    let opts = SpectrogramOptions {
        window_len: Some(32),
        hop: Some(16),
        fft_len: Some(128),
        range: RangeSelection::Nearest {
            range_m: r0 + v * 0.08,
        },
        ..SpectrogramOptions::default()
    };
    let s = Spectrogram::compute(&layout, &frames, &opts).unwrap();
    assert_eq!(s.columns(), 3 * n_frames);
    let (t, tf) = (layout.chirp_interval_s(), 40e-3);
    let dv = s.axes.velocity.step;
    for k in 0..s.columns() {
        let want_s = (k / 3) as f64 * tf + ((k % 3) * 16) as f64 * t + 15.5 * t;
        assert!((s.axes.time.value(k) - want_s).abs() < 1e-15);
        let e = s.peak_velocity_mps(k).unwrap() - apparent_velocity(&cfg, v);
        assert!(e.abs() <= dv / 2.0, "column {k}: {e}");
    }
    // A window longer than a frame's chirps would span a gap.
    let opts = SpectrogramOptions {
        window_len: Some(65),
        ..opts
    };
    assert!(matches!(
        Spectrogram::compute(&layout, &frames, &opts),
        Err(Error::OutOfRange { max, .. }) if max == 64.0
    ));
}

#[test]
fn s1_time_doppler_column_is_the_range_doppler_cut_at_the_peak() {
    let cfg = common::small_radar(64, 32, 2, 4, MimoScheme::Tdm);
    let layout = FrameLayout::virtual_frames(&cfg);
    let (r0, v) = (14.0, -3.0);
    let n_frames = 6;
    let frames = constant_velocity(&cfg, n_frames, r0, v);
    let (nr, nd) = (128, 64);
    let opts = TimeDopplerOptions {
        range_fft_len: Some(nr),
        doppler_fft_len: Some(nd),
        neighbours: 2,
        ..TimeDopplerOptions::default()
    };
    let td = TimeDopplerMap::compute(&layout, &frames, &opts).unwrap();
    let map_opts = MapOptions {
        range_window: Window::Hann,
        doppler_window: Window::Hamming,
        range_fft_len: Some(nr),
        doppler_fft_len: Some(nd),
        ..MapOptions::default()
    };
    let n = layout.frame_len();
    let tf = cfg.waveform().frame_period_s();
    let mid = 0.5 * cfg.last_chirp_start_s();
    for f in 0..n_frames {
        let rd = RangeDopplerMap::compute(&cfg, &frames[f * n..(f + 1) * n], &map_opts).unwrap();
        let peak = rd.peak();
        let pick = td.picks[f];
        assert_eq!(
            (pick.range_bin, pick.doppler_bin),
            (peak.range_bin, peak.doppler_bin)
        );
        let column = td.column(f).unwrap();
        for (d, got) in column.iter().enumerate() {
            let want: f32 = (peak.range_bin - 2..=peak.range_bin + 2)
                .map(|r| rd.at(d, r).unwrap())
                .sum();
            assert!(
                (got - want).abs() <= 1e-5 * want + 1e-9 * peak.power,
                "{got} vs {want}"
            );
        }
        // The physics: the column peaks at the target's velocity, the pick
        // at its mid-frame range.
        let dv = td.axes.velocity.step;
        let ve = apparent_velocity(&cfg, v);
        assert!((td.peak_velocity_mps(f).unwrap() - ve).abs() <= dv / 2.0);
        let re = r0 + v * (f as f64 * tf + mid) + coupling_m(&cfg, v);
        assert!((td.range_m(f).unwrap() - re).abs() <= td.range_axis.step / 2.0);
        assert_eq!(td.axes.time.value(f), f as f64 * tf);
    }
}

#[test]
fn the_range_gate_picks_the_weaker_target_inside_it() {
    let cfg = common::small_radar(64, 64, 1, 2, MimoScheme::Tdm);
    let layout = FrameLayout::virtual_frames(&cfg);
    let tf = cfg.waveform().frame_period_s();
    let frames = synth_frames(&cfg, 4, |f| {
        let t = f as f64 * tf;
        vec![
            target(30.0 + 3.0 * t, 3.0, 1e-3),
            target(10.0 - 2.0 * t, -2.0, 1e-4),
        ]
    });
    let dv = velocity_axis(&cfg, 64).unwrap().step;
    for (gate, v, r) in [
        (RangeSelection::All, 3.0, 30.0),
        (
            RangeSelection::Gate {
                min_m: 5.0,
                max_m: 15.0,
            },
            -2.0,
            10.0,
        ),
    ] {
        let opts = TimeDopplerOptions {
            gate,
            ..TimeDopplerOptions::default()
        };
        let td = TimeDopplerMap::compute(&layout, &frames, &opts).unwrap();
        for f in 0..4 {
            assert!(
                (td.peak_velocity_mps(f).unwrap() - apparent_velocity(&cfg, v)).abs() <= dv / 2.0
            );
            assert!(
                (td.range_m(f).unwrap() - r).abs() < 1.0,
                "{gate:?}: {:?}",
                td.range_m(f)
            );
        }
    }
}

/// `v(t) = v0 + a·sin(2π f_m t)`; per-frame states with the range advanced
/// by `v_f·T_F` (continuous in range, so the phase history is continuous).
fn swinging_frames(cfg: &RadarConfig, n: usize, r0: f64, v: impl Fn(f64) -> f64) -> Vec<Complex32> {
    let tf = cfg.waveform().frame_period_s();
    let mut ranges = vec![r0];
    for f in 1..n {
        ranges.push(ranges[f - 1] + v((f - 1) as f64 * tf) * tf);
    }
    synth_frames(cfg, n, |f| vec![target(ranges[f], v(f as f64 * tf), 1e-3)])
}

#[test]
fn a_swinging_scatterer_traces_its_velocity_in_the_s1_time_doppler_map() {
    // Frames 40 ms apart over two swing periods of 1 s; 64 chirps of 40 µs.
    let cfg = radar(64, 64, 1, 2, Some(40e-3));
    let layout = FrameLayout::virtual_frames(&cfg);
    let (v0, a, fm) = (-1.0, 3.0, 1.0);
    let v = |t: f64| v0 + a * (std::f64::consts::TAU * fm * t).sin();
    let n_frames = 50;
    let frames = swinging_frames(&cfg, n_frames, 15.0, v);
    let opts = TimeDopplerOptions {
        doppler_fft_len: Some(256),
        ..TimeDopplerOptions::default()
    };
    let td = TimeDopplerMap::compute(&layout, &frames, &opts).unwrap();
    let dv = td.axes.velocity.step;
    let (mut worst, mut sum) = (0.0_f64, 0.0);
    for f in 0..n_frames {
        let truth = apparent_velocity(&cfg, v(td.axes.time.value(f)));
        let e = (td.peak_velocity_mps(f).unwrap() - truth).abs();
        worst = worst.max(e);
        sum += e;
    }
    let mean = sum / n_frames as f64;
    eprintln!("S1 swing: worst {worst:.4} m/s, mean {mean:.4} m/s, bin {dv:.4} m/s");
    // Each frame holds one velocity, so the peak is its nearest bin: the
    // errors are the grid's, uniform in ±dv/2 with mean |e| = dv/4.
    assert!(worst <= (0.5 + 1e-3) * dv, "{worst} > {}", dv / 2.0);
    assert!(mean <= 0.3 * dv, "mean {mean}");
}

#[test]
fn a_swinging_scatterer_traces_its_velocity_in_the_spectrogram() {
    // Continuous chirping (2.56 ms frames), one swing period of 1 s.
    let cfg = radar(64, 64, 1, 2, None);
    let layout = FrameLayout::virtual_frames(&cfg);
    let (v0, a, fm) = (1.0, 2.0, 1.0);
    let v = |t: f64| v0 + a * (std::f64::consts::TAU * fm * t).sin();
    let tf = cfg.waveform().frame_period_s();
    let n_frames = (1.0 / tf).ceil() as usize;
    let r0 = 6.0;
    let frames = swinging_frames(&cfg, n_frames, r0, v);
    let opts = SpectrogramOptions {
        window_len: Some(128),
        hop: Some(64),
        fft_len: Some(256),
        range: RangeSelection::Gate {
            min_m: r0 - 1.0,
            max_m: r0 + 2.5,
        },
        ..SpectrogramOptions::default()
    };
    let s = Spectrogram::compute(&layout, &frames, &opts).unwrap();
    let dv = s.axes.velocity.step;
    let (mut worst, mut sum) = (0.0_f64, 0.0);
    for k in 0..s.columns() {
        let truth = apparent_velocity(&cfg, v(s.axes.time.value(k)));
        let e = (s.peak_velocity_mps(k).unwrap() - truth).abs();
        worst = worst.max(e);
        sum += e;
    }
    let mean = sum / s.columns() as f64;
    eprintln!(
        "spectrogram swing: {} columns, worst {worst:.4} m/s, mean {mean:.4} m/s, bin {dv:.4} m/s",
        s.columns()
    );
    // Mostly grid error (mean dv/4), plus the spread of v(t) over a
    // 5.12 ms window and the per-frame steps of the synthesized motion.
    assert!(mean <= 0.35 * dv, "mean {mean}");
    assert!(worst <= dv, "{worst} > {dv}");
}

#[test]
fn cpi_maps_match_the_frame_map_and_track_the_target() {
    let cfg = radar(64, 64, 1, 4, None);
    let layout = FrameLayout::virtual_frames(&cfg);
    let (r0, v) = (18.0, -6.0);
    let n_frames = 4;
    let frames = constant_velocity(&cfg, n_frames, r0, v);
    let (nr, nd) = (128, 128);
    // CPI = frame: each map is the frame's range-Doppler map.
    let opts = CpiOptions {
        range_fft_len: Some(nr),
        doppler_fft_len: Some(nd),
        ..CpiOptions::default()
    };
    let seq = RangeDopplerSequence::compute(&layout, &frames, &opts).unwrap();
    assert_eq!(seq.cpis(), n_frames);
    let map_opts = MapOptions {
        range_fft_len: Some(nr),
        doppler_fft_len: Some(nd),
        ..MapOptions::default()
    };
    let n = layout.frame_len();
    for f in 0..n_frames {
        let rd = RangeDopplerMap::compute(&cfg, &frames[f * n..(f + 1) * n], &map_opts).unwrap();
        let peak = rd.peak().power;
        for (a, b) in seq.map(f).unwrap().iter().zip(&rd.power) {
            assert!((a - b).abs() <= 1e-5 * peak, "{a} vs {b}");
        }
    }
    // Half-overlapping CPIs straddle frames: peak at the range at the CPI
    // centre and at the velocity, within half a bin each.
    let opts = CpiOptions {
        hop: Some(32),
        ..opts
    };
    let seq = RangeDopplerSequence::compute(&layout, &frames, &opts).unwrap();
    assert_eq!(seq.cpis(), (4 * 64 - 64) / 32 + 1);
    let t = layout.chirp_interval_s();
    for k in 0..seq.cpis() {
        let tc = seq.axes.time.value(k);
        assert!((tc - (32.0 * k as f64 + 31.5) * t).abs() < 1e-15);
        let peak = seq.peak(k).unwrap();
        let re = r0 + v * tc + coupling_m(&cfg, v);
        assert!(
            (peak.range_m - re).abs() <= seq.axes.range.step / 2.0,
            "{k}: {}",
            peak.range_m
        );
        let ve = apparent_velocity(&cfg, v);
        assert!((peak.velocity_mps - ve).abs() <= seq.axes.velocity.step / 2.0);
    }
}

#[test]
fn axes_follow_the_maps_conventions() {
    for (tx, frame_s) in [(2, None), (1, Some(10e-3))] {
        let cfg = radar(32, 32, tx, 2, frame_s);
        let layout = FrameLayout::virtual_frames(&cfg);
        assert_eq!(layout.is_continuous(), frame_s.is_none());
        for n in [16, 64, 63, 9] {
            let v = layout.velocity_axis(n).unwrap();
            assert_eq!(v, velocity_axis(&cfg, n).unwrap());
            assert_eq!(v.value(n / 2), 0.0);
            let dv =
                cfg.waveform().wavelength_m() / (2.0 * n as f64 * cfg.virtual_chirp_interval_s());
            assert!((v.step - dv).abs() < 1e-12 * dv);
            assert!((v.value(0) + (n / 2) as f64 * dv).abs() < 1e-9);
            assert!((v.value(n - 1) - ((n - n / 2) as f64 - 1.0) * dv).abs() < 1e-9);
            assert_eq!(layout.range_axis(n).unwrap(), range_axis(&cfg, n).unwrap());
        }
        let raw = FrameLayout::raw_frames(&cfg);
        assert_eq!(
            raw.velocity_axis(32).unwrap(),
            velocity_axis_for(&cfg.waveform().velocity(), 32).unwrap()
        );
        // Spectrogram times at window centres.
        let (w, hop, frames) = (8, 3, 5);
        let axes =
            md::doppler_time_axes(&layout, frames, SlidingWindow { len: w, hop }, 16).unwrap();
        let t = layout.chirp_interval_s();
        let l = layout.shape().chirps;
        let tf = layout.frame_period_s();
        assert_eq!(axes.time.is_uniform(), frame_s.is_none());
        for k in 0..axes.time.len {
            let want = if layout.is_continuous() {
                (k * hop) as f64 * t + 0.5 * (w - 1) as f64 * t
            } else {
                let per = (l - w) / hop + 1;
                (k / per) as f64 * tf + ((k % per) * hop) as f64 * t + 0.5 * (w - 1) as f64 * t
            };
            assert!((axes.time.value(k) - want).abs() < 1e-12, "{k}");
        }
        let per_frame = (l - w) / hop + 1;
        let expected = if layout.is_continuous() {
            (frames * l - w) / hop + 1
        } else {
            frames * per_frame
        };
        assert_eq!(axes.time.len, expected);
        let td = md::time_doppler_axes(&layout, frames, 32).unwrap();
        assert_eq!(td.time.value(3), 3.0 * tf);
    }
}

#[test]
fn range_selections_resolve_to_bins() {
    let axis = beatsim::processing::maps::LinearAxis {
        first: 0.0,
        step: 0.25,
        len: 40,
    };
    let bins = |s: RangeSelection| s.resolve(&axis);
    assert_eq!(
        bins(RangeSelection::All),
        Ok(RangeBins { first: 0, last: 39 })
    );
    assert_eq!(
        bins(RangeSelection::Gate {
            min_m: 1.0,
            max_m: 2.0
        }),
        Ok(RangeBins { first: 4, last: 8 })
    );
    assert_eq!(
        bins(RangeSelection::Gate {
            min_m: -5.0,
            max_m: 0.3
        }),
        Ok(RangeBins { first: 0, last: 1 })
    );
    assert_eq!(
        bins(RangeSelection::Gate {
            min_m: 9.5,
            max_m: 50.0
        }),
        Ok(RangeBins {
            first: 38,
            last: 39
        })
    );
    assert_eq!(
        bins(RangeSelection::Nearest { range_m: 1.13 }),
        Ok(RangeBins { first: 5, last: 5 })
    );
    assert!(matches!(
        bins(RangeSelection::Gate {
            min_m: 1.01,
            max_m: 1.2
        }),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        bins(RangeSelection::Gate {
            min_m: 12.0,
            max_m: 20.0
        }),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        bins(RangeSelection::Gate {
            min_m: 2.0,
            max_m: 1.0
        }),
        Err(Error::Inconsistent { .. })
    ));
    assert!(matches!(
        bins(RangeSelection::Gate {
            min_m: f64::NAN,
            max_m: 1.0
        }),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(
        bins(RangeSelection::Nearest { range_m: 10.2 }),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        bins(RangeSelection::Bins { first: 3, last: 40 }),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        bins(RangeSelection::Bins { first: 4, last: 3 }),
        Err(Error::Inconsistent { .. })
    ));
}

fn buffer_error(r: Result<impl std::fmt::Debug, Error>, name: &str) {
    match r {
        Err(Error::BufferSize { parameter, .. }) => assert_eq!(parameter, name),
        other => panic!("{name}: expected a buffer-size error, got {other:?}"),
    }
}

#[test]
fn every_function_rejects_bad_sizes_windows_and_hops() {
    let shape = CubeShape {
        chirps: 8,
        channels: 2,
        samples: 4,
    };
    // Gapped slow time: 8 chirps of 1e-4 s in 5 ms frames.
    let layout = FrameLayout::new(shape, 1e-4, 5e-3, 4e-3, 10.0).unwrap();
    let frames = vec![ZERO; 3 * layout.frame_len()];
    let (w4, w8) = ([1.0_f32; 4], [1.0_f32; 8]);
    let mut p4 = FftPlan::new(4).unwrap();
    let mut p8 = FftPlan::new(8).unwrap();

    // Layout and window constructors.
    assert!(matches!(
        FrameLayout::new(shape, 1e-4, 7e-4, 4e-3, 10.0),
        Err(Error::FramePeriodTooShort { .. })
    ));
    assert!(matches!(
        FrameLayout::new(shape, 0.0, 5e-3, 4e-3, 10.0),
        Err(Error::NotPositive { .. })
    ));
    assert!(matches!(
        FrameLayout::new(CubeShape { chirps: 0, ..shape }, 1e-4, 5e-3, 4e-3, 10.0),
        Err(Error::ZeroCount { .. })
    ));
    assert!(matches!(
        SlidingWindow::with_overlap(0, 0),
        Err(Error::ZeroCount { .. })
    ));
    assert!(matches!(
        SlidingWindow { len: 4, hop: 0 }.place(&layout, 3),
        Err(Error::ZeroCount { parameter: "hop" })
    ));
    // With gaps a window may not exceed a frame's chirps; continuously it may.
    assert!(
        matches!(SlidingWindow { len: 9, hop: 1 }.place(&layout, 3), Err(Error::OutOfRange { max, .. }) if max == 8.0)
    );
    let cont = FrameLayout::new(shape, 1e-4, 8e-4, 4e-3, 10.0).unwrap();
    assert_eq!(
        SlidingWindow { len: 9, hop: 1 }
            .place(&cont, 3)
            .unwrap()
            .columns(),
        16
    );
    assert!(
        matches!(SlidingWindow { len: 25, hop: 1 }.place(&cont, 3), Err(Error::OutOfRange { max, .. }) if max == 24.0)
    );
    buffer_error(layout.frame_count(frames.len() - 1), "frames");
    assert!(matches!(
        layout.frame_count(0),
        Err(Error::ZeroCount { .. })
    ));

    // Range-time.
    let mut row = [ZERO; 8];
    let mut out = vec![0.0_f32; 24 * 8];
    let spec = RangeTimeSpec {
        range_window: &w4,
        chirps_per_row: 1,
    };
    assert!(md::range_time(&layout, &frames, &spec, &mut p8, &mut row, &mut out).is_ok());
    buffer_error(
        md::range_time(&layout, &frames[1..], &spec, &mut p8, &mut row, &mut out),
        "frames",
    );
    buffer_error(
        md::range_time(&layout, &frames, &spec, &mut p8, &mut row[..4], &mut out),
        "row",
    );
    buffer_error(
        md::range_time(&layout, &frames, &spec, &mut p8, &mut row, &mut out[1..]),
        "range-time map",
    );
    let bad = RangeTimeSpec {
        range_window: &w8,
        ..spec
    };
    buffer_error(
        md::range_time(&layout, &frames, &bad, &mut p8, &mut row, &mut out),
        "range window",
    );
    let bad = RangeTimeSpec {
        chirps_per_row: 3,
        ..spec
    };
    assert!(matches!(
        md::range_time(&layout, &frames, &bad, &mut p8, &mut row, &mut out),
        Err(Error::Inconsistent { .. })
    ));
    let bad = RangeTimeSpec {
        chirps_per_row: 0,
        ..spec
    };
    assert!(matches!(
        md::range_time(&layout, &frames, &bad, &mut p8, &mut row, &mut out),
        Err(Error::ZeroCount { .. })
    ));
    let mut p2 = FftPlan::new(2).unwrap();
    assert!(matches!(
        md::range_time(&layout, &frames, &spec, &mut p2, &mut row[..2], &mut out),
        Err(Error::OutOfRange {
            parameter: "range FFT length",
            ..
        })
    ));

    // Time-Doppler.
    let spec = TimeDopplerSpec {
        range_window: &w4,
        doppler_window: &w8,
        gate: RangeSelection::All,
        neighbours: 1,
    };
    let (mut cube, mut col, mut pw) = (vec![ZERO; 8 * 2 * 4], [ZERO; 8], vec![0.0; 4 * 8]);
    let mut out = vec![0.0_f32; 3 * 8];
    let mut picks = [TimeDopplerPick::default(); 3];
    {
        let mut work = TimeDopplerWork {
            range_plan: &mut p4,
            doppler_plan: &mut p8,
            range_cube: &mut cube,
            column: &mut col,
            power: &mut pw,
        };
        assert!(md::time_doppler(&layout, &frames, &spec, &mut work, &mut out, &mut picks).is_ok());
        buffer_error(
            md::time_doppler(
                &layout,
                &frames,
                &spec,
                &mut work,
                &mut out[1..],
                &mut picks,
            ),
            "time-Doppler map",
        );
        buffer_error(
            md::time_doppler(
                &layout,
                &frames,
                &spec,
                &mut work,
                &mut out,
                &mut picks[1..],
            ),
            "picks",
        );
        buffer_error(
            md::time_doppler_frame(&layout, &frames[..10], &spec, &mut work, &mut out[..8]),
            "frame",
        );
        buffer_error(
            md::time_doppler_frame(&layout, &frames[..64], &spec, &mut work, &mut out[..7]),
            "time-Doppler column",
        );
        let bad = TimeDopplerSpec {
            doppler_window: &w4,
            ..spec
        };
        buffer_error(
            md::time_doppler(&layout, &frames, &bad, &mut work, &mut out, &mut picks),
            "Doppler window",
        );
        let bad = TimeDopplerSpec {
            gate: RangeSelection::Gate {
                min_m: 20.0,
                max_m: 30.0,
            },
            ..spec
        };
        assert!(matches!(
            md::time_doppler(&layout, &frames, &bad, &mut work, &mut out, &mut picks),
            Err(Error::OutOfRange { .. })
        ));
    }
    for (which, len) in [
        ("range cube", 63),
        ("column", 7),
        ("range-Doppler power", 31),
    ] {
        let mut cube = vec![ZERO; if which == "range cube" { len } else { 64 }];
        let mut col = vec![ZERO; if which == "column" { len } else { 8 }];
        let mut pw = vec![
            0.0;
            if which == "range-Doppler power" {
                len
            } else {
                32
            }
        ];
        let mut work = TimeDopplerWork {
            range_plan: &mut p4,
            doppler_plan: &mut p8,
            range_cube: &mut cube,
            column: &mut col,
            power: &mut pw,
        };
        buffer_error(
            md::time_doppler(&layout, &frames, &spec, &mut work, &mut out, &mut picks),
            which,
        );
    }

    // Spectrogram (gapped layout: windows within a frame).
    let spec = SpectrogramSpec {
        range_window: &w4,
        range: RangeSelection::Bins { first: 1, last: 2 },
        window: &w4,
        hop: 2,
    };
    let series_len = spec.series_len(&layout, 3, 4).unwrap();
    assert_eq!(series_len, 2 * 2 * 3 * 8);
    let (mut row, mut series, mut col) = ([ZERO; 4], vec![ZERO; series_len], [ZERO; 8]);
    let columns = 3 * ((8 - 4) / 2 + 1);
    let mut out = vec![0.0_f32; columns * 8];
    {
        let mut work = SpectrogramWork {
            range_plan: &mut p4,
            doppler_plan: &mut p8,
            row: &mut row,
            series: &mut series,
            column: &mut col,
        };
        assert!(md::doppler_time(&layout, &frames, &spec, &mut work, &mut out).is_ok());
        buffer_error(
            md::doppler_time(&layout, &frames, &spec, &mut work, &mut out[8..]),
            "spectrogram",
        );
        let bad = SpectrogramSpec { hop: 0, ..spec };
        assert!(matches!(
            md::doppler_time(&layout, &frames, &bad, &mut work, &mut out),
            Err(Error::ZeroCount { parameter: "hop" })
        ));
        let bad = SpectrogramSpec {
            window: &[],
            ..spec
        };
        assert!(matches!(
            md::doppler_time(&layout, &frames, &bad, &mut work, &mut out),
            Err(Error::ZeroCount { .. })
        ));
        let long = [1.0_f32; 9];
        let bad = SpectrogramSpec {
            window: &long,
            ..spec
        };
        assert!(matches!(
            md::doppler_time(&layout, &frames, &bad, &mut work, &mut out),
            Err(Error::OutOfRange { .. })
        ));
        let bad = SpectrogramSpec {
            range: RangeSelection::Bins { first: 1, last: 3 },
            ..spec
        };
        buffer_error(
            md::doppler_time(&layout, &frames, &bad, &mut work, &mut out),
            "series",
        );
    }
    {
        // An STFT plan shorter than the window.
        let mut work = SpectrogramWork {
            range_plan: &mut p4,
            doppler_plan: &mut p2,
            row: &mut row,
            series: &mut series,
            column: &mut col[..2],
        };
        assert!(matches!(
            md::doppler_time(&layout, &frames, &spec, &mut work, &mut out),
            Err(Error::OutOfRange {
                parameter: "STFT length",
                ..
            })
        ));
    }
    {
        let mut work = SpectrogramWork {
            range_plan: &mut p4,
            doppler_plan: &mut p8,
            row: &mut row[..3],
            series: &mut series,
            column: &mut col,
        };
        buffer_error(
            md::doppler_time(&layout, &frames, &spec, &mut work, &mut out),
            "row",
        );
    }

    // CPI sequence.
    let spec = CpiSpec {
        range_window: &w4,
        doppler_window: &w4,
        hop: 4,
    };
    let (mut cube, mut col) = (vec![ZERO; 4 * 2 * 4], [ZERO; 8]);
    let mut out = vec![0.0_f32; 6 * 8 * 4];
    let mut work = CpiWork {
        range_plan: &mut p4,
        doppler_plan: &mut p8,
        range_cube: &mut cube,
        column: &mut col,
    };
    assert!(md::range_doppler_sequence(&layout, &frames, &spec, &mut work, &mut out).is_ok());
    buffer_error(
        md::range_doppler_sequence(&layout, &frames, &spec, &mut work, &mut out[1..]),
        "range-Doppler sequence",
    );
    let bad = CpiSpec { hop: 0, ..spec };
    assert!(matches!(
        md::range_doppler_sequence(&layout, &frames, &bad, &mut work, &mut out),
        Err(Error::ZeroCount { parameter: "hop" })
    ));
    let bad = CpiSpec {
        doppler_window: &[1.0; 9],
        ..spec
    };
    assert!(matches!(
        md::range_doppler_sequence(&layout, &frames, &bad, &mut work, &mut out),
        Err(Error::OutOfRange { .. })
    ));
    let bad = CpiSpec {
        doppler_window: &w8,
        ..spec
    };
    buffer_error(
        md::range_doppler_sequence(&layout, &frames, &bad, &mut work, &mut out),
        "range cube",
    );
    let bad = CpiSpec {
        range_window: &w8,
        ..spec
    };
    buffer_error(
        md::range_doppler_sequence(&layout, &frames, &bad, &mut work, &mut out),
        "range window",
    );

    // Owned types reject the same inputs.
    let opts = SpectrogramOptions {
        hop: Some(0),
        ..SpectrogramOptions::default()
    };
    assert!(matches!(
        Spectrogram::compute(&layout, &frames, &opts),
        Err(Error::ZeroCount { parameter: "hop" })
    ));
    let opts = SpectrogramOptions {
        window_len: Some(16),
        ..SpectrogramOptions::default()
    };
    assert!(matches!(
        Spectrogram::compute(&layout, &frames, &opts),
        Err(Error::OutOfRange { .. })
    ));
    let opts = CpiOptions {
        cpi_len: Some(0),
        ..CpiOptions::default()
    };
    assert!(matches!(
        RangeDopplerSequence::compute(&layout, &frames, &opts),
        Err(Error::ZeroCount { .. })
    ));
    buffer_error(
        TimeDopplerMap::compute(&layout, &frames[3..], &TimeDopplerOptions::default()),
        "frames",
    );
    buffer_error(
        RangeTimeMap::compute(&layout, &frames[3..], &RangeTimeOptions::default()),
        "frames",
    );
}
