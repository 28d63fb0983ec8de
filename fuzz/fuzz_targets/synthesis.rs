//! Arbitrary paths on a small S2 Table 2.1 radar (4 chirps × 32 samples,
//! 2 Tx × 2 Rx TDM): `Path::validate` never panics, and for valid paths the
//! exact f64 reference, the direct f32 synthesizer, the planner and the
//! chirp stream return a typed error or finite samples.
//!
//! Paths come in two flavours: any f64 bit pattern per field (validation
//! and the synthesizers must cope), and values mapped into a physical box
//! (range ≤ 100 m, |rate| ≤ 100 m/s, |amplitude| ≤ 1 V, unit direction) so
//! that most inputs reach the synthesis code. Finiteness is asserted when
//! the paths' amplitudes sum to at most 1e30 V (the f32 cubes hold 3.4e38).

#![no_main]

use std::sync::OnceLock;

use beatsim::reference::synthesize_raw;
use beatsim::synth::synthesize_raw_f32;
use beatsim::{
    AntennaArray, ChirpStream, Complex, Complex32, FrontEnd, FrontEndSpec, MimoScheme, OutOfBand,
    Path, Planner, RadarConfig, SynthesisOptions, Vec3, Waveform, WaveformSpec,
};
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;

fn config() -> &'static RadarConfig {
    static CONFIG: OnceLock<RadarConfig> = OnceLock::new();
    CONFIG.get_or_init(|| {
        let mut spec = WaveformSpec::s2_table_2_1();
        spec.chirps_per_frame = 4;
        spec.samples_per_chirp = 32;
        spec.frame_period_s = 4.0 * spec.chirp_interval_s;
        let w = Waveform::new(spec).expect("valid waveform");
        let a = AntennaArray::ula(2, 2, w.wavelength_m()).expect("valid array");
        let fe = FrontEnd::new(FrontEndSpec::default()).expect("valid front end");
        RadarConfig::new(w, a, MimoScheme::Tdm, fe).expect("valid config")
    })
}

/// A number in `[-scale, scale]`.
fn bounded(u: &mut Unstructured, scale: f64) -> Result<f64> {
    Ok(scale * f64::from(u.arbitrary::<i32>()?) / f64::from(i32::MAX))
}

fn raw(u: &mut Unstructured) -> Result<f64> {
    Ok(f64::from_bits(u.arbitrary()?))
}

fn path(u: &mut Unstructured) -> Result<Path> {
    let mut p = Path::far_field(1.0, 0.0, Complex::new(1.0, 0.0), Vec3::X).expect("valid path");
    if u.arbitrary()? {
        p.range_m = raw(u)?;
        p.range_rate_mps = raw(u)?;
        p.amplitude_v = Complex::new(raw(u)?, raw(u)?);
        p.direction = Vec3::new(raw(u)?, raw(u)?, raw(u)?);
        p.motion.range_acceleration_mps2 = raw(u)?;
    } else {
        p.range_m = bounded(u, 100.0)?.abs();
        p.range_rate_mps = bounded(u, 100.0)?;
        p.amplitude_v = Complex::new(bounded(u, 1.0)?, bounded(u, 1.0)?);
        let d = Vec3::new(bounded(u, 1.0)?, bounded(u, 1.0)?, bounded(u, 1.0)?);
        p.direction = d.try_normalize().unwrap_or(Vec3::X);
        p.motion.range_acceleration_mps2 = bounded(u, 50.0)?;
    }
    Ok(p)
}

fn finite32(cube: &[Complex32]) -> bool {
    cube.iter().all(|v| v.re.is_finite() && v.im.is_finite())
}

fn run(u: &mut Unstructured) -> Result<()> {
    let cfg = config();
    let n = u.int_in_range(1..=3)?;
    let paths: Vec<Path> = (0..n).map(|_| path(u)).collect::<Result<_>>()?;
    let valid: Vec<Path> = paths
        .iter()
        .filter(|p| p.validate().is_ok())
        .copied()
        .collect();
    if valid.is_empty() {
        return Ok(());
    }
    let options = SynthesisOptions {
        out_of_band: match u.int_in_range(0u8..=2)? {
            0 => OutOfBand::Reject,
            1 => OutOfBand::Skip,
            _ => OutOfBand::Alias,
        },
        ..SynthesisOptions::default()
    };
    let check = valid.iter().map(|p| p.amplitude_v.norm()).sum::<f64>() <= 1e30;
    let len = cfg.raw_shape().len();

    let mut exact = vec![Complex::new(0.0, 0.0); len];
    if synthesize_raw(cfg, &valid, options, &mut exact).is_ok() && check {
        assert!(
            exact.iter().all(|v| v.re.is_finite() && v.im.is_finite()),
            "exact: {valid:?}"
        );
    }
    let mut direct = vec![Complex32::new(0.0, 0.0); len];
    if synthesize_raw_f32(cfg, &valid, options, &mut direct).is_ok() && check {
        assert!(finite32(&direct), "direct: {valid:?}");
    }
    let mut planned = vec![Complex32::new(0.0, 0.0); len];
    if let Ok(report) = Planner::new().synthesize(cfg, &valid, options, &mut planned) {
        assert!(report.plan.error_bound().is_finite() || !check);
        if check {
            assert!(finite32(&planned), "planner: {valid:?}");
        }
    }
    if let Ok(mut stream) = ChirpStream::new(cfg, &valid, options) {
        let mut chirp = vec![Complex32::new(0.0, 0.0); stream.chirp_len()];
        while let Ok(Some(_)) = stream.next_chirp(&mut chirp) {
            if check {
                assert!(finite32(&chirp), "stream: {valid:?}");
            }
        }
    }
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = run(&mut Unstructured::new(data));
});
