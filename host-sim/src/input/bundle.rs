//! A set of files read together: a folder on disk, a `.zip` archive, or
//! files held in memory. Paths inside are relative, `/`-separated.

use std::fs::File;
use std::path::{Path, PathBuf};

use super::{InputError, InputErrorKind, MAX_FILE_BYTES, MAX_ZIP_ENTRIES, is_zip};

/// How deep a test folder is listed.
const MAX_DEPTH: usize = 3;

pub(crate) enum Bundle {
    Dir {
        root: PathBuf,
        files: Vec<String>,
    },
    Zip {
        path: PathBuf,
        archive: zip::ZipArchive<File>,
        files: Vec<String>,
    },
    /// Files given as bytes; `files` sorted, `bytes` in the same order.
    Mem {
        root: PathBuf,
        files: Vec<String>,
        bytes: Vec<Vec<u8>>,
    },
}

impl Bundle {
    /// Opens a folder (listed 3 levels deep) or a `.zip`.
    pub fn open(path: &Path) -> Result<Self, InputError> {
        Self::open_depth(path, MAX_DEPTH)
    }

    /// Opens a folder listed `depth` levels deep (1: its files only), or a
    /// `.zip`.
    pub fn open_depth(path: &Path, depth: usize) -> Result<Self, InputError> {
        if is_zip(path) && !path.is_dir() {
            // The archive itself may be large (a test with its films); its
            // entries are what the limits bound.
            let f = File::open(path).map_err(|e| InputError::file(path, e.into()))?;
            if !f
                .metadata()
                .map_err(|e| InputError::file(path, e.into()))?
                .is_file()
            {
                return Err(InputError::file(
                    path,
                    InputErrorKind::NotRegularFile("not a regular file"),
                ));
            }
            let archive = zip::ZipArchive::new(f)
                .map_err(|e| InputError::file(path, InputErrorKind::Zip(e.to_string())))?;
            if archive.len() > MAX_ZIP_ENTRIES {
                return Err(InputError::file(
                    path,
                    InputErrorKind::TooManyEntries {
                        count: archive.len(),
                        limit: MAX_ZIP_ENTRIES,
                    },
                ));
            }
            let mut files = Vec::new();
            for name in archive.file_names() {
                let name =
                    name.map_err(|e| InputError::file(path, InputErrorKind::Zip(e.to_string())))?;
                if !name.ends_with('/') {
                    files.push(name.into_owned());
                }
            }
            files.sort();
            Ok(Bundle::Zip {
                path: path.to_path_buf(),
                archive,
                files,
            })
        } else {
            let mut files = Vec::new();
            list_dir(path, "", depth, &mut files).map_err(|e| InputError::file(path, e.into()))?;
            files.sort();
            Ok(Bundle::Dir {
                root: path.to_path_buf(),
                files,
            })
        }
    }

    /// Files held in memory, each `(relative name, bytes)`, shown in
    /// messages as `root/name`. Every file is listed, whatever its depth (as
    /// in a zip). A name that is empty, absolute, ends in `/`, has an empty,
    /// `.` or `..` part, or is given twice is an error at `root` naming it.
    pub fn in_memory(root: PathBuf, files: Vec<(String, Vec<u8>)>) -> Result<Self, InputError> {
        let mut files = files;
        files.sort_by(|a, b| a.0.cmp(&b.0));
        let mut b = Bundle::Mem {
            root,
            files: Vec::with_capacity(files.len()),
            bytes: Vec::with_capacity(files.len()),
        };
        for (name, data) in files {
            let bad = if name
                .split('/')
                .any(|p| p.is_empty() || p == "." || p == "..")
            {
                Some("not a relative file name (`/`-separated, no empty, `.` or `..` part)")
            } else if b.files().last() == Some(&name) {
                Some("given twice")
            } else {
                None
            };
            if let Some(why) = bad {
                return Err(InputError::file(
                    b.root(),
                    InputErrorKind::Structure(format!("in-memory file {name:?}: {why}")),
                ));
            }
            if let Bundle::Mem { files, bytes, .. } = &mut b {
                files.push(name);
                bytes.push(data);
            }
        }
        Ok(b)
    }

    /// What names the whole bundle in messages: the folder, the archive,
    /// or the in-memory root.
    pub fn root(&self) -> &Path {
        match self {
            Bundle::Dir { root, .. } | Bundle::Mem { root, .. } => root,
            Bundle::Zip { path, .. } => path,
        }
    }

