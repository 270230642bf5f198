//! A small line-plot renderer for PNG charts (tiny-skia for the shapes, font8x8 for the text).
//!
//! [`render_rgb`] draws a [`Plot`] on a white background: a framed plot area with grid
//! lines, tick marks and numeric tick labels (decades like `1e-3` on log axes, 4–6 round
//! numbers on linear axes), the axis labels (the y label rotated), a title, each series as an
//! anti-aliased polyline with point markers in a colour-blind-friendly palette, and a legend.
//! Points that cannot be shown (non-finite, or not positive on a log axis) are skipped; empty
//! or single-point data still renders on a padded range. Nothing here panics on any input.

use font8x8::UnicodeFonts;
use tiny_skia::{
    Color, FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform,
};

/// One curve: a name for the legend and its (x, y) points.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

/// A chart: title, axis labels, log scales, the curves.
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub y_log: bool,
    pub series: Vec<Series>,
}

/// The largest width or height [`render_rgb`] accepts.
const MAX_SIDE: u32 = 8192;

/// Okabe–Ito colours (yellow swapped for Tol's wine, which reads on white), as `0xRRGGBB`.
const PALETTE: [u32; 8] = [
    0x0072B2, // blue
    0xD55E00, // vermillion
    0x009E73, // bluish green
    0xCC79A7, // reddish purple
    0xE69F00, // orange
    0x56B4E9, // sky blue
    0x000000, // black
    0x882255, // wine
];

/// The colour of series `i` as `0xRRGGBB`.
fn series_rgb(i: usize) -> u32 {
    PALETTE[i % PALETTE.len()]
}

fn colour(rgb: u32) -> Color {
    Color::from_rgba8((rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8, 255)
}

/// Values beyond this magnitude on a linear axis are skipped, so spans stay finite.
const LINEAR_LIMIT: f64 = 1e300;

/// One axis after ranging: the range in axis space (log10 of the value on a log axis) and
/// the major ticks as (axis-space position, label).
#[derive(Clone, Debug)]
struct Axis {
    log: bool,
    lo: f64,
    hi: f64,
    ticks: Vec<(f64, String)>,
    /// Minor tick positions (axis space), unlabelled; the 2..9 multiples on log axes.
    minor: Vec<f64>,
}

impl Axis {
    /// `v` in axis space, or `None` when it cannot be shown on this axis.
    fn to_axis(log: bool, v: f64) -> Option<f64> {
        if !v.is_finite() {
            None
        } else if log {
            (v > 0.0).then(|| v.log10()).filter(|t| t.is_finite())
        } else {
            (v.abs() <= LINEAR_LIMIT).then_some(v)
        }
    }

    /// The axis covering axis-space values `ts` (any may be absent: empty data is padded).
    fn new(log: bool, ts: impl Iterator<Item = f64>) -> Axis {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for t in ts {
            lo = lo.min(t);
            hi = hi.max(t);
        }
        if lo > hi {
            // No data: one decade, or the unit interval.
            (lo, hi) = (0.0, 1.0);
        } else if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
            let pad = if log {
                0.5
            } else if lo == 0.0 {
                1.0
            } else {
                0.1 * lo.abs()
            };
            (lo, hi) = (lo - pad, hi + pad);
        }
        if log {
            let (lo, hi, ticks, minor) = log_ticks(lo, hi);
            Axis {
                log,
                lo,
                hi,
                ticks,
                minor,
            }
        } else {
            let (lo, hi, ticks) = linear_ticks(lo, hi);
            Axis {
                log,
                lo,
                hi,
                ticks,
                minor: Vec::new(),
            }
        }
    }

    /// Fraction `[0, 1]` along the axis of axis-space value `t`.
    fn frac(&self, t: f64) -> f64 {
        let span = self.hi - self.lo;
        if span > 0.0 && span.is_finite() {
            (t - self.lo) / span
        } else {
            0.5
        }
    }
}

/// Decade ticks covering log10-range `[lo, hi]`: the range snapped out to whole decades (in
/// steps of several decades when the range is huge), the labelled ticks and the minor ticks.
fn log_ticks(lo: f64, hi: f64) -> (f64, f64, Vec<(f64, String)>, Vec<f64>) {
    let lo = lo.floor().clamp(-400.0, 400.0);
    let hi = hi.ceil().clamp(-400.0, 400.0).max(lo + 1.0);
    let decades = (hi - lo) as i64;
    let step = (decades + 9) / 10; // at most ~10 labelled decades
    let (first, last) = (lo as i64, hi as i64);
    let first = first.div_euclid(step) * step;
    let last = (last + step - 1).div_euclid(step) * step;
    let ticks = (first..=last)
        .step_by(step as usize)
        .map(|e| (e as f64, decade_label(e)))
        .collect();
    let minor = if step == 1 && decades <= 8 {
        (first..last)
            .flat_map(|e| (2..10).map(move |m| e as f64 + f64::from(m).log10()))
            .collect()
    } else {
        Vec::new()
    };
    (first as f64, last as f64, ticks, minor)
}

