//! `beatsim design` (chirp design from requirements, S2 section 2.3, via
//! [`beatsim::design`]) and `beatsim budget` (the radar range equation,
//! S2 section 2.4, via [`beatsim::budget`]). Their defaults are the seed's
//! worked examples: S2 Table 2.1 and S2 Table 2.2.

use std::io::Write;

use beatsim::budget::{BudgetTarget, LinkBudget, LinkBudgetTable};
use beatsim::design::{self, Choice, Requirements};
use clap::Args;

use crate::error::CliError;

/// Help text of `beatsim design`: the S2 Table 2.1 worked example.
pub const DESIGN_EXAMPLE: &str = "\
Worked example (S2 section 2.3, Table 2.1): the default requirements are
S2's (range resolution 0.1 m, velocity resolution 0.5 m/s, 10 m, 5 m/s,
60 GHz, Tp/Tc = 1.1, c = 3e8 m/s), and

  beatsim design --bandwidth 2e9 --chirp-interval 220e-6 --chirps 32 --samples 256

reproduces S2 Table 2.1: Tc = 200 us, fs = 1.28 MHz, range resolution
0.075 m, maximum range 19.2 m, velocity resolution 0.3551 m/s, velocity
grid [-5.68, 5.33] m/s. Without a choice, the tool picks B and Tp at their
bounds and powers of two for N and Ns. The [radar.waveform] table it
prints goes straight into a scenario file.";

/// Help text of `beatsim budget`: the S2 Table 2.2 worked example.
pub const BUDGET_EXAMPLE: &str = "\
Worked example (S2 section 2.4, Table 2.2): with no options the budget is
S2's: five 0.2 m trihedral reflectors (24.3 dBsm) at 10.10, 11.92, 12.73,
13.28 and 14.61 m, 60 GHz, 0 dBi antennas, noise figure 12 dB, -174 dBm/Hz
over 1.28 MHz, G_FFT = 39 dB and a target SNR of 15 dB. It prints path
losses of -94.87 ... -101.28 dB and minimal TX powers of -30.06 ... -23.64
dBm (0.99 ... 4.32 uW). S2 lists -23.65 for the last: the exact value is
-23.644996 dBm, which S2's sum of rounded terms puts just below -23.645;
the tool carries full precision (--decimals 6 shows it):

  beatsim budget
  beatsim budget --range 10.10 --range 14.61 --tx-power-dbm 7";

/// Options of `beatsim design`.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct DesignArgs {
    /// Required range resolution, m.
    #[arg(long, default_value_t = 0.1)]
    pub range_resolution: f64,
    /// Required velocity resolution, m/s.
    #[arg(long, default_value_t = 0.5)]
    pub velocity_resolution: f64,
    /// Maximum range, m.
    #[arg(long, default_value_t = 10.0)]
    pub max_range: f64,
    /// Maximum radial speed, m/s.
    #[arg(long, default_value_t = 5.0)]
    pub max_speed: f64,
    /// Carrier (ramp start) frequency, Hz.
    #[arg(long, default_value_t = 60e9)]
    pub carrier: f64,
    /// Tp/Tc, chirp repetition interval over chirp duration (≥ 1).
    #[arg(long, default_value_t = 1.1)]
    pub ratio: f64,
    /// Propagation speed, m/s (S2 uses 3e8).
    #[arg(long, default_value_t = 3e8)]
    pub wave_speed: f64,
    /// Chosen bandwidth B, Hz (default: the lower bound).
    #[arg(long)]
    pub bandwidth: Option<f64>,
    /// Chosen chirp repetition interval Tp, s (default: the upper bound).
    #[arg(long)]
    pub chirp_interval: Option<f64>,
    /// Chosen chirps per frame N (default: a power of two within the bounds).
    #[arg(long)]
    pub chirps: Option<usize>,
    /// Chosen samples per chirp Ns (default: the next power of two).
    #[arg(long)]
    pub samples: Option<usize>,
}

