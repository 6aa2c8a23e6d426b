//! The review report in a real browser: Debian's `chromium`, headless
//! (installed by `scripts/browser.sh`, which the test command runs first).
//! Without it these tests skip with a reason, and fail under CI
//! (`CI=true`, `RTTF_REQUIRE_SHARED_DATA` or `RTTF_REQUIRE_BROWSER` set).
//!
//! For a test report (example pulses, the real Camry where the shared data
//! is present, and one bad file) and for a scorecard report:
//! * `--dump-dom` holds every number of the JSON output of the same run, as
//!   the page formats it ([`rttf_sim::review::format::Quantity`]);
//! * a `--screenshot` is the size asked, with many distinct colours;
//! * `--print-to-pdf` has the expected page count (`pdfinfo`): the head and
//!   contents, then two pages a test (tables, plots), one a failed file;
//! * nothing in the file refers outside it.

use std::path::{Path, PathBuf};
use std::process::Command as Process;

use rttf_sim::review::format::Quantity;
use serde_json::Value;

mod common;
use common::sim;
use common::{chromium, has_number, recorded, repo, run_chromium};

/// Every number of `v` with the key it stands under (a quality flag's
/// `value` and `threshold` under its `unit`), as the page writes it.
fn numbers(v: &Value, key: &str, unit: Option<&str>, out: &mut Vec<(String, String)>) {
    match v {
        Value::Number(n) => {
            let x = n.as_f64().unwrap();
            let q = match unit {
                Some(u) if key == "value" || key == "threshold" => match u {
                    "m/s^2" => Quantity::Accel,
                    "s" => Quantity::Time,
                    "m" => Quantity::Length,
                    "m/s" => Quantity::Speed,
                    _ => Quantity::Ratio,
                },
                _ => Quantity::of_key(key),
            };
            out.push((key.to_string(), q.text(x)));
        }
        Value::Array(a) => {
            for x in a {
                numbers(x, key, None, out);
            }
        }
        Value::Object(m) => {
            let unit = m.get("unit").and_then(Value::as_str);
            for (k, x) in m {
                // `worst_margin_s: {must, no, may}`: the parent's unit.
                let k = if Quantity::of_key(k) == Quantity::Count && key.ends_with("_s") {
                    key
                } else {
                    k
                };
                numbers(x, k, unit, out);
            }
        }
        _ => {}
    }
}

/// Nothing in the page refers outside it: no URL, no script, no linked
/// style sheet or image; links and clip paths are to anchors in the page.
fn assert_self_contained(html: &str) {
    let lower = html.to_ascii_lowercase();
    for bad in [
        "http:", "https:", "//", "<script", "<link", "@import", "src=", "<iframe", "<img",
    ] {
        let hits: Vec<&str> = lower
            .match_indices(bad)
            .map(|(i, _)| &html[i.saturating_sub(40)..(i + 40).min(html.len())])
            .filter(|ctx| !(bad == "//" && ctx.contains("<!DOCTYPE")))
            .collect();
        assert!(hits.is_empty(), "{bad:?} in the page: {hits:?}");
    }
    for (i, _) in lower.match_indices("href=\"") {
        assert_eq!(
            &lower[i + 6..i + 7],
            "#",
            "{}",
            &html[i..(i + 60).min(html.len())]
        );
    }
    for (i, _) in lower.match_indices("url(") {
        assert_eq!(
            &lower[i + 4..i + 5],
            "#",
            "{}",
            &html[i..(i + 60).min(html.len())]
        );
    }
}

/// The PNG's size and its number of distinct colours.
fn png_facts(path: &Path) -> (u32, u32, usize) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let bytes = info.color_type.samples();
    let mut colours: Vec<u32> = buf[..info.buffer_size()]
        .chunks(bytes)
        .map(|p| {
            let c = |i: usize| u32::from(*p.get(i).unwrap_or(&0));
            (c(0) << 16) | (c(1) << 8) | c(2)
        })
        .collect();
    colours.sort_unstable();
    colours.dedup();
    (info.width, info.height, colours.len())
}

fn pdf_pages(pdf: &Path) -> usize {
    let out = Process::new("pdfinfo")
        .arg(pdf)
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run pdfinfo (poppler-utils; scripts/browser.sh installs it): {e}")
        });
    let text = String::from_utf8(out.stdout).unwrap();
    text.lines()
        .find_map(|l| l.strip_prefix("Pages:"))
        .unwrap_or_else(|| panic!("no page count from pdfinfo: {text}"))
        .trim()
        .parse()
        .unwrap()
}

