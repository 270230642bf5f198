//! `sdf trace`: one ray, every step of its march.

use clap::Args;
use glam::Vec3;
use sdf_core::march::march_traced;
use sdf_core::normals::{gradient, DEFAULT_NORMAL_STEP};
use sdf_core::scenes::NamedScene;
use sdf_core::{MarchSettings, NormalMethod, Ray, Sdf};
use serde::Serialize;

/// Flags of `sdf trace`.
#[derive(Args, Debug)]
pub struct TraceArgs {
    /// Scene to trace: sphere, plane, box, cylinder, torus, basic-objects, lighting, shadows,
    /// mirror-room, booleans, terrain, domain, occlusion, antialias.
    #[arg(long)]
    scene: String,
    /// Ray origin as X,Y,Z.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    origin: Vec3,
    /// Ray direction as X,Y,Z (normalised by the tool).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    dir: Vec3,
    /// Surface threshold.
    #[arg(long, default_value_t = MarchSettings::default().epsilon)]
    epsilon: f32,
    /// Step budget.
    #[arg(long, default_value_t = MarchSettings::default().max_steps)]
    max_steps: u32,
    /// Distance past which the ray is a miss.
    #[arg(long, default_value_t = MarchSettings::default().max_distance)]
    max_distance: f32,
    /// Fraction of the distance each step moves (1 = Hart's textbook loop).
    #[arg(long, default_value_t = 1.0)]
    step_factor: f32,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// Parse `X,Y,Z` into a vector; each part must be a finite number.
fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("expected three numbers X,Y,Z, got `{s}`"));
    }
    let mut v = [0.0_f32; 3];
    for (slot, part) in v.iter_mut().zip(&parts) {
        *slot = part
            .parse()
            .map_err(|_| format!("`{part}` is not a number (in `{s}`)"))?;
        if !slot.is_finite() {
            return Err(format!("`{part}` is not a finite number (in `{s}`)"));
        }
    }
    Ok(Vec3::from_array(v))
}

/// The JSON answer of `sdf trace --json`.
#[derive(Serialize, Debug)]
struct TraceReport {
    scene: &'static str,
    origin: [f32; 3],
    dir: [f32; 3],
    outcome: &'static str,
    t: f32,
    steps: u32,
    evals: u32,
    point: [f32; 3],
    normal: Option<[f32; 3]>,
    material: Option<u16>,
    distance: f32,
    trace: Vec<[f32; 2]>,
}

/// Run `sdf trace`.
pub fn run(args: &TraceArgs) -> Result<(), String> {
    let scene = NamedScene::from_name(&args.scene)?;
    let settings = MarchSettings {
        epsilon: args.epsilon,
        relative_epsilon: 0.0,
        max_steps: args.max_steps,
        max_distance: args.max_distance,
        step_factor: args.step_factor,
        relaxation: 1.0,
    };
    settings.validate()?;
    let ray = Ray::new(args.origin, args.dir)
        .ok_or_else(|| format!("--dir must be a non-zero finite vector, got {}", args.dir))?;

    let mut trace = Vec::new();
    let result = march_traced(&scene, &ray, &settings, |t, d| trace.push([t, d]));
    let point = ray.at(result.t);
    let (normal, material) = if result.is_hit() {
        let g = gradient(&scene, point, NormalMethod::Central, DEFAULT_NORMAL_STEP);
        let n = g.try_normalize().map(|n| n.to_array());
        (n, Some(scene.sample(point).material))
    } else {
        (None, None)
    };
    let report = TraceReport {
        scene: scene.name(),
        origin: ray.origin.to_array(),
        dir: ray.dir.to_array(),
        outcome: result.outcome.name(),
        t: result.t,
        steps: result.steps,
        evals: result.evals,
        point: point.to_array(),
        normal,
        material,
        distance: result.distance,
        trace,
    };
    if args.json {
        let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
        println!("{json}");
    } else {
        print_table(&report);
    }
    Ok(())
}

fn print_table(r: &TraceReport) {
    let [ox, oy, oz] = r.origin;
    let [dx, dy, dz] = r.dir;
    println!(
        "scene {}  origin ({ox}, {oy}, {oz})  dir ({dx:.6}, {dy:.6}, {dz:.6})",
        r.scene
    );
    println!("{:>6}  {:>14}  {:>14}", "step", "t", "distance");
    for (i, [t, d]) in r.trace.iter().enumerate() {
        println!("{:>6}  {:>14.6}  {:>14.6e}", i + 1, t, d);
    }
    let [px, py, pz] = r.point;
    print!(
        "{} after {} steps at t = {:.6}, point ({px:.6}, {py:.6}, {pz:.6})",
        r.outcome, r.steps, r.t
    );
    if let Some([nx, ny, nz]) = r.normal {
        print!(", normal ({nx:.4}, {ny:.4}, {nz:.4})");
    }
    println!();
}
