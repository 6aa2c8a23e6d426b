//! ISO/TS 13499 multimedia exchange (ISO-MME) test folders.
//!
//! What is read, and how (the ISO-MME 1.6 layout, checked against verbatim
//! headers of a real BASt barrier test; no whole real test was at hand):
//!
//! ```text
//! T01/                      the test folder (or T01.zip holding it, at
//!   T01.mme                 its top or inside one folder)
//!   Channel/T01.chn         channel list
//!   Channel/T01.001 ...     one file per channel
//! ```
//!
//! * Every file is made of `Key :value` lines (the key padded with spaces,
//!   split at the first `:`; `NOVALUE` or an empty value means "not
//!   given"). A non-empty line that is not of that form in a header is an
//!   error. Text may be UTF-8 or ISO 8859-1.
//! * `<name>.mme` (the one `.mme` file at the folder's top): every given
//!   pair is kept as metadata, in order. The impact speed is
//!   `Velocity test object N` (also spelt `Test object velocity N`, and
//!   `Velocity test object N lon.` as Euro NCAP writers do), for the test
//!   object `N` of the chosen channel (its `Test object number`, else its
//!   code's first character when a digit: a barrier's code starts with
//!   `M`), in **m/s** unless the value carries a unit (`50 km/h`). A real
//!   BASt header (`Velocity test object 1 :13.92`, a 50 km/h barrier)
//!   confirms m/s without a unit.
//! * `Channel/<name>.chn` (or the one `.chn` there): the lines
//!   `Name of channel NNN :CODE...` (also `Name of the channel NNN`) list
//!   the channels; the channel code is the value's first word (up to a
//!   space or `/`). When that word is not a 16-character code, the channel
//!   file's own `Channel code` is used. Channel `NNN` is the file
//!   `Channel/<chn name>.NNN`. Only the chosen channel's file must exist.
//! * A channel file: a header of `Key :value` lines, then one value per line
//!   (the header ends at the first line that is a number). Read fields:
//!   `Channel code`, `Name of the channel`, `Unit` (`g`, `m/s**2`,
//!   `m/s^2`, `m/s2`), `Time of first sample` (s), `Sampling interval` (s),
//!   `Number of samples` (the count of values that must follow), `Channel
//!   frequency class` (the CFC already applied; when not given, the code's
//!   last character: `A` 1000, `B` 600, `C` 180, `D` 60, others none). All
//!   given header pairs are kept as metadata, keyed `channel: <field>`.
//!   Signs are taken as SAE J211 (ISO 6487), as the standard prescribes.
//! * Channel choice ([`ReadOptions::channel`]): a code pattern with `?` and
//!   `*` wildcards (case-insensitive), or a channel number (`3`, `003`); by
//!   default the vehicle pulse of [`super::channel_rule`] among the channels
//!   of test object [`ReadOptions::vehicle`] (default 1): a vehicle CG x
//!   acceleration (`?0VEHCCG...ACX?`), else occupant-compartment structure
//!   (`SILL`, `BPIL`, `FLOR`, `SEAT`, `SEBE`, ...), never a dummy's; else an
//!   error listing the structure's acceleration channels.
//!
//! A channel file can also be read alone (its path given directly, named
//! by its number extension); it then has no impact speed.

use std::path::{Path, PathBuf};

use rttf_core::cfc::CfcClass;

use super::bundle::{Bundle, split_parent};
use super::channel_rule::{self, ChannelFacts, words};
use super::{
    InputError, InputErrorKind, ReadOptions, accel_unit, decode_text, glob_match, has_ext,
    number_and_unit, speed_unit, with_file_bytes,
};
use crate::pulse::RecordedPulse;

/// One `Key :value` line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HeaderLine {
    /// The key, trimmed.
    pub key: String,
    /// The value, trimmed.
    pub value: String,
    /// Its 1-based line.
    pub line: u64,
}

/// A parsed channel file.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelFile {
    /// The header lines, in order.
    pub header: Vec<HeaderLine>,
    /// `Channel code`, if given.
    pub code: Option<String>,
    /// `Name of the channel`, if given.
    pub name: Option<String>,
    /// `Unit`, as written.
    pub unit: String,
    /// `Time of first sample`, s.
    pub t0_s: f64,
    /// `Sampling interval`, s.
    pub sample_period_s: f64,
    /// `Channel frequency class` (or from the code's last character).
    pub cfc: Option<CfcClass>,
    /// The values, in the file's unit.
    pub values: Vec<f64>,
}

