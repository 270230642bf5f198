//! The render plan: switching an effect off removes exactly its rays and its cost.
//!
//! Every expectation here is derived from how the work is defined, not from a recorded run:
//! a shadow ray is only marched for a light whose plan slot casts shadows, a reflection ray
//! only for a reflective material while bounces remain, fog is a colour mix that evaluates no
//! SDF. So turning one effect off must leave every *other* counter bit-for-bit unchanged and
//! lower `sdf_evals` by exactly the effect's own evaluations. Counters are integers, so all
//! comparisons are exact (no tolerance).

use clap::Parser;
use glam::Vec3;
use sdf_app::{render_once, render_scene, Counters, Frame};
use sdf_core::render::RenderPlan;
use sdf_core::scene::{Fog, Material, Scene, ShadingModel, Shadows};
use sdf_core::scenes::{BasicObjects, MirrorRoom, PbrPlayground};
use sdf_core::Sdf;

const W: u32 = 160;
const H: u32 = 90;

fn render<S: Sdf>(scene: &Scene<S>) -> (Frame, Counters) {
    scene.validate().expect("test scenes are valid");
    let mut frame = Frame::new(W, H);
    let c = render_scene(&mut frame, scene, false);
    (frame, c)
}

/// The counters that belong to primary rays only (march, hit classification).
fn primary_part(c: &Counters) -> (u64, u64, u32, u64, u64, u64, u64) {
    (
        c.primary_rays,
        c.primary_steps,
        c.primary_steps_max,
        c.hits,
        c.misses,
        c.step_limits,
        c.other_outcomes,
    )
}

/// `sdf_evals` minus what shadow and reflection rays spent: the primary marches plus the
/// normal and material evaluations at primary hits.
fn primary_evals(c: &Counters) -> u64 {
    c.sdf_evals - c.shadow_evals - c.reflection_evals
}

/// The evaluation bookkeeping identity: for sphere tracing a march costs one evaluation per
/// step, and each shaded primary surface (a hit, or a step-limit ray that stopped within 1 %
/// of `t` of a surface: `near_hits`) costs one material lookup plus the normal stencil,
/// unless flat shading without reflections needs no normal.
fn assert_eval_identity<S>(scene: &Scene<S>, c: &Counters, what: &str) {
    let plan = sdf_core::render::RenderPlan::of(scene);
    let needs_normal = scene.effects.shading.uses_lights() || plan.bounces > 0;
    let per_hit = 1 + if needs_normal {
        u64::from(scene.normals.evals())
    } else {
        0
    };
    assert_eq!(
        primary_evals(c),
        c.primary_steps + (c.hits + c.near_hits) * per_hit,
        "{what}: primary evaluations = steps + shaded surfaces x (material + normal stencil): {c:?}"
    );
}

#[test]
fn shadows_off_removes_exactly_the_shadow_rays_and_their_evals() {
    for mode in [
        Shadows::Hard,
        Shadows::Soft { k: 8.0 },
        Shadows::Improved { k: 16.0 },
    ] {
        let with = BasicObjects::scene(ShadingModel::BlinnPhong, mode);
        let without = BasicObjects::scene(ShadingModel::BlinnPhong, Shadows::None);
        assert_eq!(RenderPlan::of(&with).shadow_lights(), 1, "{mode:?}");
        assert_eq!(RenderPlan::of(&without).shadow_lights(), 0);

        let (fw, cw) = render(&with);
        let (fo, co) = render(&without);

        // The comparison only means something if shadows did cost something.
        assert!(
            cw.shadow_rays > 0 && cw.shadow_evals >= cw.shadow_rays,
            "{mode:?}: {cw:?}"
        );
        // One light: at most one shadow ray per shaded primary surface (none on the unlit side).
        assert!(cw.shadow_rays <= cw.hits + cw.near_hits, "{mode:?}: {cw:?}");

        assert_eq!(co.shadow_rays, 0, "{co:?}");
        assert_eq!(co.shadow_evals, 0, "{co:?}");
        assert_eq!(primary_part(&cw), primary_part(&co), "{mode:?}");
        assert_eq!(cw.reflection_rays, co.reflection_rays);
        assert_eq!(cw.reflection_evals, co.reflection_evals);
        assert_eq!(cw.reflection_rays, 0, "basic objects do not reflect");
        assert_eq!(
            cw.sdf_evals - co.sdf_evals,
            cw.shadow_evals,
            "{mode:?}: the evals difference is exactly the shadow rays' evals"
        );
        assert_eq!(cw.nonfinite_pixels + co.nonfinite_pixels, 0);
        assert_eval_identity(&with, &cw, "with shadows");
        assert_eval_identity(&without, &co, "without shadows");

        // Visibility only multiplies light by a factor in [0, 1] and every display step
        // (Reinhard, gamma, vignette) is monotone, so no channel gets brighter with shadows,
        // and some pixels (the shadows) get darker.
        let mut darker = 0;
        for (a, b) in fw.to_rgb8().iter().zip(fo.to_rgb8().iter()) {
            assert!(
                a <= b,
                "{mode:?}: a shadowed channel is brighter ({a} > {b})"
            );
            if a + 4 < *b {
                darker += 1;
            }
        }
        assert!(darker > 100, "{mode:?}: shadows are visible ({darker})");
    }
}