    /// The folder of a file given by its path, listed `depth` levels deep
    /// (1: the file's siblings only; a folder of many tests is then not
    /// walked for each file read), and the file's name in it.
    pub fn dir_of(file: &Path, depth: usize) -> Result<(Self, String), InputError> {
        let dir = file.parent().unwrap_or(Path::new(""));
        let root = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        let name = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut b = Self::open_depth(root, depth)?;
        if let Bundle::Dir { root: r, .. } = &mut b {
            // Keep messages as the user wrote the path.
            *r = dir.to_path_buf();
        }
        Ok((b, name))
    }

    /// All files, sorted.
    pub fn files(&self) -> &[String] {
        match self {
            Bundle::Dir { files, .. } | Bundle::Zip { files, .. } | Bundle::Mem { files, .. } => {
                files
            }
        }
    }

    /// The file whose path equals `rel` ignoring ASCII case.
    pub fn find(&self, rel: &str) -> Option<String> {
        let files = self.files();
        files
            .iter()
            .find(|f| f.as_str() == rel)
            .or_else(|| files.iter().find(|f| f.eq_ignore_ascii_case(rel)))
            .cloned()
    }

    /// Files directly in folder `dir` ("" for the top) whose name ends in
    /// `.ext`, ignoring ASCII case.
    pub fn in_dir_with_ext(&self, dir: &str, ext: &str) -> Vec<String> {
        self.files()
            .iter()
            .filter(|f| {
                let (d, name) = split_parent(f);
                d.eq_ignore_ascii_case(dir) && super::has_ext(name, ext)
            })
            .cloned()
            .collect()
    }

    /// How `rel` is named in messages.
    pub fn display(&self, rel: &str) -> PathBuf {
        match self {
            Bundle::Dir { root, .. } | Bundle::Mem { root, .. } => root.join(rel),
            Bundle::Zip { path, .. } => {
                let mut s = path.as_os_str().to_owned();
                s.push("/");
                s.push(rel);
                PathBuf::from(s)
            }
        }
    }

    /// Reads a whole file: a regular file, a zip entry or an in-memory file,
    /// of at most [`MAX_FILE_BYTES`] (a zip entry that declares more, or
    /// inflates past it whatever it declares, is an error saying so: never
    /// truncated).
    pub fn read(&mut self, rel: &str) -> Result<Vec<u8>, InputError> {
        let shown = self.display(rel);
        match self {
            Bundle::Dir { root, .. } => super::text::read_file(&root.join(rel), &shown),
            Bundle::Zip { archive, .. } => {
                let entry = archive
                    .by_name(rel)
                    .map_err(|e| InputError::file(&shown, InputErrorKind::Zip(e.to_string())))?;
                if entry.size() > MAX_FILE_BYTES {
                    let kind = InputErrorKind::InflatesPastLimit {
                        declared: Some(entry.size()),
                        limit: MAX_FILE_BYTES,
                    };
                    return Err(InputError::file(&shown, kind));
                }
                // The declared size is a hint only: what counts is what
                // inflates.
                let hint = usize::try_from(entry.size().min(MAX_FILE_BYTES)).unwrap_or(0);
                let mut buf = Vec::with_capacity(hint.min(16 << 20));
                super::read_bounded(&shown, entry, &mut buf, true)?;
                Ok(buf)
            }
            Bundle::Mem { files, bytes, .. } => {
                let i = files
                    .binary_search_by(|f| f.as_str().cmp(rel))
                    .map_err(|_| {
                        let missing = std::io::Error::from(std::io::ErrorKind::NotFound);
                        InputError::file(&shown, missing.into())
                    })?;
                let data = &bytes[i];
                if data.len() as u64 > MAX_FILE_BYTES {
                    let kind = InputErrorKind::TooLarge {
                        size: data.len() as u64,
                        limit: MAX_FILE_BYTES,
                    };
                    return Err(InputError::file(&shown, kind));
                }
                Ok(data.clone())
            }
        }
    }
}

/// `("a/b", "c.txt")` for `"a/b/c.txt"`, `("", "c.txt")` for `"c.txt"`.
pub(crate) fn split_parent(rel: &str) -> (&str, &str) {
    rel.rsplit_once('/').unwrap_or(("", rel))
}

