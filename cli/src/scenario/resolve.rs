//! Scenario file → [`Resolved`]: every field checked with its position in
//! the file, defaults applied, core types built.

use beatsim::array::{MAX_RX, MAX_TX};
use beatsim::constants::SPEED_OF_LIGHT_MPS;
use beatsim::effects::Effects;
use beatsim::frontend::{FrontEnd, FrontEndSpec};
use beatsim::geometry::{Orientation, Vec3};
use beatsim::pattern::{FieldOfView, Patch, TabulatedPattern};
use beatsim::processing::Window;
use beatsim::rcs::RcsModel;
use beatsim::target::PointTarget;
use beatsim::waveform::Sweep;
use beatsim::{AntennaArray, Complex, MimoScheme, OutOfBand, RadarConfig, WaveformSpec};
use beatsim_kernels::cfar::CfarKind;

use super::check::{Ctx, KeyPath, join, num};
use super::error::ScenarioError;
use super::file;
use super::locate::{DisplayPath, Key};
use super::model::*;

use Key::{Field as F, Index as I};

/// The largest seed: 2⁶³ − 1, the largest integer a TOML file (and so the
/// manifest's scenario) can hold.
pub const MAX_SEED: u64 = i64::MAX as u64;

/// Largest magnitude of a position component (scene and radar frames), m:
/// far beyond any radar range, and small enough that squared distances
/// stay finite.
pub const MAX_POSITION_M: f64 = 1e12;

/// Largest magnitude of a velocity component, m/s.
pub const MAX_SPEED_MPS: f64 = 1e8;

/// Largest |cos| of the angle between an orientation's `x_axis` and
/// `y_axis`: they must be orthogonal to this tolerance (the y axis is then
/// re-orthogonalised exactly).
pub const AXES_COS_TOLERANCE: f64 = 1e-6;

/// Window names accepted by `processing.*_window`.
pub const WINDOWS: [&str; 8] = [
    "rectangular",
    "hann",
    "hamming",
    "blackman",
    "blackman-harris",
    "nuttall",
    "taylor",
    "chebyshev",
];

/// The window called `name` (see [`WINDOWS`]); Taylor is n̄ = 5 at −35 dB,
/// Chebyshev −60 dB.
pub fn window_by_index(i: usize) -> Window {
    match i {
        0 => Window::Rectangular,
        1 => Window::Hann,
        2 => Window::Hamming,
        3 => Window::Blackman,
        4 => Window::BlackmanHarris,
        5 => Window::Nuttall,
        6 => Window::Taylor {
            nbar: 5,
            sidelobe_level_db: -35.0,
        },
        _ => Window::Chebyshev {
            sidelobe_level_db: -60.0,
        },
    }
}

fn core_err(ctx: &Ctx<'_>, path: &[Key], e: beatsim::Error) -> ScenarioError {
    ctx.err(path, format!("{}: {e}", DisplayPath(path)), None)
}

