//! Chapter 7's packet path equals the plain terrain code bit for bit: the fbm bound of eight
//! points ([`FbmTerrain::distance_bound_x8`]), the bounded march of eight rays
//! ([`march_bounded_x8`]) and the bisection march ([`march_bisection_x8`]), heights and sun shadows of eight points
//! ([`FbmTerrain::height_x8`], [`terrain_shadow_x8`]) and the shaded span (with
//! `relaxation` 1) ([`TerrainShader`]'s `shade_span` against its
//! `shade`, pixel by pixel, with the counters).
//!
//! The over-relaxed march (`march_bounded_relaxed_x8`, the chapter's default on the packet
//! path) takes other steps, so it is held to a tolerance instead: its frames against the plain
//! frames within `Tolerance::STRICT_RENDER` (the golden tests' tolerance) on every pixel where
//! the plain march answered (not a step limit: there the relaxed march, with steps to spare,
//! often finds the ground the plain one gave up on), hit masks agreeing on at least 99.5 % of
//! all pixels with at most one in twenty of the differing ones where the plain march did not
//! give up, and every relaxed hit within the threshold of the surface.

use glam::Vec3;
use sdf_core::counters::Counters;
use sdf_core::march::{MarchSettings, Outcome};
use sdf_core::ray::Ray;
use sdf_core::scenes::TerrainScene;
use sdf_core::shading::PixelShader;
use sdf_core::terrain::{
    march_bisection_x8, march_bounded_x8, march_terrain, terrain_shadow, terrain_shadow_x8,
    FbmTerrain, HeightField, Terrain, TerrainMarch, TerrainShader, TERRAIN_LANES,
};

fn lcg(s: &mut u64) -> f32 {
    *s = s
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    ((*s >> 40) as f32) / (1u64 << 24) as f32
}

fn same(a: f32, b: f32) -> bool {
    a.to_bits() == b.to_bits() || a == b || (a.is_nan() && b.is_nan())
}

#[test]
fn bound_of_eight_points_is_the_scalar_bound() {
    let mut s = 5u64;
    let mut checked = 0;
    let mut full = 0;
    for octaves in [1, 2, 4, 7, 9, 12] {
        let f = TerrainScene::fbm(octaves);
        for round in 0..4000 {
            // Near the ground, high above it, below it, and (a few) far out where the lane
            // floor hands over to the scalar code.
            let scale = if round % 97 == 0 { 3e6 } else { 120.0 };
            let mut p = [Vec3::ZERO; TERRAIN_LANES];
            for q in &mut p {
                let x = (lcg(&mut s) - 0.5) * scale;
                let z = (lcg(&mut s) - 0.5) * scale;
                let y = f.height(x, z) + (lcg(&mut s) - 0.3) * [0.01, 0.5, 4.0, 20.0][round % 4];
                *q = Vec3::new(x, y, z);
            }
            let active = if round % 5 == 0 {
                (lcg(&mut s) * 255.0) as u8 | 1
            } else {
                0xff
            };
            // Lanes outside `active` may hold anything: they change nothing and read 0.
            for (i, q) in p.iter_mut().enumerate() {
                if active & (1 << i) == 0 && round % 2 == 0 {
                    *q = Vec3::splat(f32::NAN);
                }
            }
            let b = f.distance_bound_x8(&p, active);
            for (i, &q) in p.iter().enumerate() {
                if active & (1 << i) == 0 {
                    assert_eq!((b.bound[i], b.height[i], b.full[i]), (0.0, 0.0, false));
                    continue;
                }
                let want = f.distance_bound(q);
                assert!(
                    same(b.bound[i], want),
                    "{octaves} octaves, {}: lane {} vs scalar {want}",
                    q,
                    b.bound[i]
                );
                if b.full[i] {
                    full += 1;
                    let h = f.height(q.x, q.z);
                    assert!(same(b.height[i], h), "{q}: {} vs {h}", b.height[i]);
                }
                checked += 1;
            }
        }
    }
    eprintln!("{checked} lanes equal, {full} of them with the full height");
    assert!(full > 1000);
}

