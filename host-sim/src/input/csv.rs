//! CSV pulses: a header row naming the columns with their units, then one
//! sample per row.
//!
//! ```text
//! # test: CEP1705
//! # v0_mps: 17.88
//! # cfc: 60
//! time_s,accel_x_g
//! -0.0999,-0.0739
//! ...
//! ```
//!
//! * **Preamble.** Blank lines and `#` comment lines may come before the
//!   header; a comment `# key: value` becomes a metadata pair (in order).
//!   `# v0_mps: 6.2589` (also `v0_kmh`, `v0_mph`, `impact_speed_mps`,
//!   `impact_velocity [km/h]`, or a unit after the value: `# v0: 56 km/h`)
//!   sets the impact speed, and `# v0_source: guess` says it was itself
//!   guessed (`scale` writes it; any other value, or none, a measured one);
//!   `# static_crush_mm: 518` (or `_m`, `_in`) the
//!   static crush; `# cfc: 60` (or `none`) says which CFC filter
//!   was already applied. Other keys (`# model: sine`, the `synth` command's
//!   parameters...) are kept as metadata only. After the header, `#` lines
//!   and blank lines are skipped.
//! * **Delimiter.** Comma, semicolon or tab: the one that occurs most in
//!   the header line.
//! * **Columns** (names case-insensitive, the unit after the last `_` or
//!   space, or in brackets): time `time_s`, `time_ms`, `t_s`, `time (s)`,
//!   `Time [ms]`, `time/s`...; acceleration `accel_g`, `accel_x_g`, `acc_g`,
//!   `ax_g`, `accel_mps2`, `accel_m/s2`, `a_x [g]`, `acceleration (m/s^2)`...
//!   (SAE J211 signs), or deceleration `decel_g` (positive when slowing;
//!   negated on read). With several acceleration columns the default is the
//!   first x (or axis-less) one; [`ReadOptions::channel`] picks another by
//!   its header (whole, or without the unit). Other columns are ignored.
//! * **Rows** have exactly as many fields as the header (the `csv` crate
//!   with `flexible(false)`); fields may be padded with spaces.
//! * **Time** must strictly increase with a uniform step: each step within
//!   1 % of the median step; the mean step `(t_last - t_first) / (n - 1)`
//!   becomes the sample period and the first time `t0`. (For speed, the
//!   steps are first checked against the first step on the fly, and only a
//!   record that strays from it is read again and checked against the
//!   median.)
//!
//! Errors name the file and line: empty file, header only, a row of the
//! wrong length, unknown or missing unit, text or NaN/inf in a number
//! column, time going backwards, a duplicate time, a non-uniform step.

use std::path::Path;

use rttf_core::cfc::CfcClass;

use super::{
    ACCEL_UNITS, InputError, InputErrorKind, ReadOptions, TIME_UNITS, accel_unit, decode_text,
    number_and_unit, speed_unit, split_unit, time_unit, uniform_step, with_file_bytes,
};
use crate::pulse::{RecordedPulse, RecordedUnit};

/// Reads a CSV pulse file.
pub fn read_csv(path: &Path, options: &ReadOptions) -> Result<RecordedPulse, InputError> {
    with_file_bytes(path, |bytes| parse_csv(path, bytes, options))
}

/// What a header cell is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    Time,
    /// Acceleration (`decel == false`) or deceleration, with its axis.
    Accel {
        axis: Option<char>,
        decel: bool,
    },
    Other,
}

fn role(name: &str) -> Role {
    let n: String = name
        .chars()
        .filter(|c| !matches!(c, '_' | ' ' | '-' | '.'))
        .collect();
    if n == "time" || n == "t" {
        return Role::Time;
    }
    for (stems, decel) in [
        (&["acceleration", "accel", "accn", "acc", "a"][..], false),
        (&["deceleration", "decel", "dec"][..], true),
    ] {
        for stem in stems {
            if let Some(rest) = n.strip_prefix(stem) {
                let axis = match rest {
                    "" => None,
                    "x" => Some('x'),
                    "y" => Some('y'),
                    "z" => Some('z'),
                    _ => continue,
                };
                return Role::Accel { axis, decel };
            }
            for axis in ['x', 'y', 'z'] {
                if n.strip_prefix(axis) == Some(stem) {
                    return Role::Accel {
                        axis: Some(axis),
                        decel,
                    };
                }
            }
        }
    }
    Role::Other
}

