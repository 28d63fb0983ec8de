//! Builds `tests/c/test_beatsim.c` with the system C compiler against the
//! static library `libbeatsim_ffi.a` of this build and runs it.
//!
//! The library is the one cargo built for this test (an integration test
//! depends on its crate's library, which is compiled with every crate
//! type, `staticlib` included, into the same target directory). The C
//! compiler is `$CC`, else `cc` from `PATH`; without one the test says so
//! and passes (CI has gcc).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The target directory of this profile (`target/debug`), from the test
/// executable's path (`target/debug/deps/c_program-…`).
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test executable's path");
    exe.parent()
        .and_then(Path::parent)
        .expect("the test executable lives in <target>/<profile>/deps")
        .to_path_buf()
}

fn static_library() -> PathBuf {
    let dir = profile_dir();
    let name = if cfg!(windows) {
        "beatsim_ffi.lib"
    } else {
        "libbeatsim_ffi.a"
    };
    [dir.join(name), dir.join("deps").join(name)]
        .into_iter()
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("{name} not found in {} or its deps/", dir.display()))
}

/// The system libraries a Rust static library needs (`rustc --print
/// native-static-libs`).
fn native_libs() -> &'static [&'static str] {
    if cfg!(target_os = "macos") {
        &["-lSystem", "-lc", "-lm"]
    } else {
        &[
            "-lgcc_s",
            "-lutil",
            "-lrt",
            "-lpthread",
            "-lm",
            "-ldl",
            "-lc",
        ]
    }
}

fn compiler() -> Option<String> {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let found = Command::new(&cc)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    found.then_some(cc)
}

#[test]
fn c_test_program_passes() {
    let Some(cc) = compiler() else {
        eprintln!("SKIPPED: no C compiler (`cc` or $CC) found; the C test program was not built");
        return;
    };
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let exe = out_dir.join("test_beatsim");
    let library = static_library();
    let build = Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O1",
        ])
        .arg("-I")
        .arg(manifest.join("include"))
        .arg(manifest.join("tests/c/test_beatsim.c"))
        .arg(&library)
        .args(native_libs())
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("run the C compiler");
    assert!(
        build.status.success(),
        "{cc} failed on tests/c/test_beatsim.c with {}:\n{}",
        library.display(),
        String::from_utf8_lossy(&build.stderr)
    );
    let run = Command::new(&exe).output().expect("run the C test program");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        run.status.success(),
        "test_beatsim failed ({}):\n{stdout}\n{stderr}",
        run.status
    );
    println!("{stdout}");
    assert!(stdout.contains(": ok"), "{stdout}");
}
