//! Inline SVG charts for the review report: axes with round ticks, lines
//! (thinned to the chart's resolution, clipped to the plot area), vertical
//! and horizontal markers with their values, points. Colours and dashes
//! come from CSS classes (`s0` ... `s5`, `ref`, `raw`, `mark`), so they
//! print as they show.

use std::fmt::Write as _;

use super::format::esc;

/// The chart's size in the SVG's user units (a page's plot; a small panel
/// sets [`Chart::size`]), and the margins around its plot area.
pub const SIZE: (f64, f64) = (520.0, 280.0);
const LEFT: f64 = 58.0;
const RIGHT: f64 = 14.0;
const TOP: f64 = 14.0;
const BOTTOM: f64 = 42.0;

/// One line of a chart.
#[derive(Clone, Debug)]
pub struct Line {
    /// Legend label.
    pub label: String,
    /// CSS class (colour, dash).
    pub class: &'static str,
    /// Points `(x, y)`; non-finite ones break the line.
    pub points: Vec<(f64, f64)>,
}

/// A marker across the plot at one value, labelled with it.
#[derive(Clone, Debug)]
pub struct Rule {
    /// Where, in the axis's units.
    pub at: f64,
    /// Label written beside it.
    pub label: String,
    /// CSS class.
    pub class: &'static str,
}

/// A chart: axes, lines and markers.
#[derive(Clone, Debug)]
pub struct Chart {
    /// Width and height in SVG user units ([`SIZE`] by default): the text
    /// is 10 units high whatever the size, so a smaller chart shown in a
    /// smaller box keeps its text readable.
    pub size: (f64, f64),
    /// x axis label, with its unit.
    pub x_label: String,
    /// y axis label, with its unit.
    pub y_label: String,
    /// x range shown.
    pub x: (f64, f64),
    /// y range shown.
    pub y: (f64, f64),
    /// Lines, drawn in order.
    pub lines: Vec<Line>,
    /// Vertical markers (x values).
    pub vertical: Vec<Rule>,
    /// Horizontal markers (y values).
    pub horizontal: Vec<Rule>,
    /// Points `(x, y, label, class)`, labelled below them.
    pub points: Vec<(f64, f64, String, &'static str)>,
    /// Points labelled above them, with short labels (a second set at the
    /// same heights as [`Chart::points`], whose labels would meet those
    /// below).
    pub points_above: Vec<(f64, f64, String, &'static str)>,
    /// A note written in the plot's top left corner (e.g. what is clipped).
    pub note: Option<String>,
}

impl Default for Chart {
    fn default() -> Self {
        Self {
            size: SIZE,
            x_label: String::new(),
            y_label: String::new(),
            x: (0.0, 1.0),
            y: (0.0, 1.0),
            lines: Vec::new(),
            vertical: Vec::new(),
            horizontal: Vec::new(),
            points: Vec::new(),
            points_above: Vec::new(),
            note: None,
        }
    }
}

/// Round tick values over `lo..hi`, about `n` of them (steps of 1, 2 or 5
/// times a power of ten).
pub fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span > 0.0) || !span.is_finite() {
        return vec![lo];
    }
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick label: as few decimals as the step needs.
fn tick_text(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let s = format!("{v:.decimals$}");
    if s.strip_prefix('-')
        .is_some_and(|r| r.bytes().all(|b| b == b'0' || b == b'.'))
    {
        s[1..].to_string()
    } else {
        s
    }
}

/// A range around the finite values of `v`, padded by `pad` of its span
/// (and including zero when `zero`).
pub fn range_of(v: impl IntoIterator<Item = f64>, zero: bool, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = v
        .into_iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 0.0 {
        hi = lo + 1.0;
    }
    let p = (hi - lo) * pad;
    (if zero && lo == 0.0 { 0.0 } else { lo - p }, hi + p)
}

impl Chart {
    fn px(&self, x: f64) -> f64 {
        let w = self.size.0;
        LEFT + (x - self.x.0) / (self.x.1 - self.x.0) * (w - LEFT - RIGHT)
    }

    fn py(&self, y: f64) -> f64 {
        let h = self.size.1;
        h - BOTTOM - (y - self.y.0) / (self.y.1 - self.y.0) * (h - TOP - BOTTOM)
    }