fn given(value: &str) -> bool {
    !(value.is_empty() || value.eq_ignore_ascii_case("novalue"))
}

/// `Key :value` lines of a whole header file (`.mme`, `.chn`).
fn parse_key_values(path: &Path, text: &str) -> Result<Vec<HeaderLine>, InputError> {
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i as u64 + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        match l.split_once(':') {
            Some((k, v)) if !k.trim().is_empty() => out.push(HeaderLine {
                key: k.trim().to_owned(),
                value: v.trim().to_owned(),
                line,
            }),
            _ => {
                return Err(InputError::at(
                    path,
                    line,
                    InputErrorKind::BadHeaderLine(l.to_owned()),
                ));
            }
        }
    }
    Ok(out)
}

fn find<'a>(header: &'a [HeaderLine], key: &str) -> Option<&'a HeaderLine> {
    header.iter().find(|h| h.key.eq_ignore_ascii_case(key))
}

/// Whether text looks like an ISO-MME channel file header.
pub(crate) fn looks_like_channel_file(text: &str) -> bool {
    const KEYS: [&str; 4] = [
        "number of samples",
        "sampling interval",
        "data format edition number",
        "instrumentation standard",
    ];
    text.lines().take(60).any(|l| {
        l.split_once(':').is_some_and(|(k, _)| {
            let k = k.trim().to_ascii_lowercase();
            KEYS.contains(&k.as_str())
        })
    })
}

/// Parses a channel file: header then values. `path` names it in errors.
pub fn parse_channel_file(path: &Path, bytes: &[u8]) -> Result<ChannelFile, InputError> {
    let text = decode_text(path, bytes, true)?;
    if text.trim().is_empty() {
        return Err(InputError::file(path, InputErrorKind::Empty));
    }
    let (header, values) = header_and_values(path, &text)?;
    let required = |key: &'static str| {
        find(&header, key)
            .filter(|h| given(&h.value))
            .ok_or_else(|| InputError::file(path, InputErrorKind::MissingHeaderField(key)))
    };
    let number = |key: &'static str, positive: bool| -> Result<f64, InputError> {
        let h = required(key)?;
        match fast_float2::parse::<f64, _>(&h.value) {
            Ok(v) if v.is_finite() && (!positive || v > 0.0) => Ok(v),
            _ => Err(InputError::at(
                path,
                h.line,
                InputErrorKind::BadHeaderValue {
                    field: key.to_owned(),
                    value: h.value.clone(),
                    expected: if positive {
                        "a positive number (s)"
                    } else {
                        "a number (s)"
                    },
                },
            )),
        }
    };
    let sample_period_s = number("Sampling interval", true)?;
    let t0_s = number("Time of first sample", false)?;
    let unit = required("Unit")?.value.clone();
    let code = find(&header, "Channel code")
        .filter(|h| given(&h.value))
        .map(|h| h.value.clone());
    let name = find(&header, "Name of the channel")
        .filter(|h| given(&h.value))
        .map(|h| h.value.clone());
    let cfc = match find(&header, "Channel frequency class").filter(|h| given(&h.value)) {
        Some(h) => crate::filter::parse_cfc_class(&h.value).map_err(|_| {
            InputError::at(
                path,
                h.line,
                InputErrorKind::BadHeaderValue {
                    field: h.key.clone(),
                    value: h.value.clone(),
                    expected: "a CFC class (60, 180, 600, 1000) or NOVALUE",
                },
            )
        })?,
        None => code.as_deref().and_then(cfc_of_code),
    };
    Ok(ChannelFile {
        header,
        code,
        name,
        unit,
        t0_s,
        sample_period_s,
        cfc,
        values,
    })
}