fn list_dir(dir: &Path, prefix: &str, depth: usize, out: &mut Vec<String>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let rel = if prefix.is_empty() {
            name
        } else {
            format!("{prefix}/{name}")
        };
        let ty = entry.file_type()?;
        if ty.is_dir() || (ty.is_symlink() && entry.path().is_dir()) {
            if depth > 1 {
                list_dir(&entry.path(), &rel, depth - 1, out)?;
            }
        } else {
            out.push(rel);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    use crate::input::{InputErrorKind, ReadOptions, read_pulse, read_pulse_from_memory};

    type Files = Vec<(&'static str, Vec<u8>)>;

    /// Every file of a folder, `(relative name, bytes)`.
    fn files_of(root: &Path) -> Vec<(String, Vec<u8>)> {
        let mut names = Vec::new();
        super::list_dir(root, "", super::MAX_DEPTH, &mut names).unwrap();
        names
            .into_iter()
            .map(|n| {
                let bytes = std::fs::read(root.join(&n)).unwrap();
                (n, bytes)
            })
            .collect()
    }

    fn example(rel: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../examples/pulses")
            .join(rel)
    }

    #[test]
    fn memory_reads_a_test_as_its_folder() {
        for dir in ["isomme/BARRIER14", "ev5/BARRIER14"] {
            let root = example(dir);
            for options in [ReadOptions::default(), ReadOptions::with_channel("1")] {
                let disk = read_pulse(&root, &options).unwrap();
                let mem = read_pulse_from_memory(&root, files_of(&root), &options).unwrap();
                assert_eq!(mem, disk, "{dir}");
                assert!(disk.samples_mps2.len() > 1000 && disk.v0_mps.is_some());
            }
        }
    }

    #[test]
    fn memory_errors_name_the_file_and_line_as_the_folder() {
        let tmp = tempfile::tempdir().unwrap();
        // A channel file whose value 3 (line 8) is not a number, and an EV5
        // curve whose line 3 has no value.
        let chn = "Name of channel 001 :10VEHCCG0000ACXP / x\n";
        let ch = "Channel code :10VEHCCG0000ACXP\nUnit :g\nTime of first sample :0\n\
                  Sampling interval :0.0001\nNumber of samples :4\n1\n2\nabc\n4\n";
        let ev5 = std::fs::read(example("ev5/BARRIER14/BARRIER14.EV5")).unwrap();
        let cases: [(&str, Files, &str, u64); 2] = [
            (
                "iso",
                vec![
                    ("T.mme", b"Title :t\n".to_vec()),
                    ("Channel/T.chn", chn.into()),
                    ("Channel/T.001", ch.into()),
                ],
                "Channel/T.001",
                8,
            ),
            (
                "ev5",
                vec![
                    ("BARRIER14.EV5", ev5),
                    ("BARRIER14.001", b"0 0\n1 1\n2\n".to_vec()),
                ],
                "BARRIER14.001",
                3,
            ),
        ];
        for (name, files, bad, line) in cases {
            let root = tmp.path().join(name);
            for (n, b) in &files {
                let p = root.join(n);
                std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                std::fs::write(p, b).unwrap();
            }
            let options = ReadOptions::default();
            let disk = read_pulse(&root, &options).unwrap_err();
            let mem = read_pulse_from_memory(&root, files, &options).unwrap_err();
            assert_eq!(mem.to_string(), disk.to_string());
            assert_eq!(
                (&mem.path, mem.line),
                (&root.join(bad), Some(line)),
                "{mem}"
            );
        }
    }

    #[test]
    fn memory_refuses_bad_names_and_unknown_tests() {
        let options = ReadOptions::default();
        for name in [
            "",
            "/T.mme",
            "a//T.mme",
            "../T.mme",
            "a/./T.mme",
            "Channel/",
        ] {
            let e = read_pulse_from_memory("T", [(name, "x")], &options).unwrap_err();
            assert!(
                matches!(e.kind, InputErrorKind::Structure(_)),
                "{name:?}: {e}"
            );
            assert_eq!(e.path, Path::new("T"), "{e}");
        }
        let twice = [("T.EV5", "a"), ("T.EV5", "b")];
        let e = read_pulse_from_memory("T", twice, &options).unwrap_err();
        assert_eq!(e.to_string(), "T: in-memory file \"T.EV5\": given twice");
        let e = read_pulse_from_memory("T", [("a.csv", "time_s,accel_g\n")], &options);
        assert!(matches!(e.unwrap_err().kind, InputErrorKind::UnknownFormat));
    }
}