fn chapter_rays(w: u32, h: u32) -> (sdf_core::scene::Scene<TerrainScene>, Vec<Ray>) {
    let scene = TerrainScene::scene(2.0, TerrainScene::with_octaves(7));
    let cam = scene.camera;
    let rays = (0..h)
        .flat_map(|y| (0..w).map(move |x| cam.ray_for_pixel(x, y, w, h)))
        .collect();
    (scene, rays)
}

#[test]
fn march_of_eight_rays_is_the_scalar_march() {
    let (scene, rays) = chapter_rays(160, 90);
    let Terrain::Fbm(f) = &scene.sdf.terrain else {
        panic!("the chapter's default terrain is an fbm");
    };
    let f: &FbmTerrain = f;
    let mut s = 9u64;
    let mut outcomes = [0usize; 5];
    for (k, chunk) in rays.chunks(TERRAIN_LANES).enumerate() {
        let mut r8 = [chunk[0]; TERRAIN_LANES];
        r8[..chunk.len()].copy_from_slice(chunk);
        let mut max_distance = [scene.march.max_distance; TERRAIN_LANES];
        if k % 3 == 0 {
            for m in &mut max_distance {
                *m = 2.0 + lcg(&mut s) * 60.0;
            }
        }
        let mut settings = scene.march;
        if k % 7 == 0 {
            settings.max_steps = 1 + (lcg(&mut s) * 40.0) as u32;
        }
        let active = if k % 4 == 1 { 0b1011_0110 } else { 0xff };
        let got = march_bounded_x8(f, &r8, &max_distance, &settings, active);
        for i in 0..TERRAIN_LANES {
            if active & (1 << i) == 0 {
                continue;
            }
            let lane = MarchSettings {
                max_distance: max_distance[i],
                ..settings
            };
            let want = march_terrain(f, &r8[i], &lane, TerrainMarch::Bounded);
            assert_eq!(got[i], want, "span {k} lane {i}");
            assert!(same(got[i].t, want.t) && same(got[i].distance, want.distance));
            outcomes[match want.outcome {
                Outcome::Hit => 0,
                Outcome::Miss => 1,
                Outcome::StepLimit => 2,
                Outcome::Inside => 3,
                Outcome::Invalid => 4,
            }] += 1;
        }
    }
    eprintln!("hit, miss, step limit, inside, invalid: {outcomes:?}");
    assert!(outcomes[0] > 1000 && outcomes[1] > 1000 && outcomes[2] > 10);
    // A ray that starts under the ground.
    let under = Ray::new(Vec3::new(0.0, -30.0, 0.0), Vec3::Z).unwrap();
    let got = march_bounded_x8(
        f,
        &[under; TERRAIN_LANES],
        &[90.0; TERRAIN_LANES],
        &scene.march,
        0xff,
    );
    assert_eq!(got[3].outcome, Outcome::Inside);
    assert_eq!(
        got[3],
        march_terrain(f, &under, &scene.march, TerrainMarch::Bounded)
    );
}

/// Every pixel of the span path against `shade`, and the counters.
fn assert_spans_equal(scene: &sdf_core::scene::Scene<TerrainScene>, method: TerrainMarch) {
    let (w, h) = (213, 120); // not a multiple of eight: the last span is short
    let mut shader = TerrainShader::new(scene, method);
    // Without over-relaxation and local bounds the packet path is the plain code bit for bit.
    shader.relaxation = 1.0;
    shader.local = false;
    let mut plain = Counters::default();
    let mut span = Counters::default();
    let mut out = [Vec3::ZERO; TERRAIN_LANES];
    let mut steps = [0u32; TERRAIN_LANES];
    for y in 0..h {
        for x0 in (0..w).step_by(TERRAIN_LANES) {
            let n = (w - x0).min(TERRAIN_LANES as u32) as usize;
            shader.shade_span(x0, y, w, h, &mut out[..n], &mut steps[..n], &mut span);
            for i in 0..n {
                let before = plain.primary_steps;
                let want = shader.shade(x0 + i as u32, y, w, h, &mut plain);
                let got = out[i];
                assert!(
                    same(got.x, want.x) && same(got.y, want.y) && same(got.z, want.z),
                    "{method:?} pixel ({}, {y}): {got} vs {want}",
                    x0 + i as u32
                );
                assert_eq!(steps[i] as u64, plain.primary_steps - before);
            }
        }
    }
    assert_eq!(format!("{span:?}"), format!("{plain:?}"));
}