/// `10^e` written compactly: `0.01`, `0.1`, `1`, `10`, `100`, `1000`, otherwise `1e-3`.
fn decade_label(e: i64) -> String {
    match e {
        -2 => "0.01".into(),
        -1 => "0.1".into(),
        0..=3 => 10u32.pow(e as u32).to_string(),
        _ => format!("1e{e}"),
    }
}

/// 4–6 round ticks covering `[lo, hi]`: the range snapped out to the ticks, and the ticks.
fn linear_ticks(lo: f64, hi: f64) -> (f64, f64, Vec<(f64, String)>) {
    let span = hi - lo;
    let mut best: Option<(f64, i64, i64)> = None; // (step, first index, last index)
    let mut best_score = f64::INFINITY;
    if span > 0.0 && span.is_finite() {
        let e0 = span.log10().floor() as i32;
        for e in (e0 - 2)..=(e0 + 1) {
            for m in [1.0, 2.0, 2.5, 5.0] {
                let step = m * 10f64.powi(e);
                if !(step > 0.0 && step.is_finite()) {
                    continue;
                }
                let (a, b) = ((lo / step).floor(), (hi / step).ceil());
                let n = b - a + 1.0;
                if !(4.0..=6.0).contains(&n) {
                    continue;
                }
                // Prefer 5 ticks, then the tightest fit, then 1/2/5 over 2.5.
                let waste = (b - a) * step / span - 1.0;
                let score = (n - 5.0).abs() + waste + if m == 2.5 { 1.5 } else { 0.0 };
                if score < best_score {
                    best_score = score;
                    best = Some((step, a as i64, b as i64));
                }
            }
        }
    }
    let Some((step, a, b)) = best else {
        // Cannot happen for a finite positive span; draw the ends alone.
        return (
            lo,
            hi,
            vec![(lo, fmt_num(lo, span)), (hi, fmt_num(hi, span))],
        );
    };
    let ticks = (a..=b)
        .map(|i| {
            let v = i as f64 * step;
            (v, fmt_num(v, step))
        })
        .collect();
    (a as f64 * step, b as f64 * step, ticks)
}

/// `v` with as many decimals as tick spacing `step` needs; exponent form for huge or tiny.
fn fmt_num(v: f64, step: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            "?".into()
        };
    }
    let mag = v.abs();
    if mag >= 1e6 || step < 1e-4 {
        // Mantissa with enough digits to tell neighbouring ticks apart.
        let e = mag.log10().floor();
        let digits = (e - step.log10().floor()).clamp(0.0, 6.0) as usize;
        let s = format!("{:.*e}", digits, v);
        return tidy_exp(&s);
    }
    let mut decimals = (-step.log10().floor()).max(0.0) as usize;
    // 2.5-style steps need one more digit.
    let scaled = step / 10f64.powi(step.log10().floor() as i32);
    if (scaled - 2.5).abs() < 1e-9 {
        decimals += 1;
    }
    let s = format!("{:.*}", decimals.min(8), v);
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

/// `1.50e3` → `1.5e3`, `2.00e-5` → `2e-5`.
fn tidy_exp(s: &str) -> String {
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{e}")
        }
        _ => s.to_string(),
    }
}

/// Everything placed: the plot area in pixels, both axes, text scale, legend box.
struct Layout {
    /// Plot area left, top, right, bottom in pixels.
    left: f32,
    top: f32,
    right: f32,
    bottom: f32,
    x: Axis,
    y: Axis,
    /// Text scale: each glyph pixel is `scale × scale`.
    scale: f32,
    /// Legend top-left corner and size, if there is anything to list.
    legend: Option<(f32, f32, f32, f32)>,
}

/// Characters of a legend entry shown before it is cut short.
const LEGEND_CHARS: usize = 28;

