//! NHTSA test data in the EV5 ASCII exchange format, as NHTSA's Vehicle
//! Crash Test Database downloads it ("EV5 ASCII X-Y").
//!
//! Checked against a real download: NCAP test 10146 (2018 Toyota Camry,
//! 634 channels, no VECG channel; `DELT` 100 at 10 kHz).
//!
//! ```text
//! v10146/                   a folder, or NHTSA's download zip of it
//!   v10146.EV5              header file
//!   v10146.093 ...          one curve file per channel (CURNO, 3 digits)
//! ```
//!
//! **Header file.** `#` comment lines (NHTSA's download starts with two),
//! then sections that start with marker lines `----- NAME -----`: `EV5`,
//! `TEST`, `VEHICLE`, `BARRIER`, `OCCUPANT`, `RESTRAINT`,
//! `INSTRUMENTATION`, `END`. Inside a section each non-blank line is one
//! record whose fields are separated by `|` (positional, trimmed; extra
//! trailing fields are ignored). Fields read:
//!
//! * `TEST` (the first record; at least 15 fields): `VERNO, TITLE, TSTOBJ,
//!   TSTDAT, TSTPRF, CONNO, TSTREF, TSTTYP, TSTCFN, TKSURF, TKCOND, TEMP,
//!   RECTYP, LINK, CLSSPD, IMPANG, OFFSET, IMPPNT, TOTCRV, TSTCOM`.
//!   `CLSSPD` is the closing speed, km/h.
//! * `VEHICLE` (one record per vehicle, `VEHNO` first): `MAKE, MODEL,
//!   YEAR` (NHTSA writes codes), `VEHTWT` (field 11, test weight kg),
//!   `VEHSPD` (field 42, the vehicle's impact speed, km/h) and `CRHDST`
//!   (field 57, the static crush, mm) are read; the whole record is kept
//!   as metadata. The impact speed `v0` is the channel's vehicle's
//!   `VEHSPD` when positive, else `CLSSPD` for a test with one vehicle,
//!   else unknown (a struck vehicle at rest has none).
//! * `INSTRUMENTATION` (one record per channel; at least 17 fields):
//!   `VEHNO, CURNO, SENTYP, SENLOC, SENATT, AXIS, XUNITS, YUNITS, PREFIL,
//!   INSMAN, CALDAT, INSRAT, CHLMAX, INIVEL, NFP, NLP, DELT, DASTAT, CHSTAT,
//!   INSCOM`. `SENTYP` `AC` is an accelerometer, `LC` a load cell;
//!   `SENLOC` is a seat position (`01`, `02`, ...) for a dummy's channel and
//!   `NA` on the vehicle; `SENATT` the attachment (`VECG` the vehicle CG,
//!   `FLLR`/`FLRR` the left/right rear-seat crossmember, `HDCG` a dummy's
//!   head); `CHSTAT` `P` primary or `R` redundant; `INSCOM` the channel's
//!   description. `XUNITS` is `SEC` (also `S`; `MSEC`/`MS` for ms),
//!   `YUNITS` `G'S` (also `G`, `GS`) or `M/S**2`.
//! * **Time fields**: `DELT` is the sample period in **microseconds**, and
//!   the curve holds samples `NFP` to `NLP`, so its first time is
//!   `NFP DELT`, its last `NLP DELT` and it has `NLP - NFP + 1` points.
//!   Each is checked against the curve file's own time column (the step
//!   within 1 %, the ends within half a step), and a disagreement names
//!   both. `PREFIL` is the hardware pre-filter, not a CFC: the pulse's
//!   [`RecordedPulse::cfc`] is `None` (NHTSA data are as measured).
//!
//! **Curve files** `<header name>.<CURNO as 3 digits>` (case-insensitive;
//! else the one file in the folder with that extension): one point per line,
//! `time<TAB>value` (spaces, commas or semicolons also separate), LF or CRLF;
//! lines before the first numeric one are skipped as a header. Time in
//! `XUNITS`, values in `YUNITS`, SAE J211 signs (NHTSA's x is forward); the
//! time axis is checked as for CSV (increasing, uniform within 1 %).
//! Only the chosen channel's curve file must be there: NHTSA lets a user
//! download some curves of a test. Trailing zeros are kept: the real EV5
//! download at hand has none, and a synthetic pulse ends in zeros (the
//! per-curve TSV reader, whose real file has padding, cuts it).
//!
//! **Vehicles** ([`ReadOptions::vehicle`]): a vehicle-to-vehicle test lists
//! two vehicles (`VEHNO` 1 and 2); channels are chosen among the asked
//! vehicle's, by default vehicle 1.
//!
//! **Channel choice** ([`ReadOptions::channel`]): a curve number (`93`,
//! `093`), or words that must each equal (ignoring case) one of `SENTYP`,
//! `SENLOC`, `SENATT`, `AXIS` or a word of them or of `INSCOM`, e.g.
//! `"FLRR XG"`. By default, the vehicle pulse by
//! [`super::channel_rule`]; when nothing qualifies, an error lists the
//! vehicle's structure acceleration channels, one per line.

