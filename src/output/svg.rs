//! Small helpers shared by the SVG writers: number formatting, XML escaping, "nice" axis ticks,
//! a string builder for SVG elements and a plot-axes mapping with frame, grid and labels.
//!
//! Everything is plain text; no plotting crate is used.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// Font stack used by every figure.
pub const FONT: &str = "Helvetica, Arial, sans-serif";

/// Escape the five XML special characters of a text or attribute value.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

/// A coordinate rounded to 0.01 (trailing zeros dropped, no `-0`): keeps big files small.
pub fn coord(v: f64) -> String {
    fixed(v, 2)
}

/// `v` with at most `decimals` decimals, trailing zeros and a negative zero dropped.
/// Non-finite values are written as `0` (an SVG reader would reject `NaN`).
pub fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "0".into();
    }
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

/// `v` with `digits` significant digits (plain decimal notation), e.g. `sig(12.345, 3) = "12.3"`.
pub fn sig(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    let scale = 10f64.powi(mag - digits as i32 + 1);
    let rounded = if decimals == 0 {
        (v / scale).round() * scale
    } else {
        v
    };
    fixed(rounded, decimals)
}

/// The step of the 1–2–5 series that divides `span` into a number of intervals closest to
/// `target` (the larger step on a tie).
pub fn nice_step(span: f64, target: usize) -> f64 {
    let target = target.max(1) as f64;
    let raw = span.abs() / target;
    if raw <= 0.0 || !raw.is_finite() {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let mut best = (f64::INFINITY, 1.0);
    for m in [1.0, 2.0, 5.0, 10.0] {
        let step = m * mag;
        let miss = (span.abs() / step - target).abs();
        if miss <= best.0 {
            best = (miss, step);
        }
    }
    best.1
}

/// Axis range `[lo, hi]` widened to multiples of a nice step, with that step. An empty range
/// at 0 becomes `[0, 1]`, one at `v ≠ 0` becomes `[v − 1, v + 1]` before rounding.
pub fn nice_range(lo: f64, hi: f64, target: usize) -> (f64, f64, f64) {
    let (mut lo, mut hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if !lo.is_finite() || !hi.is_finite() || hi - lo <= 1e-300 {
        let c = if lo.is_finite() { lo } else { 0.0 };
        (lo, hi) = if c == 0.0 {
            (0.0, 1.0)
        } else {
            (c - 1.0, c + 1.0)
        };
    }
    let step = nice_step(hi - lo, target);
    let a = (lo / step + 1e-9).floor() * step;
    let b = (hi / step - 1e-9).ceil() * step;
    (a, b, step)
}

/// Tick values from `lo` to `hi` (both multiples of `step`).
pub fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let n = ((hi - lo) / step).round().max(0.0) as usize;
    (0..=n).map(|k| lo + k as f64 * step).collect()
}

/// Decimals needed to print multiples of `step` exactly.
pub fn decimals_for(step: f64) -> usize {
    if step <= 0.0 || !step.is_finite() {
        return 0;
    }
    let d = -(step.log10() + 1e-9).floor();
    if d > 0.0 {
        d as usize
    } else {
        0
    }
}

/// Text anchor of a label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

impl Anchor {
    fn name(self) -> &'static str {
        match self {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        }
    }
}

/// An SVG document under construction.
///
/// Writing into a `String` cannot fail, so the `fmt::Result`s of `write!` are discarded.
#[derive(Debug, Clone)]
pub struct Svg {
    buf: String,
}

