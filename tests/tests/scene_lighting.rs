//! Lighting at the scene level: what `SceneShader::radiance` returns for a single sphere,
//! against the closed-form answer from `sdf_core::analytic::ray_sphere`.
//!
//! The scene is a unit sphere at the origin, one directional light, no ambient, no fog, no
//! tone mapping, gamma 1 and no vignette, so the linear radiance is the lighting model and
//! nothing else.
//!
//! ## Why the march is close to the analytic answer, and how close
//!
//! The march stops at the first point `p_m` with `0 <= d(p_m) < ε` (it approaches from
//! outside with a step factor below 1 and the sphere SDF is exact, so it never overshoots).
//! For a ray meeting the sphere at angle `α` from the normal (`cos α = n·v`), `p_m` lies
//! `δ <= ε / cos α` before the true hit along the ray, displaced `δ sin α` sideways, so the
//! normal there is off by at most `ε tan α / r` radians. Central differences of `|p| - r` in
//! f32 add about `ulp(1) / (2h) ≈ 6e-5` per component (cancellation with `h = 1e-3`); the
//! truncation error `O(h²/r²)` is far below that. Any cosine computed from the estimated
//! normal is therefore off by at most `ε tan α / r + NORMAL_NOISE`. Pixels with
//! `cos α < MIN_COS` (the silhouette, where the bound blows up and march and analytic answer
//! may disagree about hit or miss) are skipped.

use glam::{Vec2, Vec3};
use sdf_app::{render_scene, Frame};
use sdf_core::analytic::ray_sphere;
use sdf_core::primitives::sd_sphere;
use sdf_core::render::SceneShader;
use sdf_core::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use sdf_core::sdf::with_materials;
use sdf_core::{Camera, Counters, MarchSettings, NormalMethod, Ray, Sample, Sdf};

const RADIUS: f32 = 1.0;
/// Pixels whose ray meets the sphere more obliquely than this are not compared.
const MIN_COS: f32 = 0.3;
/// f32 noise of a central-difference normal of the unit sphere (see the module doc), with a
/// factor of 3 of headroom: `3 * 6e-5`.
const NORMAL_NOISE: f32 = 2e-4;

fn sphere_scene(
    shading: ShadingModel,
    material: Material,
    light: Light,
    camera: Camera,
) -> Scene<impl Sdf> {
    let scene = Scene {
        sdf: with_materials(|p: Vec3| Sample::new(sd_sphere(p, RADIUS), 0)),
        materials: vec![material],
        lights: vec![light],
        camera,
        march: MarchSettings::default(),
        normals: NormalMethod::Central,
        effects: Effects {
            shading,
            ambient: Vec3::ZERO,
            fog: None,
            vignette: None,
            tone_map: false,
            gamma: 1.0,
            ..Effects::default()
        },
    };
    scene.validate().expect("valid test scene");
    scene
}

/// The analytic hit of a primary ray: point, outward normal and `cos α = n·v`.
struct Hit {
    n: Vec3,
    cos_view: f32,
}

fn analytic_hit(ray: &Ray) -> Option<Hit> {
    let t = ray_sphere(ray, Vec3::ZERO, RADIUS)?;
    let p = ray.at(t);
    let n = p.normalize();
    Some(Hit {
        n,
        cos_view: n.dot(-ray.dir),
    })
}

/// Distance from the sphere centre to the ray's line (for rays pointing toward it).
fn closest_approach(ray: &Ray) -> f32 {
    let o = ray.origin;
    (o - ray.dir * o.dot(ray.dir)).length()
}

/// Worst error of a cosine computed from the estimated normal at a pixel with `cos α`.
fn cosine_error(cos_view: f32, epsilon: f32) -> f32 {
    let tan = (1.0 - cos_view * cos_view).max(0.0).sqrt() / cos_view;
    epsilon * tan / RADIUS + NORMAL_NOISE
}