/// The page in the browser: its DOM, a screenshot's size and colours, and
/// the printed page count.
fn in_browser(chromium: &Path, page: &Path, dir: &Path) -> (String, (u32, u32, usize), usize) {
    let dom = String::from_utf8(run_chromium(chromium, page, &["--dump-dom".into()])).unwrap();
    let png = dir.join("shot.png");
    run_chromium(
        chromium,
        page,
        &[
            "--window-size=1200,1500".into(),
            format!("--screenshot={}", png.display()),
        ],
    );
    let pdf = dir.join("page.pdf");
    run_chromium(
        chromium,
        page,
        &[format!("--print-to-pdf={}", pdf.display())],
    );
    (dom, png_facts(&png), pdf_pages(&pdf))
}

/// The layout probe: a script the test adds to a copy of the page (the page
/// itself has none) that lists, once the browser has laid it out, every
/// element that reaches beyond the window's width, every box whose content
/// is wider than the box (a clipped or scrolled table), and every chart text
/// cut at its chart's edge; the list is written into the page as JSON, for
/// `--dump-dom`.
const LAYOUT_PROBE: &str = r#"(function () {
  var out = [];
  var vw = document.documentElement.clientWidth;
  function name(e) {
    var t = (e.textContent || "").replace(/\s+/g, " ").trim().slice(0, 50);
    var c = typeof e.className === "string" && e.className ? "." + e.className : "";
    return e.tagName.toLowerCase() + c + " '" + t + "'";
  }
  if (document.documentElement.scrollWidth > vw + 1) {
    out.push("the page scrolls sideways: " + document.documentElement.scrollWidth + " px in " + vw);
  }
  var all = document.body.getElementsByTagName("*");
  for (var i = 0; i < all.length; i++) {
    var e = all[i];
    if (e.closest("svg") && e.tagName.toLowerCase() !== "svg") continue;
    var r = e.getBoundingClientRect();
    if (r.width === 0 && r.height === 0) continue;
    if (r.right > vw + 1 || r.left < -1) {
      out.push("beyond the page (" + Math.round(r.left) + " to " + Math.round(r.right) + " px of " + vw + "): " + name(e));
    }
    var ox = getComputedStyle(e).overflowX;
    if (ox !== "visible" && e.scrollWidth > e.clientWidth + 1) {
      out.push("wider than its box (" + e.scrollWidth + " px in " + e.clientWidth + "): " + name(e));
    }
  }
  var texts = document.querySelectorAll("svg text");
  for (var k = 0; k < texts.length; k++) {
    var t = texts[k];
    if (t.hasAttribute("transform")) continue;
    var vb = t.ownerSVGElement.viewBox.baseVal;
    var b = t.getBBox();
    if (b.x < vb.x - 0.5 || b.x + b.width > vb.x + vb.width + 0.5) {
      out.push("chart text cut at the chart's edge (" + Math.round(b.x) + " to " + Math.round(b.x + b.width) + " of " + vb.width + "): " + name(t));
    }
  }
  var pre = document.createElement("pre");
  pre.id = "layout-probe";
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
})();"#;

/// What does not fit when the page is laid out `width` CSS pixels wide (see
/// [`LAYOUT_PROBE`]).
fn layout_faults(chromium: &Path, page: &Path, width: u32) -> Vec<String> {
    let html = std::fs::read_to_string(page).unwrap();
    assert!(html.contains("</body>"));
    let probed = page.with_file_name(format!("probed-{width}.html"));
    std::fs::write(
        &probed,
        html.replace(
            "</body>",
            &format!("<script>{LAYOUT_PROBE}</script></body>"),
        ),
    )
    .unwrap();
    let dom = String::from_utf8(run_chromium(
        chromium,
        &probed,
        &[format!("--window-size={width},1000"), "--dump-dom".into()],
    ))
    .unwrap();
    let start = dom
        .find("<pre id=\"layout-probe\">")
        .unwrap_or_else(|| panic!("the layout probe did not run at {width} px"));
    let rest = &dom[start + "<pre id=\"layout-probe\">".len()..];
    let json = &rest[..rest.find("</pre>").unwrap()];
    let json = json
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    serde_json::from_str(&json).unwrap()
}