/// Splits a channel file into its `Key :value` header and its values,
/// checking the count against `Number of samples`.
fn header_and_values(path: &Path, text: &str) -> Result<(Vec<HeaderLine>, Vec<f64>), InputError> {
    let mut header = Vec::new();
    let mut values = Vec::new();
    let mut expected: Option<u64> = None;
    let mut last_line = 0;
    for (i, raw) in text.lines().enumerate() {
        let line = i as u64 + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        last_line = line;
        if expected.is_none() {
            if fast_float2::parse::<f64, _>(l).is_ok() {
                expected = Some(field_count(path, &header)?);
            } else {
                match l.split_once(':') {
                    Some((k, v)) if !k.trim().is_empty() => {
                        header.push(HeaderLine {
                            key: k.trim().to_owned(),
                            value: v.trim().to_owned(),
                            line,
                        });
                        continue;
                    }
                    _ => {
                        let kind = InputErrorKind::BadHeaderLine(l.to_owned());
                        return Err(InputError::at(path, line, kind));
                    }
                }
            }
        }
        let n = expected.unwrap_or(0);
        if values.len() as u64 >= n {
            let kind = InputErrorKind::ExtraValues {
                expected: n,
                field: "Number of samples",
            };
            return Err(InputError::at(path, line, kind));
        }
        match fast_float2::parse::<f64, _>(l) {
            Ok(v) if v.is_finite() => values.push(v),
            r => {
                let what = format!("value {}", values.len() + 1);
                let text = l.to_owned();
                let kind = if r.is_ok() {
                    InputErrorKind::NonFinite { what, text }
                } else {
                    InputErrorKind::NotANumber { what, text }
                };
                return Err(InputError::at(path, line, kind));
            }
        }
    }
    let n = match expected {
        Some(n) => n,
        None => field_count(path, &header)?,
    };
    if (values.len() as u64) < n {
        let kind = InputErrorKind::Truncated {
            expected: n,
            found: values.len() as u64,
            field: "Number of samples",
        };
        return Err(InputError::at(path, last_line + 1, kind));
    }
    Ok((header, values))
}

/// `Number of samples`.
fn field_count(path: &Path, header: &[HeaderLine]) -> Result<u64, InputError> {
    let h = find(header, "Number of samples")
        .filter(|h| given(&h.value))
        .ok_or_else(|| {
            InputError::file(
                path,
                InputErrorKind::MissingHeaderField("Number of samples"),
            )
        })?;
    match h.value.parse::<u64>() {
        Ok(n) if n > 0 => {
            // Before a single value is read or stored.
            super::check_samples(path, Some(h.line), "Number of samples", n)?;
            Ok(n)
        }
        _ => Err(InputError::at(
            path,
            h.line,
            InputErrorKind::BadHeaderValue {
                field: h.key.clone(),
                value: h.value.clone(),
                expected: "a positive whole number",
            },
        )),
    }
}

/// The CFC of a channel code's filter class character.
pub fn cfc_of_code(code: &str) -> Option<CfcClass> {
    if code.len() != 16 {
        return None;
    }
    match code.as_bytes()[15].to_ascii_uppercase() {
        b'A' => Some(CfcClass::Cfc1000),
        b'B' => Some(CfcClass::Cfc600),
        b'C' => Some(CfcClass::Cfc180),
        b'D' => Some(CfcClass::Cfc60),
        _ => None,
    }
}

fn is_code(s: &str) -> bool {
    s.len() == 16 && s.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'?')
}

/// A channel listed in the `.chn` file.
#[derive(Clone, Debug)]
struct Listed {
    number: String,
    code: String,
    /// What the `.chn` line says after the code.
    description: String,
    line: u64,
    /// Where its file should be (`Channel/<name>.NNN`).
    expected: String,
    /// The file found there (case-insensitive), if any.
    file: Option<String>,
    /// For a code that is not ISO 13499's 16 characters: the channel
    /// file's own `Dimension` and `Direction` fields, where it has them.
    own_axis: Option<(String, String)>,
}

/// ISO 13499's channel code length.
const CODE_LEN: usize = 16;

impl Listed {
    /// Whether its code is malformed (not [`CODE_LEN`] characters).
    fn malformed(&self) -> bool {
        self.code.chars().count() != CODE_LEN
    }

    /// `013 11CHST0000H3ACXC  Driver chest x`, for lists.
    fn line(&self) -> String {
        if self.description.is_empty() {
            format!("{} {}", self.number, self.code)
        } else {
            format!("{} {}  {}", self.number, self.code, self.description)
        }
    }

    /// What a list of channels says of a malformed code.
    fn malformed_note(&self) -> String {
        let n = self.code.chars().count();
        match &self.own_axis {
            Some((dim, dir)) => format!(
                "malformed code {}: {n} characters, not {CODE_LEN}; its header says Dimension {dim}, Direction {dir}",
                self.code
            ),
            None => format!(
                "malformed code {}: {n} characters, not {CODE_LEN}, and no Dimension and Direction in its header",
                self.code
            ),
        }
    }
}