/// Resolves a parsed scenario; `ctx` gives the file name and text for
/// error positions.
///
/// # Errors
/// A [`ScenarioError`] at the first offending field.
pub fn resolve(ctx: &Ctx<'_>, s: &file::Scenario) -> Result<Resolved, ScenarioError> {
    let mut out_file = s.clone();
    let frames = s.frames.unwrap_or(1);
    if frames == 0 || frames > 100_000 {
        return Err(ctx.err(
            &[F("frames")],
            format!("frames = {frames} is out of range"),
            Some("allowed: an integer from 1 to 100000".into()),
        ));
    }
    let seed = s.seed.unwrap_or(1);
    if seed > MAX_SEED {
        return Err(ctx.err(
            &[F("seed")],
            format!("seed = {seed} is out of range"),
            Some(format!(
                "allowed: an integer from 0 to {MAX_SEED} (2^63 - 1, the largest TOML integer)"
            )),
        ));
    }
    out_file.frames = Some(frames);
    out_file.seed = Some(seed);

    // Waveform.
    let wp: KeyPath = vec![F("radar"), F("waveform")];
    let w = &s.radar.waveform;
    let at = |f: &'static str| join(&wp, &[F(f)]);
    let f0 = ctx.positive(&at("start_frequency_hz"), w.start_frequency_hz)?;
    let sweep = match (w.slope_hz_per_s, w.ramp_bandwidth_hz) {
        (Some(mu), None) => Sweep::Slope {
            hz_per_s: ctx.positive(&at("slope_hz_per_s"), mu)?,
        },
        (None, Some(b)) => Sweep::RampBandwidth {
            hz: ctx.positive(&at("ramp_bandwidth_hz"), b)?,
        },
        (None, None) => {
            return Err(ctx.err(
                &wp,
                "the waveform needs its sweep".into(),
                Some("give exactly one of `slope_hz_per_s` and `ramp_bandwidth_hz`".into()),
            ));
        }
        (Some(_), Some(_)) => {
            return Err(ctx.err(
                &at("ramp_bandwidth_hz"),
                "both `slope_hz_per_s` and `ramp_bandwidth_hz` are given".into(),
                Some("give exactly one of them (slope = bandwidth / chirp_duration_s)".into()),
            ));
        }
    };
    let tc = ctx.positive(&at("chirp_duration_s"), w.chirp_duration_s)?;
    let tp = ctx.positive(&at("chirp_interval_s"), w.chirp_interval_s)?;
    if tp < tc {
        return Err(ctx.err(
            &at("chirp_interval_s"),
            format!("chirp_interval_s = {tp} s is shorter than chirp_duration_s = {tc} s"),
            Some("the repetition interval Tp must be at least the ramp duration Tc".into()),
        ));
    }
    let adc_delay =
        ctx.non_negative(&at("adc_start_delay_s"), w.adc_start_delay_s.unwrap_or(0.0))?;
    let fs = ctx.positive(&at("sample_rate_hz"), w.sample_rate_hz)?;
    let ns = ctx.count(&at("samples_per_chirp"), w.samples_per_chirp, 2, 16384)?;
    let chirps = ctx.count(&at("chirps_per_frame"), w.chirps_per_frame, 1, 65536)?;
    let last_sample = adc_delay + (ns - 1) as f64 / fs;
    if last_sample > tc * (1.0 + 1e-9) {
        return Err(ctx.err(
            &at("samples_per_chirp"),
            format!(
                "the ADC window ends {:.3} µs after ramp start, beyond the ramp ({:.3} µs)",
                last_sample * 1e6,
                tc * 1e6
            ),
            Some(format!(
                "adc_start_delay_s + (samples_per_chirp − 1)/sample_rate_hz must be <= chirp_duration_s: \
                 at most {} samples at this rate and delay",
                ((tc - adc_delay) * fs).floor() as i64 + 1
            )),
        ));
    }
    let train = chirps as f64 * tp;
    let frame_period = w.frame_period_s.unwrap_or(train);
    ctx.positive(&at("frame_period_s"), frame_period)?;
    if frame_period < train * (1.0 - 1e-12) {
        return Err(ctx.err(
            &at("frame_period_s"),
            format!(
                "frame_period_s = {frame_period} s is shorter than the chirp train ({train} s)"
            ),
            Some("allowed: at least chirps_per_frame × chirp_interval_s".into()),
        ));
    }
    let c = ctx.positive(
        &at("wave_speed_mps"),
        w.wave_speed_mps.unwrap_or(SPEED_OF_LIGHT_MPS),
    )?;
    let spec = WaveformSpec {
        start_frequency_hz: f0,
        sweep,
        chirp_duration_s: tc,
        chirp_interval_s: tp,
        adc_start_delay_s: adc_delay,
        sample_rate_hz: fs,
        samples_per_chirp: ns,
        chirps_per_frame: chirps,
        frame_period_s: frame_period,
        wave_speed_mps: c,
    };
    let waveform = beatsim::Waveform::new(spec).map_err(|e| core_err(ctx, &wp, e))?;
    out_file.radar.waveform.adc_start_delay_s = Some(adc_delay);
    out_file.radar.waveform.frame_period_s = Some(frame_period);
    out_file.radar.waveform.wave_speed_mps = Some(c);

    // Antennas.
    let ap: KeyPath = vec![F("radar"), F("antennas")];
    let ant = s.radar.antennas.clone().unwrap_or_default();
    let layout = ant.layout.as_deref().unwrap_or("siso");
    let layouts = ["siso", "ula", "planar", "custom"];
    let kind = ctx.one_of(&join(&ap, &[F("layout")]), layout, &layouts)?;
    let lambda = waveform.wavelength_m();
    let count = |f: &'static str, v: &Option<usize>, max: usize| -> Result<usize, ScenarioError> {
        let v = ctx.required(&ap, f, v, &format!("for layout = \"{layout}\""))?;
        ctx.count(&join(&ap, &[F(f)]), v, 1, max)
    };
    let given = [
        ("tx", ant.tx.is_some()),
        ("rx", ant.rx.is_some()),
        ("tx_cols", ant.tx_cols.is_some()),
        ("tx_rows", ant.tx_rows.is_some()),
        ("rx_cols", ant.rx_cols.is_some()),
        ("rx_rows", ant.rx_rows.is_some()),
        ("tx_positions_m", ant.tx_positions_m.is_some()),
        ("rx_positions_m", ant.rx_positions_m.is_some()),
    ];
    let (fields, why): (&[&str], &str) = match kind {
        0 => (&[], "layout \"siso\" has one Tx and one Rx"),
        1 => (&["tx", "rx"], "layout \"ula\" takes only `tx` and `rx`"),
        2 => (
            &["tx_cols", "tx_rows", "rx_cols", "rx_rows"],
            "layout \"planar\" takes only `tx_cols`, `tx_rows`, `rx_cols` and `rx_rows`",
        ),
        _ => (
            &["tx_positions_m", "rx_positions_m"],
            "layout \"custom\" takes only `tx_positions_m` and `rx_positions_m`",
        ),
    };
    ctx.only(&ap, &given, fields, why)?;
    let array = match kind {
        0 => AntennaArray::siso(),
        1 => {
            let tx = count("tx", &ant.tx, MAX_TX)?;
            let rx = count("rx", &ant.rx, MAX_RX)?;
            AntennaArray::ula(tx, rx, lambda).map_err(|e| core_err(ctx, &ap, e))?
        }
        2 => {
            let tc_ = count("tx_cols", &ant.tx_cols, MAX_TX)?;
            let tr = count("tx_rows", &ant.tx_rows, MAX_TX)?;
            let rc = count("rx_cols", &ant.rx_cols, MAX_RX)?;
            let rr = count("rx_rows", &ant.rx_rows, MAX_RX)?;
            if tc_ * tr > MAX_TX || rc * rr > MAX_RX {
                return Err(ctx.err(
                    &ap,
                    format!("{} Tx and {} Rx elements", tc_ * tr, rc * rr),
                    Some(format!(
                        "allowed: at most {MAX_TX} Tx and {MAX_RX} Rx elements"
                    )),
                ));
            }
            AntennaArray::planar(tc_, tr, rc, rr, lambda).map_err(|e| core_err(ctx, &ap, e))?
        }
        _ => {
            let why = "for layout = \"custom\"";
            let txp = ctx.required(&ap, "tx_positions_m", &ant.tx_positions_m, why)?;
            let rxp = ctx.required(&ap, "rx_positions_m", &ant.rx_positions_m, why)?;
            let v = |name: &'static str, list: &[[f64; 3]], max: usize| {
                let p = join(&ap, &[F(name)]);
                if list.is_empty() || list.len() > max {
                    return Err(ctx.err(
                        &p,
                        format!("{} has {} elements", DisplayPath(&p), list.len()),
                        Some(format!("allowed: 1 to {max} positions [x, y, z] in metres")),
                    ));
                }
                list.iter()
                    .enumerate()
                    .map(|(i, e)| {
                        ctx.bounded3(&join(&p, &[I(i)]), *e, MAX_POSITION_M, " m")
                            .map(Vec3::from_array)
                    })
                    .collect::<Result<Vec<_>, _>>()
            };
            let t = v("tx_positions_m", &txp, MAX_TX)?;
            let r = v("rx_positions_m", &rxp, MAX_RX)?;
            AntennaArray::new(&t, &r).map_err(|e| core_err(ctx, &ap, e))?
        }
    };
    let tx_pattern = pattern(ctx, &join(&ap, &[F("tx_pattern")]), ant.tx_pattern.as_ref())?;
    let rx_pattern = pattern(ctx, &join(&ap, &[F("rx_pattern")]), ant.rx_pattern.as_ref())?;
    let mut ant_out = ant.clone();
    ant_out.layout = Some(layout.to_string());
    out_file.radar.antennas = Some(ant_out);

    // MIMO.
    let mp: KeyPath = vec![F("radar"), F("mimo")];
    let mimo_s = s.radar.mimo.clone().unwrap_or_default();
    let scheme_name = mimo_s.scheme.as_deref().unwrap_or("tdm");
    let scheme = match ctx.one_of(
        &join(&mp, &[F("scheme")]),
        scheme_name,
        &["tdm", "ddm", "bpm", "fdm"],
    )? {
        0 => MimoScheme::Tdm,
        1 => MimoScheme::Ddm,
        2 => MimoScheme::Bpm,
        _ => MimoScheme::Fdm {
            carrier_step_hz: ctx.non_negative(
                &join(&mp, &[F("carrier_step_hz")]),
                ctx.required(
                    &mp,
                    "carrier_step_hz",
                    &mimo_s.carrier_step_hz,
                    "for scheme = \"fdm\"",
                )?,
            )?,
        },
    };
    if !matches!(scheme, MimoScheme::Fdm { .. }) {
        ctx.forbidden(
            &mp,
            "carrier_step_hz",
            &mimo_s.carrier_step_hz,
            "only FDM uses a carrier step",
        )?;
    }
    let m = array.num_tx();
    if !matches!(scheme, MimoScheme::Fdm { .. }) && chirps % m != 0 {
        let lower = chirps / m * m;
        return Err(ctx.err(
            &at("chirps_per_frame"),
            format!(
                "chirps_per_frame = {chirps} is not divisible by the {m} transmitters: \
                 {} needs a whole number of chirps per Tx",
                scheme_name.to_uppercase()
            ),
            Some(format!(
                "use a multiple of {m}, e.g. {} or {}",
                if lower > 0 { lower } else { m },
                lower + m
            )),
        ));
    }
    if scheme == MimoScheme::Bpm && !m.is_power_of_two() {
        return Err(ctx.err(
            &join(&mp, &[F("scheme")]),
            format!("BPM needs a power-of-two number of transmitters, the array has {m}"),
            Some("use 1, 2, 4, 8 or 16 transmitters, or another scheme".into()),
        ));
    }
    let mut mimo_out = mimo_s.clone();
    mimo_out.scheme = Some(scheme_name.to_string());
    out_file.radar.mimo = Some(mimo_out);

    // Receiver and ADC.
    let rp: KeyPath = vec![F("radar"), F("receiver")];
    let rs = s.radar.receiver.clone().unwrap_or_default();
    let rat = |f: &'static str| join(&rp, &[F(f)]);
    let dp: KeyPath = vec![F("radar"), F("adc")];
    let adc_s = s.radar.adc.clone().unwrap_or_default();
    let bits = adc_s.bits.unwrap_or(16);
    if !(2..=16).contains(&bits) {
        return Err(ctx.err(
            &join(&dp, &[F("bits")]),
            format!("radar.adc.bits = {bits} is out of range"),
            Some("allowed: 2 to 16 (adc.bin stores int16)".into()),
        ));
    }
    let full_scale = ctx.positive(
        &join(&dp, &[F("full_scale_v")]),
        adc_s.full_scale_v.unwrap_or(1.0),
    )?;
    let noise_target = adc_s.noise_lsb_rms.unwrap_or(4.0);
    ctx.within(
        &join(&dp, &[F("noise_lsb_rms")]),
        noise_target,
        1e-3,
        1e4,
        " LSB",
    )?;
    let mut fe_spec = FrontEndSpec {
        tx_power_w: ctx.non_negative(&rat("tx_power_w"), rs.tx_power_w.unwrap_or(5e-3))?,
        rx_gain_db: 0.0,
        noise_figure_db: ctx.within(
            &rat("noise_figure_db"),
            rs.noise_figure_db.unwrap_or(12.0),
            0.0,
            100.0,
            " dB",
        )?,
        noise_temperature_k: ctx.positive(
            &rat("noise_temperature_k"),
            rs.noise_temperature_k.unwrap_or(290.0),
        )?,
        load_resistance_ohm: ctx.positive(
            &rat("load_resistance_ohm"),
            rs.load_resistance_ohm.unwrap_or(50.0),
        )?,
    };
    let unity = FrontEnd::new(fe_spec).map_err(|e| core_err(ctx, &rp, e))?;
    let lsb = full_scale / (1u64 << (bits - 1)) as f64;
    // Per-rail noise variance is half the complex variance.
    let rail_var_unity = unity.noise_variance_v2(fs) / 2.0;
    let rx_gain_db = match rs.rx_gain_db {
        Some(g) => ctx.within(&rat("rx_gain_db"), g, -100.0, 200.0, " dB")?,
        None => {
            let g = 10.0 * ((noise_target * lsb).powi(2) / rail_var_unity).log10();
            derived_gain(ctx, &dp, &adc_s, g, noise_target, full_scale)?
        }
    };
    fe_spec.rx_gain_db = rx_gain_db;
    let front_end = FrontEnd::new(fe_spec).map_err(|e| core_err(ctx, &rp, e))?;
    let noise_lsb_rms = (rail_var_unity * 10f64.powf(rx_gain_db / 10.0)).sqrt() / lsb;
    let noise = rs.noise.unwrap_or(true);
    let dither = adc_s.dither.unwrap_or(false);
    out_file.radar.receiver = Some(file::Receiver {
        tx_power_w: Some(fe_spec.tx_power_w),
        rx_gain_db: Some(rx_gain_db),
        noise_figure_db: Some(fe_spec.noise_figure_db),
        noise_temperature_k: Some(fe_spec.noise_temperature_k),
        load_resistance_ohm: Some(fe_spec.load_resistance_ohm),
        noise: Some(noise),
    });
    out_file.radar.adc = Some(file::Adc {
        bits: Some(bits),
        full_scale_v: Some(full_scale),
        noise_lsb_rms: Some(noise_lsb_rms),
        dither: Some(dither),
    });

    let config = RadarConfig::new(waveform, array, scheme, front_end)
        .map_err(|e| core_err(ctx, &[F("radar")], e))?;

    // Platform.
    let pp: KeyPath = vec![F("platform")];
    let ps = s.platform.clone().unwrap_or_default();
    let platform_orientation = orientation(
        ctx,
        &join(&pp, &[F("orientation")]),
        ps.orientation.as_ref(),
    )?;
    let motion = match &ps.waypoints {
        Some(wps) => {
            let why = "the waypoints set the position and velocity";
            ctx.forbidden(&pp, "position_m", &ps.position_m, why)?;
            ctx.forbidden(&pp, "velocity_mps", &ps.velocity_mps, why)?;
            let wpath = join(&pp, &[F("waypoints")]);
            if wps.is_empty() {
                return Err(ctx.err(
                    &wpath,
                    "platform.waypoints is empty".into(),
                    Some("give at least one { time_s, position_m }".into()),
                ));
            }
            let mut list = Vec::with_capacity(wps.len());
            for (i, wpt) in wps.iter().enumerate() {
                let e = join(&wpath, &[I(i)]);
                let t = ctx.finite(&join(&e, &[F("time_s")]), wpt.time_s)?;
                if let Some(&(prev, _)) = list.last() {
                    if t <= prev {
                        return Err(ctx.err(
                            &join(&e, &[F("time_s")]),
                            format!("waypoint time {t} s does not follow the previous {prev} s"),
                            Some("waypoint times must be strictly increasing".into()),
                        ));
                    }
                }
                let p = ctx.bounded3(
                    &join(&e, &[F("position_m")]),
                    wpt.position_m,
                    MAX_POSITION_M,
                    " m",
                )?;
                list.push((t, Vec3::from_array(p)));
            }
            Motion::Waypoints(list)
        }
        None => Motion::Linear {
            position_m: Vec3::from_array(ctx.bounded3(
                &join(&pp, &[F("position_m")]),
                ps.position_m.unwrap_or([0.0; 3]),
                MAX_POSITION_M,
                " m",
            )?),
            velocity_mps: Vec3::from_array(ctx.bounded3(
                &join(&pp, &[F("velocity_mps")]),
                ps.velocity_mps.unwrap_or([0.0; 3]),
                MAX_SPEED_MPS,
                " m/s",
            )?),
        },
    };

    // Targets.
    let mut targets = Vec::new();
    for (i, t) in s.targets.iter().enumerate() {
        let tp_: KeyPath = vec![F("targets"), I(i)];
        let position = ctx.bounded3(
            &join(&tp_, &[F("position_m")]),
            t.position_m,
            MAX_POSITION_M,
            " m",
        )?;
        let velocity = ctx.bounded3(
            &join(&tp_, &[F("velocity_mps")]),
            t.velocity_mps.unwrap_or([0.0; 3]),
            MAX_SPEED_MPS,
            " m/s",
        )?;
        let phase = ctx.finite(
            &join(&tp_, &[F("scattering_phase_deg")]),
            t.scattering_phase_deg.unwrap_or(0.0),
        )?;
        let o = orientation(
            ctx,
            &join(&tp_, &[F("orientation")]),
            t.orientation.as_ref(),
        )?;
        let rcs = rcs(ctx, &join(&tp_, &[F("rcs")]), &t.rcs)?;
        targets.push(NamedTarget {
            name: t.name.clone().unwrap_or_else(|| format!("target {i}")),
            target: PointTarget {
                position_m: Vec3::from_array(position),
                velocity_mps: Vec3::from_array(velocity),
                acceleration_mps2: Vec3::ZERO,
                orientation: o,
                rcs,
                scattering_phase_rad: phase.to_radians(),
            },
        });
    }

    // Explicit paths.
    let mut paths = Vec::new();
    for (i, p) in s.paths.iter().enumerate() {
        let base: KeyPath = vec![F("paths"), I(i)];
        let pat = |f: &'static str| join(&base, &[F(f)]);
        let range = ctx.non_negative(&pat("range_m"), p.range_m)?;
        let rate = ctx.finite(&pat("range_rate_mps"), p.range_rate_mps.unwrap_or(0.0))?;
        let az = ctx.within(
            &pat("azimuth_deg"),
            p.azimuth_deg.unwrap_or(0.0),
            -180.0,
            180.0,
            "°",
        )?;
        let el = ctx.within(
            &pat("elevation_deg"),
            p.elevation_deg.unwrap_or(0.0),
            -90.0,
            90.0,
            "°",
        )?;
        let magnitude = match (p.amplitude_v, p.received_power_dbm) {
            (Some(a), None) => ctx.non_negative(&pat("amplitude_v"), a)?,
            (None, Some(dbm)) => {
                let dbm = ctx.within(&pat("received_power_dbm"), dbm, -300.0, 100.0, " dBm")?;
                front_end.amplitude_v(10f64.powf(dbm / 10.0) * 1e-3)
            }
            (None, None) => {
                return Err(ctx.err(
                    &base,
                    "the path needs its strength".into(),
                    Some("give `amplitude_v` (V) or `received_power_dbm`".into()),
                ));
            }
            (Some(_), Some(_)) => {
                return Err(ctx.err(
                    &pat("received_power_dbm"),
                    "both `amplitude_v` and `received_power_dbm` are given".into(),
                    Some("give exactly one of them".into()),
                ));
            }
        };
        let phase = ctx.finite(&pat("phase_deg"), p.phase_deg.unwrap_or(0.0))?;
        paths.push(NamedPath {
            name: p.name.clone().unwrap_or_else(|| format!("path {i}")),
            range_m: range,
            range_rate_mps: rate,
            direction: Vec3::from_az_el(az.to_radians(), el.to_radians()),
            amplitude_v: Complex::from_polar(magnitude, phase.to_radians()),
        });
    }
    if targets.is_empty() && paths.is_empty() {
        return Err(ctx.err(
            &[],
            "the scenario has no targets and no paths".into(),
            Some("add a [[targets]] or [[paths]] table".into()),
        ));
    }

    let (processing, proc_file) = processing(ctx, s.processing.as_ref(), &config)?;
    out_file.processing = Some(proc_file);
    let (fidelity, out_of_band, fid_file) = fidelity(ctx, s.fidelity.as_ref())?;
    out_file.fidelity = Some(fid_file);

    let o = s.outputs.clone().unwrap_or_default();
    let outputs = OutputSettings {
        cube: o.cube.unwrap_or(true),
        virtual_cube: o.virtual_cube.unwrap_or(true),
        adc: o.adc.unwrap_or(true),
        plots: o.plots.unwrap_or(true),
        detections: o.detections.unwrap_or(true),
    };
    if outputs.adc && ns % 2 != 0 {
        return Err(ctx.err(
            &at("samples_per_chirp"),
            format!("samples_per_chirp = {ns} is odd, but adc.bin stores complex samples in pairs on two LVDS lanes"),
            Some("use an even sample count, or set outputs.adc = false".into()),
        ));
    }
    out_file.outputs = Some(file::Outputs {
        cube: Some(outputs.cube),
        virtual_cube: Some(outputs.virtual_cube),
        adc: Some(outputs.adc),
        plots: Some(outputs.plots),
        detections: Some(outputs.detections),
    });

    Ok(Resolved {
        name: s.name.clone().unwrap_or_else(|| "scenario".into()),
        description: s.description.clone().unwrap_or_default(),
        frames,
        seed,
        config,
        tx_pattern,
        rx_pattern,
        noise,
        adc: AdcSettings {
            bits,
            full_scale_v: full_scale,
            rx_gain_db,
            noise_lsb_rms,
            dither,
        },
        motion,
        orientation: platform_orientation,
        targets,
        paths,
        processing,
        fidelity,
        out_of_band,
        outputs,
        file: out_file,
        source: (ctx.file.to_string(), ctx.text.to_string()),
    })
}