use std::path::Path;

use super::bundle::{Bundle, split_parent};
use super::channel_rule::{self, ChannelFacts, words};
use super::{
    InputError, InputErrorKind, ReadOptions, accel_unit, decode_text, has_ext, uniform_step,
};
use crate::pulse::{RecordedPulse, RecordedUnit};

/// `TEST` record field names, in order.
pub const TEST_FIELDS: [&str; 20] = [
    "VERNO", "TITLE", "TSTOBJ", "TSTDAT", "TSTPRF", "CONNO", "TSTREF", "TSTTYP", "TSTCFN",
    "TKSURF", "TKCOND", "TEMP", "RECTYP", "LINK", "CLSSPD", "IMPANG", "OFFSET", "IMPPNT", "TOTCRV",
    "TSTCOM",
];
/// `BARRIER` record field names, in order (rigidity `R`/`D`, shape: `LCB`
/// load-cell barrier, `FLB` flat, `POL` pole, ...).
pub const BARRIER_FIELDS: [&str; 5] = ["BARRIG", "BARSHP", "BARANG", "BARDIA", "BARCOM"];
/// `INSTRUMENTATION` record field names, in order.
pub const INSTRUMENTATION_FIELDS: [&str; 20] = [
    "VEHNO", "CURNO", "SENTYP", "SENLOC", "SENATT", "AXIS", "XUNITS", "YUNITS", "PREFIL", "INSMAN",
    "CALDAT", "INSRAT", "CHLMAX", "INIVEL", "NFP", "NLP", "DELT", "DASTAT", "CHSTAT", "INSCOM",
];
/// The `VEHICLE` fields read (index, name).
const VEHICLE_FIELDS: [(usize, &str); 8] = [
    (0, "VEHNO"),
    (1, "MAKE"),
    (2, "MODEL"),
    (3, "YEAR"),
    (10, "VEHTWT"),
    (41, "VEHSPD"),
    (55, "DAMDST"),
    (56, "CRHDST"),
];
const CLSSPD: usize = 14;
const MIN_TEST_FIELDS: usize = CLSSPD + 1;
const MIN_INSTRUMENTATION_FIELDS: usize = 17;
const VEHSPD: usize = 41;
const CRHDST: usize = 56;
const NFP: usize = 14;
const NLP: usize = 15;
const DELT: usize = 16;
const CHSTAT: usize = 18;
const INSCOM: usize = 19;
/// Seconds per `DELT` unit (NHTSA writes microseconds).
const DELT_UNIT_S: f64 = 1.0e-6;

/// One record: its line and fields.
#[derive(Clone, Debug)]
struct Record {
    line: u64,
    fields: Vec<String>,
}

impl Record {
    fn get(&self, i: usize) -> &str {
        self.fields.get(i).map_or("", String::as_str)
    }
}

/// One instrumentation record, decoded.
#[derive(Clone, Debug)]
struct Channel {
    record: Record,
    vehno: Option<u32>,
    curno: u32,
}

impl Channel {
    fn sentyp(&self) -> &str {
        self.record.get(2)
    }
    fn senloc(&self) -> &str {
        self.record.get(3)
    }
    fn senatt(&self) -> &str {
        self.record.get(4)
    }
    fn axis(&self) -> &str {
        self.record.get(5)
    }
    fn description(&self) -> &str {
        self.record.get(INSCOM)
    }
    /// `093 AC NA FLLR XG`.
    fn label(&self) -> String {
        format!(
            "{:03} {} {} {} {}",
            self.curno,
            self.sentyp(),
            self.senloc(),
            self.senatt(),
            self.axis()
        )
    }
    /// `093 AC NA FLLR XG  LEFT REAR SEAT CROSSMEMBER X`, for lists.
    fn listed(&self) -> String {
        let mut l = self.label();
        if !self.description().is_empty() {
            l.push_str("  ");
            l.push_str(self.description());
        }
        l
    }
    /// The channel in the vehicle-pulse rule's terms. A dummy's channel has
    /// a seat position (`01`, `02`, ...) as `SENLOC`.
    fn facts(&self) -> ChannelFacts {
        let loc = self.senloc().trim();
        let mut w = words(self.senatt());
        w.extend(words(self.description()));
        ChannelFacts {
            acceleration: normalized(self.sentyp()) == "AC",
            x_axis: normalized(self.axis()).starts_with('X'),
            occupant: !loc.is_empty() && loc.bytes().all(|b| b.is_ascii_digit()),
            redundant: normalized(self.record.get(CHSTAT)) == "R",
            words: w,
            iso_location: None,
        }
    }
}