#[test]
fn lambert_sphere_matches_the_cosine_law() {
    let albedo = Vec3::splat(0.8);
    let l = Vec3::new(-1.0, 0.7, 0.3).normalize();
    let colour = Vec3::new(1.0, 0.9, 0.8);
    let intensity = 1.7;
    let camera = Camera::look_at(Vec3::new(0.6, 0.8, -4.0), Vec3::ZERO, Vec3::Y, 3.0).unwrap();
    let scene = sphere_scene(
        ShadingModel::Lambert,
        Material::matte(albedo),
        Light::directional(l, colour, intensity, Shadows::None),
        camera,
    );
    let shader = SceneShader::new(&scene);
    let eps = scene.march.epsilon;
    let (w, h) = (96, 72);
    let (mut lit, mut unlit, mut sky) = (0, 0, 0);
    let mut worst = 0.0f32;
    for y in 0..h {
        for x in 0..w {
            let ray = camera.ray_for_pixel(x, y, w, h);
            let mut c = Counters::default();
            let got = shader.radiance(&ray, &mut c);
            match analytic_hit(&ray) {
                Some(hit) if hit.cos_view >= MIN_COS => {
                    let expected = albedo * colour * intensity * hit.n.dot(l).max(0.0);
                    // max(·, 0) is 1-Lipschitz, so the cosine error carries over unchanged,
                    // scaled by the largest albedo × light channel.
                    let tol = (albedo * colour * intensity).max_element()
                        * cosine_error(hit.cos_view, eps)
                        + 1e-6;
                    let err = (got - expected).abs().max_element();
                    worst = worst.max(err / tol);
                    assert!(
                        err <= tol,
                        "pixel ({x},{y}): radiance {got}, expected {expected} (tol {tol})"
                    );
                    assert_eq!(c.hits, 1, "pixel ({x},{y}) must hit");
                    if hit.n.dot(l) > 0.0 {
                        lit += 1;
                    } else {
                        unlit += 1;
                    }
                }
                // Clear misses (the line passes 1 % of the radius outside): pure sky.
                None if closest_approach(&ray) > RADIUS * 1.01 => {
                    let expected = scene.effects.sky.colour(ray.dir);
                    assert!(
                        (got - expected).abs().max_element() <= 1e-6,
                        "pixel ({x},{y}) misses: {got} is not the sky {expected}"
                    );
                    assert_eq!(c.misses, 1);
                    sky += 1;
                }
                _ => {}
            }
        }
    }
    // The test only means something if it saw both sides of the terminator and the sky.
    assert!(
        lit > 500 && unlit > 200 && sky > 1000,
        "{lit} {unlit} {sky}"
    );
    eprintln!("lambert: worst error / tolerance = {worst:.3}");
}

/// With tone mapping off, gamma 1 and no vignette, `display` is a clamp, so the frame that
/// `render_scene` writes is the linear radiance quantised to 8 bits (±1 level for rounding).
#[test]
fn identity_display_writes_the_linear_radiance() {
    let camera = Camera::look_at(Vec3::new(0.0, 0.5, -4.0), Vec3::ZERO, Vec3::Y, 3.0).unwrap();
    let scene = sphere_scene(
        ShadingModel::Lambert,
        Material::matte(Vec3::new(0.7, 0.5, 0.3)),
        Light::directional(Vec3::new(1.0, 1.0, -1.0), Vec3::ONE, 1.0, Shadows::None),
        camera,
    );
    let shader = SceneShader::new(&scene);
    let (w, h) = (64, 48);
    let mut frame = Frame::new(w, h);
    render_scene(&mut frame, &scene, false);
    for y in (0..h).step_by(3) {
        for x in (0..w).step_by(3) {
            let ray = camera.ray_for_pixel(x, y, w, h);
            let lin = shader.radiance(&ray, &mut Counters::default());
            let uv = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            assert_eq!(shader.display(lin, uv), lin.clamp(Vec3::ZERO, Vec3::ONE));
            let px = frame.rgb(x, y);
            for i in 0..3 {
                let want = lin[i].clamp(0.0, 1.0) * 255.0;
                assert!(
                    (f32::from(px[i]) - want).abs() <= 1.0,
                    "pixel ({x},{y}) channel {i}: {} vs {want}",
                    px[i]
                );
            }
        }
    }
}

