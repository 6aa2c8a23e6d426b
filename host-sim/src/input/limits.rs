//! The readers' resource limits: what one hostile file can make the reader
//! read or allocate.
//!
//! The limits and what each refuses are tabled in the [module
//! docs](super#resource-limits).

use std::fs::File;
use std::io::Read;
use std::path::Path;

use super::{InputError, InputErrorKind};

/// Largest file read, bytes: on disk, or a zip entry inflated (256 MiB).
pub const MAX_FILE_BYTES: u64 = 256 << 20;
/// Most samples in one record (2^25).
pub const MAX_SAMPLES: u64 = 1 << 25;
/// Most entries in one zip archive.
pub const MAX_ZIP_ENTRIES: usize = 1 << 16;

/// Opens `path` for reading after checking that it is a regular file no
/// larger than [`MAX_FILE_BYTES`] (it is then read through [`read_bounded`],
/// since a file can grow between the check and the read).
pub(crate) fn open_regular(path: &Path) -> Result<File, InputError> {
    let meta = std::fs::metadata(path).map_err(|e| InputError::file(path, e.into()))?;
    if !meta.is_file() {
        return Err(InputError::file(
            path,
            InputErrorKind::NotRegularFile(file_type_name(meta.file_type())),
        ));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(InputError::file(
            path,
            InputErrorKind::TooLarge {
                size: meta.len(),
                limit: MAX_FILE_BYTES,
            },
        ));
    }
    File::open(path).map_err(|e| InputError::file(path, e.into()))
}

/// Appends all of `reader` to `buf`, refusing more than [`MAX_FILE_BYTES`]:
/// `zip` says the bytes come from a zip entry (the error then says that it
/// inflates past the limit). Never reads more than one byte past the limit.
pub(crate) fn read_bounded(
    shown: &Path,
    reader: impl Read,
    buf: &mut Vec<u8>,
    zip: bool,
) -> Result<(), InputError> {
    let start = buf.len();
    reader
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(buf)
        .map_err(|e| InputError::file(shown, e.into()))?;
    let read = (buf.len() - start) as u64;
    if read > MAX_FILE_BYTES {
        buf.truncate(start);
        buf.shrink_to_fit();
        let kind = if zip {
            InputErrorKind::InflatesPastLimit {
                declared: None,
                limit: MAX_FILE_BYTES,
            }
        } else {
            InputErrorKind::TooLarge {
                size: read,
                limit: MAX_FILE_BYTES,
            }
        };
        return Err(InputError::file(shown, kind));
    }
    Ok(())
}

/// Checks a sample count (announced by `field`, or counted) against
/// [`MAX_SAMPLES`].
pub(crate) fn check_samples(
    path: &Path,
    line: Option<u64>,
    field: &'static str,
    count: u64,
) -> Result<(), InputError> {
    if count <= MAX_SAMPLES {
        return Ok(());
    }
    let kind = InputErrorKind::TooManySamples {
        field,
        count,
        limit: MAX_SAMPLES,
    };
    Err(match line {
        Some(l) => InputError::at(path, l, kind),
        None => InputError::file(path, kind),
    })
}

#[cfg(unix)]
fn file_type_name(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt as _;
    if t.is_dir() {
        "a folder"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

#[cfg(not(unix))]
fn file_type_name(t: std::fs::FileType) -> &'static str {
    if t.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}
