//! PNG plots of a sweep: error against time and evaluations against epsilon, per scene.

use std::path::Path;

use super::scenes::AccScene;
use super::Row;
use crate::plot::{render_png, Plot, Series};

/// Plot size in pixels.
const SIZE: (u32, u32) = (800, 500);

/// Methods in first-seen order.
fn methods(rows: &[&Row]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in rows {
        if !out.contains(&r.method) {
            out.push(r.method.clone());
        }
    }
    out
}

/// Write `SCENE-error-vs-time.png` and `SCENE-evals-vs-epsilon.png` for every scene; returns
/// how many files were written.
pub fn write(out: &Path, rows: &[Row], scenes: &[AccScene]) -> Result<usize, String> {
    let mut written = 0;
    for scene in scenes {
        let rows: Vec<&Row> = rows.iter().filter(|r| r.scene == scene.name()).collect();
        let names = methods(&rows);
        let series = |f: &dyn Fn(&Row) -> Option<(f64, f64)>| -> Vec<Series> {
            names
                .iter()
                .map(|name| Series {
                    name: name.clone(),
                    points: rows
                        .iter()
                        .filter(|r| &r.method == name)
                        .filter_map(|r| f(r))
                        .collect(),
                })
                .filter(|s| !s.points.is_empty())
                .collect()
        };
        // Log axes cannot show a zero error: floor it at 1e-9.
        let error = Plot {
            title: format!("{}: depth error vs time", scene.name()),
            x_label: "ms per frame".into(),
            y_label: "mean relative depth error".into(),
            x_log: false,
            y_log: true,
            series: series(&|r| Some((r.ms, r.m.depth_err_mean.max(1e-9)))),
        };
        render_png(
            &error,
            SIZE.0,
            SIZE.1,
            &out.join(format!("{}-error-vs-time.png", scene.name())),
        )?;
        // The footprint method has no swept epsilon: it is left out of this plot.
        let evals = Plot {
            title: format!("{}: evaluations vs epsilon", scene.name()),
            x_label: "epsilon".into(),
            y_label: "SDF evaluations per pixel".into(),
            x_log: true,
            y_log: false,
            series: series(&|r| {
                (r.relative_epsilon == 0.0).then_some((f64::from(r.epsilon), r.m.evals_mean))
            }),
        };
        render_png(
            &evals,
            SIZE.0,
            SIZE.1,
            &out.join(format!("{}-evals-vs-epsilon.png", scene.name())),
        )?;
        written += 2;
    }
    Ok(written)
}
