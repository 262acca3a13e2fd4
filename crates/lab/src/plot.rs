//! The benchmark's frame-time plot: one row per method, every frame as a
//! dot, a box from the 25th to the 75th percentile, the median as a line and
//! whiskers at the 5th and 95th. Written as SVG, rasterised to PNG by resvg.

use super::stats::quantile;
use waterline::error::{Error, Result};

const WIDTH: f64 = 900.0;
const LEFT: f64 = 90.0;
const RIGHT: f64 = 30.0;
const ROW: f64 = 56.0;
const TOP: f64 = 50.0;

fn nice_step(range: f64) -> f64 {
    let raw = range / 6.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(10.0 * magnitude)
}

/// The benchmark's frame times: one row per method, `(name, frame times in ms)`.
pub fn frame_time_svg(title: &str, rows: &[(String, Vec<f64>)]) -> String {
    let all: Vec<f64> = rows.iter().flat_map(|(_, v)| v.iter().copied()).filter(|v| v.is_finite()).collect();
    let lo = all.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = all.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > lo { (lo, hi) } else { (0.0, 1.0) };
    let pad = (hi - lo) * 0.05;
    let (lo, hi) = ((lo - pad).max(0.0), hi + pad);
    let height = TOP + ROW * rows.len() as f64 + 50.0;
    let x = |ms: f64| LEFT + (ms - lo) / (hi - lo) * (WIDTH - LEFT - RIGHT);

    let mut s = svg_start([WIDTH, height], 13, [LEFT, 22.0], title);
    let step = nice_step(hi - lo);
    let mut tick = (lo / step).ceil() * step;
    let axis_y = TOP + ROW * rows.len() as f64 + 5.0;
    while tick <= hi {
        let tx = x(tick);
        s += &format!(
            r##"<line x1="{tx:.1}" y1="{TOP}" x2="{tx:.1}" y2="{axis_y}" stroke="#e4e4e4"/><text x="{tx:.1}" y="{:.1}" text-anchor="middle">{}</text>
"##,
            axis_y + 18.0,
            format_tick(tick, step)
        );
        tick += step;
    }
    s += &format!(
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">milliseconds</text>
"#,
        (LEFT + WIDTH - RIGHT) / 2.0,
        axis_y + 38.0
    );
    let colours = ["#777777", "#d95f02", "#1b9e77", "#7570b3", "#e7298a"];
    for (row, (name, values)) in rows.iter().enumerate() {
        let cy = TOP + ROW * row as f64 + ROW / 2.0;
        let colour = colours[row % colours.len()];
        let mut values = values.clone();
        s += &format!(
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{name}</text>
"#,
            LEFT - 10.0,
            cy + 4.0
        );
        for (i, v) in values.iter().enumerate() {
            // A deterministic jitter spreads the dots over the row.
            let jitter = ((i as f64 * 0.618_034).fract() - 0.5) * ROW * 0.55;
            s += &format!(
                r#"<circle cx="{:.1}" cy="{:.1}" r="1.8" fill="{colour}" fill-opacity="0.45"/>
"#,
                x(*v),
                cy + jitter
            );
        }
        values.sort_by(f64::total_cmp);
        let q = |p: f64| x(quantile(&values, p));
        let (h, top) = (ROW * 0.6, cy - ROW * 0.3);
        s += &format!(
            r#"<line x1="{:.1}" y1="{cy:.1}" x2="{:.1}" y2="{cy:.1}" stroke="black"/><rect x="{:.1}" y="{top:.1}" width="{:.1}" height="{h:.1}" fill="none" stroke="black"/><line x1="{:.1}" y1="{top:.1}" x2="{:.1}" y2="{:.1}" stroke="black" stroke-width="2.5"/>
"#,
            q(0.05),
            q(0.95),
            q(0.25),
            (q(0.75) - q(0.25)).max(0.5),
            q(0.5),
            q(0.5),
            top + h
        );
    }
    s += "</svg>\n";
    s
}

