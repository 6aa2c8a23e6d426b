//! Bounded resources on hostile input: every limit of
//! `rttf_sim::input` (see its "Resource limits") tested with a generated
//! hostile file, and `batch` on a folder of unreadable files, symlink loops
//! and a file deleted after the folder was listed.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rttf_sim::input::{InputErrorKind, MAX_FILE_BYTES, MAX_SAMPLES, ReadOptions, read_pulse};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dest = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &dest);
        } else {
            std::fs::copy(e.path(), dest).unwrap();
        }
    }
}

/// A sparse file one byte past the limit: refused from its size, before a
/// byte is read (so at once).
fn sparse_past_limit(path: &Path) {
    let f = std::fs::File::create(path).unwrap();
    f.set_len(MAX_FILE_BYTES + 1).unwrap();
}

fn assert_too_large(path: &Path, shown: &str) {
    let start = Instant::now();
    let e = read_pulse(path, &ReadOptions::default()).unwrap_err();
    assert!(
        matches!(e.kind, InputErrorKind::TooLarge { size, limit } if size == MAX_FILE_BYTES + 1 && limit == MAX_FILE_BYTES),
        "{e}"
    );
    assert!(e.to_string().contains(shown), "{e}");
    assert!(
        e.to_string()
            .contains("more than the limit of 268435456 bytes"),
        "{e}"
    );
    assert!(
        start.elapsed() < Duration::from_secs(2),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn a_csv_past_the_size_limit_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("huge.csv");
    sparse_past_limit(&csv);
    assert_too_large(&csv, "huge.csv");
}

#[test]
fn an_isomme_channel_file_past_the_size_limit_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("T001");
    copy_dir(&fixtures().join("isomme/T001"), &t);
    sparse_past_limit(&t.join("Channel/T001.001"));
    assert_too_large(&t, "T001.001");
    // Alone, by its own path.
    assert_too_large(&t.join("Channel/T001.001"), "T001.001");
}

#[test]
fn an_ev5_curve_file_past_the_size_limit_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("01234");
    copy_dir(&fixtures().join("ev5/01234"), &t);
    sparse_past_limit(&t.join("01234.001"));
    assert_too_large(&t, "01234.001");
}

/// `Number of samples: 999999999999` is refused at its line before any
/// value is read: the file has three values only, and the error is not the
/// truncation the reader would otherwise find at the end.
#[test]
fn a_huge_announced_sample_count_is_refused_before_anything_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("T001");
    copy_dir(&fixtures().join("isomme/T001"), &t);
    let ch = t.join("Channel/T001.001");
    let text = std::fs::read_to_string(&ch).unwrap();
    let header: Vec<&str> = text.lines().take_while(|l| l.contains(':')).collect();
    let mut hostile = header
        .iter()
        .map(|l| {
            if l.starts_with("Number of samples") {
                "Number of samples           :999999999999".to_owned()
            } else {
                (*l).to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    hostile.push_str("\n0\n1\n2\n");
    std::fs::write(&ch, hostile).unwrap();
    for path in [t.clone(), ch.clone()] {
        let e = read_pulse(&path, &ReadOptions::default()).unwrap_err();
        assert!(
            matches!(e.kind, InputErrorKind::TooManySamples { count: 999_999_999_999, limit, .. } if limit == MAX_SAMPLES),
            "{e}"
        );
        assert_eq!(e.line, Some(13), "{e}");
        assert!(
            e.to_string()
                .contains("Number of samples is 999999999999, more than the limit of 33554432"),
            "{e}"
        );
    }
}

#[test]
fn a_huge_ev5_point_count_is_refused_before_the_curve_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("01234");
    copy_dir(&fixtures().join("ev5/01234"), &t);
    let h = t.join("01234.EV5");
    let text = std::fs::read_to_string(&h).unwrap();
    std::fs::write(&h, text.replace("|-10|89|", "|-10|999999999999|")).unwrap();
    // The curve is not even there: the count is refused first.
    std::fs::remove_file(t.join("01234.001")).unwrap();
    std::fs::write(t.join("01234.001"), "").unwrap();
    let e = read_pulse(&t, &ReadOptions::default()).unwrap_err();
    assert!(
        matches!(
            e.kind,
            InputErrorKind::TooManySamples {
                field: "NLP - NFP + 1",
                count: 1_000_000_000_010,
                ..
            }
        ),
        "{e}"
    );
}

/// A CSV of nothing but newlines reserves no more than one sample per 4
/// bytes (it used to reserve 8 bytes per newline): read as `NoSamples`.
#[test]
fn a_csv_of_blank_lines_is_no_samples() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("blank.csv");
    let mut text = b"time_s,accel_g\n".to_vec();
    text.resize(8 << 20, b'\n');
    std::fs::write(&csv, text).unwrap();
    let e = read_pulse(&csv, &ReadOptions::default()).unwrap_err();
    assert!(matches!(e.kind, InputErrorKind::NoSamples), "{e}");
}