/// The data part of a CSV file: the header row and what follows.
struct Body<'a> {
    bytes: &'a [u8],
    delimiter: u8,
    /// Line of the header row in the file (1-based).
    header_line: u64,
}

impl<'a> Body<'a> {
    fn reader(&self) -> ::csv::Reader<&'a [u8]> {
        ::csv::ReaderBuilder::new()
            .delimiter(self.delimiter)
            .has_headers(true)
            .flexible(false)
            .comment(Some(b'#'))
            .from_reader(self.bytes)
    }

    /// The file line of a record. The `csv` crate puts a record that
    /// follows `#` comment or blank lines at the first of them: those are
    /// skipped here, so the line is the record's own.
    fn line(&self, rec: &::csv::ByteRecord) -> u64 {
        let Some(pos) = rec.position() else {
            return self.header_line;
        };
        let (mut at, mut line) = (pos.byte() as usize, pos.line());
        while let Some(&c) = self.bytes.get(at) {
            if !matches!(c, b'#' | b'\n' | b'\r') {
                break;
            }
            match memchr::memchr(b'\n', self.bytes.get(at..).unwrap_or(&[])) {
                Some(i) => {
                    at += i + 1;
                    line += 1;
                }
                None => break,
            }
        }
        self.header_line - 1 + line
    }

    /// Reads records `0..=upto` again (the error path only), pushing their
    /// times; returns the line of the last one read.
    fn reread(&self, upto: usize, time: usize, scale: f64, times: &mut Vec<f64>) -> u64 {
        let mut rdr = self.reader();
        let mut rec = ::csv::ByteRecord::new();
        for _ in 0..=upto {
            if !matches!(rdr.read_byte_record(&mut rec), Ok(true)) {
                break;
            }
            times.push(number(&rec[time]).unwrap_or(f64::NAN) * scale);
        }
        self.line(&rec)
    }
}

/// Reads the comment lines before the header; returns the metadata, and
/// the header's line, byte offset and text.
fn preamble<'t>(path: &Path, text: &'t str) -> Result<(Preamble, u64, usize, &'t str), InputError> {
    let mut meta = Preamble::default();
    let mut offset = 0_usize;
    for (i, raw) in text.split_inclusive('\n').enumerate() {
        let line = raw.trim();
        if let Some(comment) = line.strip_prefix('#') {
            meta.comment(path, i as u64 + 1, comment)?;
        } else if !line.is_empty() {
            return Ok((meta, i as u64 + 1, offset, line));
        }
        offset += raw.len();
    }
    Err(InputError::file(path, InputErrorKind::NoHeader))
}