impl Layout {
    fn new(plot: &Plot, width: u32, height: u32) -> Layout {
        let (w, h) = (width as f32, height as f32);
        let s: f32 = if width.min(height) >= 480 { 2.0 } else { 1.0 };
        let ch = 8.0 * s; // glyph cell
        let pad = 6.0 * s;
        let tick = 4.0 * s;

        let xs = plot
            .series
            .iter()
            .flat_map(|se| se.points.iter())
            .filter_map(|&(x, y)| {
                Some((Axis::to_axis(plot.x_log, x)?, Axis::to_axis(plot.y_log, y)?))
            });
        let x = Axis::new(plot.x_log, xs.clone().map(|p| p.0));
        let y = Axis::new(plot.y_log, xs.map(|p| p.1));

        let ytick_chars = y
            .ticks
            .iter()
            .map(|t| t.1.chars().count())
            .max()
            .unwrap_or(1);
        let has_ylabel = !plot.y_label.trim().is_empty();
        let has_xlabel = !plot.x_label.trim().is_empty();
        let has_title = !plot.title.trim().is_empty();

        let mut left = pad + ytick_chars as f32 * ch + tick + pad * 0.5;
        if has_ylabel {
            left += ch + pad;
        }
        let mut top = pad + ch * 0.5;
        if has_title {
            top += ch * title_scale(&plot.title, s, w) / s + pad;
        }
        let mut bottom = h - (pad + tick + ch + pad * 0.5);
        if has_xlabel {
            bottom -= ch + pad;
        }
        // Room for half of the last x tick label.
        let last_x = x.ticks.last().map_or(1, |t| t.1.chars().count()) as f32;
        let mut right = w - pad - (last_x * ch / 2.0).max(ch);

        // Legend: to the right of the plot area when it fits in 30% of the width, else inside
        // the plot area at the top right.
        let names: Vec<usize> = plot
            .series
            .iter()
            .map(|se| se.name.chars().count().min(LEGEND_CHARS))
            .collect();
        let mut inside = None;
        let legend = if names.is_empty() {
            None
        } else {
            let swatch = 3.0 * ch;
            let lw = pad + swatch + pad + *names.iter().max().unwrap_or(&1) as f32 * ch + pad;
            let row = ch + pad;
            let lh = pad + names.len() as f32 * row;
            if lw <= 0.3 * w {
                right = w - pad - lw - pad;
                Some((w - pad - lw, top, lw, lh))
            } else {
                inside = Some((lw, lh));
                None
            }
        };
        // Keep a usable area even on tiny images.
        if right - left < 10.0 {
            left = (w * 0.1).min(left);
            right = (w - 1.0).max(left + 1.0);
        }
        if bottom - top < 10.0 {
            top = (h * 0.1).min(top);
            bottom = (h - 1.0).max(top + 1.0);
        }
        let mut l = Layout {
            left,
            top,
            right,
            bottom,
            x,
            y,
            scale: s,
            legend,
        };
        if let Some((lw, lh)) = inside {
            l.legend = Some(l.emptiest_corner(plot, lw, lh, pad));
        }
        l
    }

    /// The corner of the plot area for an inside legend of `lw × lh` that hides the least
    /// data: each candidate counts the points and segment samples it would cover.
    fn emptiest_corner(&self, plot: &Plot, lw: f32, lh: f32, pad: f32) -> (f32, f32, f32, f32) {
        let (xl, xr) = (self.left + pad, self.right - pad - lw);
        let (yt, yb) = (self.top + pad, self.bottom - pad - lh);
        let corners = [(xr, yt), (xl, yt), (xr, yb), (xl, yb)];
        let mut hits = [0usize; 4];
        for se in &plot.series {
            let pts: Vec<(f32, f32)> = se
                .points
                .iter()
                .filter_map(|&(x, y)| self.map(x, y))
                .collect();
            let mut samples = pts.clone();
            for pair in pts.windows(2).take(10_000) {
                let (a, b) = (pair[0], pair[1]);
                for k in 1..16 {
                    let f = k as f32 / 16.0;
                    samples.push((a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f));
                }
            }
            for (c, &(cx, cy)) in corners.iter().enumerate() {
                hits[c] += samples
                    .iter()
                    .filter(|p| p.0 >= cx && p.0 <= cx + lw && p.1 >= cy && p.1 <= cy + lh)
                    .count();
            }
        }
        let best = (0..4).min_by_key(|&c| hits[c]).unwrap_or(0);
        let (cx, cy) = corners[best];
        (cx, cy, lw, lh)
    }

    /// Pixel x of axis-space value `t`.
    fn px(&self, t: f64) -> f32 {
        self.left + (self.x.frac(t) as f32) * (self.right - self.left)
    }

    /// Pixel y of axis-space value `t`.
    fn py(&self, t: f64) -> f32 {
        self.bottom - (self.y.frac(t) as f32) * (self.bottom - self.top)
    }

    /// The pixel position of data point `(x, y)`, or `None` when it is skipped.
    fn map(&self, x: f64, y: f64) -> Option<(f32, f32)> {
        let tx = Axis::to_axis(self.x.log, x)?;
        let ty = Axis::to_axis(self.y.log, y)?;
        Some((self.px(tx), self.py(ty)))
    }
}