/// The reason a field does not apply to a choice: what the choice takes.
fn fields_of(choice: &str, value: &str, fields: &[&str]) -> String {
    if fields.is_empty() {
        return format!("{choice} = \"{value}\" takes no other fields");
    }
    let list: Vec<String> = fields.iter().map(|f| format!("`{f}`")).collect();
    format!("{choice} = \"{value}\" takes only {}", list.join(", "))
}

/// The receiver gain derived from the ADC's noise target, checked against
/// the range a given `rx_gain_db` has; out of range, the error points at
/// the ADC field that caused it.
fn derived_gain(
    ctx: &Ctx<'_>,
    adc: &[Key],
    given: &file::Adc,
    gain_db: f64,
    noise_lsb_rms: f64,
    full_scale_v: f64,
) -> Result<f64, ScenarioError> {
    if gain_db.is_finite() && (-100.0..=200.0).contains(&gain_db) {
        return Ok(gain_db);
    }
    let field = if given.full_scale_v.is_some() || given.noise_lsb_rms.is_none() {
        "full_scale_v"
    } else {
        "noise_lsb_rms"
    };
    Err(ctx.err(
        &join(adc, &[F(field)]),
        format!(
            "with full_scale_v = {} V the receiver gain that puts thermal noise at \
             {} LSB rms would be {gain_db:.1} dB, outside -100 to 200 dB",
            num(full_scale_v),
            num(noise_lsb_rms)
        ),
        Some(
            "choose a full scale (or noise_lsb_rms) nearer the receiver's noise voltage, \
             or give radar.receiver.rx_gain_db"
                .into(),
        ),
    ))
}