/// Reads CSV from bytes; `path` names the file in errors.
pub fn parse_csv(
    path: &Path,
    bytes: &[u8],
    options: &ReadOptions,
) -> Result<RecordedPulse, InputError> {
    let text = decode_text(path, bytes, false)?;
    if text.trim().is_empty() {
        return Err(InputError::file(path, InputErrorKind::Empty));
    }
    let (meta, header_line, header_offset, header_text) = preamble(path, &text)?;
    let body = Body {
        bytes: &text.as_bytes()[header_offset..],
        delimiter: sniff_delimiter(header_text),
        header_line,
    };
    let mut rdr = body.reader();
    let headers: Vec<String> = rdr
        .byte_headers()
        .map_err(|e| csv_error(path, header_line, &e))?
        .iter()
        .map(|h| {
            String::from_utf8_lossy(h)
                .trim()
                .trim_matches('"')
                .trim()
                .to_owned()
        })
        .collect();
    let cols = Columns::pick(path, header_line, header_text, &headers, options)?;

    // The common case first: an unquoted numeric body, split by lines and
    // the delimiter directly (measured: about twice the speed of the csv
    // crate's general state machine on such files). Anything unusual, an
    // error included, falls through to the general reader below, which
    // reports it with its line.
    if let Some(fast) = fast_body(&body, &cols, headers.len()) {
        return finish(path, meta, &headers, &cols, fast);
    }
    // One sample per line at most: an exact-enough capacity, no regrowth.
    let mut values = Vec::with_capacity(row_capacity(body.bytes));
    let mut rec = ::csv::ByteRecord::new();
    let (ti, ai) = (cols.time, cols.accel);
    // The time axis is checked on the fly against the first step; only a
    // file that strays from it is checked again, exactly, against the
    // median step (`uniform_step`), which also finds the offending line.
    let mut axis = TimeAxis::default();
    let mut strays = false;
    loop {
        match rdr.read_byte_record(&mut rec) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(path, header_line, &e)),
        }
        let line = body.line(&rec);
        let t = number(&rec[ti])
            .map_err(|nf| number_error(path, line, &headers[ti], &rec[ti], nf))?
            * cols.time_scale;
        let a = number(&rec[ai])
            .map_err(|nf| number_error(path, line, &headers[ai], &rec[ai], nf))?
            * cols.accel_scale;
        match axis.push(values.len(), t) {
            Step::Uniform => {}
            Step::Strays => strays = true,
            Step::NotAfter => return Err(InputError::at(path, line, axis.not_after(t))),
        }
        values.push(a);
    }
    let n = values.len();
    match n {
        0 => return Err(InputError::at(path, header_line, InputErrorKind::NoSamples)),
        1 => {
            let line = body.reread(0, ti, cols.time_scale, &mut Vec::new());
            return Err(InputError::at(path, line, InputErrorKind::OneSample));
        }
        _ => {}
    }
    if strays {
        let mut times = Vec::with_capacity(n);
        body.reread(n, ti, cols.time_scale, &mut times);
        if let Err((i, step, median)) = uniform_step(&times) {
            let line = body.reread(i, ti, cols.time_scale, &mut Vec::new());
            let kind = InputErrorKind::NonUniformStep { step, median };
            return Err(InputError::at(path, line, kind));
        }
    }
    finish(
        path,
        meta,
        &headers,
        &cols,
        Parsed {
            values,
            t_first: axis.first,
            t_last: axis.last,
            largest_step_deviation: axis.largest_deviation,
        },
    )
}

/// The time axis as rows arrive: strictly increasing, each step within 1 %
/// of the first one. The one rule of both of the reader's paths: the fast
/// path gives up at the first fault, the general one reports a time that
/// is not after the previous one at its row and checks a file that strays
/// exactly against the median step.
#[derive(Default)]
pub(crate) struct TimeAxis {
    first: f64,
    last: f64,
    first_step: f64,
    /// Largest `|step - first step|` so far, s.
    largest_deviation: f64,
}

/// What [`TimeAxis::push`] found.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Step {
    /// On the axis.
    Uniform,
    /// After the previous time, but more than 1 % off the first step.
    Strays,
    /// Not after the previous time.
    NotAfter,
}

impl TimeAxis {
    /// Takes the time of row `n` (0-based), s.
    #[inline(always)]
    pub(crate) fn push(&mut self, n: usize, t: f64) -> Step {
        let mut found = Step::Uniform;
        match n {
            0 => self.first = t,
            _ if t <= self.last => return Step::NotAfter,
            1 => self.first_step = t - self.last,
            _ => {
                let deviation = ((t - self.last) - self.first_step).abs();
                self.largest_deviation = self.largest_deviation.max(deviation);
                if deviation > 0.01 * self.first_step {
                    found = Step::Strays;
                }
            }
        }
        self.last = t;
        found
    }

    /// Whether every time of `times` (finite) is after the one before and
    /// every step within 1 % of the first: [`TimeAxis::push`]'s rule over a
    /// whole axis, with the same arithmetic, branch-free (it vectorises).
    /// `true` means `push` would return [`Step::Uniform`] for every time.
    #[allow(
        clippy::needless_bitwise_bool,
        reason = "branch-free on purpose: the fold vectorises"
    )]
    pub(crate) fn uniform(times: &[f64]) -> bool {
        let [t0, t1, ..] = *times else {
            return true;
        };
        let first_step = t1 - t0;
        times.iter().zip(&times[1..]).fold(true, |ok, (&last, &t)| {
            let deviation = ((t - last) - first_step).abs();
            ok & (t > last) & !(deviation > 0.01 * first_step)
        })
    }

    /// The error for a time `t` that [`TimeAxis::push`] found not after the
    /// previous one.
    fn not_after(&self, t: f64) -> InputErrorKind {
        if t == self.last {
            InputErrorKind::DuplicateTime(t)
        } else {
            InputErrorKind::NonMonotonicTime {
                time: t,
                previous: self.last,
            }
        }
    }
}

