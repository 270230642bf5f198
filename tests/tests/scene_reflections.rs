//! A flat mirror shows what the mirrored ray sees.
//!
//! The floor `y = 0` is a perfect mirror (reflectivity 1, black, no highlight, no Fresnel)
//! and a red matte sphere floats above it. With one bounce, a camera ray that hits the floor
//! at `p` must return exactly the radiance of the ray from `p` along its mirror image
//! `reflect(d, +y) = (d.x, -d.y, d.z)`: the floor's own colour gets weight `1 - 1 = 0`.
//!
//! ## Tolerance
//!
//! The shader's reflection ray starts where the march stopped, `δ <= ε / |d.y|` before `p`
//! along `d`, pushed `2ε` along the estimated normal. The two rays are parallel (the plane's
//! normal is exact to f32 noise), and the offset `δ d` has a component across the mirrored
//! direction of only `δ |sin 2β| <= 2ε` (`β` the elevation of `d`: `|d.y| = sin β`), so the
//! rays are at most `~4ε` apart and meet the sphere, at incidence `cos γ`, at points
//! `<= 4ε / cos γ` apart. Lambert shading then changes by at most `albedo · I · 4ε /
//! (r cos γ)`, plus the normal-estimate error at the sphere, `ε tan γ / r + 2e-4` per
//! cosine (see scene_lighting.rs).

use glam::Vec3;
use sdf_core::analytic::{ray_plane, ray_sphere};
use sdf_core::primitives::{sd_plane, sd_sphere};
use sdf_core::render::{RenderPlan, SceneShader};
use sdf_core::scene::{Effects, Light, Material, Reflections, Scene, ShadingModel, Shadows};
use sdf_core::sdf::with_materials;
use sdf_core::shadows::shadow_origin;
use sdf_core::{Camera, Counters, MarchSettings, NormalMethod, Ray, Sample, Sdf};

const FLOOR: u16 = 1;
const SPHERE: u16 = 2;
const CENTRE: Vec3 = Vec3::new(0.0, 1.3, 2.0);
const R: f32 = 1.0;
const RED: Vec3 = Vec3::new(0.9, 0.12, 0.08);
const INTENSITY: f32 = 1.0;

fn mirror_scene(floor: Material, min_weight: f32) -> Scene<impl Sdf> {
    let s = Scene {
        sdf: with_materials(|p: Vec3| {
            Sample::new(sd_plane(p, 0.0), FLOOR)
                .union(Sample::new(sd_sphere(p - CENTRE, R), SPHERE))
        }),
        materials: vec![Material::matte(Vec3::ONE), floor, Material::matte(RED)],
        lights: vec![Light::directional(
            Vec3::new(-0.4, 1.0, -0.7),
            Vec3::ONE,
            INTENSITY,
            Shadows::None,
        )],
        camera: Camera::look_at(
            Vec3::new(0.0, 1.2, -4.0),
            Vec3::new(0.0, 0.2, 2.0),
            Vec3::Y,
            1.3,
        )
        .unwrap(),
        march: MarchSettings {
            max_distance: 60.0,
            ..MarchSettings::default()
        },
        normals: NormalMethod::Central,
        effects: Effects {
            shading: ShadingModel::Lambert,
            ambient: Vec3::splat(0.05),
            reflections: Reflections {
                bounces: 1,
                fresnel: false,
                min_weight,
            },
            vignette: None,
            tone_map: false,
            gamma: 1.0,
            ..Effects::default()
        },
    };
    s.validate().unwrap();
    s
}

/// A black, highlight-free floor with mirror reflectivity `reflectivity`.
fn mirror(reflectivity: f32) -> Material {
    Material::matte(Vec3::ZERO).with_reflectivity(reflectivity)
}