fn pattern(
    ctx: &Ctx<'_>,
    base: &[Key],
    p: Option<&file::Pattern>,
) -> Result<PatternModel, ScenarioError> {
    let Some(p) = p else {
        return Ok(PatternModel::Isotropic);
    };
    let kinds = ["isotropic", "field_of_view", "patch", "tabulated"];
    let kind = ctx.one_of(&join(base, &[F("kind")]), &p.kind, &kinds)?;
    let given = [
        ("azimuth_fov_deg", p.azimuth_fov_deg.is_some()),
        ("elevation_fov_deg", p.elevation_fov_deg.is_some()),
        ("gain_dbi", p.gain_dbi.is_some()),
        ("peak_gain_dbi", p.peak_gain_dbi.is_some()),
        ("hpbw_azimuth_deg", p.hpbw_azimuth_deg.is_some()),
        ("hpbw_elevation_deg", p.hpbw_elevation_deg.is_some()),
        ("backlobe_db", p.backlobe_db.is_some()),
        ("azimuth_deg", p.azimuth_deg.is_some()),
        ("elevation_deg", p.elevation_deg.is_some()),
        ("gain_db", p.gain_db.is_some()),
    ];
    let fields: &[&str] = match kind {
        0 => &[],
        1 => &["azimuth_fov_deg", "elevation_fov_deg", "gain_dbi"],
        2 => &[
            "peak_gain_dbi",
            "hpbw_azimuth_deg",
            "hpbw_elevation_deg",
            "backlobe_db",
        ],
        _ => &["azimuth_deg", "elevation_deg", "gain_db"],
    };
    ctx.only(base, &given, fields, &fields_of("kind", &p.kind, fields))?;
    let why = format!("for kind = \"{}\"", p.kind);
    let at = |f: &'static str| join(base, &[F(f)]);
    let req = |f: &'static str, v: &Option<f64>| ctx.required(base, f, v, &why);
    let map = |e: beatsim::Error| core_err(ctx, base, e);
    Ok(match kind {
        0 => PatternModel::Isotropic,
        1 => {
            let az = ctx.within(
                &at("azimuth_fov_deg"),
                req("azimuth_fov_deg", &p.azimuth_fov_deg)?,
                1e-6,
                360.0,
                "°",
            )?;
            let el = ctx.within(
                &at("elevation_fov_deg"),
                req("elevation_fov_deg", &p.elevation_fov_deg)?,
                1e-6,
                180.0,
                "°",
            )?;
            let g = ctx.within(
                &at("gain_dbi"),
                p.gain_dbi.unwrap_or(0.0),
                -100.0,
                100.0,
                " dBi",
            )?;
            PatternModel::FieldOfView(
                FieldOfView::with_gain(az.to_radians(), el.to_radians(), 10f64.powf(g / 10.0))
                    .map_err(map)?,
            )
        }
        2 => {
            let g = ctx.within(
                &at("peak_gain_dbi"),
                req("peak_gain_dbi", &p.peak_gain_dbi)?,
                -100.0,
                100.0,
                " dBi",
            )?;
            let az = ctx.within(
                &at("hpbw_azimuth_deg"),
                req("hpbw_azimuth_deg", &p.hpbw_azimuth_deg)?,
                1e-3,
                179.9,
                "°",
            )?;
            let el = ctx.within(
                &at("hpbw_elevation_deg"),
                req("hpbw_elevation_deg", &p.hpbw_elevation_deg)?,
                1e-3,
                179.9,
                "°",
            )?;
            let back = ctx.within(
                &at("backlobe_db"),
                p.backlobe_db.unwrap_or(-20.0),
                -300.0,
                -3.02,
                " dB",
            )?;
            PatternModel::Patch(Patch::new(g, az.to_radians(), el.to_radians(), back).map_err(map)?)
        }
        _ => {
            let az: Vec<f64> = ctx
                .required(base, "azimuth_deg", &p.azimuth_deg, &why)?
                .iter()
                .map(|d| d.to_radians())
                .collect();
            let el: Vec<f64> = ctx
                .required(base, "elevation_deg", &p.elevation_deg, &why)?
                .iter()
                .map(|d| d.to_radians())
                .collect();
            let g = ctx.required(base, "gain_db", &p.gain_db, &why)?;
            TabulatedPattern::new(&az, &el, &g).map_err(map)?;
            PatternModel::Tabulated {
                azimuth_rad: az,
                elevation_rad: el,
                gain_db: g,
            }
        }
    })
}

