//! Hard shadows where geometry puts them: the footprint of a sphere on the floor under a
//! directional light.
//!
//! A floor point `p` is in the hard shadow of a sphere (centre `c`, radius `r`) exactly when
//! the ray `p + s l` (`s > 0`) toward the light passes closer than `r` to `c`. With the sphere
//! at height `h` above the plane `y = 0` and the light tilted by `θ` from the vertical toward
//! `+x`, `l = (sin θ, cos θ, 0)`, the squared distance from `c = (0, h, 0)` to that line is
//!
//! ```text
//! |c - p|² - ((c - p)·l)² = cos²θ (x + h tan θ)² + z²
//! ```
//!
//! so the footprint is the ellipse `cos²θ (x - x₀)² + z² < r²` centred at `x₀ = -h tan θ`
//! (shifted away from the light by `h tan θ`), with semi-axes `r / cos θ` along the tilt and
//! `r` across it. For `θ = 0` it is the disk of radius `r` under the sphere.
//!
//! The test shades floor points with `SceneShader::direct` (normal `+y`): shadowed is the
//! ambient term alone, lit adds the Lambert term. Points within 5 % of the boundary are not
//! judged: the march ends a grazing shadow ray at `d < ε = 1e-3` (the edge moves by `~ε`), and
//! 5 % of `r` keeps the classification far from that.

use glam::Vec3;
use sdf_core::primitives::{sd_plane, sd_sphere};
use sdf_core::render::SceneShader;
use sdf_core::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use sdf_core::sdf::with_materials;
use sdf_core::{Camera, Counters, MarchSettings, NormalMethod, Sample, Sdf};

const R: f32 = 1.0;
const HEIGHT: f32 = 2.5;
const FLOOR: u16 = 0;
const FLOOR_ALBEDO: f32 = 0.5;
const AMBIENT: f32 = 0.1;

fn scene(light: Light) -> Scene<impl Sdf> {
    let centre = Vec3::new(0.0, HEIGHT, 0.0);
    let s = Scene {
        sdf: with_materials(move |p: Vec3| {
            Sample::new(sd_plane(p, 0.0), FLOOR).union(Sample::new(sd_sphere(p - centre, R), 1))
        }),
        materials: vec![
            Material::matte(Vec3::splat(FLOOR_ALBEDO)),
            Material::matte(Vec3::new(0.8, 0.2, 0.2)),
        ],
        lights: vec![light],
        camera: Camera::look_at(Vec3::new(0.0, 4.0, -6.0), Vec3::ZERO, Vec3::Y, 1.5).unwrap(),
        march: MarchSettings {
            max_distance: 50.0,
            ..MarchSettings::default()
        },
        normals: NormalMethod::Central,
        effects: Effects {
            shading: ShadingModel::Lambert,
            ambient: Vec3::splat(AMBIENT),
            ..Effects::default()
        },
    };
    s.validate().unwrap();
    s
}