fn sections(text: &str) -> Vec<(String, Vec<Record>)> {
    let mut out: Vec<(String, Vec<Record>)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        if l.len() > 10 && l.starts_with("-----") && l.ends_with("-----") {
            let name = l.trim_matches('-').trim().to_ascii_uppercase();
            out.push((name, Vec::new()));
            continue;
        }
        if let Some((_, recs)) = out.last_mut() {
            recs.push(Record {
                line: i as u64 + 1,
                fields: l.split('|').map(|f| f.trim().to_owned()).collect(),
            });
        }
    }
    out
}

fn normalized(s: &str) -> String {
    s.chars()
        .filter(char::is_ascii_alphanumeric)
        .collect::<String>()
        .to_ascii_uppercase()
}

/// The `.EV5` header file of `path` (the file, its folder or a `.zip`).
fn open(path: &Path) -> Result<(Bundle, String), InputError> {
    if !(path.is_dir() || super::is_zip(path)) {
        return Bundle::dir_of(path, 1);
    }
    with_header(Bundle::open(path)?)
}

/// A whole test (folder, zip, in memory) and its shallowest `.EV5` file.
fn with_header(b: Bundle) -> Result<(Bundle, String), InputError> {
    let mut found: Vec<&String> = b.files().iter().filter(|f| has_ext(f, "ev5")).collect();
    found.sort_by_key(|f| f.matches('/').count());
    match found.first() {
        Some(first) => {
            let first = (*first).clone();
            Ok((b, first))
        }
        None => Err(InputError::file(
            b.root(),
            InputErrorKind::Structure("no .EV5 header file".into()),
        )),
    }
}

/// The decoded header file: the test record, the channels, the vehicles.
struct Header {
    test: Record,
    channels: Vec<Channel>,
    vehicles: Vec<Record>,
    barrier: Option<Record>,
}

impl Header {
    fn vehicle(&self, vehno: Option<u32>) -> Option<&Record> {
        let n = vehno?;
        self.vehicles
            .iter()
            .find(|v| v.get(0).parse::<u32>().ok() == Some(n))
    }
}

fn short(shown: &Path, r: &Record, section: &'static str, expected: usize) -> InputError {
    InputError::at(
        shown,
        r.line,
        InputErrorKind::ShortRecord {
            section,
            found: r.fields.len(),
            expected,
        },
    )
}

fn parse_header(shown: &Path, text: &str) -> Result<Header, InputError> {
    let sections = sections(text);
    let section = |name: &str| {
        sections
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, r)| r.as_slice())
    };
    let structure = |what: &str| InputError::file(shown, InputErrorKind::Structure(what.into()));
    let test = section("TEST")
        .and_then(<[Record]>::first)
        .ok_or_else(|| structure("no `----- TEST -----` section with a record"))?;
    if test.fields.len() < MIN_TEST_FIELDS {
        return Err(short(shown, test, "TEST", MIN_TEST_FIELDS));
    }
    let records = section("INSTRUMENTATION")
        .filter(|r| !r.is_empty())
        .ok_or_else(|| structure("no `----- INSTRUMENTATION -----` section with records"))?;
    let mut channels = Vec::with_capacity(records.len());
    for r in records {
        if r.fields.len() < MIN_INSTRUMENTATION_FIELDS {
            return Err(short(
                shown,
                r,
                "INSTRUMENTATION",
                MIN_INSTRUMENTATION_FIELDS,
            ));
        }
        let curno = r.get(1).parse::<u32>().map_err(|_| {
            InputError::at(
                shown,
                r.line,
                InputErrorKind::BadHeaderValue {
                    field: "CURNO".into(),
                    value: r.get(1).to_owned(),
                    expected: "a curve number",
                },
            )
        })?;
        channels.push(Channel {
            record: r.clone(),
            vehno: r.get(0).parse::<u32>().ok(),
            curno,
        });
    }
    Ok(Header {
        test: test.clone(),
        channels,
        vehicles: section("VEHICLE").unwrap_or(&[]).to_vec(),
        barrier: section("BARRIER").and_then(<[Record]>::first).cloned(),
    })
}

