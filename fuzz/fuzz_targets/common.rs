//! Shared by the reader targets: what every pulse a reader returns must
//! satisfy, what every error must say, a scratch folder per process, and
//! which inputs are also read from disk.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use rttf_sim::input::{InputError, MAX_SAMPLES};
use rttf_sim::pulse::RecordedPulse;

/// A pulse a reader accepted: at least two samples, no more than the
/// limit, every one finite, a finite positive period and a finite start.
pub fn check_pulse(p: &RecordedPulse) {
    assert!(
        p.samples_mps2.len() >= 2,
        "{} samples",
        p.samples_mps2.len()
    );
    assert!(p.samples_mps2.len() as u64 <= MAX_SAMPLES);
    assert!(
        p.samples_mps2.iter().all(|x| x.is_finite()),
        "a non-finite sample"
    );
    assert!(
        p.sample_period_s.is_finite() && p.sample_period_s > 0.0,
        "period {}",
        p.sample_period_s
    );
    assert!(p.t0_s.is_finite(), "t0 {}", p.t0_s);
}

/// An error names the file it is about (which is under `root`), and its
/// message starts with that file.
pub fn check_error(e: &InputError, root: &Path) {
    let s = e.to_string();
    assert!(
        e.path.starts_with(root) || e.path == root,
        "error about {} outside {}: {s}",
        e.path.display(),
        root.display()
    );
    assert!(
        s.starts_with(&e.path.display().to_string()),
        "message does not start with the file: {s}"
    );
}

/// The scratch folder of this process, made once (each input overwrites
/// the files it needs).
pub fn scratch(name: &str) -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("rttf-fuzz-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch folder");
        dir
    })
    .clone()
}

/// Whether this input is also written to a folder and read from disk: one
/// input in `n`, chosen by a hash of its bytes (FNV-1a), so an input always
/// takes the same path and a crash reproduces.
pub fn one_in(data: &[u8], n: u64) -> bool {
    let h = data.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    h % n == 0
}

/// Writes `files` (`(relative name, bytes)`) under `root`, making folders.
pub fn write_files(root: &Path, files: &[(&str, &[u8])]) {
    for (name, bytes) in files {
        let p = root.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, bytes).unwrap();
    }
}

/// The same test read from disk and from memory: the same pulse (every
/// field, as `Debug` shows it) or the same error message.
pub fn same_read(
    disk: &Result<RecordedPulse, InputError>,
    mem: &Result<RecordedPulse, InputError>,
) {
    match (disk, mem) {
        (Ok(d), Ok(m)) => assert_eq!(format!("{d:?}"), format!("{m:?}"), "disk vs memory"),
        (Err(d), Err(m)) => assert_eq!(d.to_string(), m.to_string(), "disk vs memory"),
        (d, m) => panic!("disk read {d:?}, memory read {m:?}"),
    }
}

/// Splits `data` into `n` parts at the separator line `\n--8<--\n`
/// (missing parts are empty).
pub fn split(data: &[u8], n: usize) -> Vec<&[u8]> {
    const SEP: &[u8] = b"\n--8<--\n";
    let mut parts = Vec::with_capacity(n);
    let mut rest = data;
    while parts.len() + 1 < n {
        match rest.windows(SEP.len()).position(|w| w == SEP) {
            Some(i) => {
                parts.push(&rest[..i]);
                rest = &rest[i + SEP.len()..];
            }
            None => break,
        }
    }
    parts.push(rest);
    while parts.len() < n {
        parts.push(&[]);
    }
    parts
}