/// Samples read from a body: accelerations (scaled) and the first and last
/// times (scaled), the time axis already checked.
struct Parsed {
    values: Vec<f64>,
    /// Largest deviation of a step from the first step, s.
    largest_step_deviation: f64,
    t_first: f64,
    t_last: f64,
}

fn finish(
    path: &Path,
    meta: Preamble,
    headers: &[String],
    cols: &Columns,
    p: Parsed,
) -> Result<RecordedPulse, InputError> {
    // Bounded already by the file's size (4 bytes a row at least); the
    // record limit is the same for every format.
    super::check_samples(
        path,
        None,
        "the count of sample rows",
        p.values.len() as u64,
    )?;
    let mut metadata = meta.pairs;
    if cols.decel {
        metadata.push((
            "sign".into(),
            "deceleration positive in the file, negated to SAE J211".into(),
        ));
    }
    let n = p.values.len();
    let mut pulse = RecordedPulse::new(
        path,
        headers[cols.accel].clone(),
        (p.t_last - p.t_first) / (n - 1) as f64,
        p.t_first,
        p.values,
        cols.unit,
    );
    pulse.time_step_deviation = Some(p.largest_step_deviation / pulse.sample_period_s);
    pulse.cfc = meta.cfc;
    pulse.v0_mps = meta.v0_mps;
    pulse.v0_guessed = meta.v0_guessed;
    pulse.static_crush_m = meta.static_crush_m;
    pulse.metadata = metadata;
    Ok(pulse)
}

/// The fast path of [`parse_csv`]: `None` unless every data line is
/// `number<delimiter>number...` with the header's field count, no quotes,
/// at least two samples, increasing times and a uniform step (within 1 %
/// of the first step). `#` comment lines and blank lines are skipped, as
/// the general reader skips them.
fn fast_body(body: &Body<'_>, cols: &Columns, fields: usize) -> Option<Parsed> {
    let bytes = body.bytes;
    if memchr::memchr(b'"', bytes).is_some() {
        return None;
    }
    let skip_spaces = |mut p: usize| {
        while bytes.get(p) == Some(&b' ') {
            p += 1;
        }
        p
    };
    // Past the header row.
    let mut pos = memchr::memchr(b'\n', bytes)? + 1;
    let mut values = Vec::with_capacity(row_capacity(bytes));
    let (ti, ai) = (cols.time, cols.accel);
    let mut axis = TimeAxis::default();
    while let Some(&c) = bytes.get(pos) {
        match c {
            b'\n' => {
                pos += 1;
                continue;
            }
            b'\r' if bytes.get(pos + 1) == Some(&b'\n') => {
                pos += 2;
                continue;
            }
            b'#' => {
                pos = memchr::memchr(b'\n', &bytes[pos..]).map_or(bytes.len(), |i| pos + i + 1);
                continue;
            }
            _ => {}
        }
        // One record: numbers between delimiters, parsed where they stand.
        let (mut t, mut a) = (0.0, 0.0);
        for k in 0..fields {
            pos = skip_spaces(pos);
            let (v, n) = fast_float2::parse_partial::<f64, _>(bytes.get(pos..)?).ok()?;
            if n == 0 || !v.is_finite() {
                return None;
            }
            pos = skip_spaces(pos + n);
            if k == ti {
                t = v * cols.time_scale;
            }
            if k == ai {
                a = v * cols.accel_scale;
            }
            if k + 1 < fields {
                if bytes.get(pos) != Some(&body.delimiter) {
                    return None;
                }
                pos += 1;
            }
        }
        match bytes.get(pos) {
            None => {}
            Some(b'\n') => pos += 1,
            Some(b'\r') if bytes.get(pos + 1) == Some(&b'\n') => pos += 2,
            Some(_) => return None,
        }
        if axis.push(values.len(), t) != Step::Uniform {
            return None;
        }
        values.push(a);
    }
    (values.len() >= 2).then_some(Parsed {
        values,
        t_first: axis.first,
        t_last: axis.last,
        largest_step_deviation: axis.largest_deviation,
    })
}

/// Lines in `bytes`.
fn count_newlines(bytes: &[u8]) -> usize {
    memchr::memchr_iter(b'\n', bytes).count()
}

/// The sample vector's capacity: one per line, but no more than one per 4
/// bytes (the shortest data row, `0,0\n`), so that a file of blank lines
/// does not reserve 8 bytes for each.
fn row_capacity(bytes: &[u8]) -> usize {
    (count_newlines(bytes) + 1).min(bytes.len() / 4 + 1)
}