#[cfg(unix)]
#[test]
fn a_fifo_or_a_device_is_refused_not_waited_on() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.csv");
    let ok = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(ok.success());
    let e = read_pulse(&fifo, &ReadOptions::default()).unwrap_err();
    assert!(
        matches!(e.kind, InputErrorKind::NotRegularFile("a FIFO")),
        "{e}"
    );
    // /dev/zero never ends: refused, not read.
    let e = read_pulse("/dev/zero", &ReadOptions::default()).unwrap_err();
    assert!(matches!(e.kind, InputErrorKind::NotRegularFile(_)), "{e}");
}

/// A zip of one stored-by-hand deflate entry of `count` runs of 258 zero
/// bytes (after one literal zero): 13 bits a run, so 1.7 MB inflate to
/// 256 MiB. `declared` is the uncompressed size its headers state; the
/// CRC is not computed (the limit must stop the read first).
fn zip_bomb(path: &Path, name: &str, runs: u64, declared: u32) {
    struct Bits {
        out: Vec<u8>,
        acc: u64,
        n: u32,
    }
    impl Bits {
        fn put(&mut self, value: u64, bits: u32) {
            self.acc |= value << self.n;
            self.n += bits;
            while self.n >= 8 {
                self.out.push(self.acc as u8);
                self.acc >>= 8;
                self.n -= 8;
            }
        }
        /// A Huffman code, most significant bit first.
        fn code(&mut self, code: u64, bits: u32) {
            for i in (0..bits).rev() {
                self.put((code >> i) & 1, 1);
            }
        }
    }
    let mut b = Bits {
        out: Vec::new(),
        acc: 0,
        n: 0,
    };
    b.put(1, 1); // BFINAL
    b.put(1, 2); // fixed Huffman
    b.code(0x30, 8); // literal 0
    for _ in 0..runs {
        b.code(0xC5, 8); // length 258 (code 285)
        b.code(0, 5); // distance 1
    }
    b.code(0, 7); // end of block
    b.put(0, 7);
    let data = b.out;
    let le16 = |v: &mut Vec<u8>, x: u16| v.extend_from_slice(&x.to_le_bytes());
    let le32 = |v: &mut Vec<u8>, x: u32| v.extend_from_slice(&x.to_le_bytes());
    let mut z = Vec::new();
    le32(&mut z, 0x0403_4b50);
    for x in [20u16, 0, 8, 0, 0x21] {
        le16(&mut z, x);
    }
    le32(&mut z, 0); // CRC
    le32(&mut z, data.len() as u32);
    le32(&mut z, declared);
    le16(&mut z, name.len() as u16);
    le16(&mut z, 0);
    z.extend_from_slice(name.as_bytes());
    z.extend_from_slice(&data);
    let cd = z.len() as u32;
    le32(&mut z, 0x0201_4b50);
    for x in [20u16, 20, 0, 8, 0, 0x21] {
        le16(&mut z, x);
    }
    le32(&mut z, 0);
    le32(&mut z, data.len() as u32);
    le32(&mut z, declared);
    le16(&mut z, name.len() as u16);
    for x in [0u16, 0, 0, 0] {
        le16(&mut z, x);
    }
    le32(&mut z, 0);
    le32(&mut z, 0); // local header at 0
    z.extend_from_slice(name.as_bytes());
    let cd_len = z.len() as u32 - cd;
    le32(&mut z, 0x0605_4b50);
    for x in [0u16, 0, 1, 1] {
        le16(&mut z, x);
    }
    le32(&mut z, cd_len);
    le32(&mut z, cd);
    le16(&mut z, 0);
    std::fs::write(path, z).unwrap();
}

/// Runs that inflate to one byte past the limit.
fn runs_past_limit() -> u64 {
    MAX_FILE_BYTES / 258 + 1
}

#[test]
fn a_zip_entry_declaring_more_than_the_limit_is_refused_uninflated() {
    let dir = tempfile::tempdir().unwrap();
    let zip = dir.path().join("bomb.zip");
    let runs = runs_past_limit();
    zip_bomb(&zip, "pulse.csv", runs, (1 + 258 * runs) as u32);
    let start = Instant::now();
    let e = read_pulse(&zip, &ReadOptions::default()).unwrap_err();
    assert!(
        matches!(e.kind, InputErrorKind::InflatesPastLimit { declared: Some(d), .. } if d == 1 + 258 * runs),
        "{e}"
    );
    assert!(
        e.to_string().starts_with(&format!(
            "{}/pulse.csv: zip entry inflates past the limit of 268435456 bytes",
            zip.display()
        )),
        "{e}"
    );
    assert!(start.elapsed() < Duration::from_secs(2));
}