fn orientation(
    ctx: &Ctx<'_>,
    base: &[Key],
    o: Option<&file::Orientation>,
) -> Result<Orientation, ScenarioError> {
    let Some(o) = o else {
        return Ok(Orientation::IDENTITY);
    };
    let angles = o.yaw_deg.is_some() || o.pitch_deg.is_some() || o.roll_deg.is_some();
    match (angles, o.x_axis, o.y_axis) {
        (false, Some(x), Some(y)) => {
            let x = Vec3::from_array(ctx.finite3(&join(base, &[F("x_axis")]), x)?);
            let y = Vec3::from_array(ctx.finite3(&join(base, &[F("y_axis")]), y)?);
            let cos = x.dot(y) / (x.norm() * y.norm());
            if cos.abs() > AXES_COS_TOLERANCE {
                return Err(ctx.err(
                    &join(base, &[F("y_axis")]),
                    format!(
                        "x_axis and y_axis are {:.6}° apart, not orthogonal",
                        cos.clamp(-1.0, 1.0).acos().to_degrees()
                    ),
                    Some(format!(
                        "the body axes must be orthogonal (|cos| of their angle at most {AXES_COS_TOLERANCE})"
                    )),
                ));
            }
            Orientation::from_axes(x, y).map_err(|e| {
                ctx.err(
                    base,
                    format!("the axes do not define an orientation: {e}"),
                    Some("x_axis and y_axis must be non-zero and orthogonal".into()),
                )
            })
        }
        (true, None, None) => {
            let a = |f: &'static str, v: Option<f64>| {
                ctx.finite(&join(base, &[F(f)]), v.unwrap_or(0.0))
            };
            Ok(Orientation::from_yaw_pitch_roll(
                a("yaw_deg", o.yaw_deg)?.to_radians(),
                a("pitch_deg", o.pitch_deg)?.to_radians(),
                a("roll_deg", o.roll_deg)?.to_radians(),
            ))
        }
        (false, None, None) => Ok(Orientation::IDENTITY),
        _ => Err(ctx.err(
            base,
            "the orientation mixes or half-gives its two forms".into(),
            Some("give either yaw_deg/pitch_deg/roll_deg, or both x_axis and y_axis".into()),
        )),
    }
}

