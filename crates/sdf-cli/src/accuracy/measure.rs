//! Rendering one frame with one method, and the metrics against the reference frame.

use std::time::Instant;

use rayon::prelude::*;
use sdf_core::relaxed::march_relaxed;
use sdf_core::shading::{gamma_encode, sky};
use sdf_core::terrain::TerrainMarch;
use sdf_core::{march, normal, Camera, MarchSettings, NormalMethod, Ray, Vec3};

use super::scenes::AccScene;
use super::terrain::{self, TERRAIN_MAX_STEPS};

/// Step budget of every measured method.
pub const MAX_STEPS: u32 = 256;
/// Far limit of every march (and of the reference).
pub const MAX_DISTANCE: f32 = 100.0;
/// Finite-difference step of the measured normals (central differences, 6 evaluations).
pub const NORMAL_H: f32 = 1e-3;
/// Absolute epsilon floor of the footprint method.
pub const FOOTPRINT_FLOOR: f32 = 1e-6;

/// How a ray is marched.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Hart 1996: step = d, fixed epsilon.
    Textbook,
    /// Step = 0.9 d (the safety factor for bound SDFs), fixed epsilon.
    Factor09,
    /// Over-relaxation with this omega (Keinert et al. 2014), fixed epsilon.
    Relaxed(f32),
    /// Textbook steps, stop when d < pixel_radius · t (the pixel's cone).
    Footprint,
    /// `march_terrain` with the Lipschitz-bounded step (terrain scene only).
    TerrainBounded,
    /// `march_terrain` with half-height steps and bisection (terrain scene only).
    TerrainBisection,
}

impl Method {
    /// Every method, in table order.
    pub const ALL: [Method; 5] = [
        Method::Textbook,
        Method::Factor09,
        Method::Relaxed(1.2),
        Method::Relaxed(1.6),
        Method::Footprint,
    ];

    /// The terrain marches, in table order.
    pub const TERRAIN: [Method; 2] = [Method::TerrainBounded, Method::TerrainBisection];

    /// The terrain march of a terrain method.
    pub fn terrain_march(self) -> Option<TerrainMarch> {
        match self {
            Method::TerrainBounded => Some(TerrainMarch::Bounded),
            Method::TerrainBisection => Some(TerrainMarch::BISECTION),
            _ => None,
        }
    }

    /// Name in the outputs.
    pub fn name(self) -> String {
        match self {
            Method::Textbook => "textbook".into(),
            Method::Factor09 => "factor-0.9".into(),
            Method::Relaxed(w) => format!("relaxed-{w}"),
            Method::Footprint => "footprint".into(),
            Method::TerrainBounded => "terrain-bounded".into(),
            Method::TerrainBisection => "terrain-bisection".into(),
        }
    }

    /// The march settings of this method at `epsilon` (ignored by the footprint method,
    /// which uses `pixel_radius` as its relative epsilon over a 1e-6 floor).
    pub fn settings(self, epsilon: f32, pixel_radius: f32) -> MarchSettings {
        let base = MarchSettings {
            epsilon,
            relative_epsilon: 0.0,
            max_steps: MAX_STEPS,
            max_distance: MAX_DISTANCE,
            step_factor: 1.0,
            relaxation: 1.0,
        };
        match self {
            Method::Textbook | Method::Relaxed(_) => base,
            Method::Factor09 => MarchSettings {
                step_factor: 0.9,
                ..base
            },
            Method::Footprint => MarchSettings {
                epsilon: FOOTPRINT_FLOOR,
                relative_epsilon: pixel_radius,
                ..base
            },
            Method::TerrainBounded | Method::TerrainBisection => MarchSettings {
                max_steps: TERRAIN_MAX_STEPS,
                ..base
            },
        }
    }
}

/// Half the angle one pixel subtends at the image centre: pixels are `2 / height` apart on
/// the image plane at distance `zoom`, so the half-angle is `(2 / height) / zoom · 0.5`.
pub fn pixel_radius(camera: &Camera, height: u32) -> f32 {
    (2.0 / height as f32) / camera.zoom * 0.5
}

/// What one pixel recorded.
#[derive(Clone, Copy, Debug)]
pub struct Pixel {
    /// Hit depth along the unit ray, when the march hit.
    pub t: Option<f32>,
    /// Unit normal at the hit (zero on a miss).
    pub n: Vec3,
    /// Gamma-encoded shaded colour in [0, 1].
    pub colour: Vec3,
    /// March steps.
    pub steps: u32,
    /// SDF evaluations: march plus normal.
    pub evals: u32,
    /// The march ran out of steps.
    pub step_limit: bool,
}

/// Lambert with one light and a little ambient, gamma-encoded; sky on a miss.
fn shade(ray: &Ray, hit: Option<(f32, Vec3)>) -> Vec3 {
    match hit {
        Some((_, n)) => {
            let light = Vec3::new(0.5, 0.8, -0.35).normalize();
            let albedo = Vec3::splat(0.75);
            gamma_encode(albedo * (0.08 + n.dot(light).max(0.0)))
        }
        None => gamma_encode(sky(ray.dir)),
    }
}

/// A rendered frame: row-major pixels.
pub struct Render {
    /// The pixels, row-major.
    pub pixels: Vec<Pixel>,
}

fn render_rows(width: u32, height: u32, px: impl Fn(u32, u32) -> Pixel + Sync) -> Render {
    let rows: Vec<Vec<Pixel>> = (0..height)
        .into_par_iter()
        .map(|y| (0..width).map(|x| px(x, y)).collect())
        .collect();
    Render {
        pixels: rows.into_iter().flatten().collect(),
    }
}