/// A line chart: one line (with its points) per series against a shared x
/// axis, a legend on the right. For quantities along a path.
pub fn line_chart_svg(title: &str, x_label: &str, y_label: &str, series: &[(String, Vec<(f64, f64)>)]) -> String {
    const HEIGHT: f64 = 380.0;
    const LEGEND: f64 = 150.0;
    let points: Vec<(f64, f64)> =
        series.iter().flat_map(|(_, p)| p.iter().copied()).filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
    let range = |values: Vec<f64>| {
        let lo = values.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() && hi > lo {
            (lo, hi)
        } else if lo.is_finite() {
            (lo - 0.5, lo + 0.5)
        } else {
            (0.0, 1.0)
        }
    };
    let (x_lo, x_hi) = range(points.iter().map(|p| p.0).collect());
    let (y_lo, y_hi) = range(points.iter().map(|p| p.1).collect());
    let pad = (y_hi - y_lo) * 0.08;
    let (y_lo, y_hi) = (y_lo - pad, y_hi + pad);
    let (left, right, top, bottom) = (LEFT, WIDTH - RIGHT - LEGEND, TOP, HEIGHT - 60.0);
    let px = |x: f64| left + (x - x_lo) / (x_hi - x_lo) * (right - left);
    let py = |y: f64| bottom - (y - y_lo) / (y_hi - y_lo) * (bottom - top);
    let mut s = svg_start([WIDTH, HEIGHT], 13, [LEFT, 22.0], title);
    let x_step = nice_step(x_hi - x_lo);
    let mut tick = (x_lo / x_step).ceil() * x_step;
    while tick <= x_hi + 1e-9 * x_step {
        let tx = px(tick);
        s += &format!(
            r##"<line x1="{tx:.1}" y1="{top}" x2="{tx:.1}" y2="{bottom}" stroke="#e4e4e4"/><text x="{tx:.1}" y="{:.1}" text-anchor="middle">{}</text>
"##,
            bottom + 18.0,
            format_tick(tick, x_step)
        );
        tick += x_step;
    }
    let y_step = nice_step(y_hi - y_lo);
    let mut tick = (y_lo / y_step).ceil() * y_step;
    while tick <= y_hi {
        let ty = py(tick);
        s += &format!(
            r##"<line x1="{left}" y1="{ty:.1}" x2="{right}" y2="{ty:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>
"##,
            left - 8.0,
            ty + 4.0,
            format_tick(tick, y_step)
        );
        tick += y_step;
    }
    s += &format!(
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text><text x="18" y="{:.1}" text-anchor="middle" transform="rotate(-90 18 {:.1})">{}</text>
"#,
        (left + right) / 2.0,
        bottom + 40.0,
        xml_escape(x_label),
        (top + bottom) / 2.0,
        (top + bottom) / 2.0,
        xml_escape(y_label)
    );
    let colours = ["#d95f02", "#1b9e77", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#777777"];
    for (i, (name, line)) in series.iter().enumerate() {
        let colour = colours[i % colours.len()];
        let finite: Vec<&(f64, f64)> = line.iter().filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
        let path: Vec<String> = finite.iter().map(|(x, y)| format!("{:.1},{:.1}", px(*x), py(*y))).collect();
        s += &format!(
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.6"/>
"#,
            path.join(" ")
        );
        for (x, y) in &finite {
            s += &format!(
                r#"<circle cx="{:.1}" cy="{:.1}" r="2.4" fill="{colour}"/>
"#,
                px(*x),
                py(*y)
            );
        }
        let ly = top + 10.0 + 20.0 * i as f64;
        s += &format!(
            r#"<line x1="{:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="3"/><text x="{:.1}" y="{:.1}">{}</text>
"#,
            right + 20.0,
            right + 42.0,
            right + 48.0,
            ly + 4.0,
            xml_escape(name)
        );
    }
    s += "</svg>\n";
    s
}

fn format_tick(v: f64, step: f64) -> String {
    // No "-0" where a tick falls on zero within rounding.
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    // As many decimals as the step needs (0.005: three).
    let decimals = if step >= 1.0 { 0 } else { (-step.log10()).ceil().max(1.0) as usize };
    format!("{v:.decimals$}")
}

/// An SVG's opening: its size, a white ground and its title at `at`.
fn svg_start(size: [f64; 2], font_size: u32, at: [f64; 2], title: &str) -> String {
    let ([w, h], [x, y], title) = (size, at, xml_escape(title));
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, sans-serif" font-size="{font_size}">
<rect width="100%" height="100%" fill="white"/>
<text x="{x}" y="{y}" font-size="15">{title}</text>
"#
    )
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Rasterises an SVG with resvg, using the system's fonts for its text.
pub fn svg_to_png(svg: &str) -> Result<image::RgbImage> {
    let mut options = resvg::usvg::Options::default();
    options.fontdb_mut().load_system_fonts();
    let tree =
        resvg::usvg::Tree::from_str(svg, &options).map_err(|e| Error::InvalidParameter(format!("plot SVG: {e}")))?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| Error::InvalidParameter("plot has no size".into()))?;
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let rgba = image::RgbaImage::from_raw(size.width(), size.height(), pixmap.take())
        .ok_or_else(|| Error::InvalidParameter("plot raster has the wrong size".into()))?;
    Ok(image::DynamicImage::ImageRgba8(rgba).to_rgb8())
}