    /// The chart as an `<svg>` element; `id` must be unique in the page
    /// (it names the clip path).
    pub fn svg(&self, id: &str) -> String {
        let mut s = String::new();
        let (w, h) = self.size;
        let (pw, ph) = (w - LEFT - RIGHT, h - TOP - BOTTOM);
        let _ = write!(
            s,
            r#"<svg class="chart" viewBox="0 0 {w} {h}" role="img" aria-label="{}"><defs><clipPath id="{id}"><rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}"/></clipPath></defs>"#,
            esc(&format!("{} against {}", self.y_label, self.x_label))
        );
        let _ = write!(
            s,
            r#"<rect class="frame" x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}"/>"#
        );
        let xt = ticks(self.x.0, self.x.1, 8);
        let yt = ticks(self.y.0, self.y.1, 6);
        let step = |t: &[f64]| if t.len() > 1 { t[1] - t[0] } else { 1.0 };
        let (xs, ys) = (step(&xt), step(&yt));
        for &t in &xt {
            let x = self.px(t);
            let _ = write!(
                s,
                r#"<line class="grid" x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{:.1}"/><text class="tick" x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                h - BOTTOM,
                h - BOTTOM + 14.0,
                tick_text(t, xs)
            );
        }
        for &t in &yt {
            let y = self.py(t);
            let _ = write!(
                s,
                r#"<line class="grid" x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}"/><text class="tick" x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
                w - RIGHT,
                LEFT - 5.0,
                y + 3.5,
                tick_text(t, ys)
            );
        }
        if self.y.0 < 0.0 && self.y.1 > 0.0 {
            let y = self.py(0.0);
            let _ = write!(
                s,
                r#"<line class="axis0" x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}"/>"#,
                w - RIGHT
            );
        }
        let _ = write!(
            s,
            r#"<text class="label" x="{:.1}" y="{:.1}" text-anchor="middle">{}</text><text class="label" transform="translate(14 {:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            h - 8.0,
            esc(&self.x_label),
            TOP + ph / 2.0,
            esc(&self.y_label)
        );
        let _ = write!(s, r#"<g clip-path="url(#{id})">"#);
        for line in &self.lines {
            let d = self.path(&line.points);
            if !d.is_empty() {
                let _ = write!(s, r#"<path class="{}" d="{d}"/>"#, line.class);
            }
        }
        for r in &self.vertical {
            let x = self.px(r.at);
            let _ = write!(
                s,
                r#"<line class="{}" x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{:.1}"/>"#,
                r.class,
                h - BOTTOM
            );
        }
        for r in &self.horizontal {
            let y = self.py(r.at);
            let _ = write!(
                s,
                r#"<line class="{}" x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}"/>"#,
                r.class,
                w - RIGHT
            );
        }
        for (x, y, _, class) in self.points.iter().chain(&self.points_above) {
            let _ = write!(
                s,
                r#"<circle class="{class}" cx="{:.1}" cy="{:.1}" r="3.5"/>"#,
                self.px(*x),
                self.py(*y)
            );
        }
        s.push_str("</g>");
        // Marker labels, outside the clip so that none is cut: vertical
        // ones along the top edge (staggered), horizontal at the right end.
        for (k, r) in self.vertical.iter().enumerate() {
            let x = self.px(r.at);
            if !(LEFT..=w - RIGHT).contains(&x) {
                continue;
            }
            let anchor = if x > LEFT + 0.7 * pw { "end" } else { "start" };
            let dx = if anchor == "end" { -3.0 } else { 3.0 };
            let _ = write!(
                s,
                r#"<text class="mlabel {}" x="{:.1}" y="{:.1}" text-anchor="{anchor}">{}</text>"#,
                r.class,
                x + dx,
                TOP + 11.0 + 11.0 * (k % 4) as f64,
                esc(&r.label)
            );
        }
        for r in &self.horizontal {
            let y = self.py(r.at);
            if !(TOP..=h - BOTTOM).contains(&y) {
                continue;
            }
            let _ = write!(
                s,
                r#"<text class="mlabel {}" x="{:.1}" y="{:.1}">{}</text>"#,
                r.class,
                LEFT + 4.0,
                y - 3.0,
                esc(&r.label)
            );
        }
        // Below a point: right of it, or left of it in the right part of
        // the plot, so that the label stays inside the chart; above it
        // (short labels): right of it to 0.8 of the plot's width, so that
        // the two sets' labels of one height part ways.
        let below = self.points.iter().map(|p| (p, 12.0, 0.6));
        let above = self.points_above.iter().map(|p| (p, -6.0, 0.8));
        for ((x, y, label, class), dy, right) in below.chain(above) {
            if label.is_empty() {
                continue;
            }
            let px = self.px(*x);
            let (anchor, dx) = if px > LEFT + right * pw {
                ("end", -6.0)
            } else {
                ("start", 6.0)
            };
            let _ = write!(
                s,
                r#"<text class="mlabel {class}" x="{:.1}" y="{:.1}" text-anchor="{anchor}">{}</text>"#,
                px + dx,
                self.py(*y) + dy,
                esc(label)
            );
        }
        if let Some(note) = &self.note {
            let _ = write!(
                s,
                r#"<text class="note" x="{:.1}" y="{:.1}">{}</text>"#,
                LEFT + 4.0,
                h - BOTTOM - 5.0,
                esc(note)
            );
        }
        s.push_str("</svg>");
        s
    }

    /// An SVG path of `points`, thinned to two points (the lowest and the
    /// highest, in order) per half unit of x; values far outside the plot
    /// are held just outside it (the clip path cuts them).
    fn path(&self, points: &[(f64, f64)]) -> String {
        let (w, h) = self.size;
        let mut d = String::new();
        let mut pen_down = false;
        let mut bucket: Option<Bucket> = None;
        let clamp = |y: f64| y.clamp(TOP - 20.0, h - BOTTOM + 20.0);
        let mut emit = |d: &mut String, pen: &mut bool, x: f64, y: f64| {
            let _ = write!(d, "{}{x:.1} {:.1}", if *pen { " L" } else { "M" }, clamp(y));
            *pen = true;
        };
        for &(x, y) in points {
            if !(x.is_finite() && y.is_finite()) {
                if let Some((_, a, b)) = bucket.take() {
                    flush(&mut d, &mut pen_down, a, b, &mut emit);
                }
                pen_down = false;
                continue;
            }
            let (px, py) = (self.px(x), self.py(y));
            if !(LEFT - 1.0..=w - RIGHT + 1.0).contains(&px) {
                continue;
            }
            let k = (px * 2.0).floor() as i64;
            match &mut bucket {
                Some((kb, lo, hi)) if *kb == k => {
                    if py < lo.1 {
                        *lo = (px, py);
                    }
                    if py > hi.1 {
                        *hi = (px, py);
                    }
                }
                _ => {
                    if let Some((_, a, b)) = bucket.take() {
                        flush(&mut d, &mut pen_down, a, b, &mut emit);
                    }
                    bucket = Some((k, (px, py), (px, py)));
                }
            }
        }
        if let Some((_, a, b)) = bucket.take() {
            flush(&mut d, &mut pen_down, a, b, &mut emit);
        }
        d
    }
}

/// One half unit of x of a thinned line: its index, and its lowest and
/// highest points (SVG units).
type Bucket = (i64, (f64, f64), (f64, f64));

fn flush(
    d: &mut String,
    pen: &mut bool,
    a: (f64, f64),
    b: (f64, f64),
    emit: &mut impl FnMut(&mut String, &mut bool, f64, f64),
) {
    let (first, second) = if a.0 <= b.0 { (a, b) } else { (b, a) };
    emit(d, pen, first.0, first.1);
    if second != first {
        emit(d, pen, second.0, second.1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_ticks() {
        assert_eq!(ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(ticks(0.0, 190.0, 6), vec![0.0, 50.0, 100.0, 150.0]);
        assert_eq!(ticks(-0.3, 0.25, 5), vec![-0.2, 0.0, 0.2]);
        assert_eq!(tick_text(-0.0, 0.1), "0.0");
        assert_eq!(tick_text(0.2, 0.1), "0.2");
    }

    #[test]
    fn lines_are_thinned_to_the_resolution() {
        let c = Chart {
            x: (0.0, 1.0),
            y: (-1.0, 1.0),
            ..Chart::default()
        };
        let pts: Vec<(f64, f64)> = (0..100_000)
            .map(|i| {
                let x = f64::from(i) / 100_000.0;
                (x, (x * 500.0).sin())
            })
            .collect();
        let d = c.path(&pts);
        let n = d.matches('L').count() + 1;
        // Two points per half unit over 448 units at most.
        assert!(n <= 2 * 2 * 449 && n > 800, "{n}");
    }
}
