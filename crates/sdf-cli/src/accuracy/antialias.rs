//! The anti-aliasing sweep: chapter 10's scene with each method, against 16 × 16
//! supersampling.
//!
//! Per method: time per frame (median of `repeats`), primary rays per pixel, and the error
//! against the reference: mean absolute channel difference (levels of 255) over the *edge
//! pixels* (those whose 3 × 3 neighbourhood in the reference spans more than 5 %), and over
//! the whole frame. Outputs `antialias.csv`, `antialias.md` and two plots.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use sdf_app::{Counters, Frame};
use sdf_core::antialias::{edge_pixels, mean_abs_error, AaMethod, Pattern, DEFAULT_THRESHOLD};
use sdf_core::scenes::AntialiasScene;

use super::write_text;
use crate::plot::{render_png, Plot, Series};

/// Side of the reference grid.
pub const REFERENCE_GRID: u32 = 16;
/// Reference contrast that makes a pixel an edge pixel.
pub const EDGE_THRESHOLD: f32 = 0.05;

/// The methods measured, in table order.
pub fn methods() -> Vec<AaMethod> {
    vec![
        AaMethod::None,
        AaMethod::Cone,
        AaMethod::Adaptive {
            pattern: Pattern::RotatedGrid,
            threshold: DEFAULT_THRESHOLD,
        },
        AaMethod::Adaptive {
            pattern: Pattern::Grid(4),
            threshold: DEFAULT_THRESHOLD,
        },
        AaMethod::Supersample(Pattern::RotatedGrid),
        AaMethod::Supersample(Pattern::Grid(2)),
        AaMethod::Supersample(Pattern::Grid(3)),
        AaMethod::Supersample(Pattern::Grid(4)),
    ]
}

/// The method's name in the outputs (adaptive with its pattern).
fn label(m: AaMethod) -> String {
    match m {
        AaMethod::Adaptive { pattern, .. } => format!("adaptive-{}", pattern.name()),
        m => m.name(),
    }
}

/// One method measured.
#[derive(Clone, Debug)]
pub struct AaRow {
    /// Method name.
    pub method: String,
    /// Median milliseconds per frame.
    pub ms: f64,
    /// Primary rays per pixel.
    pub rays_per_px: f64,
    /// Pixels with more than one sample or a blend, in percent.
    pub aa_pixels_pct: f64,
    /// Mean absolute error over edge pixels, levels.
    pub edge_err: f64,
    /// Mean absolute error over the frame, levels.
    pub frame_err: f64,
}

fn render(method: AaMethod, width: u32, height: u32) -> (Frame, Counters) {
    let scene = AntialiasScene::scene();
    let mut frame = Frame::new(width, height);
    let c = ch10_antialiasing::render_aa(&mut frame, &scene, method, false);
    (frame, c)
}

/// Run the sweep at `width × height` and write its outputs into `out`; returns the
/// markdown section.
pub fn run(out: &Path, width: u32, height: u32, repeats: u32) -> Result<String, String> {
    let (reference, _) = render(
        AaMethod::Supersample(Pattern::Grid(REFERENCE_GRID)),
        width,
        height,
    );
    let edges = edge_pixels(&reference.pixels, width, height, EDGE_THRESHOLD);
    let all = vec![true; edges.len()];
    let edge_count = edges.iter().filter(|&&e| e).count();
    let pixels = f64::from(width * height);
    let mut rows = Vec::new();
    for m in methods() {
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let r = render(m, width, height);
            times.push(start.elapsed().as_secs_f64() * 1e3);
            last = Some(r);
        }
        times.sort_by(f64::total_cmp);
        let (frame, c) = last.expect("at least one repeat");
        rows.push(AaRow {
            method: label(m),
            ms: times[times.len() / 2],
            rays_per_px: c.primary_rays as f64 / pixels,
            aa_pixels_pct: 100.0 * c.aa_pixels as f64 / pixels,
            edge_err: mean_abs_error(&frame.pixels, &reference.pixels, &edges),
            frame_err: mean_abs_error(&frame.pixels, &reference.pixels, &all),
        });
    }
    write_text(&out.join("antialias.csv"), &csv(&rows, width, height))?;
    let md = markdown(&rows, width, height, repeats, edge_count);
    write_text(&out.join("antialias.md"), &md)?;
    plots(out, &rows)?;
    Ok(md)
}

fn csv(rows: &[AaRow], width: u32, height: u32) -> String {
    let mut s = String::from(
        "method,width,height,ms_per_frame,rays_per_px,aa_pixels_pct,edge_err_levels,frame_err_levels\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{width},{height},{:.3},{:.3},{:.2},{:.4},{:.4}",
            r.method, r.ms, r.rays_per_px, r.aa_pixels_pct, r.edge_err, r.frame_err
        );
    }
    s
}

fn markdown(rows: &[AaRow], width: u32, height: u32, repeats: u32, edges: usize) -> String {
    let mut s = String::from("## anti-aliasing methods (antialias)\n\n");
    let _ = writeln!(
        s,
        "{width}x{height}, chapter 10's scene, median of {repeats}. Error: mean absolute \
         channel difference in levels (of 255) against {REFERENCE_GRID}x{REFERENCE_GRID} \
         supersampling, over the {edges} edge pixels (3x3 contrast in the reference above \
         {:.0} %) and over the frame.\n",
        EDGE_THRESHOLD * 100.0
    );
    s.push_str("| method | ms/frame | rays/px | AA pixels % | edge err | frame err |\n");
    s.push_str("|---|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {:.2} | {:.2} | {:.1} | {:.2} | {:.3} |",
            r.method, r.ms, r.rays_per_px, r.aa_pixels_pct, r.edge_err, r.frame_err
        );
    }
    s.push('\n');
    s
}

fn plots(out: &Path, rows: &[AaRow]) -> Result<(), String> {
    let per_method = |f: &dyn Fn(&AaRow) -> (f64, f64)| -> Vec<Series> {
        rows.iter()
            .map(|r| Series {
                name: r.method.clone(),
                points: vec![f(r)],
            })
            .collect()
    };
    let time = Plot {
        title: "antialias: edge error vs time".into(),
        x_label: "ms per frame".into(),
        y_label: "edge error (levels)".into(),
        x_log: false,
        y_log: false,
        series: per_method(&|r| (r.ms, r.edge_err)),
    };
    render_png(&time, 800, 500, &out.join("antialias-error-vs-time.png"))?;
    let rays = Plot {
        title: "antialias: edge error vs rays per pixel".into(),
        x_label: "primary rays per pixel".into(),
        y_label: "edge error (levels)".into(),
        x_log: true,
        y_log: false,
        series: per_method(&|r| (r.rays_per_px, r.edge_err)),
    };
    render_png(&rays, 800, 500, &out.join("antialias-error-vs-rays.png"))
}