/// The files of an ISO-MME test being read.
struct Opened {
    bundle: Bundle,
    /// The `.mme` file, when there is one.
    mme: Option<String>,
    /// The `.chn` file, when given directly.
    chn: Option<String>,
}

impl Opened {
    /// A whole test (folder, zip, in memory): its shallowest `.mme` file.
    fn whole(bundle: Bundle) -> Result<Self, InputError> {
        let mme = shallowest(bundle.root(), &bundle, "mme")?;
        Ok(Opened {
            bundle,
            mme,
            chn: None,
        })
    }
}

/// Opens the test folder for `path` (a folder, `.zip`, `.mme` or `.chn`);
/// `None` for any other file, which is read as a single channel file.
fn open_test(path: &Path) -> Result<Option<Opened>, InputError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let name_of = |p: &Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    if path.is_dir() || super::is_zip(path) {
        Opened::whole(Bundle::open(path)?).map(Some)
    } else if ext == "mme" {
        // The .mme's folder and its Channel folder.
        let (bundle, name) = Bundle::dir_of(path, 2)?;
        Ok(Some(Opened {
            bundle,
            mme: Some(name),
            chn: None,
        }))
    } else if ext == "chn" {
        // <test>/Channel/<name>.chn: open the test folder.
        let channel_dir = path.parent().unwrap_or(Path::new(""));
        let test_dir = match channel_dir.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let bundle = Bundle::open(test_dir)?;
        let mme = shallowest(test_dir, &bundle, "mme").unwrap_or(None);
        let chn = Some(format!("{}/{}", name_of(channel_dir), name_of(path)));
        Ok(Some(Opened { bundle, mme, chn }))
    } else {
        Ok(None)
    }
}

/// The channels listed in a `.chn` file, and how it is named.
fn list_channels(bundle: &mut Bundle, chn_rel: &str) -> Result<(PathBuf, Vec<Listed>), InputError> {
    let shown = bundle.display(chn_rel);
    let bytes = bundle.read(chn_rel)?;
    let text = decode_text(&shown, &bytes, true)?;
    let header = parse_key_values(&shown, &text)?;
    let (dir, file) = split_parent(chn_rel);
    let stem = file.rsplit_once('.').map_or(file, |(s, _)| s);
    let mut listed = Vec::new();
    for h in &header {
        let Some(number) = channel_number(&h.key) else {
            continue;
        };
        let word = h
            .value
            .split(|c: char| c.is_whitespace() || c == '/')
            .find(|w| !w.is_empty())
            .unwrap_or("")
            .to_owned();
        let expected = if dir.is_empty() {
            format!("{stem}.{number}")
        } else {
            format!("{dir}/{stem}.{number}")
        };
        let description = h.value[h.value.find(&word).map_or(0, |i| i + word.len())..]
            .trim_start_matches(|c: char| c.is_whitespace() || c == '/')
            .trim()
            .to_owned();
        listed.push(Listed {
            number,
            code: word,
            description,
            line: h.line,
            file: bundle.find(&expected),
            expected,
            own_axis: None,
        });
    }
    if listed.is_empty() {
        return Err(InputError::file(
            &shown,
            InputErrorKind::Structure("no `Name of channel NNN :...` lines".into()),
        ));
    }
    // Codes that are not 16-character codes: ask the channel file.
    for l in &mut listed {
        if !is_code(&l.code)
            && let Some(f) = l.file.clone()
        {
            let bytes = bundle.read(&f)?;
            if let Ok(ChannelFile { code: Some(c), .. }) =
                parse_channel_file(&bundle.display(&f), &bytes)
            {
                l.code = c;
            }
        }
    }
    Ok((shown, listed))
}

/// The test objects (vehicles, by the first digit of the channel codes)
/// that have channels in the ISO-MME test at `path`, in order; empty for a
/// single channel file.
pub fn test_objects(path: &Path) -> Result<Vec<u32>, InputError> {
    let Some((_, listed)) = listed_channels(path)? else {
        return Ok(Vec::new());
    };
    let mut objects: Vec<u32> = listed
        .iter()
        .filter_map(|l| l.code.chars().next()?.to_digit(10))
        .filter(|&d| d > 0)
        .collect();
    objects.sort_unstable();
    objects.dedup();
    Ok(objects)
}

