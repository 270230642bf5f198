//! Drawing: the distance field per pixel, the march with tiny-skia on top of it, and text.
//!
//! The field is written straight into the pixmap's RGBA bytes, rows in parallel (rayon), one
//! scene evaluation per pixel and no allocation per pixel. Lines are antialiased from the
//! distance itself: a line at distance level `c` covers the pixels where `|d - c|` is below
//! about one pixel, with a smoothstep over the pixel size. The march, the markers and the
//! text are vector graphics drawn with tiny-skia on a transparent layer, at the same time as
//! the field, and laid over it as the frame is written ([`compose_to_frame`]).

use rayon::prelude::*;
use sdf_core::shading::heat_colour;
use sdf_core::{march_2d, Counters, MarchSettings, Outcome};
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

use crate::scene::{DemoRay, Scene2d};
use crate::view::View;

/// Fill colour inside the shapes (the talk's green, a little softer).
pub const INSIDE: [f32; 3] = [0.08, 0.52, 0.16];
/// Background outside the shapes.
pub const OUTSIDE: [f32; 3] = [0.99, 0.99, 0.97];
/// Shade of every other one-unit band outside (faint, to make the bands countable).
pub const OUTSIDE_BAND: [f32; 3] = [0.93, 0.94, 0.97];
/// Colour of the iso-lines at integer distances.
pub const ISO_LINE: [f32; 3] = [0.30, 0.33, 0.40];
/// Colour of the zero contour (the shapes' outline).
pub const OUTLINE: [f32; 3] = [0.02, 0.18, 0.05];

/// Hermite smoothstep from `e0` to `e1`.
#[inline]
fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[inline]
fn mix(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    [0, 1, 2].map(|i| a[i] + (b[i] - a[i]) * t)
}

/// How much of a line of half-width `w_px` pixels at distance `off` (world units) covers a
/// pixel of size `px`: 1 on the line, 0 a pixel away from its edge.
#[inline]
fn line_cover(off: f32, px: f32, w_px: f32) -> f32 {
    1.0 - smoothstep((w_px - 0.5) * px, (w_px + 0.5) * px, off.abs())
}

/// Colour of the field at signed distance `d` for a pixel `px` world units wide: green
/// inside, bands and iso-lines from `fract(d)` outside, a bold zero contour.
#[must_use]
pub fn field_colour(d: f32, px: f32) -> [f32; 3] {
    if d.is_nan() {
        return [1.0, 0.0, 1.0];
    }
    // Offset from the nearest integer distance: |fract(d + 1/2) - 1/2|.
    let iso = (d - d.round()).abs();
    let band = if d.floor() as i64 % 2 == 0 {
        OUTSIDE
    } else {
        OUTSIDE_BAND
    };
    let outside = mix(band, ISO_LINE, 0.85 * line_cover(iso, px, 0.6));
    // Inside: the same lines, faint, so the negative distances show too.
    let inside = mix(INSIDE, OUTLINE, 0.25 * line_cover(iso, px, 0.5));
    let c = mix(inside, outside, smoothstep(-0.5 * px, 0.5 * px, d));
    mix(c, OUTLINE, line_cover(d, px, 1.3))
}

#[inline]
fn put(px: &mut [u8], c: [f32; 3]) {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    px.copy_from_slice(&[q(c[0]), q(c[1]), q(c[2]), 255]);
}

/// Write the field of `scene` into RGBA bytes (`view.width * 4` per row, opaque), rows in
/// parallel. Counts one SDF evaluation per pixel.
pub fn shade_field(data: &mut [u8], view: &View, scene: &Scene2d) -> Counters {
    let w = view.width as usize;
    data.par_chunks_mut(w * 4)
        .enumerate()
        .map(|(y, row)| {
            let mut c = Counters::default();
            for (x, px) in row.chunks_exact_mut(4).enumerate() {
                let p = view.to_world(x as f32 + 0.5, y as f32 + 0.5);
                let d = scene.distance(p);
                if !d.is_finite() {
                    c.nonfinite_pixels += 1;
                }
                put(px, field_colour(d, view.scale));
            }
            c.sdf_evals += w as u64;
            c
        })
        .reduce(Counters::default, Counters::merge)
}

/// Steps at which the heat map saturates (the colour scale is `0..min(max_steps, this)`):
/// most pixels take a handful of steps, so the full budget would leave the picture dark.
pub const HEAT_FULL_SCALE: u32 = 32;