/// Where a point's label goes: its text from `x0` to `x1`, on `baseline`;
/// `leader` when it sits far enough from its point to need a line to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Label {
    pub x0: f64,
    pub x1: f64,
    pub baseline: f64,
    pub leader: bool,
}

impl Label {
    /// The box the text covers (12 px type: 10 above the baseline, 3 below).
    fn bounds(&self) -> (f64, f64, f64, f64) {
        (self.x0, self.baseline - 10.0, self.x1, self.baseline + 3.0)
    }
}

/// Approximate advance of a character of 12 px DejaVu Sans.
const CHAR_WIDTH: f64 = 7.0;

fn overlap(a: (f64, f64, f64, f64), b: (f64, f64, f64, f64)) -> f64 {
    let w = (a.2.min(b.2) - a.0.max(b.0)).max(0.0);
    let h = (a.3.min(b.3) - a.1.max(b.1)).max(0.0);
    w * h
}

/// Labels for marks `(x, y, characters)`, kept clear of each other and of
/// the marks, inside `area` (x0, y0, x1, y1) where they can be: each mark
/// in turn takes the first place beside it (right, left, above, below, then
/// further out with a leader line) that overlaps nothing placed so far,
/// or, failing that, the place that overlaps least.
pub fn place_labels(marks: &[(f64, f64, usize)], area: (f64, f64, f64, f64)) -> Vec<Label> {
    const PLACES: [(f64, f64, bool, bool); 12] = [
        (7.0, 4.0, true, false),
        (-7.0, 4.0, false, false),
        (5.0, -8.0, true, false),
        (5.0, 17.0, true, false),
        (-5.0, -8.0, false, false),
        (-5.0, 17.0, false, false),
        (8.0, -20.0, true, true),
        (8.0, 29.0, true, true),
        (-8.0, -20.0, false, true),
        (-8.0, 29.0, false, true),
        (12.0, -33.0, true, true),
        (12.0, 42.0, true, true),
    ];
    let mut placed: Vec<Label> = Vec::new();
    let dots: Vec<(f64, f64, f64, f64)> = marks.iter().map(|m| (m.0 - 4.0, m.1 - 4.0, m.0 + 4.0, m.1 + 4.0)).collect();
    for (i, &(x, y, chars)) in marks.iter().enumerate() {
        let width = CHAR_WIDTH * chars as f64;
        let candidate = |&(dx, dy, rightwards, leader): &(f64, f64, bool, bool)| {
            let x0 = if rightwards { x + dx } else { x + dx - width };
            Label { x0, x1: x0 + width, baseline: y + dy, leader }
        };
        let cost = |label: &Label| {
            // A little clear space around a label, so that two labels side
            // by side do not read as one word.
            let b = label.bounds();
            let b = (b.0 - 3.0, b.1 - 1.0, b.2 + 3.0, b.3 + 1.0);
            let outside =
                (area.0 - b.0).max(0.0) + (b.2 - area.2).max(0.0) + (area.1 - b.1).max(0.0) + (b.3 - area.3).max(0.0);
            let labels: f64 = placed.iter().map(|p| overlap(b, p.bounds())).sum();
            let others: f64 = dots.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, d)| overlap(b, *d)).sum();
            labels + others + 100.0 * outside
        };
        let mut best = candidate(&PLACES[0]);
        let mut best_cost = f64::INFINITY;
        for place in &PLACES {
            let label = candidate(place);
            let c = cost(&label);
            if c < best_cost {
                (best, best_cost) = (label, c);
            }
            if c == 0.0 {
                break;
            }
        }
        placed.push(best);
    }
    placed
}