/// Render `scene` with `method` at `epsilon`.
pub fn render(scene: AccScene, method: Method, epsilon: f32, width: u32, height: u32) -> Render {
    let camera = scene.camera();
    let settings = method.settings(epsilon, pixel_radius(&camera, height));
    render_rows(width, height, |x, y| {
        let ray = camera.ray_for_pixel(x, y, width, height);
        if let Some(tm) = method.terrain_march() {
            let (r, hit) = terrain::trace(&ray, &settings, tm);
            return Pixel {
                t: hit.map(|h| h.0),
                n: hit.map_or(Vec3::ZERO, |h| h.1),
                colour: shade(&ray, hit),
                steps: r.steps,
                evals: r.evals
                    + if hit.is_some() {
                        terrain::NORMAL_EVALS
                    } else {
                        0
                    },
                step_limit: r.outcome == sdf_core::Outcome::StepLimit,
            };
        }
        let r = match method {
            Method::Relaxed(omega) => march_relaxed(&scene, &ray, &settings, omega),
            _ => march(&scene, &ray, &settings),
        };
        let mut evals = r.evals;
        let hit = r.is_hit().then(|| {
            evals += NormalMethod::Central.evals();
            let n = normal(
                &scene,
                ray.at(r.t),
                NormalMethod::Central,
                NORMAL_H,
                -ray.dir,
            );
            (r.t, n)
        });
        Pixel {
            t: hit.map(|h| h.0),
            n: hit.map_or(Vec3::ZERO, |h| h.1),
            colour: shade(&ray, hit),
            steps: r.steps,
            evals,
            step_limit: r.outcome == sdf_core::Outcome::StepLimit,
        }
    })
}

/// Render the reference frame of `scene`.
pub fn render_reference(scene: AccScene, width: u32, height: u32) -> Render {
    let camera = scene.camera();
    render_rows(width, height, |x, y| {
        let ray = camera.ray_for_pixel(x, y, width, height);
        let hit = scene.reference(&ray, MAX_DISTANCE);
        Pixel {
            t: hit.map(|h| h.0),
            n: hit.map_or(Vec3::ZERO, |h| h.1),
            colour: shade(&ray, hit),
            steps: 0,
            evals: 0,
            step_limit: false,
        }
    })
}

/// Render `repeats` times; the median wall time in ms and the last frame.
pub fn timed(repeats: u32, mut f: impl FnMut() -> Render) -> (f64, Render) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let r = f();
        times.push(start.elapsed().as_secs_f64() * 1e3);
        last = Some(r);
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], last.expect("at least one repeat"))
}

/// Metrics of one frame against the reference frame.
#[derive(Clone, Debug, Default)]
pub struct Metrics {
    /// Mean SDF evaluations per pixel (march + normal).
    pub evals_mean: f64,
    /// 99th percentile of evaluations per pixel.
    pub evals_p99: u32,
    /// Most evaluations of any pixel.
    pub evals_max: u32,
    /// Mean march steps per pixel.
    pub steps_mean: f64,
    /// Pixels that ran out of steps, in percent.
    pub step_limit_pct: f64,
    /// Pixels where exactly one of frame and reference hit, in percent.
    pub mismatch_pct: f64,
    /// Mean `|t - t_ref| / t_ref` over pixels both hit (0 when there are none).
    pub depth_err_mean: f64,
    /// Largest relative depth error.
    pub depth_err_max: f64,
    /// Mean angle between normal and reference normal, degrees, over pixels both hit.
    pub normal_err_mean: f64,
    /// Largest normal angle error, degrees.
    pub normal_err_max: f64,
    /// PSNR of the shaded frame against the reference's, dB (99 when identical).
    pub psnr: f64,
}

/// Compare `frame` with `reference`.
pub fn metrics(frame: &Render, reference: &Render) -> Metrics {
    let n = frame.pixels.len().max(1) as f64;
    let mut evals: Vec<u32> = frame.pixels.iter().map(|p| p.evals).collect();
    evals.sort_unstable();
    let mut m = Metrics {
        evals_mean: evals.iter().map(|&e| f64::from(e)).sum::<f64>() / n,
        evals_p99: evals
            .get(((evals.len() as f64 * 0.99).ceil() as usize).saturating_sub(1))
            .copied()
            .unwrap_or(0),
        evals_max: evals.last().copied().unwrap_or(0),
        steps_mean: frame.pixels.iter().map(|p| f64::from(p.steps)).sum::<f64>() / n,
        step_limit_pct: 100.0 * frame.pixels.iter().filter(|p| p.step_limit).count() as f64 / n,
        ..Metrics::default()
    };
    let (mut both, mut mismatch, mut se) = (0usize, 0usize, 0.0f64);
    for (p, r) in frame.pixels.iter().zip(&reference.pixels) {
        let d = (p.colour - r.colour).as_dvec3();
        se += d.length_squared() / 3.0;
        match (p.t, r.t) {
            (Some(t), Some(tr)) => {
                both += 1;
                let e = f64::from((t - tr).abs()) / f64::from(tr).max(1e-6);
                m.depth_err_mean += e;
                m.depth_err_max = m.depth_err_max.max(e);
                let c = f64::from(p.n.dot(r.n)).clamp(-1.0, 1.0);
                let a = c.acos().to_degrees();
                m.normal_err_mean += a;
                m.normal_err_max = m.normal_err_max.max(a);
            }
            (None, None) => {}
            _ => mismatch += 1,
        }
    }
    if both > 0 {
        m.depth_err_mean /= both as f64;
        m.normal_err_mean /= both as f64;
    }
    m.mismatch_pct = 100.0 * mismatch as f64 / n;
    let mse = se / n;
    m.psnr = if mse > 0.0 {
        (10.0 * (1.0 / mse).log10()).min(99.0)
    } else {
        99.0
    };
    m
}