#[test]
fn flat_shading_casts_no_shadow_rays_even_with_shadowing_lights() {
    let flat = BasicObjects::scene(ShadingModel::Flat, Shadows::Hard);
    let plan = RenderPlan::of(&flat);
    assert_eq!(plan.lights, 0, "flat shading uses no lights");
    assert_eq!(plan.shadow_lights(), 0);
    assert!(flat.lights.iter().all(|l| l.shadows.casts()));
    let (ff, cf) = render(&flat);
    assert_eq!(cf.shadow_rays, 0, "{cf:?}");
    assert_eq!(cf.shadow_evals, 0, "{cf:?}");
    // And the shadow setting makes no difference at all to a flat render.
    let (fn_, cn) = render(&BasicObjects::scene(ShadingModel::Flat, Shadows::None));
    assert_eq!(cf, cn);
    assert_eq!(ff, fn_);
    assert_eval_identity(&flat, &cf, "flat");

    let pbr_flat = PbrPlayground::scene(ShadingModel::Flat);
    assert!(pbr_flat.lights.iter().any(|l| l.shadows.casts()));
    let (_, c) = render(&pbr_flat);
    assert_eq!((c.shadow_rays, c.shadow_evals), (0, 0), "{c:?}");
}

#[test]
fn reflections_off_removes_exactly_the_reflection_rays_and_their_evals() {
    let (f0, c0) = render(&MirrorRoom::scene(0.0, 0));
    assert_eq!(RenderPlan::of(&MirrorRoom::scene(0.0, 0)).bounces, 0);
    assert_eq!(c0.reflection_rays, 0, "{c0:?}");
    assert_eq!(c0.reflection_evals, 0, "{c0:?}");
    assert_eval_identity(&MirrorRoom::scene(0.0, 0), &c0, "0 bounces");

    for bounces in [1, 3] {
        let scene = MirrorRoom::scene(0.0, bounces);
        assert_eq!(RenderPlan::of(&scene).bounces, bounces);
        let (fb, cb) = render(&scene);
        assert!(cb.reflection_rays > 0 && cb.reflection_evals > 0, "{cb:?}");
        // Reflections never change the primary rays.
        assert_eq!(primary_part(&cb), primary_part(&c0), "{bounces} bounces");
        // Reflection hits cast shadow rays of their own, so shadows can only grow.
        assert!(cb.shadow_rays >= c0.shadow_rays);
        // The primary part of the evaluations (primary marches, normals, materials) is the
        // same: everything extra is accounted for by reflection_evals plus the shadow rays
        // of reflection hits.
        assert_eq!(primary_evals(&cb), primary_evals(&c0), "{bounces} bounces");
        assert_eq!(
            cb.sdf_evals - c0.sdf_evals,
            cb.reflection_evals + (cb.shadow_evals - c0.shadow_evals),
        );
        assert_eval_identity(&scene, &cb, "with bounces");
        // Every wall, cube and sphere reflects with weight >= 0.15 > min_weight, so every
        // primary hit casts a reflection ray; each ray casts at most `bounces` of them.
        let min_reflectivity = scene.materials[1..]
            .iter()
            .map(|m| m.reflectivity)
            .fold(f32::INFINITY, f32::min);
        assert!(min_reflectivity >= scene.effects.reflections.min_weight);
        if bounces == 1 {
            assert_eq!(
                cb.reflection_rays,
                cb.hits + cb.near_hits,
                "one bounce: one ray per shaded surface"
            );
        } else {
            assert!(cb.reflection_rays > cb.hits);
        }
        assert!(cb.reflection_rays <= cb.primary_rays * u64::from(bounces));
        assert_ne!(fb, f0, "reflections change the picture");
    }
}