/// The trade-off's Pareto plot: a cost (x) against an error (y; a log
/// scale where the errors span more than a decade), one labelled point per
/// method, the Pareto front joined by a line. `axes` are the x and y
/// labels; `points` are `(name, cost, error, fits ps_2_0)`.
pub fn pareto_svg(title: &str, axes: (&str, &str), points: &[(String, f64, f64, bool)]) -> String {
    let points: Vec<(&str, f64, f64, bool)> = points
        .iter()
        .filter(|(_, ms, error, _)| ms.is_finite() && error.is_finite())
        .map(|(n, ms, error, ps2)| (n.as_str(), *ms, error.max(1e-3), *ps2))
        .collect();
    if points.is_empty() {
        // No method has a figure on this axis (a region under its floor of
        // pixels): say so rather than draw an empty frame.
        let mut s = svg_start([WIDTH, 120.0], 12, [80.0, 24.0], title);
        s += &format!(
            r#"<text x="80" y="70">no method has a figure of {} here</text>
</svg>
"#,
            xml_escape(axes.1)
        );
        return s;
    }
    let (y_min, y_max) = points.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), p| (lo.min(p.2), hi.max(p.2)));
    let log = y_max > 10.0 * y_min;
    let scale = move |y: f64| if log { y.log10() } else { y };
    let (w, h) = (WIDTH, 520.0);
    let (left, right, top, bottom) = (80.0, 160.0, 50.0, 60.0);
    let xs: Vec<f64> = points.iter().map(|p| p.1).collect();
    let ys: Vec<f64> = points.iter().map(|p| scale(p.2)).collect();
    let fold = |v: &[f64], f: fn(f64, f64) -> f64, init: f64| v.iter().cloned().fold(init, f);
    let (x_lo, x_hi) = (fold(&xs, f64::min, f64::INFINITY), fold(&xs, f64::max, f64::NEG_INFINITY));
    let (y_lo, y_hi) = (fold(&ys, f64::min, f64::INFINITY), fold(&ys, f64::max, f64::NEG_INFINITY));
    let y_step = if log { 1.0 } else { nice_step(y_hi - y_lo) };
    let (y_lo, y_hi) = ((y_lo / y_step).floor() * y_step, (y_hi / y_step).ceil() * y_step);
    let (x_lo, x_hi) =
        if x_hi > x_lo { (x_lo - 0.05 * (x_hi - x_lo), x_hi + 0.05 * (x_hi - x_lo)) } else { (x_lo - 1.0, x_hi + 1.0) };
    let (y_lo, y_hi) = if y_hi > y_lo { (y_lo, y_hi) } else { (y_lo - 1.0, y_hi + 1.0) };
    let px = |x: f64| left + (x - x_lo) / (x_hi - x_lo) * (w - left - right);
    let py = |y: f64| top + (y_hi - scale(y)) / (y_hi - y_lo) * (h - top - bottom);
    let mut s = svg_start([w, h], 12, [left, 24.0], title);
    let step = nice_step(x_hi - x_lo);
    let mut tick = (x_lo / step).ceil() * step;
    while tick <= x_hi {
        s += &format!(
            r##"<line x1="{0:.1}" y1="{top}" x2="{0:.1}" y2="{1:.1}" stroke="#e4e4e4"/><text x="{0:.1}" y="{2:.1}" text-anchor="middle">{3}</text>
"##,
            px(tick),
            h - bottom,
            h - bottom + 18.0,
            format_tick(tick, step)
        );
        tick += step;
    }
    let mut decade = y_lo;
    while decade <= y_hi + 1e-9 {
        let value = if log { 10f64.powf(decade) } else { decade };
        let y = py(value);
        s += &format!(
            r##"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>
"##,
            w - right,
            left - 8.0,
            y + 4.0,
            if log { value.to_string() } else { format_tick(value, y_step) }
        );
        decade += y_step;
    }
    s += &format!(
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text><text x="18" y="{:.1}" transform="rotate(-90 18 {:.1})" text-anchor="middle">{}</text>
"#,
        (left + w - right) / 2.0,
        h - 18.0,
        axes.0,
        (top + h - bottom) / 2.0,
        (top + h - bottom) / 2.0,
        axes.1
    );
    // The Pareto front: no other method is both cheaper and more accurate.
    let mut front: Vec<&(&str, f64, f64, bool)> =
        points.iter().filter(|p| !points.iter().any(|q| q.1 <= p.1 && q.2 < p.2 || q.1 < p.1 && q.2 <= p.2)).collect();
    front.sort_by(|a, b| a.1.total_cmp(&b.1));
    let path: Vec<String> = front.iter().map(|p| format!("{:.1},{:.1}", px(p.1), py(p.2))).collect();
    if path.len() > 1 {
        s += &format!(
            r##"<polyline points="{}" fill="none" stroke="#1b9e77" stroke-width="1.5" stroke-dasharray="5 3"/>
"##,
            path.join(" ")
        );
    }
    let marks: Vec<(f64, f64, usize)> = points.iter().map(|p| (px(p.1), py(p.2), p.0.chars().count())).collect();
    let labels = place_labels(&marks, (left, top, w - 10.0, h - bottom));
    for ((name, x, y, sm2), label) in points.iter().zip(&labels) {
        let colour = if *sm2 { "#d95f02" } else { "#7570b3" };
        let (cx, cy) = (px(*x), py(*y));
        if label.leader {
            let (lx, ly) = (label.x0.max(cx.min(label.x1)), label.baseline - 4.0);
            s += &format!(
                r##"<line x1="{cx:.1}" y1="{cy:.1}" x2="{lx:.1}" y2="{ly:.1}" stroke="#999999" stroke-width="0.8"/>
"##
            );
        }
        s += &format!(
            r#"<circle cx="{cx:.1}" cy="{cy:.1}" r="4" fill="{colour}"/><text x="{:.1}" y="{:.1}">{name}</text>
"#,
            label.x0, label.baseline
        );
    }
    s += &format!(
        r##"<circle cx="{0:.1}" cy="{1:.1}" r="4" fill="#d95f02"/><text x="{2:.1}" y="{3:.1}">ps_2_0</text><circle cx="{0:.1}" cy="{4:.1}" r="4" fill="#7570b3"/><text x="{2:.1}" y="{5:.1}">needs SM3</text>
"##,
        w - right + 20.0,
        top + 10.0,
        w - right + 30.0,
        top + 14.0,
        top + 30.0,
        top + 34.0
    );
    s += "</svg>\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_of_a_tight_cluster_do_not_overlap() {
        // Harbor's cluster: DBS, DBP and the four iterations within a few
        // pixels of each other, and a far point.
        let marks = [
            (140.0, 270.0, 3),
            (152.0, 271.0, 3),
            (188.0, 276.0, 9),
            (203.0, 269.0, 9),
            (206.0, 270.0, 9),
            (229.0, 268.0, 9),
            (600.0, 400.0, 5),
        ];
        let labels = place_labels(&marks, (80.0, 50.0, 890.0, 460.0));
        for (i, a) in labels.iter().enumerate() {
            for (j, b) in labels.iter().enumerate().skip(i + 1) {
                assert_eq!(overlap(a.bounds(), b.bounds()), 0.0, "labels {i} {a:?} and {j} {b:?} overlap");
            }
            for (j, m) in marks.iter().enumerate() {
                let dot = (m.0 - 4.0, m.1 - 4.0, m.0 + 4.0, m.1 + 4.0);
                assert!(i == j || overlap(a.bounds(), dot) == 0.0, "label {i} covers point {j}");
            }
        }
        // A lone point keeps the plain place, right of it.
        assert_eq!(labels[6], Label { x0: 607.0, x1: 642.0, baseline: 404.0, leader: false });
    }
}
