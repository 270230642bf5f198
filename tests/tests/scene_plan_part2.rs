//! Part 2's effects in the render plan: ambient occlusion and anti-aliasing cost exactly
//! their own work, and nothing when a scene does not ask for them.
//!
//! As in `scene_plan.rs`, every expectation follows from how the work is defined: AO
//! evaluates the SDF `samples` times per shaded surface point and marches nothing;
//! supersampling casts `n` primary rays per pixel; adaptive supersampling casts the pattern's
//! rays only in the pixels its mask marks. Counters are integers: comparisons are exact.

use glam::Vec3;
use sdf_app::{render_scene, render_shader, Counters, Frame};
use sdf_core::antialias::{
    adaptive_mask, edge_pixels, mean_abs_error, AaMethod, Pattern, Refine, Supersample,
};
use sdf_core::occlusion::AmbientOcclusion;
use sdf_core::primitives::sd_sphere;
use sdf_core::render::{RenderPlan, SceneShader};
use sdf_core::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use sdf_core::scenes::{BasicObjects, BooleansScene, MirrorRoom, OcclusionScene, PbrPlayground};
use sdf_core::{Camera, MarchSettings, NormalMethod, Sdf};

const W: u32 = 160;
const H: u32 = 90;

fn render<S: Sdf>(scene: &Scene<S>) -> (Frame, Counters) {
    scene.validate().expect("test scenes are valid");
    let mut frame = Frame::new(W, H);
    let c = render_scene(&mut frame, scene, false);
    (frame, c)
}

fn primary_part(c: &Counters) -> (u64, u64, u32, u64, u64, u64, u64, u64) {
    (
        c.primary_rays,
        c.primary_steps,
        c.primary_steps_max,
        c.hits,
        c.misses,
        c.step_limits,
        c.near_hits,
        c.other_outcomes,
    )
}

#[test]
fn scenes_without_ao_do_no_ao_work() {
    assert_eq!(Effects::default().ambient_occlusion, None);
    let c = [
        render(&BasicObjects::scene(
            ShadingModel::BlinnPhong,
            Shadows::Hard,
        ))
        .1,
        render(&PbrPlayground::scene(ShadingModel::Pbr)).1,
        render(&MirrorRoom::scene(0.0, 2)).1,
        render(&BooleansScene::scene(BooleansScene::default())).1,
        render(&OcclusionScene::scene(None)).1,
    ];
    for (i, c) in c.iter().enumerate() {
        assert_eq!((c.ao_points, c.ao_evals), (0, 0), "scene {i}: {c:?}");
        assert_eq!((c.aa_samples, c.aa_pixels), (0, 0), "scene {i}: {c:?}");
    }
    assert_eq!(
        RenderPlan::of(&OcclusionScene::scene(None)).ambient_occlusion,
        None
    );
}

#[test]
fn ao_costs_exactly_samples_per_shaded_point_and_nothing_else() {
    for samples in [1, 5, 16] {
        let ao = AmbientOcclusion {
            samples,
            ..OcclusionScene::AO
        };
        let with = OcclusionScene::scene(Some(ao));
        let without = OcclusionScene::scene(None);
        assert_eq!(RenderPlan::of(&with).ambient_occlusion, Some(ao));
        let (fw, cw) = render(&with);
        let (fo, co) = render(&without);
        // The march is the same; AO adds one estimate per shaded surface point (Lambert, no
        // reflections: one per hit) of `samples` evaluations, counted into sdf_evals.
        assert_eq!(primary_part(&cw), primary_part(&co));
        assert_eq!(cw.ao_points, cw.hits + cw.near_hits);
        assert_eq!(cw.ao_evals, cw.ao_points * u64::from(samples));
        assert_eq!(cw.sdf_evals, co.sdf_evals + cw.ao_evals);
        assert_eq!(
            (cw.shadow_rays, cw.reflection_rays),
            (co.shadow_rays, co.reflection_rays)
        );
        assert_ne!(fw, fo, "AO must darken something");
    }
}