/// Parses one numeric field (ASCII spaces around it allowed): NaN and
/// infinities are `Err(true)`, anything else that is not a number
/// `Err(false)`.
#[inline]
fn number(field: &[u8]) -> Result<f64, bool> {
    let f = field.trim_ascii();
    match fast_float2::parse::<f64, _>(f) {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(true),
        Err(_) => Err(false),
    }
}

/// The error for a field `number` refused (`non_finite` from its `Err`).
#[cold]
fn number_error(
    path: &Path,
    line: u64,
    column: &str,
    field: &[u8],
    non_finite: bool,
) -> InputError {
    let text = String::from_utf8_lossy(field.trim_ascii()).into_owned();
    let what = format!("column {column}");
    let kind = if non_finite {
        InputErrorKind::NonFinite { what, text }
    } else {
        InputErrorKind::NotANumber { what, text }
    };
    InputError::at(path, line, kind)
}

fn sniff_delimiter(header: &str) -> u8 {
    let count = |c: char| header.matches(c).count();
    let (comma, semi, tab) = (count(','), count(';'), count('\t'));
    if semi > comma && semi >= tab {
        b';'
    } else if tab > comma && tab > semi {
        b'\t'
    } else {
        b','
    }
}

fn csv_error(path: &Path, header_line: u64, e: &::csv::Error) -> InputError {
    let line_of = |p: &::csv::Position| header_line - 1 + p.line();
    match e.kind() {
        ::csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => {
            let kind = InputErrorKind::FieldCount {
                expected: *expected_len,
                found: *len,
            };
            match pos {
                Some(p) => InputError::at(path, line_of(p), kind),
                None => InputError::file(path, kind),
            }
        }
        ::csv::ErrorKind::Io(io) => InputError::file(
            path,
            InputErrorKind::Io(std::io::Error::new(io.kind(), io.to_string())),
        ),
        _ => match e.position() {
            Some(p) => InputError::at(path, line_of(p), InputErrorKind::Csv(e.to_string())),
            None => InputError::file(path, InputErrorKind::Csv(e.to_string())),
        },
    }
}

/// The chosen columns and their scales to SI.
struct Columns {
    time: usize,
    time_scale: f64,
    accel: usize,
    accel_scale: f64,
    unit: RecordedUnit,
    decel: bool,
}

impl Columns {
    fn pick(
        path: &Path,
        line: u64,
        header_text: &str,
        headers: &[String],
        options: &ReadOptions,
    ) -> Result<Self, InputError> {
        let err = |kind| InputError::at(path, line, kind);
        let parts: Vec<(String, Option<String>)> = headers.iter().map(|h| split_unit(h)).collect();
        let roles: Vec<Role> = parts.iter().map(|(n, _)| role(n)).collect();
        let list = || headers.join(", ");

        let Some(time) = roles.iter().position(|r| *r == Role::Time) else {
            if headers
                .iter()
                .all(|h| fast_float2::parse::<f64, _>(h.trim()).is_ok())
            {
                return Err(err(InputErrorKind::MissingHeader(header_text.to_owned())));
            }
            return Err(err(InputErrorKind::NoTimeColumn(list())));
        };
        let time_scale = match &parts[time].1 {
            None => return Err(err(InputErrorKind::MissingUnit(headers[time].clone()))),
            Some(u) => time_unit(u).ok_or_else(|| {
                err(InputErrorKind::UnknownUnit {
                    column: headers[time].clone(),
                    unit: u.clone(),
                    expected: TIME_UNITS,
                })
            })?,
        };

        let accel = if let Some(want) = &options.channel {
            let want = want.trim();
            headers
                .iter()
                .zip(&parts)
                .position(|(h, (name, _))| {
                    h.eq_ignore_ascii_case(want) || name.eq_ignore_ascii_case(want)
                })
                .ok_or_else(|| {
                    err(InputErrorKind::UnknownChannel {
                        requested: want.to_owned(),
                        available: headers.to_vec(),
                    })
                })?
        } else {
            let x_or_none = |r: &Role, d: bool| matches!(r, Role::Accel { axis: None | Some('x'), decel } if *decel == d);
            roles
                .iter()
                .position(|r| x_or_none(r, false))
                .or_else(|| roles.iter().position(|r| x_or_none(r, true)))
                .ok_or_else(|| err(InputErrorKind::NoAccelColumn(list())))?
        };
        let decel = matches!(roles[accel], Role::Accel { decel: true, .. });
        let unit = match &parts[accel].1 {
            None => return Err(err(InputErrorKind::MissingUnit(headers[accel].clone()))),
            Some(u) => accel_unit(u).ok_or_else(|| {
                err(InputErrorKind::UnknownUnit {
                    column: headers[accel].clone(),
                    unit: u.clone(),
                    expected: ACCEL_UNITS,
                })
            })?,
        };
        let sign = if decel { -1.0 } else { 1.0 };
        Ok(Self {
            time,
            time_scale,
            accel,
            accel_scale: sign * unit.to_si(),
            unit,
            decel,
        })
    }
}

