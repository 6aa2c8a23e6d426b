//! A set of files read together: a folder on disk or a `.zip` archive.
//! Paths inside are relative, `/`-separated.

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
            Bundle::Dir { files, .. } | Bundle::Zip { files, .. } => files,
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
            Bundle::Dir { root, .. } => root.join(rel),
            Bundle::Zip { path, .. } => {
                let mut s = path.as_os_str().to_owned();
                s.push("/");
                s.push(rel);
                PathBuf::from(s)
            }
        }
    }

    /// Reads a whole file: a regular file, or a zip entry, of at most
    /// [`MAX_FILE_BYTES`] (a zip entry that declares more, or inflates past
    /// it whatever it declares, is an error saying so: never truncated).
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
