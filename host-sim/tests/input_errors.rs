//! The bad-input table: every reader error names the file, the line where
//! there is one, and the problem.

use std::path::{Path, PathBuf};

use rttf_sim::input::{InputError, InputErrorKind, ReadOptions, read_pulse};

fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(rel)
}

/// Reads `path` (with `channel`) expecting an error in file `file` (the end
/// of its path) at `line`, with `message` in its text.
fn expect_error(
    path: &Path,
    channel: Option<&str>,
    file: &str,
    line: Option<u64>,
    message: &str,
) -> InputError {
    let options = ReadOptions {
        channel: channel.map(str::to_owned),
        ..ReadOptions::default()
    };
    let err = match read_pulse(path, &options) {
        Ok(p) => panic!(
            "{}: read {} samples, expected an error",
            path.display(),
            p.len()
        ),
        Err(e) => e,
    };
    let text = err.to_string();
    eprintln!("{text}");
    assert!(
        err.path
            .to_string_lossy()
            .replace('\\', "/")
            .ends_with(file),
        "{text}: expected file {file}"
    );
    assert_eq!(err.line, line, "{text}");
    let located = match line {
        Some(l) => format!("{file}:{l}: "),
        None => format!("{file}: "),
    };
    assert!(
        text.contains(&located),
        "{text:?} should contain {located:?}"
    );
    assert!(
        text.contains(message),
        "{text:?} should contain {message:?}"
    );
    err
}

#[test]
fn csv_bad_inputs() {
    let table: [(&str, Option<u64>, &str); 16] = [
        ("empty.csv", None, "file is empty"),
        ("comments_only.csv", None, "no header row"),
        ("header_only.csv", Some(2), "header but no samples"),
        ("one_sample.csv", Some(2), "only one sample"),
        (
            "unknown_unit.csv",
            Some(1),
            "column accel_furlongs: unknown unit \"furlongs\"",
        ),
        ("missing_unit.csv", Some(1), "column accel: no unit"),
        ("no_time.csv", Some(1), "no time column"),
        ("no_header.csv", Some(1), "is data, not a header"),
        (
            "text_in_number.csv",
            Some(5),
            "column accel_g: \"abc\" is not a number",
        ),
        (
            "nan.csv",
            Some(3),
            "column accel_g: \"NaN\" is not a finite number",
        ),
        (
            "inf.csv",
            Some(4),
            "column accel_g: \"inf\" is not a finite number",
        ),
        (
            "nonmonotonic.csv",
            Some(4),
            "time 0.001 s is before the previous sample's 0.002 s",
        ),
        ("duplicate.csv", Some(4), "duplicate time 0.001 s"),
        ("nonuniform.csv", Some(5), "non-uniform time step"),
        (
            "wrong_fields.csv",
            Some(3),
            "3 fields, but the header has 2",
        ),
        ("bad_v0.csv", Some(1), "v0_mps: \"fast\": not a number"),
    ];
    for (name, line, message) in table {
        let path = fixture(&format!("csv/bad/{name}"));
        expect_error(&path, None, &format!("bad/{name}"), line, message);
    }
}

#[test]
fn csv_kinds() {
    let e = expect_error(
        &fixture("csv/bad/text_in_number.csv"),
        None,
        "text_in_number.csv",
        Some(5),
        "abc",
    );
    assert!(matches!(e.kind, InputErrorKind::NotANumber { ref text, .. } if text == "abc"));
    let e = expect_error(
        &fixture("csv/bad/wrong_fields.csv"),
        None,
        "wrong_fields.csv",
        Some(3),
        "fields",
    );
    assert!(matches!(
        e.kind,
        InputErrorKind::FieldCount {
            expected: 2,
            found: 3
        }
    ));
}

#[test]
fn csv_unknown_channel_lists_the_columns() {
    let e = expect_error(
        &fixture("csv/halfsine_2khz.csv"),
        Some("accel_z"),
        "halfsine_2khz.csv",
        Some(7),
        "no channel matches \"accel_z\"; the channels here:\n  time_s\n  accel_x_g\n  accel_y_g",
    );
    assert!(matches!(e.kind, InputErrorKind::UnknownChannel { .. }));
}