/// Seconds per `XUNITS` unit, and the `YUNITS` unit, of a channel.
fn units(shown: &Path, ch: &Channel) -> Result<(f64, RecordedUnit), InputError> {
    let rec = &ch.record;
    let xunits = rec.get(6);
    // Empty is taken as seconds, as NHTSA's files mean it.
    let time_scale = match xunits.trim() {
        "" => Some(1.0),
        u => super::time_unit(u),
    };
    let Some(time_scale) = time_scale else {
        let kind = InputErrorKind::UnknownUnit {
            column: "XUNITS".into(),
            unit: xunits.to_owned(),
            expected: "SEC or MSEC",
        };
        return Err(InputError::at(shown, rec.line, kind));
    };
    let yunits = rec.get(7);
    let unit = accel_unit(yunits).ok_or_else(|| {
        let kind = InputErrorKind::NotAcceleration {
            channel: ch.label(),
            unit: yunits.to_owned(),
        };
        InputError::at(shown, rec.line, kind)
    })?;
    Ok((time_scale, unit))
}

/// The curve file of a channel: `<stem>.<CURNO>` beside the header file,
/// else the one file there with that extension.
fn curve_file(
    bundle: &Bundle,
    ev5: &str,
    shown: &Path,
    ch: &Channel,
) -> Result<String, InputError> {
    let (dir, name) = split_parent(ev5);
    let stem = name.rsplit_once('.').map_or(name, |(s, _)| s);
    let ext = format!("{:03}", ch.curno);
    let want = if dir.is_empty() {
        format!("{stem}.{ext}")
    } else {
        format!("{dir}/{stem}.{ext}")
    };
    let found = bundle.find(&want).or_else(|| {
        let others = bundle.in_dir_with_ext(dir, &ext);
        (others.len() == 1).then(|| others[0].clone())
    });
    found.ok_or_else(|| {
        InputError::at(
            shown,
            ch.record.line,
            InputErrorKind::MissingFile {
                what: "curve file",
                file: bundle.display(&want),
            },
        )
    })
}

/// Checks the curve against `NFP`, `NLP` and `DELT` (microseconds);
/// returns the period, s. `shown` is the header file, `curve_shown` the
/// curve file: a disagreement names both, and the values each gives.
fn check_curve(
    shown: &Path,
    curve_shown: &Path,
    rec: &Record,
    times: &[f64],
    lines: &[u64],
) -> Result<f64, InputError> {
    let (nfp, nlp) = (
        rec.get(NFP).parse::<i64>().ok(),
        rec.get(NLP).parse::<i64>().ok(),
    );
    if let (Some(nfp), Some(nlp)) = (nfp, nlp) {
        let expected = nlp - nfp + 1;
        let found = times.len() as i64;
        if expected > 0 && found != expected {
            let field = "NLP - NFP + 1";
            let kind = if found < expected {
                InputErrorKind::Truncated {
                    expected: expected as u64,
                    found: found as u64,
                    field,
                }
            } else {
                InputErrorKind::ExtraValues {
                    expected: expected as u64,
                    field,
                }
            };
            return Err(InputError::file(curve_shown, kind));
        }
    }
    if times.len() < 2 {
        return Err(InputError::file(curve_shown, InputErrorKind::OneSample));
    }
    let period = uniform_step(times).map_err(|(i, step, median)| {
        let kind = InputErrorKind::NonUniformStep { step, median };
        InputError::at(curve_shown, lines[i], kind)
    })?;
    let disagree = |field: &'static str, header: String, curve: String| {
        InputError::at(
            shown,
            rec.line,
            InputErrorKind::HeaderDisagrees {
                field,
                detail: format!(
                    "{header}, but the curve file {} {curve}",
                    curve_shown.display()
                ),
            },
        )
    };
    let Ok(delt) = rec.get(DELT).parse::<f64>() else {
        return Ok(period);
    };
    if !(delt.is_finite() && delt > 0.0) {
        return Ok(period);
    }
    let delt_s = delt * DELT_UNIT_S;
    if (period - delt_s).abs() > 0.01 * period {
        return Err(disagree(
            "DELT",
            format!("{} us ({:.6} s)", rec.get(DELT), delt_s),
            format!("steps by {:.6} s ({:.3} us)", period, period / DELT_UNIT_S),
        ));
    }
    let (first, last) = (times[0], times[times.len() - 1]);
    for (field, n, t, which) in [("NFP", nfp, first, "first"), ("NLP", nlp, last, "last")] {
        if let Some(n) = n
            && (n as f64 * delt_s - t).abs() > 0.5 * period
        {
            return Err(disagree(
                field,
                format!(
                    "{n} (x DELT {} us: t = {:.6} s)",
                    rec.get(DELT),
                    n as f64 * delt_s
                ),
                format!("has its {which} sample at {t:.6} s"),
            ));
        }
    }
    Ok(period)
}

