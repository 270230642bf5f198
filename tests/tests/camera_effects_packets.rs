//! Chapter 11's packet path (`camera_effects::span_radiance`: lens ray `i` of eight
//! neighbouring pixels as one packet, `SceneShader::radiance_of_rays_x8`) against the plain
//! `pixel_radiance`, pixel by pixel: the same linear radiance bit for bit and the same counts,
//! for the lens settings the chapter's flags and keys reach (the golden images hold the
//! frames, bloom included).

use sdf_app::Counters;
use sdf_core::camera_effects::{pixel_radiance, span_radiance, DepthOfField};
use sdf_core::packet::LANES;
use sdf_core::render::SceneShader;
use sdf_core::scene::Scene;
use sdf_core::scenes::CameraEffectsScene;
use sdf_core::Vec3;

const W: u32 = 203; // not a multiple of eight: the last span of a row is short
const H: u32 = 60;

fn settings() -> Vec<Option<DepthOfField>> {
    let d = CameraEffectsScene::DOF;
    vec![
        Some(d),
        None,
        Some(DepthOfField { aperture: 0.0, ..d }),
        Some(DepthOfField { samples: 1, ..d }),
        Some(DepthOfField {
            samples: 13,
            aperture: 0.3,
            focus_distance: 12.0,
        }),
    ]
}

fn check(scene: &Scene<CameraEffectsScene>, label: &str) {
    let shader = SceneShader::new(scene);
    let dof = scene.effects.depth_of_field.as_ref();
    let (mut cp, mut cf) = (Counters::default(), Counters::default());
    let mut plain_steps = Vec::new();
    let mut fast_steps = Vec::new();
    for y in 0..H {
        let mut x0 = 0;
        while x0 < W {
            let n = LANES.min((W - x0) as usize);
            let mut out = [Vec3::ZERO; LANES];
            let mut steps = [0u32; LANES];
            span_radiance(
                &shader,
                dof,
                x0,
                y,
                W,
                H,
                &mut out[..n],
                &mut steps[..n],
                &mut cf,
            );
            for k in 0..n {
                let x = x0 + k as u32;
                let before = cp.primary_steps;
                let want = pixel_radiance(&shader, dof, x, y, W, H, &mut cp);
                plain_steps.push(cp.primary_steps - before);
                fast_steps.push(u64::from(steps[k]));
                assert!(
                    (0..3).all(|c| want[c].to_bits() == out[k][c].to_bits()),
                    "{label}: pixel ({x}, {y}): {} vs {want}",
                    out[k]
                );
            }
            x0 += n as u32;
        }
    }
    assert_eq!(cp, cf, "{label}: counters");
    assert_eq!(plain_steps, fast_steps, "{label}: steps per pixel");
}

#[test]
fn lens_ray_packets_equal_the_plain_pixel_radiance() {
    for dof in settings() {
        check(
            &CameraEffectsScene::scene(dof, Some(CameraEffectsScene::BLOOM)),
            &format!("{dof:?}"),
        );
    }
}

/// Eight rays given in SIMD lanes (`radiance_of_ray_lanes_x8`, as the lens path hands them
/// over) are shaded as each ray alone (`radiance`), bit for bit with the same counts: rays
/// from the eye and from the floor, directions with signed zero, tiny and huge components
/// (infinite and NaN ones normalise to the fallback).
#[test]
fn rays_in_lanes_are_shaded_as_each_ray_alone() {
    use sdf_core::ray::Ray;
    use sdf_core::shading::packet_of;
    let scene = CameraEffectsScene::scene(None, None);
    let shader = SceneShader::new(&scene);
    let (nan, inf) = (f32::NAN, f32::INFINITY);
    let odd = [0.0, -0.0, 1e-39, -1e-30, 3e38, inf, -inf, nan];
    let eye = CameraEffectsScene::EYE;
    let mut shaded = 0;
    for k in 0..600usize {
        let rays: [Ray; LANES] = std::array::from_fn(|i| {
            let j = k * LANES + i;
            let a = j as f32 * 0.37;
            let mut dir = Vec3::new(a.sin() * 0.6, -0.1 - 0.4 * (a * 1.3).cos().abs(), 1.0);
            let origin = if j % 3 == 0 {
                Vec3::new(a.cos() * 3.0, 0.002, 1.0 + a.sin() * 4.0)
            } else {
                eye
            };
            if j % 4 == 0 {
                let v = odd[(j / 4) % odd.len()];
                match (j / 32) % 3 {
                    0 => dir.x = v,
                    1 => dir.y = v,
                    _ => dir.z = v,
                }
            }
            Ray {
                origin,
                dir: dir.normalize_or(Vec3::Z),
            }
        });
        let lanes = packet_of(&rays);
        let (mut cp, mut cf) = (Counters::default(), Counters::default());
        let (fast, _) = shader.radiance_of_ray_lanes_x8(&rays, Some(&lanes), LANES, &mut cf);
        for (i, ray) in rays.iter().enumerate() {
            let want = shader.radiance(ray, &mut cp);
            let bits = |v: Vec3| v.to_array().map(f32::to_bits);
            assert_eq!(bits(fast[i]), bits(want), "{ray:?}");
            shaded += usize::from(want != Vec3::ZERO);
        }
        assert_eq!(cp, cf, "packet {k}");
    }
    assert!(shaded > 3000, "{shaded}");
}

