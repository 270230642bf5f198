//! `sdf accuracy`: what accuracy costs in time.
//!
//! For every scene, march method and epsilon it renders a frame, times it (median of
//! `--repeats` renders, rows in parallel) and compares it with a reference that is more
//! accurate than anything measured: closed-form intersections for `sphere-plane` and
//! `grazing-plane`, otherwise a march with epsilon 1e-7, 20000 steps and step factor 0.5
//! followed by bisection on the sign of the SDF. Outputs `accuracy.csv`, `accuracy.md` and
//! PNG plots into `--out`.
//!
//! The `terrain` scene is marched with `march_terrain` (methods `terrain-bounded` and
//! `terrain-bisection`) against the bounded terrain march at epsilon 1e-6 + 1e-6·t with
//! 200000 steps (see [`terrain`]). When `basic-objects` is swept, the normal-method table
//! (forward / central / tetrahedron × h) goes into `normals.csv` and a section of
//! `accuracy.md` (see [`normals`]).
//!
//! The `footprint` method stops when `d < pixel_radius · t` with
//! `pixel_radius = (2 / height) / zoom · 0.5`, the half-angle of one pixel (1e-6 floor);
//! it is not swept over epsilon.

mod antialias;
mod measure;
mod normals;
mod occlusion;
mod plots;
mod scenes;
mod terrain;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use measure::{metrics, pixel_radius, render, render_reference, timed, Method, Metrics};
use scenes::AccScene;

/// Epsilons of the full sweep.
pub const EPSILONS: [f32; 6] = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6];
/// Epsilons of `--quick`.
pub const QUICK_EPSILONS: [f32; 3] = [1e-1, 1e-3, 1e-5];

/// Flags of `sdf accuracy`.
#[derive(Args, Debug)]
pub struct AccuracyArgs {
    /// Output folder for accuracy.csv, accuracy.md and the plots (created if missing).
    #[arg(long, default_value = "accuracy-out")]
    out: PathBuf,
    /// Small sweep for CI: 2 scenes (sphere-plane, grazing-plane), epsilons 1e-1, 1e-3, 1e-5, 160x90, 1 repeat.
    #[arg(long)]
    quick: bool,
    /// Comma-separated scenes: sphere-plane, grazing-plane, thin-torus, basic-objects, booleans,
    /// lighting, mirror-room, terrain.
    #[arg(long, value_delimiter = ',')]
    scenes: Vec<String>,
    /// Image width (default 320; 160 with --quick).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=8192))]
    width: Option<u32>,
    /// Image height (default 180; 90 with --quick).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=8192))]
    height: Option<u32>,
    /// Renders timed per combination; the median is reported (default 3; 1 with --quick).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1000))]
    repeats: Option<u32>,
    /// Comma-separated sweeps: march (methods x epsilons over --scenes), occlusion (AO sample
    /// count 1..=16, chapter 9), antialias (AA methods vs 16x16 supersampling, chapter 10, at
    /// half the width and height). Default: all three; with --quick, march only.
    #[arg(long, value_delimiter = ',')]
    sweeps: Vec<String>,
}

/// Which sweeps `sdf accuracy` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sweeps {
    /// March methods and epsilons over the scenes.
    pub march: bool,
    /// Ambient-occlusion sample count.
    pub occlusion: bool,
    /// Anti-aliasing methods.
    pub antialias: bool,
}

impl Sweeps {
    /// The sweeps named in `names` (all three when empty; march only with `quick`).
    pub fn parse(names: &[String], quick: bool) -> Result<Sweeps, String> {
        if names.is_empty() {
            return Ok(Sweeps {
                march: true,
                occlusion: !quick,
                antialias: !quick,
            });
        }
        let mut s = Sweeps {
            march: false,
            occlusion: false,
            antialias: false,
        };
        for n in names {
            match n.trim() {
                "march" => s.march = true,
                "occlusion" => s.occlusion = true,
                "antialias" => s.antialias = true,
                other => {
                    return Err(format!(
                        "unknown sweep `{other}`; known sweeps: march, occlusion, antialias"
                    ))
                }
            }
        }
        Ok(s)
    }
}