/// A positive speed field (km/h) as m/s; `None` when empty or zero.
fn speed_field(shown: &Path, r: &Record, i: usize, field: &str) -> Result<Option<f64>, InputError> {
    let text = r.get(i);
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(Some(v * rttf_core::units::KMH)),
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(None),
        _ if text.is_empty() => Ok(None),
        _ => Err(InputError::at(
            shown,
            r.line,
            InputErrorKind::BadHeaderValue {
                field: field.into(),
                value: text.to_owned(),
                expected: "a speed in km/h",
            },
        )),
    }
}

/// The impact speed of vehicle `vehno`: its `VEHSPD`, else the test's
/// `CLSSPD` when the test has one vehicle.
fn impact_speed(
    shown: &Path,
    header: &Header,
    vehno: Option<u32>,
) -> Result<Option<f64>, InputError> {
    if let Some(v) = header.vehicle(vehno)
        && let Some(speed) = speed_field(shown, v, VEHSPD, "VEHSPD")?
    {
        return Ok(Some(speed));
    }
    if header.vehicles.len() <= 1 {
        return speed_field(shown, &header.test, CLSSPD, "CLSSPD");
    }
    Ok(None)
}

/// `CRHDST` (mm) of vehicle `vehno` as m, when positive.
fn static_crush(header: &Header, vehno: Option<u32>) -> Option<f64> {
    let mm = header.vehicle(vehno)?.get(CRHDST).parse::<f64>().ok()?;
    (mm.is_finite() && mm > 0.0).then_some(mm * 1.0e-3)
}

/// `PREFIX.NAME = value` for each non-empty field of a record.
fn push_named(out: &mut Vec<(String, String)>, prefix: &str, names: &[&str], r: &Record) {
    for (i, name) in names.iter().enumerate() {
        if !r.get(i).is_empty() {
            out.push((format!("{prefix}.{name}"), r.get(i).to_owned()));
        }
    }
}

fn metadata(stem: &str, header: &Header, ch: &Channel) -> Vec<(String, String)> {
    let mut metadata = vec![("test".to_owned(), stem.to_owned())];
    push_named(&mut metadata, "TEST", &TEST_FIELDS, &header.test);
    if let Some(b) = &header.barrier {
        push_named(&mut metadata, "BARRIER", &BARRIER_FIELDS, b);
    }
    if let Some(v) = header.vehicle(ch.vehno) {
        for (i, name) in VEHICLE_FIELDS {
            if !v.get(i).is_empty() {
                metadata.push((format!("VEHICLE.{name}"), v.get(i).to_owned()));
            }
        }
    }
    push_named(
        &mut metadata,
        "INSTRUMENTATION",
        &INSTRUMENTATION_FIELDS,
        &ch.record,
    );
    metadata
}

/// The header file of an EV5 test, read and decoded.
struct Opened {
    bundle: Bundle,
    ev5: String,
    shown: std::path::PathBuf,
    header: Header,
}

fn open_header(path: &Path) -> Result<Opened, InputError> {
    let (bundle, ev5) = open(path)?;
    decode_header(bundle, ev5)
}

/// Reads and decodes the header file `ev5` of `bundle`.
fn decode_header(mut bundle: Bundle, ev5: String) -> Result<Opened, InputError> {
    let shown = bundle.display(&ev5);
    let bytes = bundle.read(&ev5)?;
    let text = decode_text(&shown, &bytes, true)?;
    if text.trim().is_empty() {
        return Err(InputError::file(&shown, InputErrorKind::Empty));
    }
    let header = parse_header(&shown, &text)?;
    Ok(Opened {
        bundle,
        ev5,
        shown,
        header,
    })
}

/// The vehicles (`VEHNO`) of an EV5 test, in order: from its `VEHICLE`
/// records, else from its channels; `[1]` when neither says.
pub fn vehicles(path: &Path) -> Result<Vec<u32>, InputError> {
    let Opened { header, .. } = open_header(path)?;
    let mut v: Vec<u32> = header
        .vehicles
        .iter()
        .filter_map(|r| r.get(0).parse().ok())
        .collect();
    if v.is_empty() {
        v = header.channels.iter().filter_map(|c| c.vehno).collect();
    }
    v.sort_unstable();
    v.dedup();
    if v.is_empty() {
        v.push(1);
    }
    Ok(v)
}