/// Check the footprint under a light tilted by `theta` (radians) toward `+x`.
fn check_footprint(theta: f32) {
    let l = Vec3::new(theta.sin(), theta.cos(), 0.0);
    let s = scene(Light::directional(l, Vec3::ONE, 1.0, Shadows::Hard));
    let shader = SceneShader::new(&s);
    let (cos, tan) = (theta.cos(), theta.tan());
    let x0 = -HEIGHT * tan;
    let shadowed = AMBIENT * FLOOR_ALBEDO;
    let lit = (AMBIENT + cos) * FLOOR_ALBEDO;
    // `rho` < 1 inside the footprint ellipse, > 1 outside (the module doc).
    let rho = |x: f32, z: f32| (cos * cos * (x - x0) * (x - x0) + z * z).sqrt() / R;
    let shade = |x: f32, z: f32, c: &mut Counters| {
        shader
            .direct(Vec3::new(x, 0.0, z), Vec3::Y, Vec3::Y, FLOOR, c)
            .x
    };

    let mut c = Counters::default();
    let (mut inside, mut outside, mut points) = (0, 0, 0u64);
    let half_x = 1.3 * R / cos + 0.5;
    let n = 60;
    for i in 0..=n {
        for j in 0..=n {
            let x = x0 - half_x + 2.0 * half_x * i as f32 / n as f32;
            let z = -1.8 * R + 3.6 * R * j as f32 / n as f32;
            let got = shade(x, z, &mut c);
            points += 1;
            let r = rho(x, z);
            if r < 0.95 {
                assert!(
                    (got - shadowed).abs() < 1e-6,
                    "θ = {theta}: ({x}, {z}) is inside the footprint (ρ = {r}) but lit: {got}"
                );
                inside += 1;
            } else if r > 1.05 {
                assert!(
                    (got - lit).abs() < 1e-5,
                    "θ = {theta}: ({x}, {z}) is outside the footprint (ρ = {r}) but {got} != {lit}"
                );
                outside += 1;
            }
        }
    }
    // Every floor point faces the light (cos θ > 0): exactly one shadow ray each.
    assert_eq!(c.shadow_rays, points, "one shadow ray per lit-facing point");
    assert!(inside > 300 && outside > 1000, "{inside} {outside}");

    // The footprint's centre is shifted away from the light by h tan θ, and stretched by
    // 1 / cos θ along the tilt: check the centre and the four ends of the axes.
    let mut c = Counters::default();
    assert_eq!(
        shade(x0, 0.0, &mut c),
        shadowed,
        "θ = {theta}: shifted centre"
    );
    for (x, z) in [
        (x0 + 0.95 * R / cos, 0.0),
        (x0 - 0.95 * R / cos, 0.0),
        (x0, 0.95 * R),
        (x0, -0.95 * R),
    ] {
        assert_eq!(
            shade(x, z, &mut c),
            shadowed,
            "θ = {theta}: ({x}, {z}) inside"
        );
    }
    for (x, z) in [
        (x0 + 1.05 * R / cos, 0.0),
        (x0 - 1.05 * R / cos, 0.0),
        (x0, 1.05 * R),
        (x0, -1.05 * R),
    ] {
        assert!(
            (shade(x, z, &mut c) - lit).abs() < 1e-5,
            "θ = {theta}: ({x}, {z}) outside"
        );
    }
}

#[test]
fn hard_shadow_of_a_sphere_under_a_vertical_light_is_its_disk() {
    check_footprint(0.0);
}

#[test]
fn hard_shadow_under_a_tilted_light_is_the_shifted_stretched_ellipse() {
    for degrees in [25.0f32, 40.0, 55.0] {
        let theta = degrees.to_radians();
        check_footprint(theta);
        // With this tilt the shadow has left the point under the sphere entirely
        // (h sin θ > 1.05 r): a footprint that was not shifted would fail here.
        if HEIGHT * theta.sin() > 1.05 * R {
            let s = scene(Light::directional(
                Vec3::new(theta.sin(), theta.cos(), 0.0),
                Vec3::ONE,
                1.0,
                Shadows::Hard,
            ));
            let got = SceneShader::new(&s)
                .direct(
                    Vec3::ZERO,
                    Vec3::Y,
                    Vec3::Y,
                    FLOOR,
                    &mut Counters::default(),
                )
                .x;
            assert!(
                (got - (AMBIENT + theta.cos()) * FLOOR_ALBEDO).abs() < 1e-5,
                "θ = {degrees}°: the point under the sphere is lit ({got})"
            );
        }
    }
}