impl Svg {
    /// A document of `width × height` pixels with the given user-space `view_box`
    /// (`[x, y, w, h]`) and a white background over the view box.
    pub fn new(width: f64, height: f64, view_box: [f64; 4]) -> Svg {
        let mut buf = String::with_capacity(1 << 16);
        buf.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            buf,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{}\" height=\"{}\" \
             viewBox=\"{} {} {} {}\" font-family=\"{FONT}\">",
            coord(width),
            coord(height),
            coord(view_box[0]),
            coord(view_box[1]),
            coord(view_box[2]),
            coord(view_box[3]),
        );
        let _ = writeln!(
            buf,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\"/>",
            coord(view_box[0]),
            coord(view_box[1]),
            coord(view_box[2]),
            coord(view_box[3]),
        );
        Svg { buf }
    }

    /// Append raw markup (must be well-formed).
    pub fn raw(&mut self, s: &str) {
        self.buf.push_str(s);
    }

    /// Open a group with the given attribute string (e.g. `id="cracks" stroke="red"`).
    pub fn open_group(&mut self, attrs: &str) {
        let _ = writeln!(self.buf, "<g {attrs}>");
    }

    /// Close the innermost group.
    pub fn close_group(&mut self) {
        self.buf.push_str("</g>\n");
    }

    /// A line segment; `attrs` may be empty (style inherited from the group).
    pub fn line(&mut self, a: [f64; 2], b: [f64; 2], attrs: &str) {
        let _ = write!(
            self.buf,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"",
            coord(a[0]),
            coord(a[1]),
            coord(b[0]),
            coord(b[1])
        );
        self.close_tag(attrs);
    }

    /// A circle; `attrs` may be empty.
    pub fn circle(&mut self, c: [f64; 2], r: f64, attrs: &str) {
        let _ = write!(
            self.buf,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"",
            coord(c[0]),
            coord(c[1]),
            coord(r)
        );
        self.close_tag(attrs);
    }

    /// An axis-aligned rectangle from its lower-left corner (in SVG coordinates: smallest x, y).
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, attrs: &str) {
        let _ = write!(
            self.buf,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"",
            coord(x),
            coord(y),
            coord(w),
            coord(h)
        );
        self.close_tag(attrs);
    }

    /// A closed polygon.
    pub fn polygon(&mut self, pts: &[[f64; 2]], attrs: &str) {
        self.buf.push_str("<polygon points=\"");
        self.push_points(pts);
        self.buf.push('"');
        self.close_tag(attrs);
    }

    /// An open polyline.
    pub fn polyline(&mut self, pts: &[[f64; 2]], attrs: &str) {
        self.buf.push_str("<polyline points=\"");
        self.push_points(pts);
        self.buf.push('"');
        self.close_tag(attrs);
    }

    /// A text label (escaped) at `p` with font size `size`; extra attributes in `attrs`.
    pub fn text(&mut self, p: [f64; 2], size: f64, anchor: Anchor, text: &str, attrs: &str) {
        let _ = writeln!(
            self.buf,
            "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{}\"{}{}>{}</text>",
            coord(p[0]),
            coord(p[1]),
            coord(size),
            anchor.name(),
            if attrs.is_empty() { "" } else { " " },
            attrs,
            escape(text)
        );
    }

    /// A `width` × `height` page with a bold title and a grey subtitle centred on top (the
    /// layout of every plot rcdem writes).
    pub fn titled(width: f64, height: f64, title: &str, subtitle: &str) -> Svg {
        let mut doc = Svg::new(width, height, [0.0, 0.0, width, height]);
        doc.text(
            [0.5 * width, 30.0],
            20.0,
            Anchor::Middle,
            title,
            "font-weight=\"bold\"",
        );
        doc.text(
            [0.5 * width, 54.0],
            13.0,
            Anchor::Middle,
            subtitle,
            "fill=\"#444\"",
        );
        doc
    }

    /// Close the document and return its text.
    pub fn finish(mut self) -> String {
        self.buf.push_str("</svg>\n");
        self.buf
    }

    fn push_points(&mut self, pts: &[[f64; 2]]) {
        for (k, p) in pts.iter().enumerate() {
            if k > 0 {
                self.buf.push(' ');
            }
            let _ = write!(self.buf, "{},{}", coord(p[0]), coord(p[1]));
        }
    }

    fn close_tag(&mut self, attrs: &str) {
        if !attrs.is_empty() {
            self.buf.push(' ');
            self.buf.push_str(attrs);
        }
        self.buf.push_str("/>\n");
    }
}

/// Write a finished document to `path`.
pub fn write_file(path: &Path, text: &str) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    f.write_all(text.as_bytes())?;
    f.flush()
}

/// A plot panel: a pixel rectangle and the data ranges mapped onto it (y up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    /// Left, top, width, height of the plotting area (pixels).
    pub frame: [f64; 4],
    /// Data range and tick step along x: `[lo, hi, step]`.
    pub x: [f64; 3],
    /// Data range and tick step along y: `[lo, hi, step]`.
    pub y: [f64; 3],
}