/// One channel of an ISO-MME test's channel list, for rules outside the
/// reader (the dummy rule, [`super::dummy_rule`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ListedChannel {
    /// The channel number as written (`013`): its `--channel` selector.
    pub number: String,
    /// The ISO 13499 channel code (the channel file's own where the list's
    /// is not a code).
    pub code: String,
    /// Whether its channel file is there.
    pub present: bool,
    /// `013 11CHST0000H3ACXC  Driver chest x`, for lists.
    pub listed: String,
}

/// The channels listed by the ISO-MME test at `path` (a folder, `.zip`,
/// `.mme` or `.chn`), in file order, and the channel list as shown in
/// messages; an error for a lone channel file (it lists nothing).
pub fn channel_list(path: &Path) -> Result<(PathBuf, Vec<ListedChannel>), InputError> {
    let Some((shown, listed)) = listed_channels(path)? else {
        return Err(InputError::file(
            path,
            InputErrorKind::Structure(
                "a lone channel file: give the test folder, its .mme or its .chn".into(),
            ),
        ));
    };
    let channels = listed
        .iter()
        .map(|l| ListedChannel {
            number: l.number.clone(),
            code: l.code.to_ascii_uppercase(),
            present: l.file.is_some(),
            listed: l.line(),
        })
        .collect();
    Ok((shown, channels))
}

/// The channel list of the ISO-MME test at `path` as shown in messages,
/// and its channels; `None` for a lone channel file (it lists nothing).
fn listed_channels(path: &Path) -> Result<Option<(PathBuf, Vec<Listed>)>, InputError> {
    let Some(Opened {
        mut bundle,
        mme,
        chn,
    }) = open_test(path)?
    else {
        return Ok(None);
    };
    let chn_rel = chn_of(&bundle, mme.as_deref(), chn, path)?;
    list_channels(&mut bundle, &chn_rel).map(Some)
}

/// The channel list of a test: the `.chn` given, else the one the `.mme`
/// file names by its folder and stem; an error without either.
fn chn_of(
    bundle: &Bundle,
    mme: Option<&str>,
    chn: Option<String>,
    path: &Path,
) -> Result<String, InputError> {
    if let Some(c) = chn {
        return Ok(c);
    }
    let m = mme.ok_or_else(|| {
        InputError::file(
            path,
            InputErrorKind::Structure("no .mme file in the test folder".into()),
        )
    })?;
    let (dir, name) = split_parent(m);
    let prefix = if dir.is_empty() {
        String::new()
    } else {
        format!("{dir}/")
    };
    let stem = name.rsplit_once('.').map_or(name, |(s, _)| s);
    find_chn(bundle, &prefix, stem, path)
}

/// Reads one channel of an ISO-MME test: `path` is the test folder, its
/// `.mme` or `.chn` file, a `.zip` of the folder, or a single channel file.
pub fn read_isomme(path: &Path, options: &ReadOptions) -> Result<RecordedPulse, InputError> {
    match open_test(path)? {
        Some(opened) => read_opened(path, opened, options),
        None => read_single_channel(path),
    }
}

/// Reads one channel of a whole test held in `bundle` (see
/// [`super::read_pulse_from_memory`]).
pub(crate) fn read_bundle(
    bundle: Bundle,
    options: &ReadOptions,
) -> Result<RecordedPulse, InputError> {
    let root = bundle.root().to_path_buf();
    read_opened(&root, Opened::whole(bundle)?, options)
}

