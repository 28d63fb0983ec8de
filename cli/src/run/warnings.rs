//! Warnings about the ADC, printed on standard error and written to the
//! manifest: an undithered noiseless ADC (before the run) and clipped
//! samples (after it).

use crate::scenario::{Key, Resolved, line_column, locate};

/// `file:line:column: ` of `path` in the scenario (or of the nearest
/// enclosing table that is written), or nothing.
fn at(r: &Resolved, path: &[Key]) -> String {
    let (file, text) = (&r.source.0, &r.source.1);
    match locate(text, path) {
        Some(span) => {
            let (line, column) = line_column(text, span.start);
            format!("{file}:{line}:{column}: ")
        }
        None => format!("{file}: "),
    }
}

/// Warnings known before the run: with `noise = false` and no dither the
/// quantization error repeats chirp after chirp, and its spurs are
/// detected as targets.
pub fn before_run(r: &Resolved) -> Vec<String> {
    if r.noise || r.adc.dither {
        return Vec::new();
    }
    let path = [
        Key::Field("radar"),
        Key::Field("receiver"),
        Key::Field("noise"),
    ];
    vec![format!(
        "{}warning: with noise = false the {}-bit ADC is undithered: its quantization error \
         repeats chirp after chirp, and its spurs can be detected as targets; \
         set radar.adc.dither = true to spread them into a floor",
        at(r, &path),
        r.adc.bits
    )]
}

/// Warnings from the run: samples clipped at the ADC's code limits.
pub fn after_run(r: &Resolved, clipped: u64) -> Vec<String> {
    if clipped == 0 {
        return Vec::new();
    }
    let total = r.config.raw_shape().len() as u64 * r.frames;
    let path = [
        Key::Field("radar"),
        Key::Field("adc"),
        Key::Field("full_scale_v"),
    ];
    let how = if clipped >= total {
        format!("all {total} complex samples clipped")
    } else {
        format!(
            "{clipped} of {total} complex samples ({:.3} %) clipped",
            100.0 * clipped as f64 / total as f64
        )
    };
    vec![format!(
        "{}warning: {how} at the ADC's full scale of {} V: the captured signal is distorted \
         (harmonics, spurious detections); lower radar.receiver.tx_power_w or rx_gain_db, \
         or raise radar.adc.full_scale_v",
        at(r, &path),
        r.adc.full_scale_v
    )]
}