/// The Blinn-Phong highlight sits where theory puts it: at the point whose normal is the half
/// vector `normalize(l + v)` (`l` mirrored about `n` is `v`), and nowhere on the unlit side.
#[test]
fn blinn_phong_highlight_is_where_the_normal_is_the_half_vector() {
    let albedo = Vec3::splat(0.5);
    let shininess = 400.0;
    let specular = Vec3::ONE;
    let material = Material {
        specular,
        shininess,
        ..Material::matte(albedo)
    };
    let l = Vec3::new(1.0, 0.8, -1.2).normalize();
    let intensity = 1.0;
    let light = Light::directional(l, Vec3::ONE, intensity, Shadows::None);
    // Off-axis camera: the eye *position* is not the view direction at the highlight, so
    // `normalize(eye + l)` (one demo's bug) would put the highlight elsewhere.
    let eye = Vec3::new(-1.2, 0.9, -3.6);
    let camera = Camera::look_at(eye, Vec3::ZERO, Vec3::Y, 3.0).unwrap();
    let bp = sphere_scene(ShadingModel::BlinnPhong, material, light, camera);
    let lambert = sphere_scene(ShadingModel::Lambert, material, light, camera);
    assert_ne!(SceneShader::new(&bp).plan.specular, 0);
    let (sb, sl) = (SceneShader::new(&bp), SceneShader::new(&lambert));
    let eps = bp.march.epsilon;

    let (w, h) = (160u32, 120u32);
    let mut best_rendered = (0.0f32, (0u32, 0u32));
    let mut best_analytic = (-1.0f32, (0u32, 0u32));
    let mut unlit_checked = 0;
    for y in 0..h {
        for x in 0..w {
            let ray = camera.ray_for_pixel(x, y, w, h);
            // Blinn-Phong's diffuse term is Lambert's, so the difference is the highlight.
            let spec = (sb.radiance(&ray, &mut Counters::default())
                - sl.radiance(&ray, &mut Counters::default()))
            .max_element();
            if spec > best_rendered.0 {
                best_rendered = (spec, (x, y));
            }
            if let Some(hit) = analytic_hit(&ray) {
                let v = -ray.dir;
                let n_dot_h = hit.n.dot((l + v).normalize());
                if hit.n.dot(l) > 0.0 && n_dot_h > best_analytic.0 {
                    best_analytic = (n_dot_h, (x, y));
                }
                // The unlit side, with a margin for the normal error: no highlight at all
                // (the shader skips lights behind the surface).
                if hit.cos_view >= MIN_COS && hit.n.dot(l) < -cosine_error(hit.cos_view, eps) {
                    assert!(
                        spec.abs() <= 1e-6,
                        "pixel ({x},{y}) is unlit but has a highlight {spec}"
                    );
                    unlit_checked += 1;
                }
            }
        }
    }
    assert!(unlit_checked > 300, "{unlit_checked}");
    let (rx, ry) = best_rendered.1;
    let (ax, ay) = best_analytic.1;
    let dist = ((rx as f32 - ax as f32).powi(2) + (ry as f32 - ay as f32).powi(2)).sqrt();
    // Neighbouring pixels near the peak differ by ~0.03 rad of normal, the estimated normal
    // by < 1e-3 rad: the argmax can move to a neighbour on a near-tie, not further.
    assert!(
        dist <= 1.5,
        "highlight at pixel ({rx},{ry}), theory puts it at ({ax},{ay})"
    );
    // The peak value is (n·h)^s at that pixel (≈ 1), times the highlight colour and light.
    let peak = specular.max_element() * intensity * best_analytic.0.powf(shininess);
    assert!(
        best_rendered.0 >= 0.8 * peak && best_rendered.0 <= intensity + 1e-4,
        "highlight peak {} vs analytic {peak}",
        best_rendered.0
    );
    // The highlight is not at the image centre (the sphere point facing the camera): this
    // guards against a setup in which a highlight computed from the wrong vectors would pass.
    assert!(
        ax.abs_diff(w / 2) > 5 || ay.abs_diff(h / 2) > 5,
        "degenerate setup"
    );
}

fn fibonacci_sphere(m: usize) -> Vec<Vec3> {
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    (0..m)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / m as f32;
            let r = (1.0 - y * y).sqrt();
            let a = golden * i as f32;
            Vec3::new(r * a.cos(), y, r * a.sin())
        })
        .collect()
}

