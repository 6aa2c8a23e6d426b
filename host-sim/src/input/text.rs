//! Reading a file's bytes and decoding its text, shared by the readers.

use std::path::Path;

use super::{InputError, InputErrorKind};

pub(crate) fn read_head(path: &Path, n: usize) -> Result<Vec<u8>, InputError> {
    use std::io::Read;
    let f = super::open_regular(path)?;
    let mut buf = Vec::with_capacity(n);
    f.take(n as u64)
        .read_to_end(&mut buf)
        .map_err(|e| InputError::file(path, e.into()))?;
    Ok(buf)
}

pub(crate) fn is_zip(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("zip"))
}

/// `name` ends in `.ext`, ignoring ASCII case.
pub(crate) fn has_ext(name: &str, ext: &str) -> bool {
    name.rsplit_once('.').is_some_and(|(stem, e)| {
        !stem.is_empty() && !stem.ends_with('/') && e.eq_ignore_ascii_case(ext)
    })
}

/// The 1-based line of byte offset `at` in `bytes`.
pub(crate) fn line_of_offset(bytes: &[u8], at: usize) -> u64 {
    let before = &bytes[..at.min(bytes.len())];
    before.iter().map(|&b| u64::from(b == b'\n')).sum::<u64>() + 1
}

/// Reads the whole file at `path` and hands its bytes to `parse`: a
/// regular file of at most [`super::MAX_FILE_BYTES`], else an error.
///
/// The bytes go through one buffer per thread, kept from file to file: a
/// batch then does not hand the allocator back a file-sized block for every
/// file, which made glibc trim and re-fault its heap (13 226 page faults for
/// a 2000-file CSV batch with evaluation, 1 737 with the buffer kept).
pub(crate) fn with_file_bytes<T>(
    path: &Path,
    parse: impl FnOnce(&[u8]) -> Result<T, InputError>,
) -> Result<T, InputError> {
    thread_local! {
        static BUFFER: std::cell::RefCell<Vec<u8>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    BUFFER.with_borrow_mut(|bytes| {
        bytes.clear();
        let read =
            super::open_regular(path).and_then(|f| super::read_bounded(path, f, bytes, false));
        let out = read.and_then(|()| parse(bytes));
        // A very large file's buffer is not kept.
        if bytes.capacity() > 64 << 20 {
            *bytes = Vec::new();
        }
        out
    })
}

/// Reads the whole file at `path` (a regular file of at most
/// [`super::MAX_FILE_BYTES`]) into a new buffer.
pub(crate) fn read_file(path: &Path, shown: &Path) -> Result<Vec<u8>, InputError> {
    let f = super::open_regular(path).map_err(|mut e| {
        shown.clone_into(&mut e.path);
        e
    })?;
    let mut bytes = Vec::new();
    super::read_bounded(shown, f, &mut bytes, false)?;
    Ok(bytes)
}

/// Checks that `bytes` are text and returns them as a string: UTF-8, or
/// (with `latin1`) ISO 8859-1 when they are not UTF-8. NUL bytes, invalid
/// UTF-8 without `latin1`, and control characters other than tab, CR, LF
/// and form feed in Latin-1 text are reported as binary.
pub(crate) fn decode_text<'a>(
    path: &Path,
    bytes: &'a [u8],
    latin1: bool,
) -> Result<std::borrow::Cow<'a, str>, InputError> {
    // `contains` on bytes is a vectorised memchr; find the place only then.
    if bytes.contains(&0) {
        let at = bytes.iter().position(|&b| b == 0).unwrap_or(0);
        return Err(InputError::at(
            path,
            line_of_offset(bytes, at),
            InputErrorKind::Binary("NUL byte".into()),
        ));
    }
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(std::borrow::Cow::Borrowed(
            s.strip_prefix('\u{feff}').unwrap_or(s),
        )),
        Err(e) => {
            let at = e.valid_up_to();
            if latin1 {
                if let Some(bad) = bytes.iter().position(|&b| {
                    (b < 0x20 && !matches!(b, b'\t' | b'\r' | b'\n' | 0x0c)) || b == 0x7f
                }) {
                    return Err(InputError::at(
                        path,
                        line_of_offset(bytes, bad),
                        InputErrorKind::Binary(format!("control byte 0x{:02x}", bytes[bad])),
                    ));
                }
                Ok(std::borrow::Cow::Owned(
                    bytes.iter().map(|&b| char::from(b)).collect(),
                ))
            } else {
                Err(InputError::at(
                    path,
                    line_of_offset(bytes, at),
                    InputErrorKind::Binary(format!("invalid UTF-8 at byte {at}")),
                ))
            }
        }
    }
}
