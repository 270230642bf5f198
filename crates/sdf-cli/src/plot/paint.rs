//! Painting: grid, axes, curves, markers, legend and font8x8 text into a tiny-skia pixmap.

use tiny_skia::{FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

use super::*;

pub(super) const INK: u32 = 0x202020;
pub(super) const GRID: u32 = 0xE4E4E4;
pub(super) const GRID_MINOR: u32 = 0xF2F2F2;

pub(super) fn paint(rgb: u32, anti_alias: bool) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(colour(rgb));
    p.anti_alias = anti_alias;
    p
}

pub(super) fn fill_rect(pm: &mut Pixmap, x: f32, y: f32, w: f32, h: f32, rgb: u32) {
    if let Some(r) = Rect::from_xywh(x, y, w, h) {
        pm.fill_rect(r, &paint(rgb, false), Transform::identity(), None);
    }
}

/// A crisp 1-device-pixel (times `width`) axis-aligned line from `(x0, y0)` to `(x1, y1)`.
pub(super) fn hline(pm: &mut Pixmap, x0: f32, x1: f32, y: f32, width: f32, rgb: u32) {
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

pub(super) fn vline(pm: &mut Pixmap, x: f32, y0: f32, y1: f32, width: f32, rgb: u32) {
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

pub(super) fn draw(pm: &mut Pixmap, plot: &Plot, l: &Layout) {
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
pub(super) fn marker(pm: &mut Pixmap, series: usize, x: f32, y: f32, r: f32, rgb: u32) {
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

/// Pixel width of `text` at `scale`.
pub(super) fn text_width(text: &str, scale: f32) -> f32 {
    text.chars().count() as f32 * 8.0 * scale
}

/// Draw `text` with the font8x8 glyphs, each glyph pixel a `scale × scale` filled rect, the
/// top-left corner at `(x, y)`. Characters without a glyph are left blank.
pub(super) fn draw_text(pm: &mut Pixmap, x: f32, y: f32, scale: f32, text: &str, rgb: u32) {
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
pub(super) fn draw_text_up(pm: &mut Pixmap, x: f32, y: f32, scale: f32, text: &str, rgb: u32) {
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
pub(super) fn draw_glyphs(
    pm: &mut Pixmap,
    text: &str,
    rgb: u32,
    place: impl Fn(usize, u32, u32, usize) -> Option<Rect>,
) {
    let mut pb = PathBuilder::new();
    for (i, c0, c1, row) in sdf_app::text::glyph_runs(text) {
        if let Some(r) = place(i, c0, c1, row) {
            pb.push_rect(r);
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