#[test]
fn non_reflective_materials_plan_no_bounces_and_cast_no_reflection_rays() {
    let mut scene = MirrorRoom::scene(0.0, 3);
    for m in &mut scene.materials {
        m.reflectivity = 0.0;
    }
    let plan = RenderPlan::of(&scene);
    assert_eq!(plan.bounces, 0, "nothing reflects: no bounces planned");
    assert_eq!(plan.reflective, 0);
    let (f, c) = render(&scene);
    assert_eq!((c.reflection_rays, c.reflection_evals), (0, 0), "{c:?}");

    // Reflectivity enters nothing but the reflection weight, so this is exactly the
    // zero-bounce render of the original room: same counters, same pixels.
    let (f0, c0) = render(&MirrorRoom::scene(0.0, 0));
    assert_eq!(c, c0);
    assert_eq!(f, f0);
}

#[test]
fn fog_costs_no_evaluations_but_changes_pixels() {
    let clear = BasicObjects::scene(ShadingModel::BlinnPhong, Shadows::Hard);
    assert!(!RenderPlan::of(&clear).fog);
    let (fc, cc) = render(&clear);
    for fog in [
        Fog::Exponential {
            density: 0.12,
            colour: Vec3::new(0.6, 0.6, 0.65),
        },
        Fog::Height {
            density: 0.3,
            falloff: 0.8,
            colour: Vec3::new(0.7, 0.6, 0.5),
        },
    ] {
        let mut foggy = clear.clone();
        foggy.effects.fog = Some(fog);
        assert!(RenderPlan::of(&foggy).fog);
        let (ff, cf) = render(&foggy);
        assert_eq!(cf, cc, "{fog:?}: fog is a colour mix, it marches nothing");
        let changed = ff
            .pixels
            .iter()
            .zip(&fc.pixels)
            .filter(|(a, b)| a != b)
            .count();
        assert!(
            changed > (W * H / 10) as usize,
            "{fog:?}: fog changed only {changed} pixels"
        );
    }
}

#[test]
fn specular_mask_follows_the_materials() {
    let glossy = BasicObjects::scene(ShadingModel::BlinnPhong, Shadows::None);
    // The documented rule: a specular term exists where there is a highlight colour and a
    // positive exponent (`Material::glossy` has both, `Material::matte` neither).
    let expected: u64 = glossy
        .materials
        .iter()
        .enumerate()
        .filter(|(_, m)| m.shininess > 0.0 && m.specular.max_element() > 0.0)
        .map(|(i, _)| 1u64 << i)
        .sum();
    assert_ne!(expected, 0, "the lit basic objects have glossy materials");
    assert_eq!(RenderPlan::of(&glossy).specular, expected);
    // Only Blinn-Phong has a specular term to plan.
    for model in [ShadingModel::Flat, ShadingModel::Lambert, ShadingModel::Pbr] {
        assert_eq!(
            RenderPlan::of(&BasicObjects::scene(model, Shadows::None)).specular,
            0,
            "{model:?}"
        );
    }

    // Without any specular material the plan has no specular bits, and Blinn-Phong is then
    // Lambert: identical pixels and counters.
    let matte = |model| {
        let mut s = BasicObjects::scene(model, Shadows::Hard);
        s.materials = s
            .materials
            .iter()
            .map(|m| Material::matte(m.albedo))
            .collect();
        s
    };
    let bp = matte(ShadingModel::BlinnPhong);
    assert_eq!(RenderPlan::of(&bp).specular, 0);
    let (fb, cb) = render(&bp);
    let (fl, cl) = render(&matte(ShadingModel::Lambert));
    assert_eq!(cb, cl);
    assert_eq!(fb, fl);
}

#[test]
fn chapter_two_casts_no_shadow_or_reflection_rays() {
    let args = ch02_3d::Args::parse_from(["ch02-3d", "--width", "160", "--height", "90"]);
    let mut chapter = ch02_3d::BasicObjectsChapter::new(&args).unwrap();
    let (_, stats) = render_once(&mut chapter, &args.common);
    assert_eq!(stats.primary_rays, 160 * 90);
    assert!(stats.hits > 0 && stats.misses > 0, "{stats:?}");
    assert_eq!(stats.shadow_rays, 0, "{stats:?}");
    assert_eq!(stats.shadow_evals, 0, "{stats:?}");
    assert_eq!(stats.reflection_rays, 0, "{stats:?}");
    assert_eq!(stats.reflection_evals, 0, "{stats:?}");
    assert_eq!(stats.nonfinite_pixels, 0);
}