/// Metadata from the comment lines before the header.
#[derive(Default)]
struct Preamble {
    pairs: Vec<(String, String)>,
    v0_mps: Option<f64>,
    v0_guessed: bool,
    static_crush_m: Option<f64>,
    cfc: Option<CfcClass>,
}

impl Preamble {
    fn comment(&mut self, path: &Path, line: u64, comment: &str) -> Result<(), InputError> {
        let Some((key, value)) = comment.split_once(':') else {
            return Ok(());
        };
        let (key, value) = (key.trim(), value.trim());
        if key.is_empty() || key.len() > 64 {
            // Free text that happens to contain a colon.
            return Ok(());
        }
        let bad = |reason: &str| {
            InputError::at(
                path,
                line,
                InputErrorKind::BadMetadata {
                    key: key.to_owned(),
                    value: value.to_owned(),
                    reason: reason.to_owned(),
                },
            )
        };
        let whole: String = key
            .chars()
            .filter(|c| !matches!(c, '_' | ' ' | '-'))
            .collect::<String>()
            .to_ascii_lowercase();
        if whole == "v0source" {
            // `scale` writes `guess` when its record's v0 was one.
            self.v0_guessed = value.eq_ignore_ascii_case("guess");
            self.pairs.push((key.to_owned(), value.to_owned()));
            return Ok(());
        }
        let (name, key_unit) = split_unit(key);
        let name: String = name
            .chars()
            .filter(|c| !matches!(c, '_' | ' ' | '-'))
            .collect();
        if matches!(
            name.as_str(),
            "v0" | "impactspeed" | "impactvelocity" | "vimpact"
        ) {
            let (v, value_unit) = number_and_unit(value)
                .ok_or_else(|| bad("not a number (write e.g. `# v0_mps: 15.6`)"))?;
            let ((Some(unit), "") | (None, unit)) = (key_unit.as_deref(), value_unit.as_str())
            else {
                return Err(bad("unit given twice"));
            };
            if unit.is_empty() {
                return Err(bad("no unit: write v0_mps, v0_kmh or v0_mph"));
            }
            let scale =
                speed_unit(unit).ok_or_else(|| bad("unknown speed unit (mps, kmh, mph)"))?;
            // 0 is "no impact speed" (a misuse event's file), not an error.
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad("impact speed must be positive (or 0: no impact speed)"));
            }
            self.v0_mps = (v > 0.0).then_some(v * scale);
        } else if name == "staticcrush" {
            let (v, value_unit) = number_and_unit(value)
                .ok_or_else(|| bad("not a number (write e.g. `# static_crush_mm: 518`)"))?;
            let ((Some(unit), "") | (None, unit)) = (key_unit.as_deref(), value_unit.as_str())
            else {
                return Err(bad("unit given twice"));
            };
            if unit.is_empty() {
                return Err(bad("no unit: write static_crush_m or static_crush_mm"));
            }
            let scale = crate::quantity::LENGTH
                .factor(unit)
                .ok_or_else(|| bad("unknown length unit (mm, cm, m, in, ft)"))?;
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad("a crush is not negative"));
            }
            self.static_crush_m = Some(v * scale);
        } else if name == "cfc" {
            self.cfc = crate::filter::parse_cfc_class(value)
                .map_err(|_| bad("expected a CFC class (60, 180, 600, 1000) or none"))?;
        }
        self.pairs.push((key.to_owned(), value.to_owned()));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roles() {
        assert_eq!(role("time"), Role::Time);
        assert_eq!(role("t"), Role::Time);
        for a in ["accel", "acc", "a", "acceleration"] {
            assert_eq!(
                role(a),
                Role::Accel {
                    axis: None,
                    decel: false
                },
                "{a}"
            );
        }
        for a in ["accel_x", "a_x", "ax", "x_accel", "acc x"] {
            assert_eq!(
                role(a),
                Role::Accel {
                    axis: Some('x'),
                    decel: false
                },
                "{a}"
            );
        }
        assert_eq!(
            role("accel_y"),
            Role::Accel {
                axis: Some('y'),
                decel: false
            }
        );
        assert_eq!(
            role("decel"),
            Role::Accel {
                axis: None,
                decel: true
            }
        );
        assert_eq!(role("velocity"), Role::Other);
        assert_eq!(role("angle"), Role::Other);
    }

    #[test]
    fn delimiters() {
        assert_eq!(sniff_delimiter("time_s,accel_g"), b',');
        assert_eq!(sniff_delimiter("time_s;accel_g"), b';');
        assert_eq!(sniff_delimiter("time_s\taccel_g"), b'\t');
        // A decimal comma inside a unit does not fool it.
        assert_eq!(sniff_delimiter("time [s];a [m/s2];note"), b';');
    }

    #[test]
    fn newline_count() {
        let text: String = (0..20_000)
            .map(|i| if i % 7 == 0 { '\n' } else { 'x' })
            .collect();
        let want: usize = text.bytes().map(|b| usize::from(b == b'\n')).sum();
        for cut in [0, 1, 31, 32, 33, 8160, 8161, 20_000] {
            let b = &text.as_bytes()[..cut];
            let naive: usize = b.iter().map(|&c| usize::from(c == b'\n')).sum();
            assert_eq!(count_newlines(b), naive);
        }
        assert_eq!(count_newlines(text.as_bytes()), want);
    }

    #[test]
    fn cfc_values() {
        use crate::filter::parse_cfc_class;
        assert_eq!(parse_cfc_class("60"), Ok(Some(CfcClass::Cfc60)));
        assert_eq!(parse_cfc_class("CFC 180"), Ok(Some(CfcClass::Cfc180)));
        assert_eq!(parse_cfc_class("none"), Ok(None));
        assert_eq!(parse_cfc_class("NOVALUE"), Ok(None));
        assert!(parse_cfc_class("soft").is_err());
    }
}