/// The title's text scale: one step larger than the rest when there is room, smaller when
/// a long title would not fit the width otherwise.
fn title_scale(title: &str, s: f32, w: f32) -> f32 {
    let fits = |scale: f32| text_width(title, scale) <= w - 16.0;
    if w >= 360.0 && fits(s + 1.0) {
        s + 1.0
    } else if fits(s) || s <= 1.0 {
        s
    } else {
        1.0
    }
}

/// Render `plot` as a `width` x `height` RGB image (row-major, 3 bytes per pixel).
pub fn render_rgb(plot: &Plot, width: u32, height: u32) -> Result<Vec<u8>, String> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "plot size {width}x{height} out of range (1..={MAX_SIDE} per side)"
        ));
    }
    let mut pm = Pixmap::new(width, height)
        .ok_or_else(|| format!("cannot allocate a {width}x{height} plot"))?;
    pm.fill(Color::WHITE);
    let l = Layout::new(plot, width, height);
    draw(&mut pm, plot, &l);
    // Every pixel is opaque (white background), so premultiplied RGBA is plain RGBA.
    Ok(pm
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect())
}

/// Render `plot` and write it as a PNG to `path` atomically.
pub fn render_png(
    plot: &Plot,
    width: u32,
    height: u32,
    path: &std::path::Path,
) -> Result<(), String> {
    let rgb = render_rgb(plot, width, height)?;
    let pixels = rgb
        .chunks_exact(3)
        .map(|p| (u32::from(p[0]) << 16) | (u32::from(p[1]) << 8) | u32::from(p[2]))
        .collect();
    let frame = sdf_app::Frame {
        width,
        height,
        pixels,
    };
    sdf_app::output::write_png_atomic(path, &frame)
}

const INK: u32 = 0x202020;
const GRID: u32 = 0xE4E4E4;
const GRID_MINOR: u32 = 0xF2F2F2;

fn paint(rgb: u32, anti_alias: bool) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(colour(rgb));
    p.anti_alias = anti_alias;
    p
}

fn fill_rect(pm: &mut Pixmap, x: f32, y: f32, w: f32, h: f32, rgb: u32) {
    if let Some(r) = Rect::from_xywh(x, y, w, h) {
        pm.fill_rect(r, &paint(rgb, false), Transform::identity(), None);
    }
}

/// A crisp 1-device-pixel (times `width`) axis-aligned line from `(x0, y0)` to `(x1, y1)`.
fn hline(pm: &mut Pixmap, x0: f32, x1: f32, y: f32, width: f32, rgb: u32) {
    let y = y.round() - (width / 2.0).floor();
    fill_rect(
        pm,
        x0.min(x1).round(),
        y,
        (x1 - x0).abs().round().max(1.0),
        width,
        rgb,
    );
}

fn vline(pm: &mut Pixmap, x: f32, y0: f32, y1: f32, width: f32, rgb: u32) {
    let x = x.round() - (width / 2.0).floor();
    fill_rect(
        pm,
        x,
        y0.min(y1).round(),
        width,
        (y1 - y0).abs().round().max(1.0),
        rgb,
    );
}