/// Where a camera ray meets the floor before anything else, not too obliquely.
fn floor_first(ray: &Ray) -> Option<Vec3> {
    let t = ray_plane(ray, Vec3::Y, 0.0)?;
    if t > 40.0 || -ray.dir.y < 0.1 {
        return None;
    }
    // Rays that come within 2 % of the sphere are skipped: silhouettes are not compared.
    if ray_sphere(ray, CENTRE, R * 1.02).is_some_and(|ts| ts < t) {
        return None;
    }
    Some(ray.at(t))
}

fn mirrored(d: Vec3) -> Vec3 {
    Vec3::new(d.x, -d.y, d.z)
}

#[test]
fn a_flat_mirror_shows_what_the_mirrored_ray_sees() {
    let scene = mirror_scene(mirror(1.0), 0.02);
    let shader = SceneShader::new(&scene);
    assert_eq!(shader.plan.bounces, 1);
    let eps = scene.march.epsilon;
    let sky = scene.effects.sky;
    let (w, h) = (96, 72);
    let (mut sphere_seen, mut sky_seen) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let ray = scene.camera.ray_for_pixel(x, y, w, h);
            let Some(p) = floor_first(&ray) else {
                continue;
            };
            let m = mirrored(ray.dir);
            let reflected = Ray {
                origin: shadow_origin(p, Vec3::Y, eps),
                dir: m,
            };
            let mut c = Counters::default();
            let got = shader.radiance(&ray, &mut c);
            assert_eq!(
                c.reflection_rays, 1,
                "pixel ({x},{y}): one bounce off the mirror"
            );

            // What the mirrored ray meets, analytically.
            if let Some(t) = ray_sphere(&reflected, CENTRE, R) {
                let n = (reflected.at(t) - CENTRE).normalize();
                let cos_g = n.dot(-m);
                if cos_g < 0.3 {
                    continue; // the sphere's silhouette in the mirror
                }
                let mut c2 = Counters::default();
                let direct = shader.radiance(&reflected, &mut c2);
                assert_eq!(c2.reflection_rays, 0, "the sphere does not reflect");
                let tan_g = (1.0 - cos_g * cos_g).sqrt() / cos_g;
                let tol = RED.max_element()
                    * INTENSITY
                    * (4.0 * eps / (R * cos_g) + eps * tan_g / R + 2e-4)
                    + 1e-5;
                assert!(
                    (got - direct).abs().max_element() <= tol,
                    "pixel ({x},{y}): the mirror shows {got}, the mirrored ray sees {direct} (tol {tol})"
                );
                // ... and that is the red sphere, not the sky.
                assert!(
                    got.x > 2.0 * got.y && got.x > 2.0 * got.z && got.x > 0.04,
                    "pixel ({x},{y}): the reflection is not red: {got}"
                );
                assert!(
                    (got - sky.colour(m)).abs().max_element() > 0.3,
                    "pixel ({x},{y}): the mirror shows the sky instead of the sphere"
                );
                sphere_seen += 1;
            } else if ray_sphere(&reflected, CENTRE, R * 1.05).is_none() {
                // The mirrored ray goes to the sky: the mirror shows the sky colour along
                // the mirrored direction (the sky is smooth, d(sky)/dy <= 1/(2 sqrt(y)) of
                // its colour range, and the estimated normal is ~1e-4 rad off).
                let expected = sky.colour(m);
                assert!(
                    (got - expected).abs().max_element() <= 1e-3,
                    "pixel ({x},{y}): the mirror shows {got}, the sky there is {expected}"
                );
                sky_seen += 1;
            }
        }
    }
    assert!(
        sphere_seen > 50 && sky_seen > 300,
        "{sphere_seen} {sky_seen}"
    );
}