/// The number of words of a printed PDF, and those that reach into the
/// page's left or right margin (10 mm, the report's `@page`) or beyond the
/// paper: clipped columns, titles or legends (`pdftotext -bbox`,
/// poppler-utils).
fn words_outside_margins(pdf: &Path) -> (usize, Vec<String>) {
    let out = Process::new("pdftotext")
        .arg("-bbox")
        .arg(pdf)
        .arg("-")
        .output()
        .unwrap_or_else(|e| panic!("cannot run pdftotext (poppler-utils): {e}"));
    let text = String::from_utf8(out.stdout).unwrap();
    let attr = |line: &str, name: &str| -> Option<f64> {
        let i = line.find(&format!("{name}=\""))? + name.len() + 2;
        line[i..].split('"').next()?.parse().ok()
    };
    let margin = 10.0 / 25.4 * 72.0;
    let (mut width, mut page, mut words, mut bad) = (0.0, 0, 0, Vec::new());
    for line in text.lines() {
        if line.trim_start().starts_with("<page ") {
            width = attr(line, "width").unwrap();
            page += 1;
        } else if line.trim_start().starts_with("<word ") {
            words += 1;
            let (x0, x1) = (attr(line, "xMin").unwrap(), attr(line, "xMax").unwrap());
            if x0 < margin - 2.0 || x1 > width - margin + 2.0 {
                bad.push(format!(
                    "page {page}, {x0:.0} to {x1:.0} pt of {width:.0}: {line}"
                ));
            }
        }
    }
    (words, bad)
}

/// The page fits: at 1200 px and at 720 px (a narrow window; about the
/// width of A4's printable area) nothing reaches beyond the window, no
/// table is clipped or scrolled, no chart text is cut; printed (the PDF
/// `in_browser` wrote), no word is in the margins.
fn assert_fits(chromium: &Path, page: &Path, dir: &Path) {
    for width in [1200, 720] {
        let faults = layout_faults(chromium, page, width);
        assert!(
            faults.is_empty(),
            "{} faults at {width} px, the first: {:#?}",
            faults.len(),
            &faults[..faults.len().min(12)]
        );
    }
    let (words, bad) = words_outside_margins(&dir.join("page.pdf"));
    assert!(words > 500, "{words} words in the PDF");
    assert!(bad.is_empty(), "printed beyond the margins: {bad:#?}");
}

/// The numbers of `json` missing from `dom`.
fn missing(json: &Value, dom: &str) -> Vec<(String, String)> {
    let mut all = Vec::new();
    numbers(json, "", None, &mut all);
    assert!(all.len() > 40, "{}", all.len());
    all.into_iter()
        .filter(|(_, t)| !has_number(dom, t))
        .collect()
}

#[test]
fn test_report_in_a_real_browser() {
    let Some(chromium) = chromium("test_report_in_a_real_browser") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let pulses = repo().join("examples/pulses");
    let mut files: Vec<PathBuf> = vec![
        pulses.join("barrier_14mph_c10in_sine.csv"),
        pulses.join("kelvin_35mph_c600mm_tm75ms.csv"),
    ];
    if let Some(shared) = recorded("test_report_in_a_real_browser") {
        files.push(shared.join("nhtsa-10146-camry-2018-ncap/v10146.EV5"));
    }
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "time_s,accel_g\n0,-1\n0.0001,-2\n0.0002,abc\n").unwrap();
    let options = common::TWO_CLEARANCES_FIRE_AT;
    let page = dir.path().join("report.html");
    let run = sim()
        .arg("report")
        .args(&files)
        .arg(&bad)
        .args(options)
        .arg("-o")
        .arg(&page)
        .output()
        .unwrap();
    // One file failed: exit 2, as for `evaluate`; the others are reported.
    assert_eq!(run.status.code(), Some(2));
    let html = std::fs::read_to_string(&page).unwrap();
    assert_self_contained(&html);
    // The bad file's section names the file, the line and the problem.
    assert!(
        html.contains("bad.csv:4"),
        "no file:line in the failed section"
    );
    assert!(html.contains("abc"));

    let out = sim()
        .arg("evaluate")
        .args(&files)
        .args(options)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let (dom, (w, h, colours), pages) = in_browser(&chromium, &page, dir.path());
    for line in String::from_utf8(out.stdout).unwrap().lines() {
        let mut json: Value = serde_json::from_str(line).unwrap();
        let gone = missing(&json, &dom);
        assert!(
            gone.is_empty(),
            "{}: not on the page: {gone:?}",
            json["file"]
        );
        // The check can fail: a v0 off by 1.234 m/s is not on the page.
        json["v0_mps"] = (json["v0_mps"].as_f64().unwrap() + 1.234).into();
        assert_eq!(missing(&json, &dom).len(), 1);
    }
    assert_eq!((w, h), (1200, 1500));
    assert!(colours > 200, "{colours} colours: a blank page?");
    // Head and contents, two pages a test, one for the failed file.
    assert_eq!(pages, 1 + 2 * files.len() + 1);
    assert_fits(&chromium, &page, dir.path());
}