#[test]
fn shaded_spans_are_the_plain_pixels() {
    for time in [0.0, 2.0, 11.0] {
        let scene = TerrainScene::scene(time, TerrainScene::with_octaves(7));
        assert_spans_equal(&scene, TerrainMarch::Bounded);
    }
    let scene = TerrainScene::scene(2.0, TerrainScene::with_octaves(3));
    assert_spans_equal(&scene, TerrainMarch::Bounded);
    assert_spans_equal(&scene, TerrainMarch::BISECTION);
    assert_spans_equal(&scene, TerrainMarch::TALK);
    // The lake fills much of the view looking down.
    let mut scene = TerrainScene::scene(2.0, TerrainScene::with_octaves(7));
    scene.camera = scene.sdf.flight_camera(2.0, 0.6, -0.5);
    assert_spans_equal(&scene, TerrainMarch::Bounded);
}

#[test]
fn heights_and_shadows_of_eight_points_are_the_scalar_ones() {
    let f = TerrainScene::fbm(7);
    let sun = TerrainScene::SUN.normalize();
    let mut s = 21u64;
    let mut lit = 0;
    let mut dark = 0;
    for round in 0..3000 {
        let scale = if round % 101 == 0 { 4e6 } else { 80.0 };
        let mut x = [0.0; TERRAIN_LANES];
        let mut z = [0.0; TERRAIN_LANES];
        let mut o = [Vec3::ZERO; TERRAIN_LANES];
        for i in 0..TERRAIN_LANES {
            x[i] = (lcg(&mut s) - 0.5) * scale;
            z[i] = (lcg(&mut s) - 0.5) * scale;
            o[i] = Vec3::new(x[i], f.height(x[i], z[i]) + 0.002 + lcg(&mut s) * 0.3, z[i]);
        }
        if round == 1 {
            // The lattice point -0 (whose floor is -0).
            (x[3], z[3]) = (-0.0, -0.0);
        }
        if round % 40 == 0 {
            // A NaN origin: the scalar loop steps on by its minimum step (lit).
            o[round / 40 % TERRAIN_LANES] = Vec3::splat(f32::NAN);
        }
        let active = if round % 3 == 0 {
            (lcg(&mut s) * 255.0) as u8
        } else {
            0xff
        };
        let h = f.height_x8(&x, &z, active);
        let (k, steps) = if round % 2 == 0 { (24.0, 32) } else { (1e4, 7) };
        let sh = terrain_shadow_x8(&f, &o, sun, k, steps, active);
        for i in 0..TERRAIN_LANES {
            if active & (1 << i) == 0 {
                assert_eq!(sh[i], (1.0, 0));
                continue;
            }
            assert!(
                same(h[i], f.height(x[i], z[i])),
                "height at {}, {}",
                x[i],
                z[i]
            );
            let want = terrain_shadow(&f, o[i], sun, k, steps);
            assert!(
                same(sh[i].0, want.0) && sh[i].1 == want.1,
                "shadow from {}: {:?} vs {want:?}",
                o[i],
                sh[i]
            );
            if want.0 > 0.5 {
                lit += 1;
            } else {
                dark += 1;
            }
        }
    }
    eprintln!("shadows: {lit} lit, {dark} dark");
    assert!(lit > 1000 && dark > 1000);
}

