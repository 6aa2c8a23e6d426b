//! The folder walk of a batch: which files under some paths are pulse
//! files (`rttf-sim batch`, and any caller that must walk folders exactly
//! as it does).
//!
//! Files named directly are always taken. Folders are searched
//! recursively for pulse files by extension: `.csv`, `.tsv`, `.mme` (an
//! ISO-MME test; its `Channel/` files are read through it), `.ev5` (an
//! NHTSA test; its curve files, and per-curve TSV files beside it, are read
//! through it) and `.zip`, and by name NHTSA's per-curve TSV files
//! (`vNNNNNtsv.CCC`); other files there are listed in
//! [`Collected::skipped`], and NHTSA's metadata archives (`vNNNNNjson.zip`,
//! the test's description, no pulse) in [`Collected::metadata`], never
//! dropped without a word. A path given more than once (the same file or
//! folder, by its canonical path) is taken once and listed in
//! [`Collected::repeated`].
//!
//! Nothing found stops the walk: a path that does not exist, a folder that
//! cannot be listed, a folder reached a second time through a link (a
//! symlink loop) is each recorded in [`Collected::failed`], and the rest is
//! walked.

use std::collections::{HashMap, HashSet};
use std::fs;
use std::path::{Path, PathBuf};

use crate::input::{InputError, InputErrorKind};

/// The extensions of the pulse files a folder walk takes.
pub const PULSE_EXTENSIONS: [&str; 5] = ["csv", "tsv", "mme", "ev5", "zip"];

/// What [`collect`] found under the paths.
#[derive(Debug, Default)]
pub struct Collected {
    /// The pulse files, sorted.
    pub files: Vec<PathBuf>,
    /// The files passed over (not pulse files by extension).
    pub skipped: Vec<PathBuf>,
    /// NHTSA metadata archives passed over (`vNNNNNjson.zip`).
    pub metadata: Vec<PathBuf>,
    /// Paths given again (the same file or folder as one before), taken
    /// once.
    pub repeated: Vec<PathBuf>,
    /// Paths that could not be walked, each with its error: a path given
    /// that does not exist, a folder that cannot be listed, a folder
    /// reached a second time (a symlink loop). Each is a failed row of the
    /// batch; the walk goes on past it.
    pub failed: Vec<InputError>,
}

/// Finds the pulse files under `paths`. Nothing stops the walk: a path
/// that cannot be read or walked is recorded in [`Collected::failed`] and
/// the rest is walked. Folders are entered once each, by their canonical
/// path, so a symlink loop ends (and is reported) at its first turn.
pub fn collect(paths: &[PathBuf]) -> Collected {
    let mut found = Collected::default();
    let mut walked = HashMap::new();
    let mut given = HashSet::new();
    for p in paths {
        // The same file or folder named twice is taken once (and said).
        if let Ok(real) = fs::canonicalize(p)
            && !given.insert(real.clone())
        {
            found.repeated.push(p.clone());
            continue;
        }
        match fs::metadata(p) {
            Ok(meta) if meta.is_dir() => walk(p, &mut walked, &mut found),
            Ok(_) => found.files.push(p.clone()),
            Err(e) => found.failed.push(InputError::file(p, e.into())),
        }
    }
    found.files.sort();
    found.files.dedup();
    if paths.len() > 1 {
        // A file named and also found under a folder named: once.
        let mut seen = HashSet::new();
        found
            .files
            .retain(|f| fs::canonicalize(f).map_or(true, |real| seen.insert(real)));
    }
    found
}

/// Whether `p` is NHTSA's metadata archive of a test (`vNNNNNjson.zip`).
pub fn is_nhtsa_metadata(p: &Path) -> bool {
    p.file_name()
        .and_then(|n| n.to_str())
        .map(str::to_ascii_lowercase)
        .and_then(|n| {
            n.strip_prefix('v')
                .and_then(|r| r.strip_suffix("json.zip"))
                .map(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
        })
        .unwrap_or(false)
}

fn walk(dir: &Path, walked: &mut HashMap<PathBuf, PathBuf>, found: &mut Collected) {
    match fs::canonicalize(dir) {
        Ok(real) => {
            if let Some(first) = walked.get(&real) {
                let kind = InputErrorKind::FolderLoop(first.clone());
                found.failed.push(InputError::file(dir, kind));
                return;
            }
            walked.insert(real, dir.to_path_buf());
        }
        Err(e) => {
            found.failed.push(InputError::file(dir, e.into()));
            return;
        }
    }
    let listed: std::io::Result<Vec<PathBuf>> =
        fs::read_dir(dir).and_then(|entries| entries.map(|e| e.map(|e| e.path())).collect());
    let mut entries = match listed {
        Ok(entries) => entries,
        Err(e) => {
            found.failed.push(InputError::file(dir, e.into()));
            return;
        }
    };
    entries.sort();
    // An ISO-MME test folder is read through its .mme file; an EV5 test
    // through its .ev5 header: their channel and curve files are not pulses.
    let is_test_folder = entries.iter().any(|p| has_ext(p, &["mme", "ev5"]));
    for p in entries {
        // Follows symlinks; a dangling link or one that loops on itself is
        // not a folder, and is read (and its error reported) if its name is
        // a pulse file's.
        if fs::metadata(&p).is_ok_and(|m| m.is_dir()) {
            if is_test_folder
                && p.file_name()
                    .is_some_and(|n| n.eq_ignore_ascii_case("channel"))
            {
                continue;
            }
            walk(&p, walked, found);
        } else if is_nhtsa_metadata(&p) {
            found.metadata.push(p);
        } else if has_ext(&p, &PULSE_EXTENSIONS)
            || (!is_test_folder && super::nhtsa_tsv::name_pattern(&p).is_some())
        {
            found.files.push(p);
        } else if !is_test_folder {
            found.skipped.push(p);
        }
    }
}

fn has_ext(p: &Path, exts: &[&str]) -> bool {
    p.to_str()
        .is_some_and(|name| exts.iter().any(|x| super::has_ext(name, x)))
}
