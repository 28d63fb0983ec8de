//! Arbitrary numbers (every f64 bit pattern: NaN, ±Inf, subnormals, huge)
//! → `Waveform::new`, `AntennaArray::new`, `FrontEnd::new`,
//! `RadarConfig::new`: a typed error or a valid value whose derived figures
//! are finite, never a panic.

#![no_main]

use beatsim::{
    AntennaArray, FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Sweep, Vec3, Waveform,
    WaveformSpec,
};
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;

/// An f64 that is often a plausible radar value and sometimes any bit pattern.
fn number(u: &mut Unstructured, typical: f64) -> Result<f64> {
    Ok(match u.int_in_range(0u8..=3)? {
        0 => f64::from_bits(u.arbitrary()?),
        1 => typical * f64::from(u.arbitrary::<i16>()?) / 1024.0,
        _ => typical * (1.0 + f64::from(u.arbitrary::<i8>()?) / 256.0),
    })
}

fn count(u: &mut Unstructured, typical: usize) -> Result<usize> {
    Ok(match u.int_in_range(0u8..=3)? {
        0 => u.arbitrary()?,
        1 => u.int_in_range(0..=4 * typical)?,
        _ => typical,
    })
}

fn spec(u: &mut Unstructured) -> Result<WaveformSpec> {
    let s2 = WaveformSpec::s2_table_2_1();
    Ok(WaveformSpec {
        start_frequency_hz: number(u, s2.start_frequency_hz)?,
        sweep: if u.arbitrary()? {
            Sweep::Slope {
                hz_per_s: number(u, 1e13)?,
            }
        } else {
            Sweep::RampBandwidth {
                hz: number(u, 2e9)?,
            }
        },
        chirp_duration_s: number(u, s2.chirp_duration_s)?,
        chirp_interval_s: number(u, s2.chirp_interval_s)?,
        adc_start_delay_s: number(u, 1e-6)?,
        sample_rate_hz: number(u, s2.sample_rate_hz)?,
        samples_per_chirp: count(u, s2.samples_per_chirp)?,
        chirps_per_frame: count(u, s2.chirps_per_frame)?,
        frame_period_s: number(u, s2.frame_period_s)?,
        wave_speed_mps: number(u, s2.wave_speed_mps)?,
    })
}

fn positions(u: &mut Unstructured) -> Result<Vec<Vec3>> {
    let n = u.int_in_range(0..=18)?;
    (0..n)
        .map(|_| {
            Ok(Vec3::new(
                number(u, 2.5e-3)?,
                number(u, 2.5e-3)?,
                number(u, 2.5e-3)?,
            ))
        })
        .collect()
}

fn check_waveform(w: &Waveform) {
    let figures = [
        ("slope", w.slope_hz_per_s()),
        ("idle", w.idle_time_s()),
        ("sample interval", w.sample_interval_s()),
        ("last sample", w.last_sample_time_s()),
        ("ramp bandwidth", w.ramp_bandwidth_hz()),
        ("sampled bandwidth", w.sampled_bandwidth_hz()),
        ("wavelength", w.wavelength_m()),
        ("centre frequency", w.centre_frequency_hz()),
        ("range resolution", w.range_resolution_m()),
        ("max range", w.max_range_m()),
        ("max range last bin", w.max_range_last_bin_m()),
        ("migration limit", w.range_migration_speed_limit_mps()),
        ("velocity resolution", w.velocity().resolution_mps()),
        ("nyquist speed", w.velocity().nyquist_speed_mps()),
    ];
    for (name, v) in figures {
        assert!(v.is_finite(), "{name} = {v} for a valid waveform {w:?}");
    }
}

fn run(u: &mut Unstructured) -> Result<()> {
    let waveform = Waveform::new(spec(u)?);
    if let Ok(w) = &waveform {
        check_waveform(w);
    }
    let array = AntennaArray::new(&positions(u)?, &positions(u)?);
    if let Ok(a) = &array {
        assert!(a.virtual_channels() >= 1);
    }
    let front_end = FrontEnd::new(FrontEndSpec {
        tx_power_w: number(u, 1e-2)?,
        rx_gain_db: number(u, 30.0)?,
        noise_figure_db: number(u, 10.0)?,
        noise_temperature_k: number(u, 290.0)?,
        load_resistance_ohm: number(u, 50.0)?,
    });
    if let Ok(fe) = &front_end {
        for (name, v) in [
            ("rx power gain", fe.rx_power_gain()),
            ("rx voltage gain", fe.rx_voltage_gain()),
            ("noise factor", fe.noise_factor()),
            ("noise variance at 1 MHz", fe.noise_variance_v2(1e6)),
        ] {
            assert!(v.is_finite(), "{name} = {v} for a valid front end {fe:?}");
        }
    }
    let mimo = match u.int_in_range(0u8..=3)? {
        0 => MimoScheme::Tdm,
        1 => MimoScheme::Ddm,
        2 => MimoScheme::Bpm,
        _ => MimoScheme::Fdm {
            carrier_step_hz: number(u, 1e9)?,
        },
    };
    if let (Ok(w), Ok(a), Ok(fe)) = (waveform, array, front_end) {
        if let Ok(cfg) = RadarConfig::new(w, a, mimo, fe) {
            let _ = cfg.raw_shape().checked_len();
            let _ = cfg.virtual_shape().checked_len();
            let v = cfg.velocity();
            assert!(v.nyquist_speed_mps().is_finite() && v.resolution_mps().is_finite());
        }
    }
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = run(&mut Unstructured::new(data));
});