/// Reflection rays are only cast while the reflected weight is at least `min_weight`.
#[test]
fn no_reflection_ray_below_min_weight() {
    let min_weight = 0.02;
    let floor = |r: f32| Material::matte(Vec3::splat(0.5)).with_reflectivity(r);
    let (w, h) = (64, 48);
    let render_counts = |r: f32| {
        let scene = mirror_scene(floor(r), min_weight);
        let shader = SceneShader::new(&scene);
        let mut total = Counters::default();
        let mut floor_hits = 0u64;
        let mut colours = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let ray = scene.camera.ray_for_pixel(x, y, w, h);
                let mut c = Counters::default();
                colours.push(shader.radiance(&ray, &mut c));
                total = total.merge(c);
                if floor_first(&ray).is_some() {
                    floor_hits += 1;
                }
            }
        }
        (RenderPlan::of(&scene), total, floor_hits, colours)
    };

    // Below min_weight: the plan still calls the floor reflective (reflectivity > 0), but
    // no ray is worth casting, and the floor keeps all of its own colour, exactly as if it
    // did not reflect at all.
    let (plan, below, _, colours_below) = render_counts(0.5 * min_weight);
    assert_eq!(plan.bounces, 1);
    assert_ne!(plan.reflective & (1 << FLOOR), 0);
    assert_eq!(below.reflection_rays, 0, "{below:?}");
    assert_eq!(below.reflection_evals, 0, "{below:?}");
    let (_, none, _, colours_none) = render_counts(0.0);
    assert_eq!(below, none);
    assert_eq!(colours_below, colours_none);

    // Just above it: every primary hit on the floor casts one reflection ray.
    let (_, above, floor_hits, _) = render_counts(1.5 * min_weight);
    assert!(
        above.reflection_rays >= floor_hits && floor_hits > 500,
        "{} reflection rays for {floor_hits} clear floor hits",
        above.reflection_rays
    );
    assert!(above.reflection_rays <= above.hits, "{above:?}");
}

/// Fog lies between the eye and every surface, mirrors included: what a mirror at distance
/// `t₁` shows must be fogged over `t₁` too, on top of the fog along the reflected segment.
/// For exponential fog the two segments compose exactly,
/// `mix(mix(c, f, a₂), f, a₁) = mix(c, f, 1 - e^{-σ (t₁ + t₂)})`, so the camera ray must see
/// `mix(L_mirrored, f, 1 - e^{-σ t₁})` where `L_mirrored` (the mirrored ray traced on its own
/// by the same foggy shader) already carries the fog over `t₂`.
///
/// Tolerance: the mirror tolerance of [`a_flat_mirror_shows_what_the_mirrored_ray_sees`],
/// plus the change of the fog amount when `t₁` is off by the march's stopping distance
/// `ε / |d.y|` (and `t₂` by a few `ε`): `σ (ε / |d.y| + 4ε)`.
#[test]
fn fog_in_front_of_a_mirror_also_fogs_the_reflection() {
    let density = 0.08;
    let fog_colour = Vec3::splat(0.5);
    let mut scene = mirror_scene(mirror(1.0), 0.02);
    scene.effects.fog = Some(sdf_core::scene::Fog::Exponential {
        density,
        colour: fog_colour,
    });
    let shader = SceneShader::new(&scene);
    let eps = scene.march.epsilon;
    let (w, h) = (96, 72);
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let ray = scene.camera.ray_for_pixel(x, y, w, h);
            let Some(p) = floor_first(&ray) else {
                continue;
            };
            let m = mirrored(ray.dir);
            let reflected = Ray {
                origin: shadow_origin(p, Vec3::Y, eps),
                dir: m,
            };
            let Some(t) = ray_sphere(&reflected, CENTRE, R) else {
                continue;
            };
            let cos_g = (reflected.at(t) - CENTRE).normalize().dot(-m);
            if cos_g < 0.3 {
                continue;
            }
            let t1 = (p - ray.origin).length();
            let behind = shader.radiance(&reflected, &mut Counters::default());
            let a1 = 1.0 - (-density * t1).exp();
            let expected = behind * (1.0 - a1) + fog_colour * a1;
            let got = shader.radiance(&ray, &mut Counters::default());
            let tan_g = (1.0 - cos_g * cos_g).sqrt() / cos_g;
            let tol =
                RED.max_element() * INTENSITY * (4.0 * eps / (R * cos_g) + eps * tan_g / R + 2e-4)
                    + density * (eps / -ray.dir.y + 4.0 * eps)
                    + 1e-5;
            assert!(
                (got - expected).abs().max_element() <= tol,
                "pixel ({x},{y}): mirror {t1:.2} away in fog shows {got}, expected {expected} \
                 (the mirrored ray alone sees {behind})"
            );
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked}");
}