/// The same bits, or both NaN (a NaN's payload is not part of the definition).
fn same(a: Vec3, b: Vec3) -> bool {
    (0..3).all(|c| a[c].to_bits() == b[c].to_bits() || (a[c].is_nan() && b[c].is_nan()))
}

/// `radiance_of_ray_lanes_x8` of odd rays against `radiance` ray by ray: directions that
/// are not unit (up steeper than the zenith, so the sky's clamp bites), zero, NaN or
/// infinite, origins NaN, infinite or far away, mixed in one packet with ordinary rays (the
/// direct light and the sky are summed in lanes, with masks per light and outcome).
fn assert_odd_rays_are_shaded_as_each_ray_alone<S: sdf_core::Sdf>(scene: &Scene<S>, label: &str) {
    use sdf_core::ray::Ray;
    use sdf_core::shading::packet_of;
    let shader = SceneShader::new(scene);
    let (nan, inf) = (f32::NAN, f32::INFINITY);
    let eye = scene.camera.eye;
    let forward = scene.camera.forward;
    let odd_dirs = [
        Vec3::new(0.1, 2.5, 0.3),
        Vec3::ZERO,
        Vec3::new(nan, 0.2, 1.0),
        Vec3::new(0.0, nan, 1.0),
        Vec3::new(0.0, inf, 0.0),
        Vec3::new(0.3, -inf, 1.0),
        Vec3::new(-0.0, -0.0, -0.0),
        Vec3::new(1e-39, -1e-39, 1e-39),
        forward * 3.0,
    ];
    let odd_origins = [
        Vec3::new(nan, 1.0, 0.0),
        Vec3::splat(inf),
        Vec3::new(0.0, -inf, 0.0),
        Vec3::new(1e30, 2.0, -1e30),
    ];
    let (mut cp, mut cf) = (Counters::default(), Counters::default());
    let mut lit = 0;
    for k in 0..240usize {
        let rays: [Ray; LANES] = std::array::from_fn(|i| {
            let j = k * LANES + i;
            let a = j as f32 * 0.61;
            let aim = Vec3::new(a.sin() * 0.5, -0.05 - 0.35 * (a * 1.7).cos().abs(), 0.0);
            let mut ray = Ray {
                origin: eye,
                dir: (forward + aim).normalize_or(Vec3::Z),
            };
            match j % 5 {
                1 => ray.dir = odd_dirs[(j / 5) % odd_dirs.len()],
                3 if j % 15 == 3 => ray.origin = odd_origins[(j / 15) % odd_origins.len()],
                _ => {}
            }
            ray
        });
        let lanes = packet_of(&rays);
        let (fast, steps) = shader.radiance_of_ray_lanes_x8(&rays, Some(&lanes), LANES, &mut cf);
        for (i, ray) in rays.iter().enumerate() {
            let before = cp.primary_steps;
            let want = shader.radiance(ray, &mut cp);
            let marched = (cp.primary_steps - before) as u32;
            assert_eq!(steps[i], marched, "{label}: {ray:?}: the march");
            assert!(
                same(fast[i], want),
                "{label}: {ray:?}: {} vs {want}",
                fast[i]
            );
            lit += usize::from(want.is_finite() && want != Vec3::ZERO);
        }
    }
    assert_eq!(cp, cf, "{label}: counters");
    assert!(lit > 1000, "{label}: only {lit} rays shaded");
}

#[test]
fn odd_rays_in_lanes_are_shaded_as_each_ray_alone() {
    use sdf_core::scene::{ShadingModel, Shadows};
    use sdf_core::scenes::{BasicObjects, MaterialsScene, OcclusionScene};
    let ch11 = CameraEffectsScene::scene(None, None);
    assert_odd_rays_are_shaded_as_each_ray_alone(&ch11, "ch11");
    let basic = BasicObjects::scene(ShadingModel::BlinnPhong, Shadows::Hard);
    assert_odd_rays_are_shaded_as_each_ray_alone(&basic, "basic objects");
    let soft = BasicObjects::scene(ShadingModel::Pbr, Shadows::Improved { k: 8.0 });
    assert_odd_rays_are_shaded_as_each_ray_alone(&soft, "basic objects, PBR, soft");
    let materials = MaterialsScene::scene(MaterialsScene::KINDS, true, 0.9);
    assert_odd_rays_are_shaded_as_each_ray_alone(&materials, "materials");
    // Chapter 9's field in lanes once took `fast_min` where its scalar field takes
    // `f32::min`, so a NaN direction marched 10 steps in lanes and 6 alone (found here).
    let ao = OcclusionScene::scene(Some(OcclusionScene::AO));
    assert_odd_rays_are_shaded_as_each_ray_alone(&ao, "occlusion");
}