fn draw(pm: &mut Pixmap, plot: &Plot, l: &Layout) {
    let s = l.scale;
    let ch = 8.0 * s;
    let pad = 6.0 * s;
    let tick = 4.0 * s;
    let (w, h) = (pm.width() as f32, pm.height() as f32);

    // Grid.
    for &t in &l.x.minor {
        vline(pm, l.px(t), l.top, l.bottom, 1.0, GRID_MINOR);
    }
    for &t in &l.y.minor {
        hline(pm, l.left, l.right, l.py(t), 1.0, GRID_MINOR);
    }
    for (t, _) in &l.x.ticks {
        vline(pm, l.px(*t), l.top, l.bottom, 1.0, GRID);
    }
    for (t, _) in &l.y.ticks {
        hline(pm, l.left, l.right, l.py(*t), 1.0, GRID);
    }

    // Tick marks (outward) and labels, thinned when they would overlap.
    for &t in &l.x.minor {
        vline(pm, l.px(t), l.bottom, l.bottom + tick * 0.5, 1.0, INK);
    }
    for &t in &l.y.minor {
        hline(pm, l.left - tick * 0.5, l.left, l.py(t), 1.0, INK);
    }
    let xw =
        l.x.ticks
            .iter()
            .map(|t| t.1.chars().count())
            .max()
            .unwrap_or(1) as f32
            * ch;
    let xgap = if l.x.ticks.len() > 1 {
        (l.right - l.left) / (l.x.ticks.len() - 1) as f32
    } else {
        f32::INFINITY
    };
    let xevery = ((xw + ch) / xgap).ceil().max(1.0) as usize;
    for (i, (t, label)) in l.x.ticks.iter().enumerate() {
        let x = l.px(*t);
        vline(pm, x, l.bottom, l.bottom + tick, s, INK);
        if i % xevery == 0 {
            let tw = text_width(label, s);
            draw_text(pm, x - tw / 2.0, l.bottom + tick + pad * 0.5, s, label, INK);
        }
    }
    let ygap = if l.y.ticks.len() > 1 {
        (l.bottom - l.top) / (l.y.ticks.len() - 1) as f32
    } else {
        f32::INFINITY
    };
    let yevery = ((ch * 1.5) / ygap).ceil().max(1.0) as usize;
    for (i, (t, label)) in l.y.ticks.iter().enumerate() {
        let y = l.py(*t);
        hline(pm, l.left - tick, l.left, y, s, INK);
        if i % yevery == 0 {
            let tw = text_width(label, s);
            draw_text(
                pm,
                l.left - tick - pad * 0.5 - tw,
                y - ch / 2.0,
                s,
                label,
                INK,
            );
        }
    }

    // Frame.
    hline(pm, l.left, l.right, l.top, s, INK);
    hline(pm, l.left, l.right, l.bottom, s, INK);
    vline(pm, l.left, l.top, l.bottom, s, INK);
    vline(pm, l.right, l.top, l.bottom, s, INK);

    // Title, centred on the image; axis labels centred on the plot area.
    if !plot.title.trim().is_empty() {
        let ts = title_scale(&plot.title, s, w);
        let tw = text_width(&plot.title, ts);
        draw_text(pm, ((w - tw) / 2.0).max(pad), pad, ts, &plot.title, INK);
    }
    if !plot.x_label.trim().is_empty() {
        let tw = text_width(&plot.x_label, s);
        let cx = (l.left + l.right) / 2.0;
        let y = (h - pad - ch).max(l.bottom + tick + ch + pad);
        draw_text(pm, (cx - tw / 2.0).max(pad), y, s, &plot.x_label, INK);
    }
    if !plot.y_label.trim().is_empty() {
        let tw = text_width(&plot.y_label, s);
        let cy = (l.top + l.bottom) / 2.0;
        // Rotated text reads bottom to top; `y` is where the first character starts.
        let y = (cy + tw / 2.0).min(h - pad);
        draw_text_up(pm, pad, y, s, &plot.y_label, INK);
    }

    // Series: polylines, then markers on top.
    let stroke = Stroke {
        width: 2.0 * s.sqrt(),
        line_cap: LineCap::Round,
        line_join: LineJoin::Round,
        ..Stroke::default()
    };
    for (i, se) in plot.series.iter().enumerate() {
        let pts: Vec<(f32, f32)> = se.points.iter().filter_map(|&(x, y)| l.map(x, y)).collect();
        let rgb = series_rgb(i);
        if pts.len() >= 2 {
            let mut pb = PathBuilder::new();
            pb.move_to(pts[0].0, pts[0].1);
            for &(x, y) in &pts[1..] {
                pb.line_to(x, y);
            }
            if let Some(path) = pb.finish() {
                pm.stroke_path(
                    &path,
                    &paint(rgb, true),
                    &stroke,
                    Transform::identity(),
                    None,
                );
            }
        }
        for &(x, y) in &pts {
            marker(pm, i, x, y, 3.0 * s.sqrt(), rgb);
        }
    }

    // Legend.
    if let Some((lx, ly, lw, lh)) = l.legend {
        fill_rect(pm, lx, ly, lw, lh, 0xFFFFFF);
        hline(pm, lx, lx + lw, ly, 1.0, 0x909090);
        hline(pm, lx, lx + lw, ly + lh, 1.0, 0x909090);
        vline(pm, lx, ly, ly + lh, 1.0, 0x909090);
        vline(pm, lx + lw, ly, ly + lh, 1.0, 0x909090);
        let swatch = 3.0 * ch;
        for (i, se) in plot.series.iter().enumerate() {
            let rgb = series_rgb(i);
            let y = ly + pad + i as f32 * (ch + pad);
            let cy = y + ch / 2.0;
            let (x0, x1) = (lx + pad, lx + pad + swatch);
            let mut pb = PathBuilder::new();
            pb.move_to(x0, cy);
            pb.line_to(x1, cy);
            if let Some(path) = pb.finish() {
                pm.stroke_path(
                    &path,
                    &paint(rgb, true),
                    &stroke,
                    Transform::identity(),
                    None,
                );
            }
            marker(pm, i, (x0 + x1) / 2.0, cy, 3.0 * s.sqrt(), rgb);
            let name: String = if se.name.chars().count() > LEGEND_CHARS {
                se.name
                    .chars()
                    .take(LEGEND_CHARS - 1)
                    .chain(['~'])
                    .collect()
            } else {
                se.name.clone()
            };
            draw_text(pm, x1 + pad, y, s, &name, INK);
        }
    }
}