/// Heat map: march from `start` toward every pixel (stopping there) and colour the pixel by
/// the steps it took, `0` to [`HEAT_FULL_SCALE`]; the outlines stay on top, in white. Counts
/// each pixel's march as a primary ray plus one evaluation for the outline.
pub fn shade_heat(
    data: &mut [u8],
    view: &View,
    scene: &Scene2d,
    start: glam::Vec2,
    settings: &MarchSettings,
) -> Counters {
    let w = view.width as usize;
    let budget = settings.max_steps.clamp(1, HEAT_FULL_SCALE) as f32;
    data.par_chunks_mut(w * 4)
        .enumerate()
        .map(|(y, row)| {
            let mut c = Counters::default();
            for (x, px) in row.chunks_exact_mut(4).enumerate() {
                let p = view.to_world(x as f32 + 0.5, y as f32 + 0.5);
                let to_p = p - start;
                let len = to_p.length();
                let steps = if len > settings.epsilon {
                    let s = MarchSettings {
                        max_distance: len,
                        ..*settings
                    };
                    let r = march_2d(|q| scene.distance(q), start, to_p / len, &s, |_, _| {});
                    c.primary(&r);
                    r.steps
                } else {
                    0
                };
                let d = scene.distance(p);
                c.sdf_evals += 1;
                let h = heat_colour(steps as f32 / budget).to_array();
                put(px, mix(h, [1.0; 3], 0.8 * line_cover(d, view.scale, 0.8)));
            }
            c
        })
        .reduce(Counters::default, Counters::merge)
}

fn paint(r: u8, g: u8, b: u8, a: u8) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(r, g, b, a);
    p.anti_alias = true;
    p
}

fn stroke(width: f32) -> Stroke {
    Stroke {
        width,
        ..Stroke::default()
    }
}

/// Size of lines, dots and text relative to a 640-pixel-wide image.
#[must_use]
pub fn ui_scale(view: &View) -> f32 {
    (view.width.min(view.height * 16 / 9) as f32 / 640.0).max(0.5)
}

/// Draw the march of `ray`: the ray, a circle of radius `d` around every step (the free disk
/// the step may cross), a dot at each step, and the end marked by its outcome. `on_dark`
/// switches to light strokes for the heat map.
pub fn draw_march(pixmap: &mut Pixmap, view: &View, ray: &DemoRay, on_dark: bool) {
    let u = ui_scale(view);
    let (disk, ring, ink) = if on_dark {
        (
            (255, 255, 255, 18),
            (255, 255, 255, 140),
            (255, 255, 255, 235),
        )
    } else {
        ((40, 110, 235, 22), (25, 85, 220, 150), (15, 30, 90, 235))
    };
    let rgba = |(r, g, b, a): (u8, u8, u8, u8)| paint(r, g, b, a);
    let id = Transform::identity();
    let px = |p: glam::Vec2| view.to_pixel(p);
    let at = |t: f32| px(ray.start + ray.dir * t);

    // The free disks: faint fill and a semi-transparent outline, all in one path each so
    // overlaps do not darken.
    let mut disks = PathBuilder::new();
    for &(t, d) in &ray.steps {
        let r = d.abs() / view.scale;
        if r > 0.75 && r.is_finite() {
            let (x, y) = at(t);
            disks.push_circle(x, y, r);
        }
    }
    if let Some(path) = disks.finish() {
        pixmap.fill_path(&path, &rgba(disk), FillRule::Winding, id, None);
        pixmap.stroke_path(&path, &rgba(ring), &stroke(1.4 * u), id, None);
    }

    // The ray up to where the march stopped.
    let (x0, y0) = px(ray.start);
    let (x1, y1) = px(ray.end());
    let mut line = PathBuilder::new();
    line.move_to(x0, y0);
    line.line_to(x1, y1);
    if let Some(path) = line.finish() {
        pixmap.stroke_path(&path, &rgba(ink), &stroke(1.6 * u), id, None);
    }

    // A dot at every step position.
    let mut dots = PathBuilder::new();
    for &(t, _) in &ray.steps {
        let (x, y) = at(t);
        dots.push_circle(x, y, 2.6 * u);
    }
    if let Some(path) = dots.finish() {
        pixmap.fill_path(&path, &rgba(ink), FillRule::Winding, id, None);
    }

    // Start marker, then the end marker by outcome.
    dot(pixmap, x0, y0, 5.0 * u, (20, 20, 20), u);
    let colour = match ray.result.outcome {
        Outcome::Hit => (230, 30, 40),
        Outcome::StepLimit => (245, 150, 0),
        Outcome::Miss => (120, 120, 130),
        Outcome::Inside | Outcome::Invalid => (200, 0, 200),
    };
    dot(pixmap, x1, y1, 6.0 * u, colour, u);
}