/// The same footprint seen through the camera: a camera straight above the shadow sees the
/// sphere, so look from above at an angle and use the pixels whose primary ray hits the floor
/// (analytically) clear of the sphere.
#[test]
fn camera_rays_see_the_footprint() {
    use sdf_core::analytic::{ray_plane, ray_sphere};
    let theta = 40f32.to_radians();
    let mut s = scene(Light::directional(
        Vec3::new(theta.sin(), theta.cos(), 0.0),
        Vec3::ONE,
        1.0,
        Shadows::Hard,
    ));
    let x0 = -HEIGHT * theta.tan();
    s.camera = Camera::look_at(
        Vec3::new(x0 - 6.0, 7.0, -2.0),
        Vec3::new(x0, 0.0, 0.0),
        Vec3::Y,
        1.2,
    )
    .unwrap();
    let shader = SceneShader::new(&s);
    let cos = theta.cos();
    let (w, h) = (96, 72);
    let (mut inside, mut outside) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let ray = s.camera.ray_for_pixel(x, y, w, h);
            // Floor points well within the march's reach, seen not too obliquely.
            let Some(t) = ray_plane(&ray, Vec3::Y, 0.0).filter(|&t| t < 30.0) else {
                continue;
            };
            if -ray.dir.y < 0.2 {
                continue;
            }
            if ray_sphere(&ray, Vec3::new(0.0, HEIGHT, 0.0), R * 1.05).is_some() {
                continue; // the sphere (or its silhouette) is in front of the floor
            }
            let p = ray.at(t);
            let rho = (cos * cos * (p.x - x0) * (p.x - x0) + p.z * p.z).sqrt() / R;
            let got = shader.radiance(&ray, &mut Counters::default()).x;
            if rho < 0.95 {
                assert!(
                    (got - AMBIENT * FLOOR_ALBEDO).abs() < 1e-4,
                    "pixel ({x},{y}) sees the shadow at {p}: {got}"
                );
                inside += 1;
            } else if rho > 1.05 {
                assert!(
                    (got - (AMBIENT + cos) * FLOOR_ALBEDO).abs() < 1e-3,
                    "pixel ({x},{y}) sees lit floor at {p}: {got}"
                );
                outside += 1;
            }
        }
    }
    assert!(inside > 50 && outside > 500, "{inside} {outside}");
}