/// Reads one channel of an opened test; `path` names the test in errors
/// about it as a whole.
fn read_opened(
    path: &Path,
    opened: Opened,
    options: &ReadOptions,
) -> Result<RecordedPulse, InputError> {
    let Opened {
        mut bundle,
        mme,
        chn,
    } = opened;

    // The .mme file (test metadata), optional only when given a .chn.
    let chn_rel = chn_of(&bundle, mme.as_deref(), chn, path)?;
    let (mme_header, mme_path) = match &mme {
        Some(m) => {
            let bytes = bundle.read(m)?;
            let shown = bundle.display(m);
            let text = decode_text(&shown, &bytes, true)?;
            (parse_key_values(&shown, &text)?, Some(shown))
        }
        None => (Vec::new(), None),
    };

    // The channel list, and the chosen channel.
    let (chn_shown, mut listed) = list_channels(&mut bundle, &chn_rel)?;
    // A malformed code says nothing reliable of what the channel measures:
    // its own header's dimension and direction stand in for the code's.
    for l in listed.iter_mut().filter(|l| l.malformed()) {
        let Some(file) = l.file.clone() else {
            continue;
        };
        let Ok(bytes) = bundle.read(&file) else {
            continue;
        };
        if let Ok(cf) = parse_channel_file(&bundle.display(&file), &bytes) {
            let field = |k: &str| find(&cf.header, k).map(|h| h.value.trim().to_ascii_uppercase());
            if let (Some(dim), Some(dir)) = (field("Dimension"), field("Direction")) {
                l.own_axis = Some((dim, dir));
            }
        }
    }
    let (chosen, place) =
        choose(&listed, options).map_err(|kind| InputError::file(&chn_shown, kind))?;
    let l = &listed[chosen];
    let file = l.file.clone().ok_or_else(|| {
        InputError::at(
            &chn_shown,
            l.line,
            InputErrorKind::MissingFile {
                what: "channel file",
                file: bundle.display(&l.expected),
            },
        )
    })?;
    let shown = bundle.display(&file);
    let bytes = bundle.read(&file)?;
    let cf = parse_channel_file(&shown, &bytes)?;
    let code = cf.code.clone().unwrap_or_else(|| l.code.clone());

    // Impact speed of the channel's test object: the channel header's
    // `Test object number`, else the code's first character when it is a
    // digit (a barrier's code starts with `M`), else object 1.
    let object = cf
        .header
        .iter()
        .find(|h| h.key.eq_ignore_ascii_case("Test object number"))
        .and_then(|h| h.value.trim().chars().next())
        .filter(char::is_ascii_digit)
        .or_else(|| code.chars().next().filter(char::is_ascii_digit))
        .unwrap_or('1');
    let v0_mps = match &mme_path {
        Some(p) => impact_speed(p, &mme_header, object)?,
        None => None,
    };

    let mut metadata: Vec<(String, String)> = mme_header
        .iter()
        .filter(|h| given(&h.value))
        .map(|h| (h.key.clone(), h.value.clone()))
        .collect();
    metadata.push(("channel number".into(), l.number.clone()));
    metadata.extend(
        cf.header
            .iter()
            .filter(|h| given(&h.value))
            .map(|h| (format!("channel: {}", h.key), h.value.clone())),
    );
    let mut pulse = pulse_from(shown, &cf, code, v0_mps, metadata)?;
    pulse.channel_description = cf
        .name
        .clone()
        .filter(|n| given(n))
        .unwrap_or_else(|| l.description.clone());
    pulse.channel_place = place;
    pulse.vehicle = object.to_digit(10);
    if l.malformed() {
        pulse.warnings.push(format!(
            "channel {}: {}{}",
            l.number,
            l.malformed_note(),
            if l.own_axis.is_some() {
                ": read as those"
            } else {
                ""
            }
        ));
    }
    if options.channel.is_some() {
        pulse.channel_qualifies = Some(facts(l).place().is_some());
    }
    Ok(pulse)
}

fn pulse_from(
    source: PathBuf,
    cf: &ChannelFile,
    code: String,
    v0_mps: Option<f64>,
    metadata: Vec<(String, String)>,
) -> Result<RecordedPulse, InputError> {
    let unit = accel_unit(&cf.unit).ok_or_else(|| {
        InputError::file(
            &source,
            InputErrorKind::NotAcceleration {
                channel: code.clone(),
                unit: cf.unit.clone(),
            },
        )
    })?;
    let scale = unit.to_si();
    let mut pulse = RecordedPulse::new(
        source,
        code,
        cf.sample_period_s,
        cf.t0_s,
        cf.values.iter().map(|v| v * scale).collect(),
        unit,
    );
    pulse.cfc = cf.cfc;
    pulse.v0_mps = v0_mps;
    pulse.metadata = metadata;
    Ok(pulse)
}

fn read_single_channel(path: &Path) -> Result<RecordedPulse, InputError> {
    let cf = with_file_bytes(path, |bytes| parse_channel_file(path, bytes))?;
    let code = cf
        .code
        .clone()
        .or_else(|| cf.name.clone())
        .unwrap_or_else(|| "?".into());
    let metadata = cf
        .header
        .iter()
        .filter(|h| given(&h.value))
        .map(|h| (format!("channel: {}", h.key), h.value.clone()))
        .collect();
    pulse_from(path.to_path_buf(), &cf, code, None, metadata)
}