/// A filled dot with a white ring, readable on any background.
fn dot(pixmap: &mut Pixmap, x: f32, y: f32, r: f32, (cr, cg, cb): (u8, u8, u8), u: f32) {
    if let Some(path) = PathBuilder::from_circle(x, y, r) {
        let id = Transform::identity();
        pixmap.fill_path(&path, &paint(cr, cg, cb, 255), FillRule::Winding, id, None);
        pixmap.stroke_path(
            &path,
            &paint(255, 255, 255, 255),
            &stroke(1.5 * u),
            id,
            None,
        );
    }
}

/// Draw `text` with the font8x8 glyphs, each glyph pixel a `scale × scale` filled rect, the
/// top-left corner at `(x, y)`. Characters without a glyph are left blank.
pub fn draw_text(pixmap: &mut Pixmap, x: f32, y: f32, scale: f32, text: &str, colour: Color) {
    let mut pb = PathBuilder::new();
    for (i, c0, c1, row) in sdf_app::text::glyph_runs(text) {
        let (rx, ry) = (
            x + (i as f32 * 8.0 + c0 as f32) * scale,
            y + row as f32 * scale,
        );
        if let Some(r) = Rect::from_xywh(rx, ry, (c1 - c0) as f32 * scale, scale) {
            pb.push_rect(r);
        }
    }
    if let Some(path) = pb.finish() {
        let mut p = Paint::default();
        p.set_color(colour);
        p.anti_alias = false;
        pixmap.fill_path(&path, &p, FillRule::Winding, Transform::identity(), None);
    }
}

/// Lines of text on a dark translucent panel at the top-right corner, sized by [`ui_scale`].
pub fn draw_panel(pixmap: &mut Pixmap, view: &View, lines: &[&str]) {
    let u = ui_scale(view);
    let scale = (2.0 * u).round().max(1.0);
    let pad = 6.0 * u;
    let line_h = 10.0 * scale;
    let chars = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    let w = chars as f32 * 8.0 * scale + 2.0 * pad;
    let h = lines.len() as f32 * line_h - 2.0 * scale + 2.0 * pad;
    let x = (view.width as f32 - w - pad).max(0.0);
    if let Some(r) = Rect::from_xywh(x, pad, w, h) {
        pixmap.fill_rect(r, &paint(10, 14, 30, 190), Transform::identity(), None);
    }
    for (i, l) in lines.iter().enumerate() {
        let y = 2.0 * pad + i as f32 * line_h;
        draw_text(pixmap, x + pad, y, scale, l, Color::WHITE);
    }
}

/// Lay the premultiplied `overlay` over the opaque `field` (source-over, `o + f·(255 − oₐ)/255`
/// per channel, rounded) and write the result as `0x00RRGGBB` words, rows in parallel.
/// Transparent overlay pixels (most of them) copy the field. `pixels` must hold exactly the
/// pixmaps' pixels; a mismatch writes the common prefix.
pub fn compose_to_frame(field: &Pixmap, overlay: &Pixmap, pixels: &mut [u32]) {
    let w = field.width() as usize;
    pixels
        .par_chunks_mut(w)
        .zip(field.pixels().par_chunks(w))
        .zip(overlay.pixels().par_chunks(w))
        .for_each(|((dst, src), over)| {
            for ((d, s), o) in dst.iter_mut().zip(src).zip(over) {
                let (r, g, b) = match o.alpha() {
                    0 => (s.red(), s.green(), s.blue()),
                    a => {
                        let keep = 255 - u32::from(a);
                        let over = |o: u8, f: u8| {
                            (u32::from(o) + (u32::from(f) * keep + 127) / 255).min(255) as u8
                        };
                        (
                            over(o.red(), s.red()),
                            over(o.green(), s.green()),
                            over(o.blue(), s.blue()),
                        )
                    }
                };
                *d = (u32::from(r) << 16) | (u32::from(g) << 8) | u32::from(b);
            }
        });
}