#[test]
fn binary_files() {
    let tmp = tempfile::tempdir().unwrap();
    let nul = tmp.path().join("binary.csv");
    std::fs::write(&nul, b"time_s,accel_g\n0,1\n\x00\x01\x02\xff\xfe").unwrap();
    expect_error(
        &nul,
        None,
        "binary.csv",
        Some(3),
        "binary file, not text (NUL byte)",
    );

    let latin = tmp.path().join("latin.csv");
    std::fs::write(&latin, b"# note: caf\xe9\ntime_s,accel_g\n0,1\n0.001,2\n").unwrap();
    expect_error(&latin, None, "latin.csv", Some(1), "invalid UTF-8");

    let blob = tmp.path().join("blob.bin");
    std::fs::write(&blob, [0x7f, b'E', b'L', b'F', 2, 1, 1, 0, 0, 0]).unwrap();
    expect_error(&blob, None, "blob.bin", None, "binary file, not text");

    let mme = copy_dir(&fixture("isomme/T001"), tmp.path(), "T001");
    let chan = mme.join("Channel/T001.001");
    let mut bytes = std::fs::read(&chan).unwrap();
    bytes.extend_from_slice(&[0, 0, 0x10, 0x80]);
    std::fs::write(&chan, bytes).unwrap();
    expect_error(&mme, None, "Channel/T001.001", Some(114), "binary file");
}

fn copy_dir(src: &Path, to: &Path, name: &str) -> PathBuf {
    let dst = to.join(name);
    std::fs::create_dir_all(&dst).unwrap();
    for e in std::fs::read_dir(src).unwrap() {
        let e = e.unwrap();
        let n = e.file_name();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &dst, &n.to_string_lossy());
        } else {
            std::fs::copy(e.path(), dst.join(n)).unwrap();
        }
    }
    dst
}

fn edit(path: &Path, f: impl FnOnce(String) -> String) {
    let s = std::fs::read_to_string(path).unwrap();
    std::fs::write(path, f(s)).unwrap();
}

#[test]
fn isomme_bad_inputs() {
    let tmp = tempfile::tempdir().unwrap();

    // A truncated channel file: 50 of 100 values (header lines 1-13).
    let t = copy_dir(&fixture("isomme/T001"), tmp.path(), "truncated");
    edit(&t.join("Channel/T001.001"), |s| {
        s.lines()
            .take(13 + 50)
            .map(|l| l.to_owned() + "\n")
            .collect()
    });
    let e = expect_error(
        &t,
        None,
        "Channel/T001.001",
        Some(64),
        "truncated: 50 values, but Number of samples is 100",
    );
    assert!(matches!(
        e.kind,
        InputErrorKind::Truncated {
            expected: 100,
            found: 50,
            ..
        }
    ));

    // The .chn names a channel file that is not there.
    let m = copy_dir(&fixture("isomme/T001"), tmp.path(), "missing");
    std::fs::remove_file(m.join("Channel/T001.001")).unwrap();
    let e = expect_error(&m, None, "Channel/T001.chn", Some(3), "names channel file");
    assert!(
        e.to_string().contains("T001.001, which does not exist"),
        "{e}"
    );

    // A header line without its colon.
    let b = copy_dir(&fixture("isomme/T001"), tmp.path(), "badheader");
    edit(&b.join("Channel/T001.001"), |s| {
        s.replace(
            "Sampling interval           :",
            "Sampling interval            ",
        )
    });
    expect_error(
        &b,
        None,
        "Channel/T001.001",
        Some(10),
        "not a `Key :value` header line",
    );

    // Text among the values.
    let x = copy_dir(&fixture("isomme/T001"), tmp.path(), "text");
    edit(&x.join("Channel/T001.001"), |s| {
        let mut lines: Vec<String> = s.lines().map(str::to_owned).collect();
        lines[13 + 40] = "abc".into();
        lines.join("\n")
    });
    expect_error(
        &x,
        None,
        "Channel/T001.001",
        Some(54),
        "value 41: \"abc\" is not a number",
    );

    // A missing required header field.
    let h = copy_dir(&fixture("isomme/T001"), tmp.path(), "nofield");
    edit(&h.join("Channel/T001.001"), |s| {
        s.lines()
            .filter(|l| !l.starts_with("Time of first sample"))
            .map(|l| l.to_owned() + "\n")
            .collect()
    });
    expect_error(
        &h,
        None,
        "Channel/T001.001",
        None,
        "missing header field \"Time of first sample\"",
    );

    // A velocity that is not a speed.
    let v = copy_dir(&fixture("isomme/T001"), tmp.path(), "velocity");
    edit(&v.join("T001.mme"), |s| s.replace(":15.6", ":fast"));
    expect_error(&v, None, "T001.mme", Some(11), "Velocity test object 1");

    // An unknown channel lists the available codes.
    let e = expect_error(
        &fixture("isomme/T001"),
        Some("10VEHCCG0000ACZ?"),
        "Channel/T001.chn",
        None,
        "the channels here:\n  001 10VEHCCG0000ACXP  Vehicle CG acceleration X\n  002 10VEHCCG0000ACYP  Vehicle CG acceleration Y\n  003 11HEAD0000H3ACXA  Driver head acceleration X",
    );
    assert!(matches!(e.kind, InputErrorKind::UnknownChannel { .. }));

    // No vehicle x acceleration at all.
    let n = copy_dir(&fixture("isomme/T001"), tmp.path(), "nodefault");
    edit(&n.join("Channel/T001.chn"), |s| {
        s.lines()
            .filter(|l| !l.contains(" 001 "))
            .map(|l| l.to_owned() + "\n")
            .collect()
    });
    expect_error(
        &n,
        None,
        "Channel/T001.chn",
        None,
        "no channel is the vehicle pulse by the rule",
    );
    // Only the structure's accelerations are offered, one per line: the
    // vehicle CG y, not the dummy's head.
    let e = read_pulse(&n, &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with("Acceleration channels:\n  002 10VEHCCG0000ACYP  Vehicle CG acceleration Y"),
        "{e}"
    );
}

