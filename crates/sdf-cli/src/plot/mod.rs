//! A small line-plot renderer for PNG charts (tiny-skia for the shapes, font8x8 for the text).
//!
//! [`render_rgb`] draws a [`Plot`] on a white background: a framed plot area with grid
//! lines, tick marks and numeric tick labels (decades like `1e-3` on log axes, 4–6 round
//! numbers on linear axes), the axis labels (the y label rotated), a title, each series as an
//! anti-aliased polyline with point markers in a colour-blind-friendly palette, and a legend.
//! Points that cannot be shown (non-finite, or not positive on a log axis) are skipped; empty
//! or single-point data still renders on a padded range. Nothing here panics on any input.

use tiny_skia::{Color, Pixmap};

mod axis;
mod layout;
mod paint;

use axis::*;
use layout::*;
use paint::*;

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
pub(crate) const MAX_SIDE: u32 = 8192;

/// Okabe–Ito colours (yellow swapped for Tol's wine, which reads on white), as `0xRRGGBB`.
pub(crate) const PALETTE: [u32; 8] = [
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
pub(crate) fn series_rgb(i: usize) -> u32 {
    PALETTE[i % PALETTE.len()]
}

pub(crate) fn colour(rgb: u32) -> Color {
    Color::from_rgba8((rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8, 255)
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
