//! Criterion bench: a scene loaded from its `.ron` file against the same scene written in
//! Rust code. `cargo bench -p sdf-scene --bench scene_eval`.
//!
//! Two measurements per scene, both on one thread (the machine is shared; one thread keeps
//! the figures comparable): marching 16 384 primary rays with the SDF alone (each evaluation
//! depends on the one before, as in a render), and a whole 320x180 frame through
//! `SceneShader` (normals, shadows, reflections).
//! After criterion's own figures the bench prints the file / code ratio of each (fastest of
//! alternating timings), the figure the lead asked for: aim within 1.5x.

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use sdf_app::{render_scene, Frame};
use sdf_core::scene::Scene;
use sdf_core::{march, MarchSettings, Ray, Sdf};

const W: u32 = 320;
const H: u32 = 180;
const RAYS: usize = 16_384;

fn file(rel: &str) -> sdf_scene::SceneFile {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    sdf_scene::load(&root.join(rel)).unwrap_or_else(|e| panic!("{e}"))
}

/// Rays through a grid of pixels of `scene`'s camera.
fn rays<S>(scene: &Scene<S>) -> Vec<Ray> {
    (0..RAYS)
        .map(|i| {
            let x = (i * 7919) as u32 % W;
            let y = (i * 104_729) as u32 % H;
            scene.camera.ray_for_pixel(x, y, W, H)
        })
        .collect()
}

/// March every ray through `sdf` (one thread): each evaluation depends on the one before,
/// as in a render, so no batch of independent points gets vectorised. Returns the
/// evaluations made.
fn march_all<S: Sdf>(sdf: &S, rays: &[Ray], settings: &MarchSettings) -> u64 {
    rays.iter()
        .map(|r| u64::from(march(sdf, r, settings).evals))
        .sum()
}

/// The fastest of `reps` alternating timings of `a` and `b` (ms): on a shared machine the
/// minimum is the figure least disturbed by other work.
fn min_ms_pair(mut a: impl FnMut(), mut b: impl FnMut(), reps: usize) -> (f64, f64) {
    let time = |f: &mut dyn FnMut()| {
        let s = Instant::now();
        f();
        s.elapsed().as_secs_f64() * 1e3
    };
    let (mut ta, mut tb) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..reps {
        ta = ta.min(time(&mut a));
        tb = tb.min(time(&mut b));
    }
    (ta, tb)
}

fn compare<S: Sdf>(c: &mut Criterion, name: &str, rel: &str, code: &Scene<S>) {
    let file = file(rel);
    let rays = rays(code);
    let m = code.march;
    let evals = march_all(&code.sdf, &rays, &m);
    assert_eq!(
        evals,
        march_all(&file.scene.sdf, &rays, &m),
        "{name}: same marches"
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut frame = Frame::new(W, H);
    c.bench_function(&format!("{name}/march/code"), |b| {
        b.iter(|| march_all(&code.sdf, black_box(&rays), &m))
    });
    c.bench_function(&format!("{name}/march/file"), |b| {
        b.iter(|| march_all(&file.scene.sdf, black_box(&rays), &m))
    });
    c.bench_function(&format!("{name}/frame/code"), |b| {
        b.iter(|| render_scene(&mut frame, code, false))
    });
    c.bench_function(&format!("{name}/frame/file"), |b| {
        b.iter(|| render_scene(&mut frame, &file.scene, false))
    });
    let (e_code, e_file) = min_ms_pair(
        || {
            black_box(march_all(&code.sdf, &rays, &m));
        },
        || {
            black_box(march_all(&file.scene.sdf, &rays, &m));
        },
        31,
    );
    let mut frame2 = Frame::new(W, H);
    let (f_code, f_file) = pool.install(|| {
        min_ms_pair(
            || {
                black_box(render_scene(&mut frame, code, false));
            },
            || {
                black_box(render_scene(&mut frame2, &file.scene, false));
            },
            7,
        )
    });
    println!(
        "RATIO {name}: {} ops; march {RAYS} rays ({evals} evals): code {:.1} ns/eval, file {:.1} ns/eval, \
         file/code {:.2}x; frame {W}x{H} on 1 thread: code {f_code:.1} ms, file {f_file:.1} ms, file/code {:.2}x",
        file.scene.sdf.ops.len(),
        e_code * 1e6 / evals as f64,
        e_file * 1e6 / evals as f64,
        e_file / e_code,
        f_file / f_code
    );
}

fn bench(c: &mut Criterion) {
    use sdf_core::scene::{ShadingModel, Shadows};
    use sdf_core::scenes::{BasicObjects, BooleansScene, MirrorRoom, PbrPlayground};
    compare(
        c,
        "basic-objects",
        "chapters/02-3d/scenes/basic-objects.ron",
        &BasicObjects::scene(ShadingModel::BlinnPhong, Shadows::Hard),
    );
    compare(
        c,
        "booleans",
        "chapters/06-booleans/scenes/booleans.ron",
        &BooleansScene::scene(BooleansScene::default()),
    );
    compare(
        c,
        "mirror-room",
        "chapters/05-reflections/scenes/mirror-room.ron",
        &MirrorRoom::scene(0.0, 2),
    );
    compare(
        c,
        "pbr-playground",
        "chapters/03-lighting/scenes/pbr-playground.ron",
        &PbrPlayground::scene(ShadingModel::Pbr),
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(15).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