/// The shallowest `.ext` file of a bundle; an error when several share the
/// shallowest level.
fn shallowest(path: &Path, b: &Bundle, ext: &str) -> Result<Option<String>, InputError> {
    let mut found: Vec<&String> = b.files().iter().filter(|f| has_ext(f, ext)).collect();
    found.sort_by_key(|f| f.matches('/').count());
    let Some(first) = found.first() else {
        return Ok(None);
    };
    let depth = first.matches('/').count();
    let same: Vec<&str> = found
        .iter()
        .filter(|f| f.matches('/').count() == depth)
        .map(|f| f.as_str())
        .collect();
    if same.len() > 1 {
        return Err(InputError::file(
            path,
            InputErrorKind::Structure(format!(
                "several .{ext} files ({}): give the one to read",
                same.join(", ")
            )),
        ));
    }
    Ok(Some((*first).clone()))
}

fn find_chn(b: &Bundle, prefix: &str, stem: &str, path: &Path) -> Result<String, InputError> {
    let dirs: Vec<String> = b
        .files()
        .iter()
        .filter_map(|f| {
            let rest = f.strip_prefix(prefix)?;
            let (d, _) = rest.split_once('/')?;
            d.eq_ignore_ascii_case("channel")
                .then(|| format!("{prefix}{d}"))
        })
        .collect();
    let dir = dirs
        .first()
        .cloned()
        .unwrap_or_else(|| format!("{prefix}Channel"));
    if let Some(f) = b.find(&format!("{dir}/{stem}.chn")) {
        return Ok(f);
    }
    let chns = b.in_dir_with_ext(&dir, "chn");
    match chns.as_slice() {
        [one] => Ok(one.clone()),
        [] => Err(InputError::file(
            path,
            InputErrorKind::Structure(format!("no channel list {dir}/{stem}.chn")),
        )),
        many => Err(InputError::file(
            path,
            InputErrorKind::Structure(format!(
                "several channel lists ({}), none named {stem}.chn",
                many.join(", ")
            )),
        )),
    }
}

/// `Name of channel 001` / `Name of the channel 001` -> `001`.
fn channel_number(key: &str) -> Option<String> {
    let k = key.to_ascii_lowercase();
    let rest = k
        .strip_prefix("name of the channel")
        .or_else(|| k.strip_prefix("name of channel"))?;
    let n = rest.trim();
    (!n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())).then(|| n.to_owned())
}

/// The rule's view of an ISO 13499 code `TPLLLLF1F2F3DDAF` (test object,
/// position, main location, three fine locations, dimension, direction,
/// filter class).
///
/// A malformed code (not 16 characters) has its dimension and direction
/// from the channel file's own `Dimension` and `Direction` fields where it
/// has them ([`Listed::own_axis`]).
fn facts(l: &Listed) -> ChannelFacts {
    let c = l.code.to_ascii_uppercase();
    let part = |a: usize, b: usize| c.get(a..b).unwrap_or("").to_owned();
    let mut w = words(&l.description);
    w.push(part(2, 6));
    w.push(part(6, 8));
    let (dimension, direction) = match &l.own_axis {
        Some((dim, dir)) if l.malformed() => (dim.clone(), dir.clone()),
        _ => (part(12, 14), part(14, 15)),
    };
    ChannelFacts {
        acceleration: dimension == "AC" && c.starts_with(|ch: char| ch.is_ascii_digit()),
        x_axis: direction == "X",
        occupant: channel_rule::iso_on_dummy(&part(2, 6)),
        redundant: false,
        words: w,
        iso_location: Some((part(2, 6), part(6, 8))),
    }
}