/// A white rough sphere under one unit directional light never returns more than the light
/// brings: linear radiance <= 1 + tol at every pixel, for every light direction tried.
///
/// On this module's scale a white Lambert surface facing a unit light returns exactly 1. A
/// microfacet lobe exceeds that only at its peak (`n = h`), where `D = 1/(π α²)`, `G ≈ 1`,
/// `F = f0`, i.e. by at most `f0 / (4 α²)` on top of the diffuse `(1 - E_spec)(1 - m)`. For
/// roughness >= 0.8 (`α >= 0.64`) and white albedo that peak is at normal incidence (a scan
/// of `cook_torrance` over 1° steps of view and light angle, made when writing this test,
/// puts the maximum there, 1.0038 at roughness 0.8), and the excess is
/// `f0/(4α²) - E_spec(1) < f0/(4α²) = 0.024` for the dielectric (f0 = 0.04); metals stay
/// below 1 (their diffuse part vanishes). Smoother lobes (roughness < 0.7)
/// legitimately exceed 1 pointwise at grazing angles (GGX's off-specular peak); the furnace
/// test below checks their energy instead.
#[test]
fn rough_white_sphere_never_exceeds_unit_radiance() {
    // The excess bound above at the smallest roughness of the grid, dielectric f0.
    let alpha = 0.8f32 * 0.8;
    let tol = 0.04 / (4.0 * alpha * alpha);
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, -4.0), Vec3::ZERO, Vec3::Y, 3.0).unwrap();
    let lights = [
        Vec3::new(0.0, 0.0, -1.0), // from the camera: the normal-incidence peak is visible
        Vec3::new(1.0, 1.0, -1.0),
        Vec3::new(-1.0, 0.3, 0.2),
        Vec3::new(0.2, 1.0, 0.8), // from behind: grazing highlights at the rim
    ];
    let (w, h) = (64u32, 48u32);
    let mut brightest = 0.0f32;
    for roughness in [0.8, 0.9, 1.0] {
        for metallic in [0.0, 0.5, 1.0] {
            let material = Material::matte(Vec3::ONE).with_pbr(roughness, metallic);
            for l in lights {
                let light = Light::directional(l, Vec3::ONE, 1.0, Shadows::None);
                let scene = sphere_scene(ShadingModel::Pbr, material, light, camera);
                let shader = SceneShader::new(&scene);
                for y in 0..h {
                    for x in 0..w {
                        let ray = camera.ray_for_pixel(x, y, w, h);
                        if analytic_hit(&ray).is_none() {
                            continue; // sky: not the sphere's radiance
                        }
                        let c = shader.radiance(&ray, &mut Counters::default());
                        brightest = brightest.max(c.max_element());
                        assert!(
                            c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= 1.0 + tol,
                            "roughness {roughness} metallic {metallic} light {l}: pixel ({x},{y}) {c}"
                        );
                    }
                }
            }
        }
    }
    // The light from the camera lights the front of the sphere head-on: about 1.
    assert!(brightest > 0.95, "{brightest}");
}