/// Options of `beatsim budget`.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct BudgetArgs {
    /// Target range, m (repeat for more columns; default S2 Table 2.2's).
    #[arg(long = "range")]
    pub ranges: Vec<f64>,
    /// Target RCS, dBsm.
    #[arg(long, default_value_t = 24.3, allow_negative_numbers = true)]
    pub rcs_dbsm: f64,
    /// SNR the minimal TX power must reach, dB.
    #[arg(long, default_value_t = 15.0, allow_negative_numbers = true)]
    pub target_snr: f64,
    /// TX power to evaluate the SNR at, dBm (default: the minimal one).
    #[arg(long, allow_negative_numbers = true)]
    pub tx_power_dbm: Option<f64>,
    /// TX antenna gain, dBi.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub tx_gain: f64,
    /// RX antenna gain, dBi.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub rx_gain: f64,
    /// Carrier frequency, Hz.
    #[arg(long, default_value_t = 60e9)]
    pub frequency: f64,
    /// Propagation speed, m/s (S2 uses 3e8).
    #[arg(long, default_value_t = 3e8)]
    pub wave_speed: f64,
    /// Receiver noise figure, dB.
    #[arg(long, default_value_t = 12.0)]
    pub noise_figure: f64,
    /// Thermal noise density, dBm/Hz (S2 rounds kT0 to -174).
    #[arg(long, default_value_t = -174.0, allow_negative_numbers = true)]
    pub noise_density: f64,
    /// Noise bandwidth (the ADC sample rate), Hz.
    #[arg(long, default_value_t = 1.28e6)]
    pub noise_bandwidth: f64,
    /// Processing gain G_FFT, dB (S2 rounds 10 log10(32·256) = 39.13 to 39).
    #[arg(long, default_value_t = 39.0, allow_negative_numbers = true)]
    pub processing_gain: f64,
    /// Decimals printed.
    #[arg(long, default_value_t = 2)]
    pub decimals: usize,
}

fn bad(e: beatsim::Error) -> CliError {
    CliError::Usage(e.to_string())
}

fn out(w: &mut dyn Write, s: String) -> Result<(), CliError> {
    w.write_all(s.as_bytes())
        .map_err(|e| CliError::io("<stdout>", e))
}

/// `v` in scientific notation with at most 12 significant digits and no
/// trailing zeros: `2e-4` for `1.9999999999999998e-4`, `2.2727272727e-4`
/// for `2.27272727272727e-4`.
pub fn short_e(v: f64) -> String {
    let full = format!("{v:.11e}");
    match full.split_once('e') {
        Some((mantissa, exponent)) => {
            let m = mantissa.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{exponent}")
        }
        None => full,
    }
}

/// The `[radar.waveform]` table `design` prints, checked by resolving it
/// in a scenario (one explicit path) so that it is one a scenario accepts.
///
/// # Errors
/// [`CliError::Usage`] with the scenario's complaint when it rejects the
/// table.
fn checked_waveform_table(table: &str) -> Result<(), CliError> {
    let text = format!("{table}\n[[paths]]\nrange_m = 1.0\namplitude_v = 1e-3\n");
    crate::scenario::load_str("design", &text).map_err(|e| {
        CliError::Usage(format!(
            "the design is not one a scenario accepts: {}{}; relax the requirements \
             (range resolution, maximum range, velocity resolution) or choose another \
             --bandwidth, --chirp-interval, --chirps or --samples",
            e.message,
            e.help.map(|h| format!(" ({h})")).unwrap_or_default()
        ))
    })?;
    Ok(())
}