/// A point marker of radius `r` at `(x, y)`: circle, square, triangle or diamond by series.
fn marker(pm: &mut Pixmap, series: usize, x: f32, y: f32, r: f32, rgb: u32) {
    let mut pb = PathBuilder::new();
    match series % 4 {
        0 => pb.push_circle(x, y, r),
        1 => {
            if let Some(rect) = Rect::from_xywh(x - r * 0.85, y - r * 0.85, r * 1.7, r * 1.7) {
                pb.push_rect(rect);
            }
        }
        2 => {
            pb.move_to(x, y - r * 1.15);
            pb.line_to(x + r, y + r * 0.75);
            pb.line_to(x - r, y + r * 0.75);
            pb.close();
        }
        _ => {
            pb.move_to(x, y - r * 1.2);
            pb.line_to(x + r * 1.2, y);
            pb.line_to(x, y + r * 1.2);
            pb.line_to(x - r * 1.2, y);
            pb.close();
        }
    }
    if let Some(path) = pb.finish() {
        pm.fill_path(
            &path,
            &paint(rgb, true),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    }
}

/// The glyph of `c`, from the basic, Latin-1, Greek or box-drawing sets.
fn glyph(c: char) -> Option<[u8; 8]> {
    font8x8::BASIC_FONTS
        .get(c)
        .or_else(|| font8x8::LATIN_FONTS.get(c))
        .or_else(|| font8x8::GREEK_FONTS.get(c))
        .or_else(|| font8x8::BOX_FONTS.get(c))
}

/// Pixel width of `text` at `scale`.
fn text_width(text: &str, scale: f32) -> f32 {
    text.chars().count() as f32 * 8.0 * scale
}

/// Draw `text` with the font8x8 glyphs, each glyph pixel a `scale × scale` filled rect, the
/// top-left corner at `(x, y)`. Characters without a glyph are left blank.
fn draw_text(pm: &mut Pixmap, x: f32, y: f32, scale: f32, text: &str, rgb: u32) {
    draw_glyphs(pm, text, rgb, |i, col0, col1, row| {
        let gx = x + i as f32 * 8.0 * scale;
        Rect::from_xywh(
            gx + col0 as f32 * scale,
            y + row as f32 * scale,
            (col1 - col0) as f32 * scale,
            scale,
        )
    });
}

/// Draw `text` rotated a quarter turn anticlockwise (reading bottom to top), the glyphs'
/// tops facing left, starting at `x` with the first character's baseline end at `y`.
fn draw_text_up(pm: &mut Pixmap, x: f32, y: f32, scale: f32, text: &str, rgb: u32) {
    draw_glyphs(pm, text, rgb, |i, col0, col1, row| {
        // Glyph column c goes up from y: screen y = y - (i*8 + c + 1) * scale.
        let gy = y - i as f32 * 8.0 * scale;
        Rect::from_xywh(
            x + row as f32 * scale,
            gy - col1 as f32 * scale,
            scale,
            (col1 - col0) as f32 * scale,
        )
    });
}

/// Fill, in one path, the rect `place(char index, first col, end col, row)` returns for each
/// run of set bits in each glyph row of `text`.
fn draw_glyphs(
    pm: &mut Pixmap,
    text: &str,
    rgb: u32,
    place: impl Fn(usize, u32, u32, usize) -> Option<Rect>,
) {
    let mut pb = PathBuilder::new();
    for (i, c) in text.chars().enumerate() {
        let Some(g) = glyph(c) else {
            continue;
        };
        for (row, bits) in g.iter().enumerate() {
            // Merge runs of set bits (bit 0 is the leftmost pixel) into one rect.
            let mut col = 0;
            while col < 8 {
                if bits & (1 << col) == 0 {
                    col += 1;
                    continue;
                }
                let run0 = col;
                while col < 8 && bits & (1 << col) != 0 {
                    col += 1;
                }
                if let Some(r) = place(i, run0, col, row) {
                    pb.push_rect(r);
                }
            }
        }
    }
    if let Some(path) = pb.finish() {
        pm.fill_path(
            &path,
            &paint(rgb, false),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pixel(rgb: &[u8], width: u32, x: u32, y: u32) -> u32 {
        let i = (y as usize * width as usize + x as usize) * 3;
        (u32::from(rgb[i]) << 16) | (u32::from(rgb[i + 1]) << 8) | u32::from(rgb[i + 2])
    }

    /// How many pixels within `r` of `(cx, cy)` are exactly `want`.
    fn count_near(rgb: &[u8], w: u32, h: u32, cx: f32, cy: f32, r: i32, want: u32) -> usize {
        let mut n = 0;
        for dy in -r..=r {
            for dx in -r..=r {
                let (x, y) = (cx.round() as i32 + dx, cy.round() as i32 + dy);
                if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                    n += usize::from(pixel(rgb, w, x as u32, y as u32) == want);
                }
            }
        }
        n
    }

    fn count(rgb: &[u8], w: u32, want: u32) -> usize {
        (0..rgb.len() / 3)
            .filter(|i| pixel(rgb, w, (*i as u32) % w, (*i as u32) / w) == want)
            .count()
    }

    fn sample(x_log: bool, y_log: bool) -> Plot {
        let xs = [1e-6, 1e-5, 1e-4, 1e-3, 1e-2];
        Plot {
            title: "Distance error vs epsilon".into(),
            x_label: "epsilon".into(),
            y_label: "max |error|".into(),
            x_log,
            y_log,
            series: vec![
                Series {
                    name: "sphere".into(),
                    points: xs.iter().map(|&x| (x, x * 0.5)).collect(),
                },
                Series {
                    name: "box (rounded)".into(),
                    points: xs.iter().map(|&x| (x, x.sqrt() * 0.01)).collect(),
                },
                Series {
                    name: "terrain heightfield".into(),
                    points: xs.iter().map(|&x| (x, 3e-3 + x * 2.0)).collect(),
                },
            ],
        }
    }

    #[test]
    fn log_ticks_are_decades() {
        let (lo, hi, ticks, minor) = log_ticks(-5.7, -2.2);
        assert_eq!((lo, hi), (-6.0, -2.0));
        let labels: Vec<&str> = ticks.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(labels, ["1e-6", "1e-5", "1e-4", "1e-3", "0.01"]);
        assert_eq!(minor.len(), 4 * 8);
        assert_eq!(decade_label(0), "1");
        assert_eq!(decade_label(3), "1000");
        assert_eq!(decade_label(4), "1e4");
        assert_eq!(decade_label(-3), "1e-3");
        // A huge range is labelled in steps of several decades, not hundreds of ticks.
        let (_, _, ticks, minor) = log_ticks(-300.0, 300.0);
        assert!(ticks.len() <= 12, "{} ticks", ticks.len());
        assert!(minor.is_empty());
    }

    #[test]
    fn linear_ticks_are_nice() {
        let cases: [(f64, f64, &[&str]); 5] = [
            (0.0, 1.0, &["0", "0.2", "0.4", "0.6", "0.8", "1.0"]),
            (0.0, 100.0, &["0", "20", "40", "60", "80", "100"]),
            (-3.0, 7.0, &[]), // invariants only
            (3.2, 9.7, &["2", "4", "6", "8", "10"]),
            (
                0.0,
                0.001,
                &["0", "0.0002", "0.0004", "0.0006", "0.0008", "0.0010"],
            ),
        ];
        for (lo, hi, want) in cases {
            let (a, b, ticks) = linear_ticks(lo, hi);
            assert!(a <= lo && b >= hi, "range {a}..{b} misses {lo}..{hi}");
            assert!((4..=6).contains(&ticks.len()), "{lo}..{hi}: {ticks:?}");
            if !want.is_empty() {
                let got: Vec<&str> = ticks.iter().map(|t| t.1.as_str()).collect();
                assert_eq!(got, want, "{lo}..{hi}");
            }
            // Steps are 1, 2, 2.5 or 5 times a power of ten.
            let step = ticks[1].0 - ticks[0].0;
            let m = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 2.5, 5.0, 10.0]
                    .iter()
                    .any(|n| (m - n).abs() < 1e-6),
                "step {step}"
            );
        }
        assert_eq!(fmt_num(2e7, 1e7), "2e7");
        assert_eq!(fmt_num(-0.0000001, 1.0), "0");
    }

    #[test]
    fn points_land_where_mapped_in_series_colour() {
        let plot = sample(true, true);
        let (w, h) = (640, 480);
        let rgb = render_rgb(&plot, w, h).unwrap();
        assert_eq!(rgb.len(), (w * h * 3) as usize);
        let l = Layout::new(&plot, w, h);
        for (i, se) in plot.series.iter().enumerate() {
            for &(x, y) in &se.points {
                let (px, py) = l.map(x, y).unwrap();
                assert!(px >= l.left && px <= l.right && py >= l.top && py <= l.bottom);
                let (lx, ly, lw, lh) = l.legend.unwrap();
                if px >= lx - 4.0 && px <= lx + lw + 4.0 && py >= ly - 4.0 && py <= ly + lh + 4.0 {
                    continue; // under the legend
                }
                let n = count_near(&rgb, w, h, px, py, 3, series_rgb(i));
                assert!(
                    n >= 3,
                    "series {i} point ({x}, {y}) at ({px}, {py}): {n} pixels"
                );
            }
        }
        // Larger x to the right, larger y up.
        let (x0, y0) = l.map(1e-6, 1e-6).unwrap();
        let (x1, y1) = l.map(1e-2, 1e-2).unwrap();
        assert!(x1 > x0 && y1 < y0);
        // The frame and some text are drawn in ink.
        assert!(count(&rgb, w, INK) > 1000);
    }

    #[test]
    fn legend_lists_every_series_colour() {
        let plot = sample(false, false);
        let (w, h) = (800, 500);
        let rgb = render_rgb(&plot, w, h).unwrap();
        let l = Layout::new(&plot, w, h);
        let (lx, ly, lw, lh) = l.legend.unwrap();
        for i in 0..plot.series.len() {
            let mut n = 0;
            for y in ly as u32..(ly + lh) as u32 {
                for x in lx as u32..(lx + lw) as u32 {
                    n += usize::from(pixel(&rgb, w, x, y) == series_rgb(i));
                }
            }
            assert!(n > 10, "series {i} swatch: {n} pixels");
        }
        // Distinct colours.
        for i in 0..PALETTE.len() {
            for j in 0..i {
                assert_ne!(series_rgb(i), series_rgb(j));
            }
        }
    }

    #[test]
    fn degenerate_inputs_render() {
        let nasty = vec![
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
            (0.0, 0.0),
            (-1.0, -5.0),
            (f64::NEG_INFINITY, f64::NAN),
            (1e308, -1e308),
            (f64::MIN_POSITIVE, 5e-324),
        ];
        let shapes: Vec<Vec<(f64, f64)>> = vec![
            vec![],
            vec![(1.0, 1.0)],
            vec![(0.0, 0.0)],
            vec![(2.0, 3.0), (2.0, 3.0)],
            nasty.clone(),
        ];
        for x_log in [false, true] {
            for y_log in [false, true] {
                for pts in &shapes {
                    for (w, h) in [(1, 1), (7, 5), (64, 48), (320, 240), (1000, 700)] {
                        let plot = Plot {
                            title: "t é ✓".into(),
                            x_label: String::new(),
                            y_label: "y".repeat(200),
                            x_log,
                            y_log,
                            series: vec![
                                Series {
                                    name: "a".repeat(100),
                                    points: pts.clone(),
                                },
                                Series {
                                    name: String::new(),
                                    points: vec![],
                                },
                            ],
                        };
                        let rgb = render_rgb(&plot, w, h).unwrap();
                        assert_eq!(rgb.len(), (w * h * 3) as usize);
                    }
                }
            }
        }
        // No series at all.
        let empty = Plot {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            x_log: true,
            y_log: false,
            series: vec![],
        };
        assert!(render_rgb(&empty, 200, 100).is_ok());
        // Zeros and negatives on a log axis are skipped: only the positive point shows.
        let plot = Plot {
            series: vec![Series {
                name: "s".into(),
                points: vec![(0.0, 1.0), (-1.0, 2.0), (10.0, 100.0)],
            }],
            ..sample(true, true)
        };
        let l = Layout::new(&plot, 400, 300);
        assert!(l.map(0.0, 1.0).is_none() && l.map(-1.0, 2.0).is_none());
        assert!(l.map(10.0, 100.0).is_some());
        assert!(render_rgb(&plot, 400, 300).is_ok());
    }

    #[test]
    fn bad_sizes_are_errors() {
        let plot = sample(true, true);
        for (w, h) in [
            (0, 10),
            (10, 0),
            (8193, 10),
            (10, 8193),
            (u32::MAX, u32::MAX),
        ] {
            assert!(render_rgb(&plot, w, h).is_err(), "{w}x{h}");
        }
        let path = std::env::temp_dir().join("sdf-plot-bad-size.png");
        assert!(render_png(&plot, 0, 0, &path).is_err());
    }

    /// Writes `/tmp/plot-example.png` (three series, log-log) for a human to look at.
    #[test]
    fn example_png() {
        let path = std::env::temp_dir().join("plot-example.png");
        render_png(&sample(true, true), 960, 600, &path).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 1000);
        // A small linear chart too (text at scale 1).
        let mut lin = sample(false, false);
        lin.title = "Steps per ray".into();
        for se in &mut lin.series {
            for p in &mut se.points {
                *p = (p.0 * 1e3, -p.1.log10() * 7.5);
            }
        }
        let path = std::env::temp_dir().join("plot-example-linear.png");
        render_png(&lin, 400, 300, &path).unwrap();
    }
}