#[test]
fn ao_is_not_computed_for_flat_shading() {
    let mut s = OcclusionScene::scene(Some(OcclusionScene::AO));
    s.effects.shading = ShadingModel::Flat;
    assert_eq!(RenderPlan::of(&s).ambient_occlusion, None);
    let (_, c) = render(&s);
    assert_eq!((c.ao_points, c.ao_evals), (0, 0));
}

#[test]
fn ao_is_one_on_the_open_floor_and_lower_in_the_corner() {
    let ao = OcclusionScene::AO;
    let s = OcclusionScene;
    let open = sdf_core::occlusion::ambient_occlusion(&s, OcclusionScene::OPEN_FLOOR, Vec3::Y, &ao);
    let corner = sdf_core::occlusion::ambient_occlusion(&s, OcclusionScene::CORNER, Vec3::Y, &ao);
    let under_sphere = sdf_core::occlusion::ambient_occlusion(
        &s,
        OcclusionScene::SPHERE_CENTRE * Vec3::new(1.0, 0.0, 1.0) + Vec3::new(0.3, 0.0, 0.0),
        Vec3::Y,
        &ao,
    );
    assert!((open - 1.0).abs() < 1e-4, "{open}");
    assert!(corner < 0.5, "{corner}");
    assert!(under_sphere < 0.8, "{under_sphere}");
}

/// One sphere in front of the sky, lit by one light.
fn one_sphere() -> Scene<impl Sdf> {
    Scene {
        sdf: |p: Vec3| sd_sphere(p, 1.0),
        materials: vec![Material::matte(Vec3::new(0.1, 0.1, 0.12))],
        lights: vec![Light::directional(
            Vec3::new(-0.4, 0.8, -0.5),
            Vec3::ONE,
            1.0,
            Shadows::None,
        )],
        camera: Camera::look_at(Vec3::new(0.0, 0.0, -4.0), Vec3::ZERO, Vec3::Y, 1.5).unwrap(),
        march: MarchSettings::default(),
        normals: NormalMethod::Central,
        effects: Effects {
            shading: ShadingModel::Lambert,
            ..Effects::default()
        },
    }
}

#[test]
fn supersampling_casts_n_rays_per_pixel() {
    let scene = one_sphere();
    let shader = SceneShader::new(&scene);
    let pixels = u64::from(W * H);
    for pattern in [Pattern::Grid(2), Pattern::Grid(3), Pattern::RotatedGrid] {
        let mut f = Frame::new(W, H);
        let c = render_shader(&mut f, &Supersample::new(&shader, pattern), false);
        let n = u64::from(pattern.count());
        assert_eq!(c.primary_rays, pixels * n, "{pattern:?}");
        assert_eq!(c.aa_samples, pixels * (n - 1));
        assert_eq!(c.aa_pixels, pixels);
        assert_eq!(c.nonfinite_pixels, 0);
    }
}

/// Adaptive supersampling: (frame, counters, mask).
fn adaptive<S: Sdf>(scene: &Scene<S>, threshold: f32) -> (Frame, Counters, Vec<bool>) {
    let shader = SceneShader::new(scene);
    let mut f = Frame::new(W, H);
    let c1 = render_shader(&mut f, &shader, false);
    let mask = adaptive_mask(&f.pixels, W, H, threshold);
    let first = f.pixels.clone();
    let refine = Refine {
        inner: &shader,
        first: &first,
        mask: &mask,
        offsets: &Pattern::RotatedGrid.offsets(),
    };
    let c = c1.merge(render_shader(&mut f, &refine, false));
    (f, c, mask)
}

fn supersampled<S: Sdf>(scene: &Scene<S>, pattern: Pattern) -> (Frame, Counters) {
    let shader = SceneShader::new(scene);
    let mut f = Frame::new(W, H);
    let c = render_shader(&mut f, &Supersample::new(&shader, pattern), false);
    (f, c)
}