/// One channel of an EV5 test as its `INSTRUMENTATION` record gives it:
/// the raw fields a rule outside the reader (the dummy rule,
/// [`super::dummy_rule`]) decides on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChannelRecord {
    /// `VEHNO`, when a number.
    pub vehicle: Option<u32>,
    /// `CURNO`: the channel's `--channel` selector.
    pub curve: u32,
    /// `SENTYP` (`AC` an accelerometer), trimmed.
    pub sensor_type: String,
    /// `SENLOC`: a seat position (`01`, `02`, ...) on a dummy, `NA` on the
    /// vehicle.
    pub location: String,
    /// `SENATT`, the attachment (`CHST`, `PVCN`, `HDCG`, `FLLR`, ...).
    pub attachment: String,
    /// `AXIS` (`XL` a dummy's local x, `XG` the vehicle's x).
    pub axis: String,
    /// `CHSTAT` `R`: a redundant sensor.
    pub redundant: bool,
    /// Whether the curve file is there (NHTSA lets a user download some
    /// curves only).
    pub present: bool,
    /// `013 AC 01 CHST XL  DRIVER CHEST X`, for lists.
    pub listed: String,
}

/// The channels of the EV5 test at `path` (the `.EV5` file, its folder, a
/// `.zip` of them, or one curve file beside its header), in file order,
/// and the header file as shown in messages.
pub fn channel_records(
    path: &Path,
) -> Result<(std::path::PathBuf, Vec<ChannelRecord>), InputError> {
    let header_path = header_of_curve(path).map(|(h, _)| h);
    let Opened {
        bundle,
        ev5,
        shown,
        header,
    } = open_header(header_path.as_deref().unwrap_or(path))?;
    let records = header
        .channels
        .iter()
        .map(|c| ChannelRecord {
            vehicle: c.vehno,
            curve: c.curno,
            sensor_type: normalized(c.sentyp()),
            location: c.senloc().trim().to_owned(),
            attachment: normalized(c.senatt()),
            axis: normalized(c.axis()),
            redundant: normalized(c.record.get(CHSTAT)) == "R",
            present: curve_file(&bundle, &ev5, &shown, c).is_ok(),
            listed: c.listed(),
        })
        .collect();
    Ok((shown, records))
}

/// What an EV5 header says of one curve: for the per-curve TSV reader,
/// whose files carry only `time<TAB>value`.
pub(crate) struct CurveInfo {
    /// The header file, as shown in messages.
    pub header_file: std::path::PathBuf,
    /// Seconds per time unit, and the value unit.
    pub time_scale: f64,
    /// The value unit.
    pub unit: RecordedUnit,
    /// The channel's label and description.
    pub label: String,
    /// Its description.
    pub description: String,
    /// The vehicle.
    pub vehicle: Option<u32>,
    /// Impact speed, m/s.
    pub v0_mps: Option<f64>,
    /// Static crush, m.
    pub static_crush_m: Option<f64>,
    /// Metadata as [`read_ev5`] gives it.
    pub metadata: Vec<(String, String)>,
}

/// What the EV5 header `path` says of curve `curno`; `Ok(None)` when it
/// does not list that curve.
pub(crate) fn curve_info(path: &Path, curno: u32) -> Result<Option<CurveInfo>, InputError> {
    let Opened {
        ev5, shown, header, ..
    } = open_header(path)?;
    let Some(ch) = header.channels.iter().find(|c| c.curno == curno) else {
        return Ok(None);
    };
    let (time_scale, unit) = units(&shown, ch)?;
    let stem = stem_of(&ev5);
    Ok(Some(CurveInfo {
        time_scale,
        unit,
        label: ch.label(),
        description: ch.description().to_owned(),
        vehicle: ch.vehno,
        v0_mps: impact_speed(&shown, &header, ch.vehno)?,
        static_crush_m: static_crush(&header, ch.vehno),
        metadata: metadata(stem, &header, ch),
        header_file: shown,
    }))
}

fn stem_of(ev5: &str) -> &str {
    let name = split_parent(ev5).1;
    name.rsplit_once('.').map_or(name, |(s, _)| s)
}

/// The header file `NAME.EV5` beside a curve file `NAME.CCC`, and the
/// curve number `CCC`.
pub fn header_of_curve(path: &Path) -> Option<(std::path::PathBuf, u32)> {
    let ext = path.extension()?.to_str()?;
    if !(ext.len() == 3 && ext.bytes().all(|b| b.is_ascii_digit())) {
        return None;
    }
    let stem = path.file_stem()?.to_str()?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let entries = std::fs::read_dir(if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    })
    .ok()?;
    let header = entries
        .filter_map(Result::ok)
        .map(|e| e.file_name())
        .find(|n| {
            n.to_str().is_some_and(|n| {
                n.rsplit_once('.')
                    .is_some_and(|(s, e)| s == stem && e.eq_ignore_ascii_case("ev5"))
            })
        })?;
    Some((dir.join(header), ext.parse().ok()?))
}