/// White furnace at the scene level: light the sphere from every direction at once (a
/// Fibonacci sphere of `M` directional lights, each of intensity `4 / M`, is a quadrature of
/// `(1/π) ∫ (π f_r cos θ) dω`) and the radiance seen at a pixel is the directional albedo of
/// the material there. Energy conservation bounds it by 1; the white dielectric, whose
/// diffuse weight is what the specular lobe does not reflect (`1 - E_spec`), reaches 1.
///
/// Tolerance 0.01: the quadrature error of 2048 directions on lobes of roughness >= 0.4 is
/// below 3e-3 (compared with 32768 directions), the split-sum table interpolation error is
/// below 1e-3, and the estimated normal (< 1e-3 rad off) moves the albedo far less.
#[test]
fn furnace_white_sphere_reflects_at_most_what_arrives() {
    const M: usize = 2048;
    let tol = 0.01;
    let directions = fibonacci_sphere(M);
    let camera = Camera::look_at(Vec3::new(0.0, 0.0, -4.0), Vec3::ZERO, Vec3::Y, 3.0).unwrap();
    let (w, h) = (64u32, 48u32);
    // One pixel per viewing angle: head-on to fairly grazing.
    let mut pixels = Vec::new();
    for target in [1.0f32, 0.7, 0.4, 0.2] {
        let mut best = (f32::INFINITY, 0, 0);
        for y in 0..h {
            for x in 0..w {
                if let Some(hit) = analytic_hit(&camera.ray_for_pixel(x, y, w, h)) {
                    let d = (hit.cos_view - target).abs();
                    if d < best.0 {
                        best = (d, x, y);
                    }
                }
            }
        }
        assert!(best.0 < 0.05, "no pixel at n·v = {target}");
        pixels.push((best.1, best.2));
    }
    for roughness in [0.4, 0.7, 1.0] {
        for metallic in [0.0, 0.5, 1.0] {
            let material = Material::matte(Vec3::ONE).with_pbr(roughness, metallic);
            let light = Light::directional(Vec3::Y, Vec3::ONE, 4.0 / M as f32, Shadows::None);
            let mut scene = sphere_scene(ShadingModel::Pbr, material, light, camera);
            for &(x, y) in &pixels {
                let ray = camera.ray_for_pixel(x, y, w, h);
                let mut albedo = Vec3::ZERO;
                for &d in &directions {
                    scene.lights[0] =
                        Light::directional(d, Vec3::ONE, 4.0 / M as f32, Shadows::None);
                    albedo += SceneShader::new(&scene).radiance(&ray, &mut Counters::default());
                }
                let a = albedo.max_element();
                assert!(
                    a <= 1.0 + tol,
                    "roughness {roughness} metallic {metallic} pixel ({x},{y}): albedo {a} > 1"
                );
                if metallic == 0.0 {
                    assert!(
                        a >= 1.0 - tol,
                        "white dielectric, roughness {roughness}, pixel ({x},{y}): albedo {a} < 1"
                    );
                }
            }
        }
    }
}

/// Lambert under a point light: the cosine toward the light's position and the documented
/// falloff `1 / (1 + (d / radius)²)`.
///
/// Besides the normal error, the marched point `δ <= ε / cos α` off the true hit moves the
/// direction to the light by `<= δ / (d - δ)` and the falloff by a relative `<= δ / radius`
/// (the falloff's logarithmic derivative `2x / (1 + x²) / radius <= 1 / radius`).
#[test]
fn lambert_sphere_under_a_point_light_follows_the_falloff() {
    let albedo = Vec3::new(0.9, 0.6, 0.3);
    let light_pos = Vec3::new(2.0, 1.8, -2.2);
    let (intensity, radius) = (4.0, 2.5);
    let camera = Camera::look_at(Vec3::new(-0.5, 0.4, -4.0), Vec3::ZERO, Vec3::Y, 3.0).unwrap();
    let scene = sphere_scene(
        ShadingModel::Lambert,
        Material::matte(albedo),
        Light::point(light_pos, Vec3::ONE, intensity, radius, Shadows::Hard),
        camera,
    );
    let shader = SceneShader::new(&scene);
    let eps = scene.march.epsilon;
    let (w, h) = (80, 60);
    let mut lit = 0;
    for y in 0..h {
        for x in 0..w {
            let ray = camera.ray_for_pixel(x, y, w, h);
            let Some(hit) = analytic_hit(&ray).filter(|h| h.cos_view >= MIN_COS) else {
                continue;
            };
            let p = hit.n * RADIUS;
            let to = light_pos - p;
            let d = to.length();
            let falloff = 1.0 / (1.0 + (d / radius) * (d / radius));
            let cos = hit.n.dot(to / d);
            let expected = albedo * intensity * falloff * cos.max(0.0);
            let delta = eps / hit.cos_view;
            let tol = albedo.max_element()
                * intensity
                * falloff
                * (cosine_error(hit.cos_view, eps) + delta / (d - delta) + delta / radius)
                * 1.01
                + 1e-6;
            let got = shader.radiance(&ray, &mut Counters::default());
            assert!(
                (got - expected).abs().max_element() <= tol,
                "pixel ({x},{y}): {got} expected {expected} (tol {tol})"
            );
            if cos > 0.1 {
                lit += 1;
            }
        }
    }
    assert!(lit > 300, "{lit}");
}