#[test]
fn adaptive_refines_only_the_silhouette_and_matches_full_supersampling() {
    let scene = one_sphere();
    let (fa, ca, mask) = adaptive(&scene, sdf_core::antialias::DEFAULT_THRESHOLD);
    let refined = mask.iter().filter(|&&m| m).count() as u64;
    let pixels = u64::from(W * H);
    assert_eq!(ca.aa_pixels, refined);
    assert_eq!(ca.aa_samples, 4 * refined);
    assert_eq!(ca.primary_rays, pixels + ca.aa_samples);
    assert!(
        refined > 0 && refined * 10 < pixels,
        "refined {refined} of {pixels}"
    );
    // Every silhouette pixel (centre ray hits, a 4-neighbour's misses) is refined.
    let cam = scene.camera;
    let hit = |x: u32, y: u32| {
        let r = cam.ray_for_pixel(x, y, W, H);
        sdf_core::analytic::ray_sphere(&r, Vec3::ZERO, 1.0).is_some()
    };
    let mut silhouette = 0;
    for y in 1..H - 1 {
        for x in 1..W - 1 {
            if hit(x, y) && !(hit(x - 1, y) && hit(x + 1, y) && hit(x, y - 1) && hit(x, y + 1)) {
                silhouette += 1;
                assert!(
                    mask[(y * W + x) as usize],
                    "silhouette pixel ({x}, {y}) not refined"
                );
            }
        }
    }
    assert!(silhouette > 50, "{silhouette}");
    // Edge error against 16 x 16 supersampling: adaptive is close to full rotated-grid
    // supersampling at a fraction of its rays, and far better than one ray per pixel.
    let (reference, _) = supersampled(&scene, Pattern::Grid(16));
    let edges = edge_pixels(&reference.pixels, W, H, 0.05);
    let (full, cf) = supersampled(&scene, Pattern::RotatedGrid);
    let (none, _) = supersampled(&scene, Pattern::Grid(1));
    let e_adaptive = mean_abs_error(&fa.pixels, &reference.pixels, &edges);
    let e_full = mean_abs_error(&full.pixels, &reference.pixels, &edges);
    let e_none = mean_abs_error(&none.pixels, &reference.pixels, &edges);
    eprintln!(
        "edge error (levels): none {e_none:.2}, adaptive {e_adaptive:.2} ({} rays), rgss {e_full:.2} ({} rays)",
        ca.primary_rays, cf.primary_rays
    );
    assert!(
        e_adaptive <= e_full * 1.25 + 0.5,
        "{e_adaptive} vs {e_full}"
    );
    assert!(e_adaptive < 0.6 * e_none, "{e_adaptive} vs {e_none}");
    assert!(ca.primary_rays * 3 < cf.primary_rays);
}

#[test]
fn cone_coverage_blends_only_at_silhouettes_and_lowers_the_edge_error() {
    let scene = one_sphere();
    let mut fc = Frame::new(W, H);
    let cc = render_shader(
        &mut fc,
        &sdf_core::antialias::ConeShader::new(SceneShader::new(&scene)),
        false,
    );
    let (none, cn) = supersampled(&scene, Pattern::Grid(1));
    // No extra rays; the same march (Hart's loop with the same settings) as one ray per pixel.
    assert_eq!(cc.primary_rays, cn.primary_rays);
    assert_eq!(cc.aa_samples, 0);
    assert_eq!(cc.primary_steps, cn.primary_steps);
    assert!(
        cc.aa_pixels > 0 && cc.aa_pixels * 10 < u64::from(W * H),
        "{cc:?}"
    );
    let (reference, _) = supersampled(&scene, Pattern::Grid(16));
    let edges = edge_pixels(&reference.pixels, W, H, 0.05);
    let e_cone = mean_abs_error(&fc.pixels, &reference.pixels, &edges);
    let e_none = mean_abs_error(&none.pixels, &reference.pixels, &edges);
    eprintln!("edge error (levels): none {e_none:.2}, cone {e_cone:.2}");
    assert!(e_cone < e_none, "{e_cone} vs {e_none}");
    assert_eq!(AaMethod::parse("cone"), Ok(AaMethod::Cone));
}