/// The bomb proper: it declares 1 000 bytes, or exactly the limit, and
/// inflates to 256 MiB + 1. The old reader silently truncated an entry at
/// 1 GiB; either lie is now an error naming the entry, found before more
/// than the declared (at most the limit's) bytes are inflated.
#[test]
fn a_zip_entry_inflating_past_its_declared_size_is_an_error_not_a_truncation() {
    let dir = tempfile::tempdir().unwrap();
    let zip = dir.path().join("bomb.zip");
    for declared in [1000, MAX_FILE_BYTES as u32] {
        zip_bomb(&zip, "T/pulse.csv", runs_past_limit(), declared);
        let e = read_pulse(&zip, &ReadOptions::default()).unwrap_err();
        let s = e.to_string();
        assert!(
            s.starts_with(&format!("{}/T/pulse.csv: ", zip.display())),
            "{e}"
        );
        assert!(
            matches!(
                e.kind,
                InputErrorKind::InflatesPastLimit { declared: None, .. }
            ) || s.contains("larger than its declared uncompressed size"),
            "{e}"
        );
    }
}

/// `batch` on a folder with good files, a dangling link, a link to itself,
/// a FIFO, an unreadable file (when not root), a symlink loop, a file past
/// the size limit and a file deleted after the folder was listed: each is
/// reported by name, every good file is evaluated.
#[cfg(unix)]
#[test]
fn batch_reports_every_unreadable_file_and_loses_no_other() {
    use std::os::unix::fs::{PermissionsExt as _, symlink};
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("tests");
    let sub = root.join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    let example = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/pulses/barrier_14mph_c10in_sine.csv");
    let mut good = Vec::new();
    for (i, d) in [&root, &sub, &root, &sub].iter().enumerate() {
        let p = d.join(format!("good{i}.csv"));
        std::fs::copy(&example, &p).unwrap();
        good.push(p);
    }
    symlink(root.join("nowhere.csv"), root.join("dangling.csv")).unwrap();
    symlink(root.join("self.csv"), root.join("self.csv")).unwrap();
    symlink("..", sub.join("loop")).unwrap();
    assert!(
        std::process::Command::new("mkfifo")
            .arg(root.join("pipe.csv"))
            .status()
            .unwrap()
            .success()
    );
    sparse_past_limit(&sub.join("huge.csv"));
    let locked = root.join("locked.csv");
    std::fs::copy(&example, &locked).unwrap();
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o000)).unwrap();
    // Root reads it anyway: then it is a good file.
    let locked_fails = std::fs::read(&locked).is_err();
    let doomed = sub.join("doomed.csv");
    std::fs::copy(&example, &doomed).unwrap();

    let paths = vec![root.clone()];
    let found = rttf_sim::input::walk::collect(&paths);
    assert!(found.files.contains(&doomed));
    std::fs::remove_file(&doomed).unwrap();
    assert_eq!(found.failed.len(), 1, "the loop: {:?}", found.failed);
    let out = dir.path().join("summary.json");
    let plan = rttf_sim::evaluate::EvalPlan::default();
    let code = rttf_sim::commands::batch::run_collected(
        found,
        &paths,
        &plan,
        &rttf_sim::commands::batch::BatchOutput {
            jobs: Some(2),
            out: Some(&out),
            plot: None,
            parse_only: false,
        },
    )
    .unwrap();
    assert_eq!(code, std::process::ExitCode::from(1));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let rows = v.as_array().unwrap();
    let error_of = |name: &str| -> Option<String> {
        rows.iter()
            .find(|r| r["file"].as_str().is_some_and(|f| f.ends_with(name)))
            .map(|r| r["error"].as_str().unwrap_or("").to_owned())
    };
    for g in &good {
        let name = g.file_name().unwrap().to_str().unwrap();
        assert_eq!(error_of(name).as_deref(), Some(""), "{name}: {rows:?}");
    }
    for (name, says) in [
        ("dangling.csv", "No such file"),
        ("self.csv", "symbolic links"),
        ("pipe.csv", "a FIFO, not a regular file"),
        ("huge.csv", "more than the limit"),
        ("doomed.csv", "No such file"),
        ("sub/loop", "already walked"),
    ] {
        let e = error_of(name).unwrap_or_else(|| panic!("{name} not reported: {rows:?}"));
        assert!(e.contains(name) && e.contains(says), "{name}: {e}");
    }
    let locked_error = error_of("locked.csv").unwrap();
    assert_eq!(
        locked_fails,
        locked_error.contains("Permission denied"),
        "{locked_error}"
    );
    // The good files, the seven others, and nothing else.
    assert_eq!(rows.len(), good.len() + 7, "{rows:?}");
}