#[test]
fn bisection_march_of_eight_rays_is_the_scalar_march() {
    let (scene, rays) = chapter_rays(160, 90);
    let Terrain::Fbm(f) = &scene.sdf.terrain else {
        panic!("the chapter's default terrain is an fbm");
    };
    let mut s = 13u64;
    let mut outcomes = [0usize; 5];
    for (factor, min_step) in [(0.5, 2e-3), (0.9, 1e-2)] {
        for (k, chunk) in rays.chunks(TERRAIN_LANES).enumerate() {
            let mut r8 = [chunk[0]; TERRAIN_LANES];
            r8[..chunk.len()].copy_from_slice(chunk);
            // Reflection-like rays too: from the lake upward.
            if k % 5 == 2 {
                for r in &mut r8 {
                    let d = Vec3::new(r.dir.x, (lcg(&mut s) * 0.3).max(1e-3), r.dir.z);
                    *r = Ray::new(Vec3::new(r.origin.x, 1e-3, r.origin.z + 10.0), d).unwrap();
                }
            }
            let mut max_distance = [scene.march.max_distance; TERRAIN_LANES];
            if k % 3 == 0 {
                for m in &mut max_distance {
                    *m = 2.0 + lcg(&mut s) * 60.0;
                }
            }
            let mut settings = scene.march;
            if k % 7 == 0 {
                settings.max_steps = 1 + (lcg(&mut s) * 60.0) as u32;
            }
            let active = if k % 4 == 1 { 0b0110_1101 } else { 0xff };
            let method = TerrainMarch::Bisection { factor, min_step };
            let got =
                march_bisection_x8(f, &r8, &max_distance, &settings, factor, min_step, active);
            for i in 0..TERRAIN_LANES {
                if active & (1 << i) == 0 {
                    continue;
                }
                let lane = MarchSettings {
                    max_distance: max_distance[i],
                    ..settings
                };
                let want = march_terrain(f, &r8[i], &lane, method);
                assert_eq!(got[i], want, "span {k} lane {i}");
                assert!(same(got[i].t, want.t) && same(got[i].distance, want.distance));
                outcomes[match want.outcome {
                    Outcome::Hit => 0,
                    Outcome::Miss => 1,
                    Outcome::StepLimit => 2,
                    Outcome::Inside => 3,
                    Outcome::Invalid => 4,
                }] += 1;
            }
        }
    }
    eprintln!("bisection: hit, miss, step limit, inside, invalid: {outcomes:?}");
    assert!(outcomes[0] > 1000 && outcomes[1] > 1000 && outcomes[2] > 10);
    // Rays under the ground, a budget of no steps or one, and idle lanes.
    let under = Ray::new(Vec3::new(0.0, -30.0, 0.0), Vec3::Z).unwrap();
    let mut r8: [Ray; TERRAIN_LANES] = std::array::from_fn(|i| rays[i * 997]);
    r8[3] = under;
    for max_steps in [0, 1, 2, scene.march.max_steps] {
        let settings = MarchSettings {
            max_steps,
            ..scene.march
        };
        let far = [settings.max_distance; TERRAIN_LANES];
        let got = march_bisection_x8(f, &r8, &far, &settings, 0.5, 2e-3, 0b1111_1011);
        assert_eq!((got[2].outcome, got[2].steps), (Outcome::Miss, 0));
        for i in (0..TERRAIN_LANES).filter(|&i| i != 2) {
            let method = TerrainMarch::Bisection {
                factor: 0.5,
                min_step: 2e-3,
            };
            let want = march_terrain(f, &r8[i], &settings, method);
            assert_eq!(got[i], want, "{max_steps} steps, lane {i}");
            assert!(same(got[i].t, want.t) && same(got[i].distance, want.distance));
        }
        if max_steps > 0 {
            assert_eq!(got[3].outcome, Outcome::Inside);
        }
    }
}