/// Reads one channel of an EV5 test: `path` is the `.EV5` file, its
/// folder, a `.zip` of them (NHTSA's download), or one curve file beside
/// its header (that curve is read).
pub fn read_ev5(path: &Path, options: &ReadOptions) -> Result<RecordedPulse, InputError> {
    if let Some((header, curno)) = header_of_curve(path) {
        let mut options = options.clone();
        options.channel.get_or_insert_with(|| curno.to_string());
        return read_ev5(&header, &options);
    }
    read_opened(open_header(path)?, options)
}

/// Reads one channel of a whole test held in `bundle` (see
/// [`super::read_pulse_from_memory`]).
pub(crate) fn read_bundle(
    bundle: Bundle,
    options: &ReadOptions,
) -> Result<RecordedPulse, InputError> {
    let (bundle, ev5) = with_header(bundle)?;
    read_opened(decode_header(bundle, ev5)?, options)
}

/// Reads one channel of a test whose header is decoded.
fn read_opened(opened: Opened, options: &ReadOptions) -> Result<RecordedPulse, InputError> {
    let Opened {
        mut bundle,
        ev5,
        shown,
        header,
    } = opened;
    let present = |c: &Channel| curve_file(&bundle, &ev5, &shown, c).is_ok();
    let (chosen, place) =
        choose(&header.channels, options, &present).map_err(|k| InputError::file(&shown, k))?;
    let ch = &header.channels[chosen];
    let (time_scale, unit) = units(&shown, ch)?;

    let curve = curve_file(&bundle, &ev5, &shown, ch)?;
    let curve_shown = bundle.display(&curve);
    // The count the header announces is checked before the curve is read.
    if let (Ok(nfp), Ok(nlp)) = (
        ch.record.get(NFP).parse::<i64>(),
        ch.record.get(NLP).parse::<i64>(),
    ) {
        let announced = u64::try_from(i128::from(nlp) - i128::from(nfp) + 1).unwrap_or(0);
        super::check_samples(&shown, Some(ch.record.line), "NLP - NFP + 1", announced)?;
    }
    let curve_bytes = bundle.read(&curve)?;
    let (times, values) = parse_curve(&curve_shown, &curve_bytes, time_scale)?;
    let (times, lines): (Vec<f64>, Vec<u64>) = times.into_iter().unzip();
    let period = check_curve(&shown, &curve_shown, &ch.record, &times, &lines)?;
    let deviation = super::fields::step_deviation(&times, period);

    let scale = unit.to_si();
    let mut pulse = RecordedPulse::new(
        curve_shown,
        ch.label(),
        period,
        times[0],
        values.iter().map(|v| v * scale).collect(),
        unit,
    );
    pulse.v0_mps = impact_speed(&shown, &header, ch.vehno)?;
    pulse.metadata = metadata(stem_of(&ev5), &header, ch);
    ch.description().clone_into(&mut pulse.channel_description);
    pulse.channel_place = place;
    pulse.vehicle = ch.vehno;
    pulse.static_crush_m = static_crush(&header, ch.vehno);
    pulse.time_step_deviation = Some(deviation);
    let facts = ch.facts();
    if options.channel.is_some() {
        pulse.channel_qualifies = Some(facts.place().is_some());
    } else if place.is_some() && !facts.redundant {
        pulse.redundant_channel = header
            .channels
            .iter()
            .find(|c| {
                let f = c.facts();
                c.vehno == ch.vehno && f.redundant && f.place() == place && f.side() == facts.side()
            })
            .map(|c| c.curno.to_string());
    }
    Ok(pulse)
}

type Curve = (Vec<(f64, u64)>, Vec<f64>);

