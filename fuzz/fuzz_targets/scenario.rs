//! Scenario text → parse + resolve: `Ok(Resolved)` or a `ScenarioError`
//! (whose rendering must not panic either), never a panic.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match beatsim_cli::scenario::load_str("fuzz.toml", text) {
        Ok(resolved) => {
            let _ = format!("{resolved:?}");
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
    if let Ok(parsed) = beatsim_cli::scenario::parse_str("fuzz.toml", text) {
        // The writer is the parser's inverse: its text parses again.
        if let Ok(again) = beatsim_cli::scenario::to_toml(&parsed) {
            assert!(
                beatsim_cli::scenario::parse_str("again.toml", &again).is_ok(),
                "to_toml output does not parse:\n{again}"
            );
        }
    }
});