impl Axes {
    /// Axes over the data points `pts` (the origin is always included), with nice ranges.
    pub fn fit(frame: [f64; 4], pts: &[[f64; 2]]) -> Axes {
        let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for p in pts.iter().filter(|p| p[0].is_finite() && p[1].is_finite()) {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
        // a little head room above the peak for its label
        let (ya, yb, ys) = nice_range(y0, y1 + 0.06 * (y1 - y0), 6);
        let (xa, xb, xs) = nice_range(x0, x1, 6);
        Axes {
            frame,
            x: [xa, xb, xs],
            y: [ya, yb, ys],
        }
    }

    /// Pixel position of a data point.
    pub fn map(&self, p: [f64; 2]) -> [f64; 2] {
        let [l, t, w, h] = self.frame;
        let fx = (p[0] - self.x[0]) / (self.x[1] - self.x[0]);
        let fy = (p[1] - self.y[0]) / (self.y[1] - self.y[0]);
        [l + fx * w, t + h - fy * h]
    }

    /// Frame, light grid, ticks with labels, and the axis labels.
    pub fn draw(&self, svg: &mut Svg, x_label: &str, y_label: &str) {
        let dx = decimals_for(self.x[2]);
        self.draw_with(svg, x_label, y_label, &|v| fixed(v, dx));
    }

    /// As [`Axes::draw`], the x ticks labelled by `x_tick` (categories on integer ticks).
    pub fn draw_with(
        &self,
        svg: &mut Svg,
        x_label: &str,
        y_label: &str,
        x_tick: &dyn Fn(f64) -> String,
    ) {
        let [l, t, w, h] = self.frame;
        let fs = 13.0;
        svg.open_group("stroke=\"#e3e3e3\" stroke-width=\"1\"");
        let xt = ticks(self.x[0], self.x[1], self.x[2]);
        let yt = ticks(self.y[0], self.y[1], self.y[2]);
        for &v in &xt {
            let p = self.map([v, self.y[0]]);
            svg.line([p[0], t], [p[0], t + h], "");
        }
        for &v in &yt {
            let p = self.map([self.x[0], v]);
            svg.line([l, p[1]], [l + w, p[1]], "");
        }
        svg.close_group();
        // zero lines when the range crosses zero
        svg.open_group("stroke=\"#9a9a9a\" stroke-width=\"1\"");
        if self.x[0] < 0.0 && self.x[1] > 0.0 {
            let p = self.map([0.0, 0.0]);
            svg.line([p[0], t], [p[0], t + h], "");
        }
        if self.y[0] < 0.0 && self.y[1] > 0.0 {
            let p = self.map([0.0, 0.0]);
            svg.line([l, p[1]], [l + w, p[1]], "");
        }
        svg.close_group();
        svg.rect(
            l,
            t,
            w,
            h,
            "fill=\"none\" stroke=\"black\" stroke-width=\"1.2\"",
        );
        let dy = decimals_for(self.y[2]);
        svg.open_group("stroke=\"black\" stroke-width=\"1.2\"");
        for &v in &xt {
            let p = self.map([v, self.y[0]]);
            svg.line([p[0], t + h], [p[0], t + h + 5.0], "");
        }
        for &v in &yt {
            let p = self.map([self.x[0], v]);
            svg.line([l - 5.0, p[1]], [l, p[1]], "");
        }
        svg.close_group();
        for &v in &xt {
            let p = self.map([v, self.y[0]]);
            svg.text([p[0], t + h + 20.0], fs, Anchor::Middle, &x_tick(v), "");
        }
        for &v in &yt {
            let p = self.map([self.x[0], v]);
            svg.text([l - 9.0, p[1] + 4.5], fs, Anchor::End, &fixed(v, dy), "");
        }
        svg.text(
            [l + 0.5 * w, t + h + 44.0],
            15.0,
            Anchor::Middle,
            x_label,
            "",
        );
        let (yx, yy) = (l - 58.0, t + 0.5 * h);
        svg.text(
            [yx, yy],
            15.0,
            Anchor::Middle,
            y_label,
            &format!("transform=\"rotate(-90 {} {})\"", coord(yx), coord(yy)),
        );
    }
}