fn rcs(ctx: &Ctx<'_>, base: &[Key], r: &file::Rcs) -> Result<RcsModel, ScenarioError> {
    let models = [
        "constant",
        "sphere",
        "flat_plate",
        "trihedral",
        "octahedral",
        "ellipsoid",
    ];
    let kind = ctx.one_of(&join(base, &[F("model")]), &r.model, &models)?;
    let given = [
        ("rcs_m2", r.rcs_m2.is_some()),
        ("rcs_dbsm", r.rcs_dbsm.is_some()),
        ("radius_m", r.radius_m.is_some()),
        ("width_m", r.width_m.is_some()),
        ("height_m", r.height_m.is_some()),
        ("edge_m", r.edge_m.is_some()),
        ("a_m", r.a_m.is_some()),
        ("b_m", r.b_m.is_some()),
        ("c_m", r.c_m.is_some()),
    ];
    let fields: &[&str] = match kind {
        0 => &["rcs_m2", "rcs_dbsm"],
        1 => &["radius_m"],
        2 => &["width_m", "height_m"],
        3 | 4 => &["edge_m"],
        _ => &["a_m", "b_m", "c_m"],
    };
    ctx.only(base, &given, fields, &fields_of("model", &r.model, fields))?;
    let why = format!("for model = \"{}\"", r.model);
    let len = |f: &'static str, v: &Option<f64>| -> Result<f64, ScenarioError> {
        let v = ctx.required(base, f, v, &why)?;
        ctx.positive(&join(base, &[F(f)]), v)
    };
    let map = |e: beatsim::Error| core_err(ctx, base, e);
    match kind {
        0 => {
            let m2 = match (r.rcs_m2, r.rcs_dbsm) {
                (Some(v), None) => ctx.non_negative(&join(base, &[F("rcs_m2")]), v)?,
                (None, Some(db)) => 10f64.powf(
                    ctx.within(&join(base, &[F("rcs_dbsm")]), db, -200.0, 100.0, " dBsm")? / 10.0,
                ),
                _ => {
                    return Err(ctx.err(
                        base,
                        "a constant RCS needs its value".into(),
                        Some("give exactly one of `rcs_m2` and `rcs_dbsm`".into()),
                    ));
                }
            };
            RcsModel::constant(m2).map_err(map)
        }
        1 => RcsModel::sphere(len("radius_m", &r.radius_m)?).map_err(map),
        2 => RcsModel::flat_plate(len("width_m", &r.width_m)?, len("height_m", &r.height_m)?)
            .map_err(map),
        3 => RcsModel::trihedral(len("edge_m", &r.edge_m)?).map_err(map),
        4 => RcsModel::octahedral(len("edge_m", &r.edge_m)?).map_err(map),
        _ => RcsModel::ellipsoid(
            len("a_m", &r.a_m)?,
            len("b_m", &r.b_m)?,
            len("c_m", &r.c_m)?,
        )
        .map_err(map),
    }
}