#[test]
fn ev5_bad_inputs() {
    let tmp = tempfile::tempdir().unwrap();

    // The curve file of the chosen channel is missing.
    let m = copy_dir(&fixture("ev5/01234"), tmp.path(), "missing");
    std::fs::remove_file(m.join("01234.001")).unwrap();
    let e = expect_error(
        &m.join("01234.EV5"),
        None,
        "01234.EV5",
        Some(10),
        "names curve file",
    );
    assert!(
        e.to_string().contains("01234.001, which does not exist"),
        "{e}"
    );

    // A truncated curve file.
    let t = copy_dir(&fixture("ev5/01234"), tmp.path(), "truncated");
    edit(&t.join("01234.001"), |s| {
        s.lines().take(60).map(|l| l.to_owned() + "\n").collect()
    });
    expect_error(
        &t,
        None,
        "01234.001",
        None,
        "truncated: 60 values, but NLP - NFP + 1 is 100",
    );

    // Text in a curve file.
    let x = copy_dir(&fixture("ev5/01234"), tmp.path(), "text");
    edit(&x.join("01234.001"), |s| {
        s.replacen("0.025000\t-20.000000", "0.025000\tlots", 1)
    });
    expect_error(
        &x,
        None,
        "01234.001",
        Some(36),
        "value: \"lots\" is not a number",
    );

    // A channel that is not an acceleration.
    expect_error(
        &fixture("ev5/01234"),
        Some("3"),
        "01234.EV5",
        Some(12),
        "has unit \"KPH\", not an acceleration",
    );

    // An unknown channel lists the curves.
    expect_error(
        &fixture("ev5/01234"),
        Some("AC HEAD"),
        "01234.EV5",
        None,
        "the channels here:\n  001 AC CG VEHICLE CG XG  FIXTURE\n  002 AC LRS LEFT REAR SILL XG  FIXTURE\n  003 VE CG VEHICLE CG XG  FIXTURE",
    );

    // A short INSTRUMENTATION record.
    let s = copy_dir(&fixture("ev5/01234"), tmp.path(), "short");
    edit(&s.join("01234.EV5"), |t| {
        t.replace("1|2|AC|LRS|LEFT REAR SILL|XG|", "1|2|")
    });
    expect_error(
        &s,
        None,
        "01234.EV5",
        Some(11),
        "INSTRUMENTATION record has 16 fields, expected at least 17",
    );
}

#[test]
fn unknown_format() {
    let tmp = tempfile::tempdir().unwrap();
    expect_error(tmp.path(), None, "", None, "unknown format");
    let missing = tmp.path().join("nope.csv");
    expect_error(&missing, None, "nope.csv", None, "cannot read");
}

#[test]
fn csv_errors_after_comment_lines_name_the_record_s_own_line() {
    // The csv crate puts a record that follows a `#` comment (or blank)
    // line at the comment's line; the reader reports the record's own.
    let tmp = tempfile::tempdir().unwrap();
    for (text, line) in [
        ("time_s,accel_g\n0,1\n# a comment\n0.001,abc\n0.002,1\n", 4),
        (
            "time_s,accel_g\n0,1\n# one\n# two\n\n0.001,abc\n0.002,1\n",
            6,
        ),
        (
            "time_s,accel_g\r\n0,1\r\n# crlf\r\n0.001,abc\r\n0.002,1\r\n",
            4,
        ),
        ("time_s,accel_g\n0,1\n0.001,abc\n", 3),
    ] {
        let p = tmp.path().join("c.csv");
        std::fs::write(&p, text).unwrap();
        expect_error(&p, None, "c.csv", Some(line), "\"abc\" is not a number");
    }
}