/// The report with a belted occupant (a shipped example, and the Camry's
/// driver dummy where the shared data is present): it fits on screen and
/// on paper, three pages a test (the tables are two).
#[test]
fn belted_report_fits_in_a_real_browser() {
    let Some(chromium) = chromium("belted_report_fits_in_a_real_browser") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut runs = vec![(
        repo().join("examples/pulses/kelvin_35mph_c600mm_tm75ms.csv"),
        "belted:slack=5mm,frequency=8Hz",
    )];
    if let Some(shared) = recorded("belted_report_fits_in_a_real_browser") {
        runs.push((
            shared.join("nhtsa-10146-camry-2018-ncap/v10146.EV5"),
            "dummy:driver",
        ));
    }
    for (file, occupant) in runs {
        let page = dir.path().join("report.html");
        sim()
            .arg("report")
            .arg(&file)
            .args(common::TWO_CLEARANCES_FIRE_AT)
            .args(["--occupant", occupant])
            .arg("-o")
            .arg(&page)
            .assert()
            .success();
        let (dom, _, pages) = in_browser(&chromium, &page, dir.path());
        assert!(dom.contains("The belted occupant"), "{occupant}");
        // The RTTF tables are a page of their own with an occupant.
        assert_eq!(pages, 1 + 3, "{occupant}");
        assert_fits(&chromium, &page, dir.path());
    }
}

#[test]
fn scorecard_report_in_a_real_browser() {
    let Some(chromium) = chromium("scorecard_report_in_a_real_browser") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let m = dir.path().join("m");
    sim().arg("matrix").arg("-o").arg(&m).assert().success();
    let matrix = m.join("matrix.csv");
    let options = ["--algorithm", "window:window=20ms,threshold=1.67m/s"];
    let page = dir.path().join("score.html");
    let run = sim()
        .arg("score")
        .arg(&matrix)
        .args(options)
        .arg("--html")
        .arg(&page)
        .output()
        .unwrap();
    // The default vehicle's matrix has late must-fire events: exit 1.
    assert_eq!(run.status.code(), Some(1));
    let html = std::fs::read_to_string(&page).unwrap();
    assert_self_contained(&html);
    let out = sim()
        .arg("score")
        .arg(&matrix)
        .args(options)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let (dom, (w, h, colours), pages) = in_browser(&chromium, &page, dir.path());
    let mut lines = 0;
    for line in String::from_utf8(out.stdout).unwrap().lines() {
        let json: Value = serde_json::from_str(line).unwrap();
        let mut all = Vec::new();
        numbers(&json, "", None, &mut all);
        let gone: Vec<_> = all.iter().filter(|(_, t)| !has_number(&dom, t)).collect();
        assert!(gone.is_empty(), "{line}: not on the page: {gone:?}");
        lines += 1;
    }
    assert_eq!(lines, 21, "20 events and the summary");
    // One panel pair per event.
    assert_eq!(dom.matches("<svg").count(), 1 + 2 * 20);
    assert_eq!((w, h), (1200, 1500));
    assert!(colours > 200, "{colours} colours: a blank page?");
    // Head, counts, plot and the matrix (its rows two lines high with the
    // requirement); the events, 16 to a page.
    assert_eq!(pages, 4);
    assert_fits(&chromium, &page, dir.path());
}

/// The layout check can fail: a table wider than the window, a chart label
/// past the chart's edge, and a word in the printed margin are each found.
#[test]
fn the_layout_check_finds_what_does_not_fit() {
    let Some(chromium) = chromium("the_layout_check_finds_what_does_not_fit") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("wide.html");
    let cells = "<td>a column of a table</td>".repeat(40);
    std::fs::write(
        &page,
        format!(
            "<!DOCTYPE html><html><body><table><tr>{cells}</tr></table><svg viewBox=\"0 0 100 50\" width=\"100\"><text x=\"60\" y=\"20\">a label too long for its chart</text></svg></body></html>"
        ),
    )
    .unwrap();
    let faults = layout_faults(&chromium, &page, 1200);
    assert!(
        faults
            .iter()
            .any(|f| f.contains("beyond the page") && f.contains("table")),
        "{faults:#?}"
    );
    assert!(
        faults.iter().any(|f| f.contains("chart text cut")),
        "{faults:#?}"
    );
    let pdf = dir.path().join("page.pdf");
    run_chromium(
        &chromium,
        &page,
        &[format!("--print-to-pdf={}", pdf.display())],
    );
    let (words, bad) = words_outside_margins(&pdf);
    assert!(words > 20 && !bad.is_empty(), "{words} words, {bad:#?}");
}
