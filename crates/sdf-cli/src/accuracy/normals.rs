//! The normal-method knob: forward, central and tetrahedron differences at several steps `h`,
//! on one scene marched with the textbook loop at epsilon 1e-4.
//!
//! Each pixel is marched once; every stencil then estimates the normal at the same hit point,
//! so the table isolates the normal estimate. The angle error is against the reference
//! normal (central differences with h = 2e-4 at the bisected reference hit), over pixels
//! where both hit.

use std::fmt::Write as _;

use rayon::prelude::*;
use sdf_core::{march, normal, NormalMethod};

use super::measure::{pixel_radius, Method, Render};
use super::scenes::AccScene;

/// The scene of the table.
pub const SCENE: AccScene = AccScene::BasicObjects;
/// Epsilon of the march (textbook).
pub const EPSILON: f32 = 1e-4;
/// Stencils compared.
pub const METHODS: [NormalMethod; 3] = [
    NormalMethod::Forward,
    NormalMethod::Central,
    NormalMethod::Tetrahedron,
];
/// Finite-difference steps compared.
pub const STEPS: [f32; 3] = [1e-2, 1e-3, 1e-4];

/// One row of the table.
#[derive(Clone, Debug)]
pub struct NormalRow {
    /// The stencil.
    pub method: NormalMethod,
    /// Its step.
    pub h: f32,
    /// Mean SDF evaluations per pixel (march + normal on a hit).
    pub evals_mean: f64,
    /// Mean angle error against the reference normal, degrees.
    pub err_mean: f64,
    /// Largest angle error, degrees.
    pub err_max: f64,
}

/// Name of a stencil in the outputs.
pub fn method_name(m: NormalMethod) -> &'static str {
    match m {
        NormalMethod::Forward => "forward",
        NormalMethod::Central => "central",
        NormalMethod::Tetrahedron => "tetrahedron",
    }
}

/// Measure every stencil and step against `reference` (the reference frame of [`SCENE`]).
pub fn measure(reference: &Render, width: u32, height: u32) -> Vec<NormalRow> {
    let camera = SCENE.camera();
    let settings = Method::Textbook.settings(EPSILON, pixel_radius(&camera, height));
    // (ray, march evals, hit t) per pixel.
    let marched: Vec<_> = (0..width * height)
        .into_par_iter()
        .map(|i| {
            let ray = camera.ray_for_pixel(i % width, i / width, width, height);
            let r = march(&SCENE, &ray, &settings);
            (ray, r.evals, r.is_hit().then_some(r.t))
        })
        .collect();
    let n = marched.len().max(1) as f64;
    let mut rows = Vec::new();
    for method in METHODS {
        for h in STEPS {
            let (evals, sum, max, both) = marched
                .par_iter()
                .zip(&reference.pixels)
                .map(|((ray, evals, t), r)| match t {
                    Some(t) => {
                        let e = f64::from(evals + method.evals());
                        match r.t {
                            Some(_) => {
                                let nm = normal(&SCENE, ray.at(*t), method, h, -ray.dir);
                                let a = f64::from(nm.dot(r.n).clamp(-1.0, 1.0)).acos().to_degrees();
                                (e, a, a, 1usize)
                            }
                            None => (e, 0.0, 0.0, 0),
                        }
                    }
                    None => (f64::from(*evals), 0.0, 0.0, 0),
                })
                .reduce(
                    || (0.0, 0.0, 0.0, 0),
                    |a, b| (a.0 + b.0, a.1 + b.1, a.2.max(b.2), a.3 + b.3),
                );
            rows.push(NormalRow {
                method,
                h,
                evals_mean: evals / n,
                err_mean: if both > 0 { sum / both as f64 } else { 0.0 },
                err_max: max,
            });
        }
    }
    rows
}

/// The header of `normals.csv`.
pub const CSV_HEADER: &str =
    "scene,normal_method,h,epsilon,width,height,evals_per_px_mean,normal_err_deg_mean,normal_err_deg_max";

/// `normals.csv`.
pub fn csv(rows: &[NormalRow], width: u32, height: u32) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{:e},{:e},{width},{height},{:.3},{:.4},{:.4}",
            SCENE.name(),
            method_name(r.method),
            r.h,
            EPSILON,
            r.evals_mean,
            r.err_mean,
            r.err_max
        );
    }
    s
}

/// The markdown section `## normal estimation (basic-objects)`.
pub fn markdown(rows: &[NormalRow]) -> String {
    let mut s = format!("## normal estimation ({})\n\n", SCENE.name());
    let _ = writeln!(
        s,
        "Textbook march at epsilon {EPSILON:.0e}; each stencil estimates the normal at the same \
         hit. Error against the reference normal (central, h = 2e-4, at the bisected reference \
         hit) over pixels both hit.\n"
    );
    s.push_str("| normal method | h | evals/px mean | normal err mean ° | normal err max ° |\n");
    s.push_str("|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {:.0e} | {:.1} | {:.4} | {:.2} |",
            method_name(r.method),
            r.h,
            r.evals_mean,
            r.err_mean,
            r.err_max
        );
    }
    s.push('\n');
    s
}