/// Parses a curve file (an EV5 curve or an NHTSA per-curve TSV file):
/// `(time s, line)` pairs and values.
pub(crate) fn parse_curve(path: &Path, bytes: &[u8], time_scale: f64) -> Result<Curve, InputError> {
    let text = decode_text(path, bytes, true)?;
    if text.trim().is_empty() {
        return Err(InputError::file(path, InputErrorKind::Empty));
    }
    let mut times: Vec<(f64, u64)> = Vec::new();
    let mut values = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i as u64 + 1;
        let mut it = raw
            .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
            .filter(|s| !s.is_empty());
        let (Some(a), b) = (it.next(), it.next()) else {
            continue;
        };
        let ta = fast_float2::parse::<f64, _>(a);
        if times.is_empty() && ta.is_err() {
            continue; // a header line
        }
        let Some(b) = b else {
            return Err(InputError::at(
                path,
                line,
                InputErrorKind::FieldCount {
                    expected: 2,
                    found: 1,
                },
            ));
        };
        let num = |s: &str, r: Result<f64, fast_float2::Error>, what: &str| match r {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(InputError::at(
                path,
                line,
                InputErrorKind::NonFinite {
                    what: what.to_owned(),
                    text: s.to_owned(),
                },
            )),
            Err(_) => Err(InputError::at(
                path,
                line,
                InputErrorKind::NotANumber {
                    what: what.to_owned(),
                    text: s.to_owned(),
                },
            )),
        };
        let t = num(a, ta, "time")? * time_scale;
        let v = num(b, fast_float2::parse::<f64, _>(b), "value")?;
        if let Some(&(previous, _)) = times.last() {
            if t == previous {
                return Err(InputError::at(path, line, InputErrorKind::DuplicateTime(t)));
            }
            if t < previous {
                return Err(InputError::at(
                    path,
                    line,
                    InputErrorKind::NonMonotonicTime { time: t, previous },
                ));
            }
        }
        if times.len() as u64 == super::MAX_SAMPLES {
            let rows = times.len() as u64 + 1;
            super::check_samples(path, Some(line), "the count of sample rows", rows)?;
        }
        times.push((t, line));
        values.push(v);
    }
    if times.is_empty() {
        return Err(InputError::file(path, InputErrorKind::NoSamples));
    }
    Ok((times, values))
}

/// The channel to read: asked for, or the vehicle pulse by the rule (with
/// its place).
fn choose(
    channels: &[Channel],
    options: &ReadOptions,
    present: &dyn Fn(&Channel) -> bool,
) -> Result<(usize, Option<channel_rule::Place>), InputErrorKind> {
    let vehicle = options.vehicle.unwrap_or(1);
    let on_vehicle = |c: &Channel| c.vehno.is_none_or(|v| v == vehicle);
    if let Some(want) = &options.channel {
        let want = want.trim();
        let found = if !want.is_empty() && want.bytes().all(|b| b.is_ascii_digit()) {
            let n: u32 = want.parse().unwrap_or(u32::MAX);
            channels.iter().position(|c| c.curno == n)
        } else {
            let asked: Vec<String> = want.split_whitespace().map(normalized).collect();
            channels.iter().position(|c| {
                let raw = [c.sentyp(), c.senloc(), c.senatt(), c.axis()];
                let mut fields: Vec<String> = raw.iter().map(|f| normalized(f)).collect();
                for f in raw.iter().chain([&c.description()]) {
                    fields.extend(words(f));
                }
                on_vehicle(c) && asked.iter().all(|w| fields.contains(w))
            })
        };
        return found
            .map(|i| (i, None))
            .ok_or_else(|| InputErrorKind::UnknownChannel {
                requested: want.to_owned(),
                // Only the channels whose curve file is there can be read.
                available: channels
                    .iter()
                    .filter(|c| on_vehicle(c) && present(c))
                    .map(Channel::listed)
                    .collect(),
            });
    }
    let mine: Vec<usize> = (0..channels.len())
        .filter(|&i| on_vehicle(&channels[i]))
        .collect();
    if mine.is_empty() {
        // VEHNO 0 is the barrier's (its load cells), not a vehicle.
        let mut all: Vec<u32> = channels
            .iter()
            .filter_map(|c| c.vehno)
            .filter(|&v| v > 0)
            .collect();
        all.sort_unstable();
        all.dedup();
        return Err(InputErrorKind::NoSuchVehicle {
            vehicle,
            vehicles: all,
        });
    }
    let facts: Vec<ChannelFacts> = mine.iter().map(|&i| channels[i].facts()).collect();
    if let Some((k, place)) = channel_rule::choose(&facts) {
        return Ok((mine[k], Some(place)));
    }
    let mut candidates: Vec<String> = mine
        .iter()
        .zip(&facts)
        .filter(|(_, f)| f.is_structure_acceleration())
        .map(|(&i, _)| channels[i].listed())
        .collect();
    if candidates.is_empty() {
        candidates = mine
            .iter()
            .filter(|&&i| normalized(channels[i].sentyp()) == "AC")
            .map(|&i| channels[i].listed())
            .collect();
    }
    Err(InputErrorKind::NoVehiclePulse {
        rule: channel_rule::RULE,
        candidates,
    })
}
