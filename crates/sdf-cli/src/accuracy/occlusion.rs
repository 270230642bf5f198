//! The ambient-occlusion sweep: chapter 9's scene with `N = 1..=16` samples along the normal
//! (step fixed at the scene's 0.1, so more samples reach farther), against the same estimate
//! with [`REFERENCE_SAMPLES`] samples.
//!
//! Every pixel is marched once; at each hit the occlusion is estimated with every sample
//! count and compared with the reference (mean and max absolute AO error over the hit
//! pixels, misses have none). The time per frame is the chapter's whole frame
//! (`render_scene` with that AO), median of `repeats`. Outputs `occlusion.csv`,
//! `occlusion.md` and two plots.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use sdf_app::{render_scene, Frame};
use sdf_core::occlusion::{ambient_occlusion, AmbientOcclusion};
use sdf_core::scenes::OcclusionScene;
use sdf_core::{march, normal, Vec3};

use super::write_text;
use crate::plot::{render_png, Plot, Series};

/// Sample counts of the sweep.
pub const SAMPLES: std::ops::RangeInclusive<u32> = 1..=16;
/// Samples of the reference estimate.
pub const REFERENCE_SAMPLES: u32 = 64;

/// One sample count measured.
#[derive(Clone, Debug)]
pub struct AoRow {
    /// Samples along the normal.
    pub samples: u32,
    /// Height of the farthest sample.
    pub reach: f32,
    /// Median milliseconds per chapter frame.
    pub ms: f64,
    /// AO evaluations per pixel of that frame.
    pub ao_evals_per_px: f64,
    /// Mean |ao - ao_ref| over hit pixels.
    pub err_mean: f64,
    /// Largest |ao - ao_ref|.
    pub err_max: f64,
}

/// Hit points and normals of the chapter's primary rays (`None` for misses).
fn surface_points(width: u32, height: u32) -> Vec<Option<(Vec3, Vec3)>> {
    let scene = OcclusionScene::scene(None);
    (0..height)
        .into_par_iter()
        .flat_map_iter(|y| {
            let scene = &scene;
            (0..width).map(move |x| {
                let ray = scene.camera.ray_for_pixel(x, y, width, height);
                let r = march(&scene.sdf, &ray, &scene.march);
                r.is_hit().then(|| {
                    let p = ray.at(r.t);
                    let n = normal(&scene.sdf, p, scene.normals, 1e-3, -ray.dir);
                    (p, n)
                })
            })
        })
        .collect()
}

fn ao_at(points: &[Option<(Vec3, Vec3)>], ao: &AmbientOcclusion) -> Vec<Option<f32>> {
    points
        .par_iter()
        .map(|h| h.map(|(p, n)| ambient_occlusion(&OcclusionScene, p, n, ao)))
        .collect()
}

/// Run the sweep at `width × height` and write its outputs into `out`; returns the
/// markdown section.
pub fn run(out: &Path, width: u32, height: u32, repeats: u32) -> Result<String, String> {
    let base = OcclusionScene::AO;
    let points = surface_points(width, height);
    let reference = ao_at(
        &points,
        &AmbientOcclusion {
            samples: REFERENCE_SAMPLES,
            ..base
        },
    );
    let mut rows = Vec::new();
    for samples in SAMPLES {
        let ao = AmbientOcclusion { samples, ..base };
        let values = ao_at(&points, &ao);
        let (mut sum, mut max, mut n) = (0.0f64, 0.0f64, 0usize);
        for (v, r) in values.iter().zip(&reference) {
            if let (Some(v), Some(r)) = (v, r) {
                let e = f64::from((v - r).abs());
                sum += e;
                max = max.max(e);
                n += 1;
            }
        }
        let scene = OcclusionScene::scene(Some(ao));
        let mut frame = Frame::new(width, height);
        let mut times = Vec::new();
        let mut counters = sdf_app::Counters::default();
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            counters = render_scene(&mut frame, &scene, false);
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
        times.sort_by(f64::total_cmp);
        rows.push(AoRow {
            samples,
            reach: ao.reach(),
            ms: times[times.len() / 2],
            ao_evals_per_px: counters.ao_evals as f64 / f64::from(width * height),
            err_mean: if n > 0 { sum / n as f64 } else { 0.0 },
            err_max: max,
        });
    }
    write_text(&out.join("occlusion.csv"), &csv(&rows, width, height))?;
    let md = markdown(&rows, width, height, repeats);
    write_text(&out.join("occlusion.md"), &md)?;
    plots(out, &rows)?;
    Ok(md)
}

fn csv(rows: &[AoRow], width: u32, height: u32) -> String {
    let mut s = String::from(
        "samples,step,reach,width,height,ms_per_frame,ao_evals_per_px,ao_err_mean,ao_err_max\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{width},{height},{:.3},{:.3},{:e},{:e}",
            r.samples,
            OcclusionScene::AO.step,
            r.reach,
            r.ms,
            r.ao_evals_per_px,
            r.err_mean,
            r.err_max
        );
    }
    s
}

fn markdown(rows: &[AoRow], width: u32, height: u32, repeats: u32) -> String {
    let mut s = String::from("## ambient occlusion: samples along the normal (occlusion)\n\n");
    let _ = writeln!(
        s,
        "{width}x{height}, chapter 9's scene, step {} and strength {} fixed, so `N` samples \
         reach `0.1 N`. Error: |ao − ao_ref| over hit pixels against {REFERENCE_SAMPLES} \
         samples. Time: the chapter's frame with that AO, median of {repeats}.\n",
        OcclusionScene::AO.step,
        OcclusionScene::AO.strength
    );
    s.push_str("| samples | reach | ms/frame | AO evals/px | AO err mean | AO err max |\n");
    s.push_str("|---|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {:.1} | {:.2} | {:.2} | {:.2e} | {:.2e} |",
            r.samples, r.reach, r.ms, r.ao_evals_per_px, r.err_mean, r.err_max
        );
    }
    s.push('\n');
    s
}

fn plots(out: &Path, rows: &[AoRow]) -> Result<(), String> {
    let error = Plot {
        title: "occlusion: AO error vs samples".into(),
        x_label: "samples along the normal".into(),
        y_label: "mean |ao - ao_ref|".into(),
        x_log: false,
        y_log: true,
        series: vec![Series {
            name: format!("vs {REFERENCE_SAMPLES} samples"),
            points: rows
                .iter()
                .map(|r| (f64::from(r.samples), r.err_mean.max(1e-9)))
                .collect(),
        }],
    };
    render_png(
        &error,
        800,
        500,
        &out.join("occlusion-error-vs-samples.png"),
    )?;
    let time = Plot {
        title: "occlusion: time per frame vs samples".into(),
        x_label: "samples along the normal".into(),
        y_label: "ms per frame".into(),
        x_log: false,
        y_log: false,
        series: vec![Series {
            name: "chapter 9 frame".into(),
            points: rows.iter().map(|r| (f64::from(r.samples), r.ms)).collect(),
        }],
    };
    render_png(&time, 800, 500, &out.join("occlusion-time-vs-samples.png"))
}