#[cfg(test)]
mod time_axis_screen {
    use super::{Step, TimeAxis};
    use proptest::prelude::*;

    /// `TimeAxis::push` over a whole axis: whether every step is uniform.
    fn step_by_step(times: &[f64]) -> bool {
        let mut axis = TimeAxis::default();
        times
            .iter()
            .enumerate()
            .all(|(i, &t)| axis.push(i, t) == Step::Uniform)
    }

    #[test]
    fn screen_of_hand_made_axes() {
        assert!(TimeAxis::uniform(&[0.0, 1.0, 2.0, 3.0]));
        assert!(TimeAxis::uniform(&[0.0, 1.0, 2.0099]));
        assert!(!TimeAxis::uniform(&[0.0, 1.0, 2.0101]), "a stray step");
        assert!(!TimeAxis::uniform(&[0.0, 1.0, 1.0]), "a repeated time");
        assert!(!TimeAxis::uniform(&[1.0, 0.0]), "decreasing");
        assert!(TimeAxis::uniform(&[5.0]));
    }

    proptest! {
        /// The branch-free screen says uniform exactly where the reader's
        /// step-by-step rule finds every step uniform: axes with jitter
        /// around 1 % of the step, repeated and reversed times.
        #[test]
        fn screen_is_the_step_rule(
            t0 in -1.0f64..1.0,
            h in 1e-6f64..1e-2,
            jitter in proptest::collection::vec(-0.012f64..0.012, 1..200),
            fault in proptest::option::of((0usize..200, prop_oneof![Just(0.0), Just(-1.0), Just(-2.0)])),
        ) {
            let mut times = vec![t0];
            for j in &jitter {
                let last = *times.last().unwrap();
                times.push(last + h * (1.0 + j));
            }
            if let Some((at, step)) = fault {
                let at = at % times.len();
                if at > 0 {
                    times[at] = times[at - 1] + step * h;
                }
            }
            prop_assert_eq!(TimeAxis::uniform(&times), step_by_step(&times));
        }
    }
}
