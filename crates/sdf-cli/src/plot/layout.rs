//! Where the plot area, the legend, the labels and the title go.

use super::*;

/// Everything placed: the plot area in pixels, both axes, text scale, legend box.
pub(super) struct Layout {
    /// Plot area left, top, right, bottom in pixels.
    pub(super) left: f32,
    pub(super) top: f32,
    pub(super) right: f32,
    pub(super) bottom: f32,
    pub(super) x: Axis,
    pub(super) y: Axis,
    /// Text scale: each glyph pixel is `scale × scale`.
    pub(super) scale: f32,
    /// Legend top-left corner and size, if there is anything to list.
    pub(super) legend: Option<(f32, f32, f32, f32)>,
}

/// Characters of a legend entry shown before it is cut short.
pub(super) const LEGEND_CHARS: usize = 28;

impl Layout {
    pub(super) fn new(plot: &Plot, width: u32, height: u32) -> Layout {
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
    pub(super) fn emptiest_corner(
        &self,
        plot: &Plot,
        lw: f32,
        lh: f32,
        pad: f32,
    ) -> (f32, f32, f32, f32) {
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
    pub(super) fn px(&self, t: f64) -> f32 {
        self.left + (self.x.frac(t) as f32) * (self.right - self.left)
    }

    /// Pixel y of axis-space value `t`.
    pub(super) fn py(&self, t: f64) -> f32 {
        self.bottom - (self.y.frac(t) as f32) * (self.bottom - self.top)
    }

    /// The pixel position of data point `(x, y)`, or `None` when it is skipped.
    pub(super) fn map(&self, x: f64, y: f64) -> Option<(f32, f32)> {
        let tx = Axis::to_axis(self.x.log, x)?;
        let ty = Axis::to_axis(self.y.log, y)?;
        Some((self.px(tx), self.py(ty)))
    }
}

/// The title's text scale: one step larger than the rest when there is room, smaller when
/// a long title would not fit the width otherwise.
pub(super) fn title_scale(title: &str, s: f32, w: f32) -> f32 {
    let fits = |scale: f32| text_width(title, scale) <= w - 16.0;
    if w >= 360.0 && fits(s + 1.0) {
        s + 1.0
    } else if fits(s) || s <= 1.0 {
        s
    } else {
        1.0
    }
}