fn processing(
    ctx: &Ctx<'_>,
    p: Option<&file::Processing>,
    config: &RadarConfig,
) -> Result<(ProcessingSettings, file::Processing), ScenarioError> {
    let base: KeyPath = vec![F("processing")];
    let p = p.cloned().unwrap_or_default();
    let at = |f: &'static str| join(&base, &[F(f)]);
    let win = |f: &'static str,
               v: &Option<String>,
               default: &str|
     -> Result<(Window, String), ScenarioError> {
        let name = v.clone().unwrap_or_else(|| default.to_string());
        Ok((window_by_index(ctx.one_of(&at(f), &name, &WINDOWS)?), name))
    };
    let (rw, rwn) = win("range_window", &p.range_window, "hann")?;
    let (dw, dwn) = win("doppler_window", &p.doppler_window, "hann")?;
    let (aw, awn) = win("angle_window", &p.angle_window, "rectangular")?;
    let vshape = config.virtual_shape();
    let nr = p
        .range_fft_len
        .unwrap_or(vshape.samples.next_power_of_two());
    ctx.count(&at("range_fft_len"), nr, vshape.samples, 65536)?;
    let nd = p
        .doppler_fft_len
        .unwrap_or(vshape.chirps.next_power_of_two());
    ctx.count(&at("doppler_fft_len"), nd, vshape.chirps, 65536)?;
    let bf = p.beamformer.clone().unwrap_or_else(|| "bartlett".into());
    let capon = ctx.one_of(&at("beamformer"), &bf, &["bartlett", "capon"])? == 1;
    let loading = ctx.within(
        &at("capon_loading"),
        p.capon_loading.unwrap_or(1e-2),
        1e-9,
        1e9,
        "",
    )?;
    let tdm_comp = p.tdm_compensation.unwrap_or(true);
    let cbase = join(&base, &[F("cfar")]);
    let cf = p.cfar.clone().unwrap_or_default();
    let kind = cf.kind.clone().unwrap_or_else(|| "ca".into());
    let kind_i = ctx.one_of(
        &join(&cbase, &[F("kind")]),
        &kind,
        &["ca", "go", "so", "os"],
    )?;
    let guard = cf.guard_cells.unwrap_or([2, 2]);
    let training = cf.training_cells.unwrap_or([8, 4]);
    for (i, (g, n)) in guard.iter().zip(training).enumerate() {
        let axis_len = if i == 0 { nr } else { nd };
        let g = ctx.count(
            &join(&cbase, &[F("guard_cells"), I(i)]),
            *g,
            0,
            axis_len / 2,
        )?;
        ctx.count(
            &join(&cbase, &[F("training_cells"), I(i)]),
            n,
            usize::from(i == 0),
            axis_len / 2,
        )?;
        if i == 1 && 2 * (g + n) + 1 > nd {
            return Err(ctx.err(
                &join(&cbase, &[F("training_cells")]),
                format!(
                    "the CFAR window spans {} Doppler bins, the map has {nd}",
                    2 * (g + n) + 1
                ),
                Some(format!(
                    "guard + training cells in Doppler must be at most {}",
                    (nd - 1) / 2
                )),
            ));
        }
    }
    let pfa = ctx.within(
        &join(&cbase, &[F("pfa")]),
        cf.pfa.unwrap_or(1e-6),
        1e-15,
        0.5,
        "",
    )?;
    let n_train = crate::run::detect::training_cells(guard, training);
    let os_rank = if kind_i == 3 {
        let rank = cf
            .os_rank
            .unwrap_or(((3 * n_train) as f64 / 4.0).round().max(1.0) as usize);
        Some(ctx.count(&join(&cbase, &[F("os_rank")]), rank, 1, n_train)?)
    } else {
        ctx.forbidden(
            &cbase,
            "os_rank",
            &cf.os_rank,
            "only kind = \"os\" has a rank",
        )?;
        None
    };
    let cfar_kind = match (kind_i, os_rank) {
        (1, _) => CfarKind::GreatestOf,
        (2, _) => CfarKind::SmallestOf,
        (3, Some(rank)) => CfarKind::OrderStatistic { rank },
        _ => CfarKind::CellAveraging,
    };
    let settings = ProcessingSettings {
        range_window: rw,
        doppler_window: dw,
        angle_window: aw,
        range_fft_len: nr,
        doppler_fft_len: nd,
        capon_loading: capon.then_some(loading),
        tdm_compensation: tdm_comp,
        cfar_kind,
        guard_cells: guard,
        training_cells: training,
        pfa,
        group_peaks: cf.group_peaks.unwrap_or(true),
    };
    let out = file::Processing {
        range_window: Some(rwn),
        doppler_window: Some(dwn),
        angle_window: Some(awn),
        range_fft_len: Some(nr),
        doppler_fft_len: Some(nd),
        beamformer: Some(bf),
        capon_loading: Some(loading),
        tdm_compensation: Some(tdm_comp),
        cfar: Some(file::Cfar {
            kind: Some(kind),
            guard_cells: Some(guard),
            training_cells: Some(training),
            pfa: Some(pfa),
            os_rank,
            group_peaks: Some(cf.group_peaks.unwrap_or(true)),
        }),
    };
    Ok((settings, out))
}