/// A partial mirror mixes its own colour and the mirrored radiance by the reflection weight:
/// `(1 - w) · L_local + w · L_mirrored`, with `w` the reflectivity, or with Fresnel the
/// Schlick weight `w = R + (1 - R)(1 - cos θ)⁵` (`R` the reflectivity, `cos θ = n·v`).
///
/// `L_local` is the floor's Lambert shading, analytic on a plane (`n = +y` exactly):
/// `albedo · (ambient + I · l_y)` (the light is never blocked: shadows are off). Tolerance:
/// the mirror tolerance above scaled by `w`, plus `ε`-sized changes of `cos θ` in the Fresnel
/// weight (`|dw/dcos| <= 5`, times the largest colour difference 1, times the normal noise).
#[test]
fn a_partial_mirror_mixes_by_its_reflection_weight() {
    let albedo = 0.5;
    for (reflectivity, fresnel) in [(0.3, false), (0.7, false), (0.05, true), (0.3, true)] {
        let mut scene = mirror_scene(
            Material::matte(Vec3::splat(albedo)).with_reflectivity(reflectivity),
            0.02,
        );
        scene.effects.reflections.fresnel = fresnel;
        let shader = SceneShader::new(&scene);
        let eps = scene.march.epsilon;
        let light = scene.lights[0].incident(Vec3::ZERO);
        let local = Vec3::splat(albedo) * (scene.effects.ambient + light.radiance * light.dir.y);
        let (w, h) = (64, 48);
        let mut checked = 0;
        for y in 0..h {
            for x in 0..w {
                let ray = scene.camera.ray_for_pixel(x, y, w, h);
                let Some(p) = floor_first(&ray) else {
                    continue;
                };
                let m = mirrored(ray.dir);
                let reflected = Ray {
                    origin: shadow_origin(p, Vec3::Y, eps),
                    dir: m,
                };
                // Skip mirrored rays that graze the sphere's silhouette.
                let hit = ray_sphere(&reflected, CENTRE, R);
                let cos_g = hit.map_or(1.0, |t| (reflected.at(t) - CENTRE).normalize().dot(-m));
                if (hit.is_none() && ray_sphere(&reflected, CENTRE, R * 1.05).is_some())
                    || cos_g < 0.3
                {
                    continue;
                }
                let cos_v = -ray.dir.y;
                let weight = if fresnel {
                    reflectivity + (1.0 - reflectivity) * (1.0 - cos_v).powi(5)
                } else {
                    reflectivity
                };
                let behind = shader.radiance(&reflected, &mut Counters::default());
                let expected = local * (1.0 - weight) + behind * weight;
                let got = shader.radiance(&ray, &mut Counters::default());
                let tan_g = (1.0 - cos_g * cos_g).sqrt() / cos_g;
                let tol = weight
                    * RED.max_element()
                    * INTENSITY
                    * (4.0 * eps / (R * cos_g) + eps * tan_g / R + 2e-4)
                    + 5.0 * 2e-4
                    + 1e-5;
                assert!(
                    (got - expected).abs().max_element() <= tol,
                    "R = {reflectivity}, fresnel {fresnel}, pixel ({x},{y}): {got} expected {expected}"
                );
                checked += 1;
            }
        }
        assert!(checked > 300, "{checked}");
    }
}
