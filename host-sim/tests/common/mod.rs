//! Helpers shared by the integration tests that build C plug-ins.
#![allow(dead_code)] // each test file uses a part

use std::path::{Path, PathBuf};
use std::process::Command;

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