/// The plain frame (`shade`, one ray at a time) and the packet frame (`shade_span`, relaxed)
/// as RGB8 images, with each pixel's primary march.
fn frames(
    scene: &sdf_core::scene::Scene<TerrainScene>,
    w: u32,
    h: u32,
) -> (image::RgbImage, image::RgbImage, Vec<(Outcome, Outcome)>) {
    let shader = TerrainShader::new(scene, TerrainMarch::Bounded);
    assert!(
        shader.relaxation > 1.0,
        "the chapter relaxes its packet march"
    );
    let mut plain = image::RgbImage::new(w, h);
    let mut fast = image::RgbImage::new(w, h);
    let mut outcomes = Vec::new();
    let to8 =
        |c: Vec3| image::Rgb([c.x, c.y, c.z].map(|v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8));
    let mut c = Counters::default();
    let mut out = [Vec3::ZERO; TERRAIN_LANES];
    let mut steps = [0u32; TERRAIN_LANES];
    for y in 0..h {
        for x0 in (0..w).step_by(TERRAIN_LANES) {
            let n = (w - x0).min(TERRAIN_LANES as u32) as usize;
            shader.shade_span(x0, y, w, h, &mut out[..n], &mut steps[..n], &mut c);
            let rays: [Ray; TERRAIN_LANES] = std::array::from_fn(|i| {
                scene
                    .camera
                    .ray_for_pixel(x0 + (i as u32).min(n as u32 - 1), y, w, h)
            });
            let active = ((1u32 << n) - 1) as u8;
            let relaxed = shader.trace_x8(&rays, active, &scene.march);
            for i in 0..n {
                let x = x0 + i as u32;
                fast.put_pixel(x, y, to8(out[i]));
                plain.put_pixel(x, y, to8(shader.shade(x, y, w, h, &mut c)));
                let (r_plain, _) = shader.trace(&rays[i], &scene.march);
                let (r_fast, water) = relaxed[i];
                outcomes.push((r_plain.outcome, r_fast.outcome));
                if r_fast.outcome == Outcome::Hit && !water {
                    // A relaxed hit is a point above the ground within the threshold.
                    let Terrain::Fbm(f) = &scene.sdf.terrain else {
                        unreachable!()
                    };
                    let p = rays[i].at(r_fast.t);
                    let gap = p.y - f.height(p.x, p.z);
                    assert!(
                        gap > -scene.march.threshold(r_fast.t)
                            && gap < scene.march.threshold(r_fast.t),
                        "pixel ({x}, {y}): gap {gap} at t {}",
                        r_fast.t
                    );
                }
            }
        }
    }
    (plain, fast, outcomes)
}

#[test]
fn relaxed_frames_are_the_plain_frames_within_the_golden_tolerance() {
    use sdf_tests::golden::{compare, Tolerance};
    for time in [0.0, 2.0, 11.0] {
        let scene = TerrainScene::scene(time, TerrainScene::with_octaves(7));
        let (plain, fast, outcomes) = frames(&scene, 640, 360);
        let whole = compare(&fast, &plain, &Tolerance::STRICT_RENDER);
        // Where the plain march ran out of steps it has no answer (the pixel shows sky unless
        // it ended near the ground); the relaxed march, taking fewer steps, often has one.
        // Those pixels are counted, not compared.
        let mut answered = plain.clone();
        let mut gave_up = 0;
        for (k, (o, _)) in outcomes.iter().enumerate() {
            if *o == Outcome::StepLimit {
                let (x, y) = (k as u32 % 640, k as u32 / 640);
                answered.put_pixel(x, y, *fast.get_pixel(x, y));
                gave_up += 1;
            }
        }
        let cmp = compare(&fast, &answered, &Tolerance::STRICT_RENDER);
        let hit = |o: Outcome| o == Outcome::Hit;
        let differ: Vec<_> = outcomes
            .iter()
            .filter(|(a, b)| hit(*a) != hit(*b))
            .collect();
        let agree = 1.0 - differ.len() as f64 / outcomes.len() as f64;
        let not_limits = differ
            .iter()
            .filter(|(a, _)| *a != Outcome::StepLimit)
            .count();
        eprintln!(
            "time {time}: where the plain march answered, {:.3} % of the pixels off by more \
             than 8 levels, mean {:.3} levels, max {}; the whole frame {:.3} % off, mean {:.3}; \
             {gave_up} plain step limits; hit masks agree on {:.3} % ({} pixels differ, \
             {not_limits} of them not a plain step limit)",
            100.0 * cmp.off_fraction,
            cmp.mean_levels,
            cmp.max_levels,
            100.0 * whole.off_fraction,
            whole.mean_levels,
            100.0 * agree,
            differ.len()
        );
        assert!(
            cmp.within(&Tolerance::STRICT_RENDER),
            "time {time}: {cmp:?}"
        );
        assert!(agree >= 0.995, "time {time}: masks agree on {agree}");
        assert!(
            not_limits * 20 <= differ.len().max(20),
            "time {time}: {not_limits} of {} differing masks where the plain march did not give up",
            differ.len()
        );
    }
}