fn fidelity(
    ctx: &Ctx<'_>,
    f: Option<&file::Fidelity>,
) -> Result<(FidelityMode, OutOfBand, file::Fidelity), ScenarioError> {
    let base: KeyPath = vec![F("fidelity")];
    let f = f.cloned().unwrap_or_default();
    let at = |k: &'static str| join(&base, &[F(k)]);
    let mode_name = f.mode.clone().unwrap_or_else(|| "auto".into());
    let mode_i = ctx.one_of(&at("mode"), &mode_name, &["auto", "exact", "custom"])?;
    let switches = [
        ("range_doppler_coupling", f.range_doppler_coupling),
        ("residual_video_phase", f.residual_video_phase),
        ("range_migration", f.range_migration),
        ("tdm_slot_timing", f.tdm_slot_timing),
        ("aperture_delay", f.aperture_delay),
    ];
    let mut out = file::Fidelity {
        mode: Some(mode_name.clone()),
        ..Default::default()
    };
    let mode = match mode_i {
        0 => {
            for (k, v) in switches {
                ctx.forbidden(&base, k, &v, "effect switches apply to mode = \"custom\"")?;
            }
            let t = ctx.within(
                &at("tolerance"),
                f.tolerance.unwrap_or(1e-4),
                1.2e-6,
                1.0,
                "",
            )?;
            out.tolerance = Some(t);
            FidelityMode::Auto { tolerance: t }
        }
        1 => {
            ctx.forbidden(
                &base,
                "tolerance",
                &f.tolerance,
                "mode = \"exact\" keeps every effect",
            )?;
            for (k, v) in switches {
                ctx.forbidden(&base, k, &v, "mode = \"exact\" keeps every effect")?;
            }
            FidelityMode::Exact
        }
        _ => {
            ctx.forbidden(
                &base,
                "tolerance",
                &f.tolerance,
                "mode = \"custom\" takes the effect switches, mode = \"auto\" a tolerance",
            )?;
            let on = |v: Option<bool>| v.unwrap_or(true);
            let e = Effects {
                range_doppler_coupling: on(f.range_doppler_coupling),
                residual_video_phase: on(f.residual_video_phase),
                range_migration: on(f.range_migration),
                tdm_slot_timing: on(f.tdm_slot_timing),
                aperture_delay: on(f.aperture_delay),
                range_acceleration: true,
                pair_range_rates: true,
                carrier_amplitudes: true,
            };
            out.range_doppler_coupling = Some(e.range_doppler_coupling);
            out.residual_video_phase = Some(e.residual_video_phase);
            out.range_migration = Some(e.range_migration);
            out.tdm_slot_timing = Some(e.tdm_slot_timing);
            out.aperture_delay = Some(e.aperture_delay);
            FidelityMode::Custom(e)
        }
    };
    let oob_name = f.out_of_band.clone().unwrap_or_else(|| "reject".into());
    let oob = match ctx.one_of(&at("out_of_band"), &oob_name, &["reject", "skip", "alias"])? {
        0 => OutOfBand::Reject,
        1 => OutOfBand::Skip,
        _ => OutOfBand::Alias,
    };
    out.out_of_band = Some(oob_name);
    Ok((mode, oob, out))
}
