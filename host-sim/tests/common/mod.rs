//! Helpers shared by the integration tests: the `rttf-sim` binary
//! ([`sim`], [`json`]), the shared recorded-data folder, building C
//! plug-ins, and argument lists more than one test runs.
#![allow(dead_code)] // each test file uses a part

use std::path::{Path, PathBuf};
use std::process::Command;

/// The `rttf-sim` binary of this build, ready for arguments.
pub fn sim() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("rttf-sim").unwrap()
}

/// Runs `rttf-sim ARGS --format json`, which must succeed, and parses
/// each line of its output as one JSON value.
pub fn json(args: &[&str]) -> Vec<serde_json::Value> {
    let out = sim()
        .args(args)
        .args(["--format", "json"])
        .assert()
        .success();
    String::from_utf8(out.get_output().stdout.clone())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// `rttf-sim v2v` of two Kelvin fronts: 1500 kg and 1000 kg at 60 km/h
/// closing, damping ratio 0.2 each, 10 Hz and 12 Hz; the crash the v2v plot
/// and the v2v review page are checked on.
pub const V2V_TWO_FRONTS: [&str; 15] = [
    "v2v",
    "--mass1",
    "1500kg",
    "--mass2",
    "1000kg",
    "--closing-speed",
    "60km/h",
    "--damping1",
    "0.2",
    "--frequency1",
    "10Hz",
    "--damping2",
    "0.2",
    "--frequency2",
    "12Hz",
];

/// Whether `text` occurs in `dom` as a whole number (not inside a longer
/// one).
pub fn has_number(dom: &str, text: &str) -> bool {
    let part = |c: char| c.is_ascii_digit() || c == '.';
    dom.match_indices(text).any(|(i, _)| {
        let before = dom[..i].chars().next_back();
        let after = dom[i + text.len()..].chars().next();
        !before.is_some_and(|c| part(c) || (c == '-' && !text.starts_with('-')))
            && !after.is_some_and(part)
    })
}

/// Two clearances (127 mm, 200 mm) and a fire command at 12 ms: the
/// report tests' options.
pub const TWO_CLEARANCES_FIRE_AT: [&str; 6] = [
    "--clearance",
    "127mm",
    "--clearance",
    "200mm",
    "--fire-at",
    "12ms",
];

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Builds `source` (C) as a shared library in `dir`.
pub fn build_so(dir: &Path, name: &str, source: &Path) -> PathBuf {
    let out = dir.join(format!("lib{name}.so"));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = Command::new(&cc)
        .args([
            "-std=c11",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
            "-fPIC",
            "-shared",
        ])
        .arg("-I")
        .arg(repo().join("ffi/include"))
        .arg(source)
        .arg("-o")
        .arg(&out)
        .arg("-lm")
        .status()
        .unwrap_or_else(|e| {
            panic!("cannot run the C compiler {cc:?} (install gcc or set CC): {e}")
        });
    assert!(status.success(), "{cc} failed on {}", source.display());
    out
}

pub fn window_plugin(dir: &Path) -> PathBuf {
    build_so(
        dir,
        "window_plugin",
        &repo().join("ffi/examples/plugin/window_plugin.c"),
    )
}

/// The shared recorded-data folder (beside the repository, or where
/// `RTTF_RECORDED_DIR` says: a checkout elsewhere), or `None` (after
/// saying why) when it is absent; panics then if
/// `RTTF_REQUIRE_SHARED_DATA` is set (CI sets it).
pub fn recorded(test: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("RTTF_RECORDED_DIR").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/recorded"),
        PathBuf::from,
    );
    if dir.join("nhtsa-10146-camry-2018-ncap/v10146.EV5").exists() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("RTTF_REQUIRE_SHARED_DATA").is_none(),
        "{test}: {} is absent, and RTTF_REQUIRE_SHARED_DATA is set",
        dir.display()
    );
    eprintln!(
        "SKIPPED {test}: {} is absent (the shared data folder is not beside the repository)",
        dir.display()
    );
    None
}

/// Whether a missing tool must fail the run rather than skip: under CI
/// (`CI=true`), with `RTTF_REQUIRE_SHARED_DATA` or with
/// `RTTF_REQUIRE_BROWSER` set.
pub fn required() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
        || std::env::var_os("RTTF_REQUIRE_SHARED_DATA").is_some()
        || std::env::var_os("RTTF_REQUIRE_BROWSER").is_some()
}

/// Debian's `chromium` on PATH (`scripts/browser.sh` installs it), or
/// `None` (after saying why) when it is absent; panics then under
/// [`required`].
pub fn chromium(test: &str) -> Option<PathBuf> {
    let found = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join("chromium"))
            .find(|p| p.is_file())
    });
    if found.is_none() {
        assert!(
            !required(),
            "{test}: chromium is not on PATH (scripts/browser.sh installs it), and CI or RTTF_REQUIRE_BROWSER is set"
        );
        eprintln!("SKIPPED {test}: chromium is not on PATH (scripts/browser.sh installs it)");
    }
    found
}

/// Runs headless `chromium` on `page` with `args` (`--dump-dom`,
/// `--screenshot=...`, `--print-to-pdf=...`), as root needs it: no sandbox,
/// no GPU, no network of its own, a new empty profile. Returns its standard
/// output.
pub fn run_chromium(chromium: &Path, page: &Path, args: &[String]) -> Vec<u8> {
    let profile = tempfile::tempdir().unwrap();
    let out = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-pdf-header-footer",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .arg(format!("file://{}", page.canonicalize().unwrap().display()))
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", chromium.display()));
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// A curve file's `(time s, value g)` columns, read with no help from
/// the readers: two numbers per line split at a tab or comma, lines that
/// do not start with a number skipped.
pub fn columns(path: &Path) -> Vec<(f64, f64)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let mut it = l.trim().split(['\t', ',']);
            Some((it.next()?.parse().ok()?, it.next()?.trim().parse().ok()?))
        })
        .collect()
}