fn choose(
    listed: &[Listed],
    options: &ReadOptions,
) -> Result<(usize, Option<channel_rule::Place>), InputErrorKind> {
    let listing = |l: &Listed| {
        let mut s = l.line();
        if l.malformed() {
            s.push_str("  [");
            s.push_str(&l.malformed_note());
            s.push(']');
        }
        s
    };
    if let Some(want) = &options.channel {
        let want = want.trim();
        if !want.is_empty() && want.bytes().all(|b| b.is_ascii_digit()) {
            let n: u64 = want.parse().unwrap_or(u64::MAX);
            if let Some(i) = listed
                .iter()
                .position(|l| l.number.parse::<u64>().ok() == Some(n))
            {
                return Ok((i, None));
            }
        } else if let Some(i) = listed.iter().position(|l| glob_match(want, &l.code)) {
            return Ok((i, None));
        }
        return Err(InputErrorKind::UnknownChannel {
            requested: want.to_owned(),
            available: listed.iter().map(listing).collect(),
        });
    }
    // The vehicle (test object) asked for, by the code's first character.
    let object = char::from_digit(options.vehicle.unwrap_or(1).min(9), 10).unwrap_or('1');
    let mine: Vec<usize> = (0..listed.len())
        .filter(|&i| listed[i].code.starts_with(object))
        .collect();
    let facts: Vec<ChannelFacts> = mine.iter().map(|&i| facts(&listed[i])).collect();
    if let Some((k, place)) = channel_rule::choose(&facts) {
        return Ok((mine[k], Some(place)));
    }
    Err(InputErrorKind::NoVehiclePulse {
        rule: channel_rule::RULE,
        candidates: mine
            .iter()
            .zip(&facts)
            .filter(|(i, f)| f.is_structure_acceleration() || listed[**i].malformed())
            .map(|(&i, _)| listing(&listed[i]))
            .collect(),
    })
}

fn impact_speed(
    mme_path: &Path,
    header: &[HeaderLine],
    object: char,
) -> Result<Option<f64>, InputError> {
    // `... lon.` (longitudinal) is how Euro NCAP writers spell it.
    let keys = [
        format!("Velocity test object {object}"),
        format!("Velocity test object {object} lon."),
        format!("Test object velocity {object}"),
        format!("Velocity of test object {object}"),
    ];
    let Some(h) = header
        .iter()
        .find(|h| keys.iter().any(|k| h.key.eq_ignore_ascii_case(k)))
        .filter(|h| given(&h.value))
    else {
        return Ok(None);
    };
    let bad = || {
        InputError::at(
            mme_path,
            h.line,
            InputErrorKind::BadHeaderValue {
                field: h.key.clone(),
                value: h.value.clone(),
                expected: "a speed (m/s, or with a unit: km/h, m/s, mph)",
            },
        )
    };
    let (v, unit) = number_and_unit(&h.value).ok_or_else(bad)?;
    let scale = if unit.is_empty() {
        1.0
    } else {
        speed_unit(&unit).ok_or_else(bad)?
    };
    if !(v.is_finite() && v >= 0.0) {
        return Err(bad());
    }
    // A stationary test object (0) has no impact speed of its own.
    Ok((v > 0.0).then_some(v * scale))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_numbers() {
        assert_eq!(channel_number("Name of channel 001"), Some("001".into()));
        assert_eq!(channel_number("Name of the channel 12"), Some("12".into()));
        assert_eq!(channel_number("Name of the channel"), None);
        assert_eq!(channel_number("Number of channels"), None);
    }

    #[test]
    fn code_filter_class() {
        assert_eq!(cfc_of_code("10VEHCCG0000ACXD"), Some(CfcClass::Cfc60));
        assert_eq!(cfc_of_code("10VEHCCG0000ACXC"), Some(CfcClass::Cfc180));
        assert_eq!(cfc_of_code("10VEHCCG0000ACXP"), None);
        assert_eq!(cfc_of_code("short"), None);
    }

    #[test]
    fn channel_file_minimal() {
        let text = "Name of the channel :Vehicle CG X\nChannel code :10VEHCCG0000ACXP\n\
                    Unit :g\nTime of first sample :-0.001\nSampling interval :0.0005\n\
                    Number of samples :3\nChannel frequency class :NOVALUE\n1.5\n-2\n0\n";
        let cf = parse_channel_file(Path::new("c.001"), text.as_bytes()).unwrap();
        assert_eq!(cf.values, vec![1.5, -2.0, 0.0]);
        assert_eq!(cf.code.as_deref(), Some("10VEHCCG0000ACXP"));
        assert_eq!(cf.t0_s, -0.001);
        assert_eq!(cf.sample_period_s, 0.0005);
        assert_eq!(cf.cfc, None);
        assert!(looks_like_channel_file(text));
    }
}
