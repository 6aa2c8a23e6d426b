//! The HTML review report: one self-contained page (inline CSS and SVG, no
//! script, no external reference) for a review meeting, printable to PDF
//! with one test or scorecard per page group.
//!
//! * [`test`](mod@test): a test's section (provenance, summary with units, the
//!   data-quality flags, the RTTF table, the plots) and the page over many
//!   tests (`rttf-sim report`);
//! * [`scorecard`]: the scorecard's page (`score --html`, `calibrate --html`);
//! * [`fit`]: the fits' page (`fit --html`); the v2v page is in
//!   [`v2v`] (`v2v --html`);
//! * [`svg`]: the inline charts; [`format`](mod@format): how each quantity is written,
//!   one function per kind, shared with the tests that find every number of
//!   the JSON output on the page.

pub mod fit;
pub mod format;
pub mod scorecard;
pub mod svg;
pub mod test;
pub mod v2v;

use std::fmt::Write as _;

use format::esc;

/// The page's style sheet: screen and print. Colours are dark enough to
/// print in grey; `print-color-adjust` keeps them on paper.
const CSS: &str = r#"
:root { --ink: #1a1a1a; --muted: #555; --rule: #c8c8c8; --band: #f2f4f7;
  --info: #1f5fa8; --warn: #9a5b00; --err: #b3261e; --ok: #2e7d32; }
* { box-sizing: border-box; -webkit-print-color-adjust: exact; print-color-adjust: exact; }
body { font: 14px/1.4 "DejaVu Sans", "Liberation Sans", Arial, sans-serif; color: var(--ink);
  margin: 0 auto; max-width: 1180px; padding: 16px 24px; background: #fff; }
h1 { font-size: 22px; margin: 0 0 4px; }
h2 { font-size: 17px; margin: 0; display: inline; overflow-wrap: anywhere; }
h3 { font-size: 14px; margin: 14px 0 6px; color: #23344d; border-bottom: 1px solid var(--rule); }
p.meta { color: var(--muted); margin: 0 0 10px; overflow-wrap: anywhere; }
table { border-collapse: collapse; margin: 4px 0 8px; font-size: 12.5px; }
th, td { border: 1px solid var(--rule); padding: 2px 6px; vertical-align: top; }
th { background: var(--band); text-align: left; font-weight: 600; }
td.n, th.n { text-align: right; font-variant-numeric: tabular-nums; }
td.n { white-space: nowrap; }
td.w { overflow-wrap: anywhere; }
.nw { white-space: nowrap; }
.wide { max-width: 100%; overflow-x: auto; }
.rttf { display: flex; flex-wrap: wrap; gap: 0 22px; align-items: flex-start; }
.rttf > div { min-width: 0; }
.rttf h4 { font-size: 12.5px; margin: 6px 0 2px; font-weight: 600; }
table.kv, table.sum { width: 100%; }
table.kv th { width: 30%; }
table.sum col.q { width: 44%; } table.sum col.v { width: 14%; } table.sum col.u { width: 8%; }
table.sum td:last-child { white-space: nowrap; }
.grid2 { display: grid; grid-template-columns: 1fr 1fr; gap: 0 22px; }
.grid2 > div { min-width: 0; }
.plots { display: grid; grid-template-columns: 1fr 1fr; gap: 6px 18px; }
figure { margin: 0; break-inside: avoid; }
figcaption { font-size: 12.5px; font-weight: 600; overflow-wrap: anywhere; }
.legend { font-size: 11.5px; color: var(--muted); }
.legend span { margin-right: 12px; white-space: nowrap; }
.legend i { display: inline-block; width: 18px; height: 0; border-top: 2.5px solid; vertical-align: middle; margin-right: 4px; }
svg.chart { width: 100%; height: auto; display: block; }
svg .frame { fill: #fff; stroke: #888; stroke-width: 1; }
svg .grid { stroke: #e3e3e3; stroke-width: 0.8; }
svg .axis0 { stroke: #999; stroke-width: 0.8; }
svg .tick { font-size: 10px; fill: #333; }
svg .label { font-size: 11px; fill: #222; }
svg .note { font-size: 9.5px; fill: #666; }
svg .mlabel { font-size: 9.5px; }
svg path { fill: none; stroke-width: 1.6; stroke-linejoin: round; }
.s0 { stroke: #1f4e9c; color: #1f4e9c; } .s1 { stroke: #c0392b; color: #c0392b; }
.s2 { stroke: #2e7d32; color: #2e7d32; } .s3 { stroke: #7b3fa0; color: #7b3fa0; }
.s4 { stroke: #b8860b; color: #b8860b; } .s5 { stroke: #00838f; color: #00838f; }
.raw { stroke: #a9a9a9; color: #a9a9a9; stroke-width: 0.9 !important; }
.ref { stroke: #555; color: #555; stroke-dasharray: 5 3; }
.ref2 { stroke: #888; color: #888; stroke-dasharray: 2 2; }
svg line.c0, svg line.c1, svg line.c2, svg line.c3 { stroke-width: 1.2; stroke-dasharray: 6 3; }
.c0 { stroke: #c0392b; fill: #c0392b; color: #c0392b; } .c1 { stroke: #7b3fa0; fill: #7b3fa0; color: #7b3fa0; }
.c2 { stroke: #b8860b; fill: #b8860b; color: #b8860b; } .c3 { stroke: #00838f; fill: #00838f; color: #00838f; }
svg line.v0, svg line.v1 { stroke-width: 1.2; stroke-dasharray: 6 3; }
.v0 { stroke: #1f4e9c; fill: #1f4e9c; color: #1f4e9c; } .v1 { stroke: #c0392b; fill: #c0392b; color: #c0392b; }
svg text.v0 { fill: #1f4e9c; } svg text.v1 { fill: #c0392b; }
svg line.t { stroke-width: 1; stroke-dasharray: 2 2; }
svg text.mlabel { stroke: #fff; stroke-width: 3px; stroke-opacity: 0.85; paint-order: stroke; stroke-dasharray: none; }
svg text.c0 { fill: #c0392b; } svg text.c1 { fill: #7b3fa0; } svg text.c2 { fill: #b8860b; } svg text.c3 { fill: #00838f; }
svg text.ref { fill: #444; }
svg circle { stroke: #fff; stroke-width: 0.8; }
.badge { display: inline-block; font-size: 11.5px; padding: 0 6px; border-radius: 8px; margin-left: 6px;
  border: 1px solid; vertical-align: 2px; white-space: nowrap; }
.sev-info { color: var(--info); } .sev-warning { color: var(--warn); } .sev-error { color: var(--err); }
.sev-ok { color: var(--ok); }
tr.sev-error td:first-child, tr.sev-warning td:first-child, tr.sev-info td:first-child { font-weight: 700; }
s.void { color: #777; }
section { margin: 18px 0 8px; border-top: 3px solid #23344d; padding-top: 6px; }
section.failed { border-top-color: var(--err); }
details > summary { cursor: pointer; padding: 2px 0 6px; list-style-position: outside; }
details > summary::marker { color: #23344d; }
pre.error { white-space: pre-wrap; overflow-wrap: anywhere; background: #fdf1f0; border: 1px solid #e5b3ae;
  padding: 8px; font-size: 12.5px; }
nav.toc table { width: 100%; }
nav.toc a { color: #1f4e9c; text-decoration: none; }
.fine { font-size: 11.5px; color: var(--muted); }
@media screen and (max-width: 900px) {
  body { padding: 10px 12px; }
  .grid2, .plots { grid-template-columns: 1fr; }
  details > summary { list-style-position: inside; }
}
@page { size: A4 portrait; margin: 11mm 10mm 12mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 10.5px; }
  table { font-size: 9.5px; }
  h2 { font-size: 14px; }
  section { break-before: page; margin-top: 0; }
  section.first { break-before: auto; }
  section .page2 { break-before: page; }
  details > summary::marker { content: ""; }
  .plots { gap: 2px 12px; }
  figcaption { font-size: 10px; }
  .legend { font-size: 9px; }
  a { color: inherit; text-decoration: none; }
  .wide { overflow: visible; }
}
"#;

/// A page being written: its title, head lines, table of contents and
/// sections.
#[derive(Debug, Default)]
pub struct Page {
    title: String,
    meta: Vec<String>,
    toc: String,
    sections: Vec<String>,
}

impl Page {
    /// A page titled `title`.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            ..Self::default()
        }
    }

    /// A line under the title (escaped).
    pub fn meta(&mut self, line: impl AsRef<str>) {
        self.meta.push(esc(line.as_ref()));
    }

    /// The table of contents (HTML, written by the caller).
    pub fn toc(&mut self, html: String) {
        self.toc = html;
    }

    /// A section (HTML, a `<section>` element).
    pub fn section(&mut self, html: String) {
        self.sections.push(html);
    }

    /// The whole document.
    pub fn html(&self) -> String {
        let mut s =
            String::with_capacity(self.sections.iter().map(String::len).sum::<usize>() + 16_384);
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{}</title><style>{CSS}</style></head><body><header><h1>{}</h1>",
            esc(&self.title),
            esc(&self.title)
        );
        for m in &self.meta {
            let _ = write!(s, "<p class=\"meta\">{m}</p>");
        }
        s.push_str("</header>");
        s.push_str(&self.toc);
        for sec in &self.sections {
            s.push_str(sec);
        }
        s.push_str("</body></html>\n");
        s
    }
}

/// The command line of this process as a page shows it: arguments with a
/// space quoted, and a long line (a report of 100 files) cut after 400
/// characters with the count of arguments it had.
pub fn command_line() -> String {
    let args: Vec<String> = std::env::args()
        .map(|a| if a.contains(' ') { format!("'{a}'") } else { a })
        .collect();
    let line = args.join(" ");
    if line.chars().count() <= 400 {
        return line;
    }
    let head: String = line.chars().take(400).collect();
    format!("{head} … ({} arguments in all)", args.len())
}

/// The line every page carries: the tool and its version.
pub fn generator() -> String {
    format!(
        "Written by rttf-sim {} (the rttf-core evaluator the firmware runs).",
        env!("CARGO_PKG_VERSION")
    )
}

/// A legend under a chart: `(label, class)` pairs.
pub fn legend(items: &[(String, &'static str)]) -> String {
    let mut s = String::from("<div class=\"legend\">");
    for (label, class) in items {
        let _ = write!(s, "<span><i class=\"{class}\"></i>{}</span>", esc(label));
    }
    s.push_str("</div>");
    s
}

/// A figure: caption, chart, legend.
pub fn figure(caption: &str, chart: &svg::Chart, id: &str) -> String {
    let mut items: Vec<(String, &'static str)> = chart
        .lines
        .iter()
        .map(|l| (l.label.clone(), l.class))
        .filter(|(l, _)| !l.is_empty())
        .collect();
    items.dedup();
    format!(
        "<figure><figcaption>{}</figcaption>{}{}</figure>",
        esc(caption),
        chart.svg(id),
        legend(&items)
    )
}