/// Run the part 2 sweeps `sweeps` asks for (occlusion, antialias) into `args.out`.
fn run_part2(args: &AccuracyArgs, sweeps: Sweeps) -> Result<(), String> {
    let width = args.width.unwrap_or(if args.quick { 160 } else { 320 });
    let height = args.height.unwrap_or(if args.quick { 90 } else { 180 });
    let repeats = args.repeats.unwrap_or(if args.quick { 1 } else { 3 });
    if sweeps.occlusion || sweeps.antialias {
        prepare_out(&args.out)?;
    }
    if sweeps.occlusion {
        print!("{}", occlusion::run(&args.out, width, height, repeats)?);
        println!(
            "wrote occlusion.csv, occlusion.md and 2 plots to {}",
            args.out.display()
        );
    }
    if sweeps.antialias {
        let (w, h) = ((width / 2).max(1), (height / 2).max(1));
        print!("{}", antialias::run(&args.out, w, h, repeats)?);
        println!(
            "wrote antialias.csv, antialias.md and 2 plots to {}",
            args.out.display()
        );
    }
    Ok(())
}

/// One measured combination.
#[derive(Clone, Debug)]
pub struct Row {
    /// Scene name.
    pub scene: &'static str,
    /// Method name.
    pub method: String,
    /// Absolute epsilon (the floor, for footprint).
    pub epsilon: f32,
    /// Relative epsilon (pixel radius for footprint, else 0).
    pub relative_epsilon: f32,
    /// Median milliseconds per frame.
    pub ms: f64,
    /// Metrics against the reference.
    pub m: Metrics,
}

/// Run `sdf accuracy`.
pub fn run(args: &AccuracyArgs) -> Result<(), String> {
    let sweeps = Sweeps::parse(&args.sweeps, args.quick)?;
    if !sweeps.march {
        return run_part2(args, sweeps);
    }
    let scenes: Vec<AccScene> = if args.scenes.is_empty() {
        if args.quick {
            AccScene::QUICK.to_vec()
        } else {
            AccScene::ALL.to_vec()
        }
    } else {
        args.scenes
            .iter()
            .map(|s| AccScene::from_name(s.trim()))
            .collect::<Result<_, _>>()?
    };
    let epsilons: &[f32] = if args.quick {
        &QUICK_EPSILONS
    } else {
        &EPSILONS
    };
    let width = args.width.unwrap_or(if args.quick { 160 } else { 320 });
    let height = args.height.unwrap_or(if args.quick { 90 } else { 180 });
    let repeats = args.repeats.unwrap_or(if args.quick { 1 } else { 3 });
    prepare_out(&args.out)?;

    let combos = |scene: AccScene| -> Vec<(Method, f32)> {
        scene
            .methods()
            .iter()
            .flat_map(|&m| match m {
                Method::Footprint => vec![(m, measure::FOOTPRINT_FLOOR)],
                _ => epsilons.iter().map(|&e| (m, e)).collect(),
            })
            .collect()
    };
    let total: u64 = scenes.iter().map(|&s| combos(s).len() as u64 + 1).sum();
    let bar = if args.quick {
        ProgressBar::hidden()
    } else {
        ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed_precise} {msg}")
            .map_err(|e| e.to_string())?,
    );

    // Warm up the thread pool and caches once, so the first timed combination is not penalised.
    if let Some(&first) = scenes.first() {
        drop(render(first, Method::Textbook, 1e-3, width, height));
    }
    let mut rows = Vec::new();
    let mut normal_rows = Vec::new();
    for &scene in &scenes {
        bar.set_message(format!("{} reference", scene.name()));
        let reference = render_reference(scene, width, height);
        bar.inc(1);
        if scene == normals::SCENE {
            normal_rows = normals::measure(&reference, width, height);
        }
        let pr = pixel_radius(&scene.camera(), height);
        for (method, eps) in combos(scene) {
            bar.set_message(format!("{} {} {eps:e}", scene.name(), method.name()));
            let (ms, frame) = timed(repeats, || render(scene, method, eps, width, height));
            let settings = method.settings(eps, pr);
            rows.push(Row {
                scene: scene.name(),
                method: method.name(),
                epsilon: settings.epsilon,
                relative_epsilon: settings.relative_epsilon,
                ms,
                m: metrics(&frame, &reference),
            });
            bar.inc(1);
        }
    }
    bar.finish_and_clear();

    let csv = csv(&rows, width, height);
    write_text(&args.out.join("accuracy.csv"), &csv)?;
    let mut md = markdown(&rows, &scenes, width, height, repeats);
    if !normal_rows.is_empty() {
        md.push_str(&normals::markdown(&normal_rows));
        write_text(
            &args.out.join("normals.csv"),
            &normals::csv(&normal_rows, width, height),
        )?;
    }
    write_text(&args.out.join("accuracy.md"), &md)?;
    let plots = plots::write(&args.out, &rows, &scenes)?;
    print!("{md}");
    println!(
        "wrote {} rows to {} ({} plots)",
        rows.len(),
        args.out.display(),
        plots
    );
    run_part2(args, sweeps)
}

