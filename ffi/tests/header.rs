//! The checked-in C header `include/beatsim.h` is what cbindgen generates
//! from the crate now. Regenerate it with
//! `BEATSIM_BLESS=1 cargo test -p beatsim-ffi --test header`.

use std::path::PathBuf;

fn generate() -> String {
    let crate_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml"))
        .expect("ffi/cbindgen.toml parses");
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_crate(&crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut out);
    String::from_utf8(out).expect("the header is UTF-8")
}

#[test]
fn checked_in_header_is_current() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("include/beatsim.h");
    let fresh = generate();
    if std::env::var_os("BEATSIM_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("write include/beatsim.h");
        return;
    }
    let current = std::fs::read_to_string(&path).unwrap_or_default();
    if current != fresh {
        let first = current
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(current.lines().count().min(fresh.lines().count()));
        panic!(
            "ffi/include/beatsim.h is stale (first difference at line {}); regenerate it with\n    \
             BEATSIM_BLESS=1 cargo test -p beatsim-ffi --test header\nand commit it",
            first + 1
        );
    }
}

#[test]
fn header_declares_every_exported_function() {
    let header = generate();
    for name in [
        "beatsim_version",
        "beatsim_status_message",
        "beatsim_last_error_message",
        "beatsim_config_new",
        "beatsim_config_free",
        "beatsim_stream_new",
        "beatsim_stream_next_chirp",
        "beatsim_stream_free",
        "beatsim_window",
        "beatsim_fft",
        "beatsim_add_noise",
        "beatsim_cfar1d_detect",
        "beatsim_cfar2d_detect",
    ] {
        assert!(header.contains(&format!("{name}(")), "{name} missing");
    }
    // Every declaration carries its documentation.
    let undocumented: Vec<&str> = header
        .lines()
        .collect::<Vec<_>>()
        .windows(2)
        .filter(|w| {
            let declaration = !w[1].starts_with("//") && !w[1].starts_with(' ');
            declaration && w[1].contains(" beatsim_") | w[1].contains("*beatsim_")
        })
        .filter(|w| !w[0].starts_with("//"))
        .map(|w| w[1])
        .collect();
    assert!(undocumented.is_empty(), "undocumented: {undocumented:?}");
}