/// `beatsim design`.
///
/// # Errors
/// [`CliError::Usage`] for requirements or a choice that violate a bound
/// (the message names the bound), or a design whose `[radar.waveform]`
/// table a scenario would reject (nothing is printed then).
pub fn design(a: &DesignArgs, w: &mut dyn Write) -> Result<(), CliError> {
    let req = Requirements {
        range_resolution_m: a.range_resolution,
        velocity_resolution_mps: a.velocity_resolution,
        max_range_m: a.max_range,
        max_speed_mps: a.max_speed,
        carrier_frequency_hz: a.carrier,
        interval_to_duration_ratio: a.ratio,
        wave_speed_mps: a.wave_speed,
    };
    let b = design::bounds(&req).map_err(bad)?;
    // The report is printed once the whole design, the table included,
    // has been checked.
    let mut report = String::new();
    report.push_str(&format!(
            "requirements: range resolution {} m, velocity resolution {} m/s, max range {} m, max speed {} m/s, carrier {} GHz, Tp/Tc = {}, c = {} m/s\n",
            a.range_resolution,
            a.velocity_resolution,
            a.max_range,
            a.max_speed,
            a.carrier / 1e9,
            a.ratio,
            a.wave_speed
    ));
    report.push_str(&format!(
        "step 1 (S2 eqs 2.33, 2.34): bandwidth B >= {:.4} GHz, chirp interval Tp <= {:.3} us\n",
        b.min_bandwidth_hz / 1e9,
        b.max_chirp_interval_s * 1e6
    ));
    let bandwidth = a.bandwidth.unwrap_or(b.min_bandwidth_hz);
    let tp = a.chirp_interval.unwrap_or(b.max_chirp_interval_s);
    let cb = design::chirp_bounds(&req, bandwidth, tp).map_err(bad)?;
    report.push_str(&format!(
            "step 2 (S2 eqs 2.35-2.38) for B = {:.4} GHz, Tp = {:.3} us: {:.2} <= N <= {:.2} chirps, Tc = Tp/{} = {:.3} us, Ns >= {:.2} samples\n",
            bandwidth / 1e9,
            tp * 1e6,
            cb.min_chirps,
            cb.max_chirps,
            a.ratio,
            cb.chirp_duration_s * 1e6,
            cb.min_samples_per_chirp
    ));
    let chirps = a.chirps.unwrap_or_else(|| {
        let p = cb.min_chirp_count().max(1).next_power_of_two();
        if p <= cb.max_chirp_count() {
            p
        } else {
            cb.min_chirp_count()
        }
    });
    let samples = a
        .samples
        .unwrap_or_else(|| cb.min_samples_count().max(2).next_power_of_two());
    let choice = Choice {
        bandwidth_hz: bandwidth,
        chirp_interval_s: tp,
        chirps,
        samples_per_chirp: samples,
    };
    let d = design::design(&req, &choice).map_err(bad)?;
    let wf = d.waveform();
    report.push_str(&format!(
            "step 3 (S2 eqs 2.39-2.44, 2.26): N = {chirps}, Ns = {samples}: fs = {:.4} MHz, range resolution {:.4} m, max range {:.3} m (last bin {:.3} m), \
         velocity resolution {:.4} m/s, velocity grid [{:.4}, {:.4}] m/s, range-migration limit {:.3} m/s\n\n",
            d.sample_rate_hz() / 1e6,
            d.range_resolution_m(),
            d.max_range_m(),
            d.max_range_last_bin_m(),
            d.velocity_resolution_mps(),
            d.min_velocity_mps(),
            d.max_velocity_mps(),
            d.range_migration_speed_limit_mps()
    ));
    let spec = wf.spec();
    let table = format!(
        "[radar.waveform]\nstart_frequency_hz = {}\nramp_bandwidth_hz = {}\nchirp_duration_s = {}\nchirp_interval_s = {}\n\
         adc_start_delay_s = 0.0\nsample_rate_hz = {}\nsamples_per_chirp = {}\nchirps_per_frame = {}\nframe_period_s = {}\nwave_speed_mps = {}\n",
        short_e(spec.start_frequency_hz),
        short_e(bandwidth),
        short_e(spec.chirp_duration_s),
        short_e(spec.chirp_interval_s),
        short_e(spec.sample_rate_hz),
        spec.samples_per_chirp,
        spec.chirps_per_frame,
        short_e(spec.frame_period_s),
        short_e(spec.wave_speed_mps)
    );
    checked_waveform_table(&table)?;
    out(w, report)?;
    out(w, table)
}

/// The S2 Table 2.2 ranges, m.
pub const S2_TABLE_2_2_RANGES_M: [f64; 5] = [10.10, 11.92, 12.73, 13.28, 14.61];

/// `beatsim budget`.
///
/// # Errors
/// [`CliError::Usage`] for a non-physical input (the message names it).
pub fn budget(a: &BudgetArgs, w: &mut dyn Write) -> Result<(), CliError> {
    if !(a.frequency > 0.0 && a.frequency.is_finite()) {
        return Err(CliError::Usage(format!(
            "--frequency {} must be a positive number of Hz",
            a.frequency
        )));
    }
    let budget = LinkBudget {
        target_snr_db: a.target_snr,
        tx_power_dbm: a.tx_power_dbm,
        tx_gain_dbi: a.tx_gain,
        rx_gain_dbi: a.rx_gain,
        wavelength_m: a.wave_speed / a.frequency,
        noise_figure_db: a.noise_figure,
        noise_density_dbm_per_hz: a.noise_density,
        noise_bandwidth_hz: a.noise_bandwidth,
        processing_gain_db: a.processing_gain,
    };
    let ranges: &[f64] = if a.ranges.is_empty() {
        &S2_TABLE_2_2_RANGES_M
    } else {
        &a.ranges
    };
    let targets: Vec<BudgetTarget> = ranges
        .iter()
        .map(|&range_m| BudgetTarget {
            range_m,
            rcs_dbsm: a.rcs_dbsm,
        })
        .collect();
    let rows = budget.rows(&targets).map_err(bad)?;
    out(
        w,
        format!(
            "link budget (S2 eq 2.47: SNR = P_T + PL - N_F - N_T + G_FFT), wavelength {:.4} mm, target SNR {} dB\n\n",
            budget.wavelength_m * 1e3,
            a.target_snr
        ),
    )?;
    out(w, format!("{:.*}", a.decimals, LinkBudgetTable::new(&rows)))?;
    if let Some(pt) = a.tx_power_dbm {
        let r = budget.max_range_m(pt, a.rcs_dbsm).map_err(bad)?;
        out(
            w,
            format!(
                "\nat {pt} dBm a {} dBsm target reaches {} dB SNR out to {r:.2} m\n",
                a.rcs_dbsm, a.target_snr
            ),
        )?;
    }
    Ok(())
}
