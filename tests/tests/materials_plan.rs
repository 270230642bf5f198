//! Chapter 13's procedural materials in the render plan: plain materials never reach the
//! pattern code, a procedural one is evaluated exactly once per shaded surface point of its
//! object, and the pattern changes colours, not geometry.

use sdf_app::{render_scene, Counters, Frame};
use sdf_core::march::{march, Outcome};
use sdf_core::procedural::ProceduralKind;
use sdf_core::scene::{Scene, ShadingModel, Shadows};
use sdf_core::scenes::{BasicObjects, BooleansScene, MaterialsScene, PbrPlayground};
use sdf_core::Sdf;

const W: u32 = 160;
const H: u32 = 90;

fn render<S: Sdf>(scene: &Scene<S>) -> (Frame, Counters) {
    scene.validate().unwrap();
    let mut f = Frame::new(W, H);
    let c = render_scene(&mut f, scene, false);
    (f, c)
}

/// Primary rays shaded as a surface whose material id is procedural (ids 2..=6), counted by
/// marching every pixel again.
fn procedural_surface_pixels(scene: &Scene<MaterialsScene>) -> u64 {
    let mut n = 0;
    for y in 0..H {
        for x in 0..W {
            let ray = scene.camera.ray_for_pixel(x, y, W, H);
            let r = march(&scene.sdf, &ray, &scene.march);
            let shaded = r.outcome == Outcome::Hit
                || r.outcome == Outcome::StepLimit && r.distance.abs() <= 0.01 * r.t.max(1.0);
            if shaded && scene.sdf.sample(ray.at(r.t)).material >= 2 {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn plain_scenes_never_evaluate_a_pattern() {
    let (_, a) = render(&BasicObjects::scene(
        ShadingModel::Pbr,
        Shadows::Soft { k: 8.0 },
    ));
    let (_, b) = render(&PbrPlayground::scene(ShadingModel::Pbr));
    let (_, c) = render(&BooleansScene::scene(BooleansScene::default()));
    for k in [a, b, c] {
        assert_eq!(k.procedural_shades, 0);
    }
}

#[test]
fn each_procedural_surface_point_is_shaded_once() {
    let s = MaterialsScene::scene(MaterialsScene::KINDS, true, 0.9);
    let (_, c) = render(&s);
    assert_eq!(c.procedural_shades, procedural_surface_pixels(&s));
    assert!(c.procedural_shades > u64::from(W * H) / 10);
}

#[test]
fn patterns_change_colours_not_geometry() {
    let with = MaterialsScene::scene(MaterialsScene::KINDS, true, 0.9);
    let mut plain = with.clone();
    for m in &mut plain.materials {
        m.procedural = None;
    }
    let (fp, cp) = render(&with);
    let (fq, cq) = render(&plain);
    assert_eq!(cq.procedural_shades, 0);
    let geometry = |c: &Counters| {
        (
            c.primary_rays,
            c.primary_steps,
            c.hits,
            c.misses,
            c.sdf_evals - c.shadow_evals,
        )
    };
    assert_eq!(geometry(&cp), geometry(&cq));
    assert_ne!(fp, fq);
    // Every kind on every object renders without a NaN pixel, bump on and off.
    for k in ProceduralKind::ALL {
        for bump in [false, true] {
            let (_, c) = render(&MaterialsScene::scene([k; 5], bump, 2.0));
            assert_eq!(c.nonfinite_pixels, 0, "{k:?} bump {bump}");
        }
    }
}

#[test]
fn bump_mapping_changes_only_the_leather() {
    let on = MaterialsScene::scene(MaterialsScene::KINDS, true, 0.9);
    let off = MaterialsScene::scene(MaterialsScene::KINDS, false, 0.9);
    let (f_on, _) = render(&on);
    let (f_off, _) = render(&off);
    // Pixels that differ all show the leather object (id 6 in the default order).
    let mut differing = 0;
    for y in 0..H {
        for x in 0..W {
            if f_on.rgb(x, y) == f_off.rgb(x, y) {
                continue;
            }
            differing += 1;
            let ray = on.camera.ray_for_pixel(x, y, W, H);
            let r = march(&on.sdf, &ray, &on.march);
            let id = on.sdf.sample(ray.at(r.t)).material;
            // The leather's shadow on the floor moves with its bumped normals only through
            // the shadow ray's origin offset, which is below a pixel; allow the floor too.
            assert!(
                id == 6 || id == MaterialsScene::FLOOR,
                "pixel {x},{y} id {id}"
            );
        }
    }
    assert!(differing > 100, "{differing}");
}