/// `display_span` (the chapter's display pass, eight pixels in SIMD lanes) is `display` of
/// each pixel bit for bit: with and without the vignette, short spans, an image wider than
/// the vignette's column cache, and linear colours that are NaN, infinite, negative or huge.
#[test]
fn the_display_of_a_span_is_the_display_of_each_pixel() {
    use sdf_core::Vec2;
    let (nan, inf) = (f32::NAN, f32::INFINITY);
    let odd = [nan, inf, -inf, -1.0, 0.0, -0.0, 3e38, 1e-39];
    for vignette in [None, Some(0.6)] {
        let mut scene = CameraEffectsScene::scene(None, None);
        scene.effects.vignette = vignette;
        for width in [203u32, 5000] {
            let shader = SceneShader::new(&scene);
            let height = 7;
            for y in 0..height {
                let mut x0 = 0;
                while x0 < width {
                    let n = LANES.min((width - x0) as usize);
                    let linear: Vec<Vec3> = (0..n)
                        .map(|k| {
                            let j = (x0 as usize + k) * 3 + y as usize;
                            let v = (j as f32 * 0.37).sin().abs() * 2.0;
                            let mut c = Vec3::new(v, 0.5 * v, 1.0 - v);
                            if j % 5 == 0 {
                                c[j % 3] = odd[(j / 5) % odd.len()];
                            }
                            c
                        })
                        .collect();
                    let mut out = [Vec3::ZERO; LANES];
                    shader.display_span(x0, y, width, height, &linear, &mut out[..n]);
                    for (k, c) in linear.iter().enumerate() {
                        let x = x0 + k as u32;
                        let uv01 = Vec2::new(
                            (x as f32 + 0.5) / width as f32,
                            (y as f32 + 0.5) / height as f32,
                        );
                        let want = shader.display(*c, uv01);
                        assert!(same(out[k], want), "{vignette:?} {width}: ({x}, {y}) {c}");
                    }
                    x0 += n as u32;
                }
            }
        }
    }
}

/// `span_radiance_with` the frame's `LensTables` is `span_radiance` bit for bit, with the
/// same counts: tables that fit, tables made for another size or ray count (not used), and
/// tables made and then made again for this frame.
#[test]
fn lens_tables_give_the_spans_their_own_spiral_and_rotations() {
    use sdf_core::camera_effects::{span_radiance_with, LensTables};
    for dof in settings() {
        let scene = CameraEffectsScene::scene(dof, None);
        let shader = SceneShader::new(&scene);
        let dof = scene.effects.depth_of_field.as_ref();
        let mut fits = LensTables::default();
        fits.prepare(
            Some(&DepthOfField {
                samples: 3,
                aperture: 0.2,
                focus_distance: 2.0,
            }),
            W + 1,
            H,
        );
        fits.prepare(dof, W, H);
        let mut stale = LensTables::default();
        stale.prepare(dof, W, H + 1);
        let mut other = LensTables::default();
        let more = dof.map(|d| DepthOfField {
            samples: d.samples + 2,
            ..*d
        });
        other.prepare(more.as_ref(), W, H);
        let mut want_c = Counters::default();
        let mut got_c = [Counters::default(); 3];
        for y in (0..H).step_by(7) {
            let mut x0 = 0;
            while x0 < W {
                let n = LANES.min((W - x0) as usize);
                let (mut want, mut want_s) = ([Vec3::ZERO; LANES], [0u32; LANES]);
                let (a, b) = (&mut want[..n], &mut want_s[..n]);
                span_radiance(&shader, dof, x0, y, W, H, a, b, &mut want_c);
                for (t, tables) in [&fits, &stale, &other].into_iter().enumerate() {
                    let (mut got, mut got_s) = ([Vec3::ZERO; LANES], [0u32; LANES]);
                    let (a, b, c) = (&mut got[..n], &mut got_s[..n], &mut got_c[t]);
                    span_radiance_with(&shader, dof, Some(tables), x0, y, W, H, a, b, c);
                    for k in 0..n {
                        assert!(same(got[k], want[k]), "{dof:?} table {t}: ({x0}+{k}, {y})");
                    }
                    assert_eq!(got_s, want_s, "{dof:?} table {t}: steps");
                }
                x0 += n as u32;
            }
        }
        for (t, c) in got_c.iter().enumerate() {
            assert_eq!(*c, want_c, "{dof:?} table {t}: counters");
        }
    }
}