/// Distance from `c` to the segment from `a` to `b`.
fn segment_distance(c: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let s = ((c - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (a + ab * s - c).length()
}

/// A point light's hard shadow is the sphere's projection from the light: a floor point is
/// shadowed when the segment from it to the light passes closer than `r` to the centre. An
/// occluder *beyond* the light casts nothing (the shadow ray stops at the light).
#[test]
fn point_light_shadow_is_the_projection_from_the_light() {
    let centre = Vec3::new(0.0, HEIGHT, 0.0);
    let (radius, intensity) = (4.0, 3.0);
    for light_pos in [
        Vec3::new(0.0, 5.0, 0.0),
        Vec3::new(1.5, 4.5, -0.5),
        Vec3::new(0.3, 1.2, 0.0),
    ] {
        let s = scene(Light::point(
            light_pos,
            Vec3::ONE,
            intensity,
            radius,
            Shadows::Hard,
        ));
        let shader = SceneShader::new(&s);
        let (mut inside, mut outside) = (0, 0);
        let n = 50;
        for i in 0..=n {
            for j in 0..=n {
                let p = Vec3::new(
                    -4.0 + 8.0 * i as f32 / n as f32,
                    0.0,
                    -4.0 + 8.0 * j as f32 / n as f32,
                );
                let to = light_pos - p;
                let d = to.length();
                let falloff = 1.0 / (1.0 + (d / radius) * (d / radius));
                let lit = (AMBIENT + (to.y / d) * intensity * falloff) * FLOOR_ALBEDO;
                let shadowed = AMBIENT * FLOOR_ALBEDO;
                let got = shader
                    .direct(p, Vec3::Y, Vec3::Y, FLOOR, &mut Counters::default())
                    .x;
                let rho = segment_distance(centre, p, light_pos) / R;
                if rho < 0.95 {
                    assert!(
                        (got - shadowed).abs() < 1e-6,
                        "light {light_pos}: {p} is in the projected shadow (ρ = {rho}) but {got}"
                    );
                    inside += 1;
                } else if rho > 1.05 {
                    assert!(
                        (got - lit).abs() < 1e-5,
                        "light {light_pos}: {p} is lit (ρ = {rho}): {got} != {lit}"
                    );
                    outside += 1;
                }
            }
        }
        if light_pos.y < HEIGHT - R {
            // The light hangs below the sphere: every segment to it stays below the sphere.
            assert_eq!(inside, 0);
        } else {
            assert!(inside > 50, "light {light_pos}: {inside} shadowed points");
        }
        assert!(outside > 500, "light {light_pos}: {outside}");
    }
}

fn smoothstep01(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Soft shadows keep the hard umbra black and open floor fully lit; the classic estimate is
/// never darker than the analytic penumbra.
///
/// The classic penumbra is `smoothstep(min(1, k · min_i h(t_i) / t_i))` over the march's
/// samples `t_i >= t_min = 0.01`. Its samples are a subset of all `t`, so the result is at
/// least `smoothstep(min(1, k · f*))` with `f* = min_{t >= t_min} h(t) / t` computed from the
/// exact distances along the ray (sphere and floor). `f*` is found by dense sampling (step
/// 1e-3), which overestimates it by at most `|f'| · 5e-4`; the bound is checked with `k · f*`
/// lowered by 0.01 for that. The improved estimate is darker by design (a lower bound on the
/// clearance between samples), so for it only the umbra and the fully lit region where
/// `k · f* >= 2` are checked.
#[test]
fn soft_shadow_keeps_the_umbra_and_respects_the_analytic_penumbra() {
    let centre = Vec3::new(0.0, HEIGHT, 0.0);
    let k = 8.0;
    let l = Vec3::Y;
    let eps = MarchSettings::default().epsilon;
    let f_star = |p: Vec3| {
        let o = p + Vec3::Y * (2.0 * eps);
        let mut best = f32::INFINITY;
        let mut t = 0.01f32;
        while t < 20.0 {
            let q = o + l * t;
            let h = sd_sphere(q - centre, R).min(sd_plane(q, 0.0));
            best = best.min(h / t);
            t += 1e-3;
        }
        best
    };
    for (name, mode) in [
        ("soft", Shadows::Soft { k }),
        ("improved", Shadows::Improved { k }),
    ] {
        let s = scene(Light::directional(l, Vec3::ONE, 1.0, mode));
        let shader = SceneShader::new(&s);
        let shadowed = AMBIENT * FLOOR_ALBEDO;
        let (mut umbra, mut open, mut penumbra) = (0, 0, 0);
        let n = 40;
        for i in 0..=n {
            for j in 0..=n / 2 {
                // A quadrant is enough: the footprint is rotationally symmetric.
                let p = Vec3::new(2.5 * i as f32 / n as f32, 0.0, 2.5 * j as f32 / n as f32);
                let got = shader
                    .direct(p, Vec3::Y, Vec3::Y, FLOOR, &mut Counters::default())
                    .x;
                // Visibility, from Lambert with cos = 1: got = (ambient + vis) · albedo.
                let vis = got / FLOOR_ALBEDO - AMBIENT;
                let rho = (p.x * p.x + p.z * p.z).sqrt() / R;
                let kf = k * f_star(p);
                if rho < 0.95 {
                    assert!(
                        (got - shadowed).abs() < 1e-6,
                        "{name}: {p} is in the umbra but visibility is {vis}"
                    );
                    umbra += 1;
                } else if kf >= 2.0 {
                    assert!(
                        (vis - 1.0).abs() < 1e-5,
                        "{name}: {p} clears everything (k f* = {kf}) but visibility is {vis}"
                    );
                    open += 1;
                } else if rho > 1.05 {
                    penumbra += 1;
                }
                if name == "soft" {
                    let bound = smoothstep01(kf - 0.01);
                    assert!(
                        vis >= bound - 1e-5,
                        "{name}: {p} visibility {vis} below the analytic penumbra {bound}"
                    );
                }
            }
        }
        assert!(
            umbra > 50 && open > 50 && penumbra > 20,
            "{name}: {umbra} {open} {penumbra}"
        );
    }
}