/// Light adds up: with several lights, the radiance of a hit is the ambient term once plus
/// the sum of what each light alone contributes (`L(A+B+C) = L(A) + L(B) + L(C) - 2·ambient`),
/// for every lighting model. Exact up to f32 rounding of a few additions (1e-5); a light
/// facing away contributes nothing and the ambient term is not repeated per light.
#[test]
fn lights_add_up_and_ambient_counts_once() {
    let lights = [
        Light::directional(
            Vec3::new(1.0, 1.0, -1.0),
            Vec3::new(1.0, 0.8, 0.6),
            0.9,
            Shadows::None,
        ),
        Light::point(
            Vec3::new(-2.0, 0.5, -2.0),
            Vec3::new(0.5, 0.7, 1.0),
            2.0,
            3.0,
            Shadows::Hard,
        ),
        Light::directional(
            Vec3::new(0.0, -1.0, 0.3),
            Vec3::ONE,
            0.5,
            Shadows::Soft { k: 8.0 },
        ),
    ];
    let material = Material::glossy(Vec3::new(0.7, 0.4, 0.2), 40.0).with_pbr(0.4, 0.3);
    let ambient = Vec3::splat(0.07);
    let camera = Camera::look_at(Vec3::new(0.3, 0.5, -4.0), Vec3::ZERO, Vec3::Y, 3.0).unwrap();
    let with = |ls: &[Light], shading| {
        let mut s = sphere_scene(shading, material, ls[0], camera);
        s.lights = ls.to_vec();
        s.effects.ambient = ambient;
        s
    };
    for shading in [
        ShadingModel::Lambert,
        ShadingModel::BlinnPhong,
        ShadingModel::Pbr,
    ] {
        let all = with(&lights, shading);
        let singles: Vec<_> = lights.iter().map(|l| with(&[*l], shading)).collect();
        let shader = SceneShader::new(&all);
        let (w, h) = (48, 36);
        let mut hits = 0;
        for y in 0..h {
            for x in 0..w {
                let ray = camera.ray_for_pixel(x, y, w, h);
                if !analytic_hit(&ray).is_some_and(|h| h.cos_view >= MIN_COS) {
                    continue;
                }
                let got = shader.radiance(&ray, &mut Counters::default());
                let sum: Vec3 = singles
                    .iter()
                    .map(|s| SceneShader::new(s).radiance(&ray, &mut Counters::default()))
                    .sum();
                let expected = sum - 2.0 * ambient * material.albedo;
                assert!(
                    (got - expected).abs().max_element() <= 1e-5,
                    "{shading:?} pixel ({x},{y}): {got} vs sum of lights {expected}"
                );
                assert!(got.min_element() >= (ambient * material.albedo).min_element() - 1e-7);
                hits += 1;
            }
        }
        assert!(hits > 500, "{hits}");

        // Ambient is added once per hit, not once per light: where no light reaches (the
        // unlit side of a one-light scene, or a scene without lights) exactly the ambient
        // term is left. Superposition alone cannot tell, as it is linear either way.
        let l = Vec3::X;
        let one = with(
            &[Light::directional(l, Vec3::ONE, 1.0, Shadows::Hard)],
            shading,
        );
        let mut dark = with(&lights[..1], shading);
        dark.lights.clear();
        let floor = ambient * material.albedo;
        let mut unlit = 0;
        for y in 0..h {
            for x in 0..w {
                let ray = camera.ray_for_pixel(x, y, w, h);
                let Some(hit) = analytic_hit(&ray).filter(|h| h.cos_view >= MIN_COS) else {
                    continue;
                };
                let none = SceneShader::new(&dark).radiance(&ray, &mut Counters::default());
                assert!(
                    (none - floor).abs().max_element() <= 1e-7,
                    "{shading:?}: {none}"
                );
                if hit.n.dot(l) < -cosine_error(hit.cos_view, one.march.epsilon) {
                    let got = SceneShader::new(&one).radiance(&ray, &mut Counters::default());
                    assert!(
                        (got - floor).abs().max_element() <= 1e-7,
                        "{shading:?} pixel ({x},{y}) is unlit: {got} != ambient {floor}"
                    );
                    unlit += 1;
                }
            }
        }
        assert!(unlit > 50, "{unlit}");
    }
}