/// Create the output folder, failing clearly when it cannot be written.
fn prepare_out(out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out)
        .map_err(|e| format!("cannot create output folder {}: {e}", out.display()))?;
    sdf_app::output::check_writable(&out.join("accuracy.csv"))
}

fn write_text(path: &Path, text: &str) -> Result<(), String> {
    sdf_app::output::write_atomic(path, |w| w.write_all(text.as_bytes()))
}

/// The CSV header.
pub const CSV_HEADER: &str = "scene,method,epsilon,relative_epsilon,width,height,ms_per_frame,\
evals_per_px_mean,evals_per_px_p99,evals_per_px_max,steps_per_px_mean,step_limit_pct,\
hit_mismatch_pct,depth_rel_err_mean,depth_rel_err_max,normal_err_deg_mean,normal_err_deg_max,\
psnr_db";

fn csv(rows: &[Row], width: u32, height: u32) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let m = &r.m;
        let _ = writeln!(
            s,
            "{},{},{:e},{:e},{width},{height},{:.3},{:.3},{},{},{:.3},{:.3},{:.4},{:e},{:e},{:.4},{:.4},{:.2}",
            r.scene,
            r.method,
            r.epsilon,
            r.relative_epsilon,
            r.ms,
            m.evals_mean,
            m.evals_p99,
            m.evals_max,
            m.steps_mean,
            m.step_limit_pct,
            m.mismatch_pct,
            m.depth_err_mean,
            m.depth_err_max,
            m.normal_err_mean,
            m.normal_err_max,
            m.psnr
        );
    }
    s
}

fn markdown(rows: &[Row], scenes: &[AccScene], width: u32, height: u32, repeats: u32) -> String {
    let mut s = String::from("# sdf accuracy\n\n");
    let _ = writeln!(
        s,
        "{width}x{height}, median of {repeats} render(s). Evaluations include the 6 of the \
         central-difference normal on a hit (terrain: the 1 of the analytic fbm gradient, and \
         evaluations are height evaluations). Errors against the reference over pixels both \
         hit; footprint epsilon is relative (pixel half-angle) over a 1e-6 floor.\n"
    );
    for scene in scenes {
        let reference = scene.reference_name();
        let _ = writeln!(s, "## {} (reference: {reference})\n", scene.name());
        s.push_str(
            "| method | epsilon | ms/frame | evals/px mean | p99 | max | steps/px | step limit % \
             | mismatch % | depth err mean | depth err max | normal err mean ° | normal err max ° \
             | PSNR dB |\n",
        );
        s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        for r in rows.iter().filter(|r| r.scene == scene.name()) {
            let m = &r.m;
            let eps = if r.relative_epsilon > 0.0 {
                format!("{:.2e}·t", r.relative_epsilon)
            } else {
                format!("{:.0e}", r.epsilon)
            };
            let _ = writeln!(
                s,
                "| {} | {eps} | {:.2} | {:.1} | {} | {} | {:.1} | {:.2} | {:.3} | {:.2e} | {:.2e} | {:.3} | {:.2} | {:.1} |",
                r.method,
                r.ms,
                m.evals_mean,
                m.evals_p99,
                m.evals_max,
                m.steps_mean,
                m.step_limit_pct,
                m.mismatch_pct,
                m.depth_err_mean,
                m.depth_err_max,
                m.normal_err_mean,
                m.normal_err_max,
                m.psnr
            );
        }
        s.push('\n');
    }
    s
}
