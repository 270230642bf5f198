//! Chapter 7's local bounds ([`LocalBounds`]) are bounds: every tile's height bound is at
//! least the height at dense samples over the tile, the slope bound at least the measured
//! gradient over the 3 × 3 tiles around it, [`LocalBounds::refine`] never more than the
//! distance to dense surface points nor than `y − h`, and [`LocalBounds::clear_ahead`]'s
//! segments stay above the ground at dense samples along the ray. The march with them
//! ([`march_local_relaxed_x8`]) is [`march_bounded_relaxed_x8`] bit for bit when the bounds
//! belong to another terrain, and takes far fewer steps with its own; its frames are held to
//! the plain frames by `terrain_packets.rs`'s
//! `relaxed_frames_are_the_plain_frames_within_the_golden_tolerance` (the chapter's scene
//! carries the bounds), and each of its lanes to the one-ray [`march_local_relaxed`] bit for
//! bit.

use glam::{Vec2, Vec3};
use sdf_core::march::MarchSettings;
use sdf_core::march::Outcome;
use sdf_core::ray::Ray;
use sdf_core::scenes::TerrainScene;
use sdf_core::terrain::{
    march_bounded_relaxed_x8, march_local_relaxed, march_local_relaxed_x8, FbmTerrain, HeightField,
    LocalBounds, Terrain, TerrainShader, TileRay, TERRAIN_LANES,
};

fn lcg(s: &mut u64) -> f32 {
    *s = s
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    ((*s >> 40) as f32) / (1u64 << 24) as f32
}

fn chapter() -> (FbmTerrain, LocalBounds) {
    let f = TerrainScene::fbm(7);
    let (x0, z0, tile, nx, nz) = TerrainScene::LOCAL_REGION;
    (
        f,
        LocalBounds::new(&f, x0, z0, tile, nx, nz).expect("a valid grid"),
    )
}

#[test]
fn tile_bounds_hold_at_dense_samples() {
    let (f, g) = chapter();
    let mut s = 7u64;
    let (mut tighter_top, mut tighter_slope, mut tiles) = (0, 0, 0);
    for _ in 0..300 {
        // A tile of the flight's region, sampled on a 41 × 41 grid including its edges, and
        // its 3 × 3 neighbourhood for the slope.
        let cx = (-60.0 + lcg(&mut s) * 120.0).floor();
        let cz = (-40.0 + lcg(&mut s) * 240.0).floor();
        let (inside_x, inside_z) = (cx + 0.5, cz + 0.5);
        let top = g.top_at(inside_x, inside_z);
        let slope = g.slope_at(inside_x, inside_z);
        let mut highest = f32::MIN;
        for i in 0..=40 {
            for j in 0..=40 {
                let (x, z) = (cx + i as f32 / 40.0, cz + j as f32 / 40.0);
                highest = highest.max(f.height(x, z));
            }
        }
        assert!(
            highest <= top,
            "tile ({cx}, {cz}): height {highest} > bound {top}"
        );
        let mut steepest = 0.0_f32;
        for i in 0..=60 {
            for j in 0..=60 {
                let (x, z) = (cx - 1.0 + i as f32 / 20.0, cz - 1.0 + j as f32 / 20.0);
                steepest = steepest.max(f.height_gradient(x, z).1.length());
            }
        }
        assert!(
            steepest <= slope * 1.0001,
            "tile ({cx}, {cz}): slope {steepest} > bound {slope}"
        );
        tiles += 1;
        tighter_top += usize::from(top < f.max_height() - 1.0);
        tighter_slope += usize::from(slope < 0.8 * f.lipschitz());
    }
    eprintln!(
        "{tiles} tiles: height bound 1 below the global one on {tighter_top}, slope bound \
         below 0.8 L on {tighter_slope}"
    );
    // The bounds are local: most tiles are well below the global ones.
    assert!(tighter_top * 2 > tiles && tighter_slope * 2 > tiles);
    // Outside the region: the global bounds.
    assert_eq!(g.top_at(500.0, 0.0), f.max_height());
    assert_eq!(g.slope_at(0.0, -500.0), f.lipschitz());
}

#[test]
fn refined_bound_never_exceeds_the_distance() {
    let (f, g) = chapter();
    let mut s = 11u64;
    let mut raised = 0;
    for k in 0..400 {
        let (x, z) = (-40.0 + lcg(&mut s) * 80.0, lcg(&mut s) * 120.0);
        let h = f.height(x, z);
        let y = h + lcg(&mut s) * if k % 2 == 0 { 0.5 } else { 4.0 };
        let p = Vec3::new(x, y, z);
        let d0 = f.distance_bound(p);
        let d = g.refine(p, d0, Some(h));
        assert!(
            d >= d0 && d <= y - h + 1e-6,
            "{p}: {d} against {d0}, gap {}",
            y - h
        );
        raised += usize::from(d > 1.2 * d0);
        // Dense surface points within the bound's reach (and a little more).
        let reach = d + 0.05;
        let n = 60;
        let mut nearest = f32::MAX;
        for i in -n..=n {
            for j in -n..=n {
                let q = Vec2::new(x, z) + Vec2::new(i as f32, j as f32) * (reach / n as f32);
                let surface = Vec3::new(q.x, f.height(q.x, q.y), q.y);
                nearest = nearest.min((p - surface).length());
            }
        }
        assert!(d <= nearest + 1e-4, "{p}: bound {d} > distance {nearest}");
    }
    eprintln!("{raised} of 400 bounds raised by more than 20 %");
    assert!(raised > 100);
    // NaN stays NaN, and the height below the ground is ignored.
    assert!(g
        .refine(Vec3::new(0.0, 1.0, 10.0), f32::NAN, Some(0.0))
        .is_nan());
    let below = Vec3::new(0.0, f.height(0.0, 10.0) - 0.5, 10.0);
    let d0 = f.distance_bound(below);
    assert_eq!(g.refine(below, d0, Some(below.y + 0.5)), d0);
}

#[test]
fn clear_segments_stay_above_the_ground() {
    let (f, g) = chapter();
    let mut s = 5u64;
    let (mut long, mut rays) = (0, 0);
    for _ in 0..2000 {
        let origin = Vec3::new(
            -30.0 + lcg(&mut s) * 60.0,
            3.0 + lcg(&mut s) * 5.0,
            lcg(&mut s) * 100.0,
        );
        let mut dir = Vec3::new(lcg(&mut s) - 0.5, -0.4 * lcg(&mut s), lcg(&mut s) - 0.5);
        // Some rays move in one horizontal axis only (or barely in the other): their edges
        // in the other axis are never reached.
        match rays % 10 {
            1 => dir.x = 0.0,
            2 => dir.z = 0.0,
            3 => dir.z = 1e-39,
            _ => {}
        }
        let Some(ray) = Ray::new(origin, dir) else {
            continue;
        };
        if origin.y <= f.height(origin.x, origin.z) {
            continue;
        }
        rays += 1;
        let clear = g.clear_ahead(&TileRay::new(&ray), 0.0, 60.0);
        let end = clear.min(60.0);
        long += usize::from(end > 5.0);
        for k in 0..=2000 {
            let p = ray.at(end * k as f32 / 2000.0);
            assert!(
                p.y > f.height(p.x, p.z),
                "{origin} {dir}: {p} under the ground within the clear {clear}"
            );
        }
    }
    eprintln!("{rays} rays, {long} clear for more than 5 units");
    assert!(long * 4 > rays);
}

#[test]
fn the_local_march_takes_fewer_steps_and_ignores_another_terrains_bounds() {
    let scene = TerrainScene::scene(2.0, TerrainScene::with_octaves(7));
    let Terrain::Fbm(f) = &scene.sdf.terrain else {
        panic!("the chapter's default terrain is an fbm");
    };
    let own = scene
        .sdf
        .local_bounds
        .as_deref()
        .expect("the scene's bounds");
    assert_eq!(own.terrain(), f);
    let other = {
        let o = TerrainScene::fbm(6);
        let (x0, z0, tile, nx, nz) = TerrainScene::LOCAL_REGION;
        LocalBounds::new(&o, x0, z0, tile, nx, nz).unwrap()
    };
    let (w, h) = (160, 90);
    let omega = TerrainShader::RELAXATION;
    let (mut plain_steps, mut local_steps) = (0u64, 0u64);
    let (mut hits, mut differ) = (0, 0);
    for y in 0..h {
        for x0 in (0..w).step_by(TERRAIN_LANES) {
            let rays: [Ray; TERRAIN_LANES] =
                std::array::from_fn(|i| scene.camera.ray_for_pixel(x0 + i as u32, y, w, h));
            let far = [scene.march.max_distance; TERRAIN_LANES];
            let a = march_bounded_relaxed_x8(f, &rays, &far, &scene.march, omega, 0xff);
            let b = march_local_relaxed_x8(f, Some(&other), &rays, &far, &scene.march, omega, 0xff);
            let c = march_local_relaxed_x8(f, Some(own), &rays, &far, &scene.march, omega, 0xff);
            for i in 0..TERRAIN_LANES {
                assert_eq!(
                    format!("{:?}", a[i]),
                    format!("{:?}", b[i]),
                    "({x0}+{i}, {y})"
                );
                plain_steps += u64::from(a[i].steps);
                local_steps += u64::from(c[i].steps);
                differ +=
                    usize::from((a[i].outcome == Outcome::Hit) != (c[i].outcome == Outcome::Hit));
                if c[i].outcome == Outcome::Hit {
                    hits += 1;
                    let p = rays[i].at(c[i].t);
                    let gap = p.y - f.height(p.x, p.z);
                    assert!(gap.abs() < scene.march.threshold(c[i].t), "gap {gap}");
                }
            }
        }
    }
    eprintln!(
        "steps: {plain_steps} without the local bounds, {local_steps} with them; {hits} hits, \
         {differ} hit masks differ"
    );
    assert!(hits > 5000);
    assert!(
        differ * 200 <= (w * h) as usize,
        "{differ} hit masks differ"
    );
    assert!(
        local_steps * 10 < plain_steps * 6,
        "{local_steps} vs {plain_steps}"
    );
}

/// Lane `i` of [`march_local_relaxed_x8`] is [`march_local_relaxed`] of ray `i` bit for bit:
/// the chapter's rays at four times, with the terrain's bounds, another terrain's and none,
/// relaxed and not, short limits of distance and steps, idle lanes, and rays that start under
/// the ground, outside the grid, above everything, or move along an axis.
#[test]
fn each_lane_of_the_local_march_is_the_one_ray_march() {
    let (w, h) = (96, 54);
    let other = {
        let o = TerrainScene::fbm(6);
        let (x0, z0, tile, nx, nz) = TerrainScene::LOCAL_REGION;
        LocalBounds::new(&o, x0, z0, tile, nx, nz).unwrap()
    };
    let mut s = 5u64;
    let (mut outcomes, mut walked) = ([0usize; 5], 0usize);
    for time in [0.0, 2.0, 7.0, 20.0] {
        let scene = TerrainScene::scene(time, TerrainScene::with_octaves(7));
        let Terrain::Fbm(f) = &scene.sdf.terrain else {
            panic!("the chapter's default terrain is an fbm");
        };
        let own = scene.sdf.local_bounds.as_deref();
        let mut rays: Vec<Ray> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| scene.camera.ray_for_pixel(x, y, w, h))
            .collect();
        let eye = scene.camera.ray_for_pixel(0, 0, w, h).origin;
        for (o, d) in [
            (Vec3::new(3.0, -30.0, 5.0), Vec3::Z),
            (Vec3::new(-500.0, 10.0, 20.0), Vec3::new(1.0, -0.05, 0.0)),
            (eye, Vec3::new(0.0, -0.2, 1.0)),
            (eye, Vec3::new(0.3, -0.1, 0.0)),
            (eye + Vec3::Y * 200.0, Vec3::new(0.2, -1.0, 0.7)),
            (eye, Vec3::Y),
            (eye, -Vec3::Y),
            (Vec3::new(10.0, 50.0, 300.0), Vec3::new(-0.1, -0.3, -1.0)),
        ] {
            rays.push(Ray::new(o, d).unwrap());
        }
        for (k, chunk) in rays.chunks(TERRAIN_LANES).enumerate() {
            let mut r8 = [chunk[0]; TERRAIN_LANES];
            r8[..chunk.len()].copy_from_slice(chunk);
            let mut far = [scene.march.max_distance; TERRAIN_LANES];
            if k % 3 == 0 {
                for m in &mut far {
                    *m = 2.0 + lcg(&mut s) * 60.0;
                }
            }
            let mut settings: MarchSettings = scene.march;
            if k % 7 == 0 {
                settings.max_steps = 1 + (lcg(&mut s) * 20.0) as u32;
            }
            let active = if k % 4 == 1 { 0b1011_0110 } else { 0xff };
            for (bounds, omega) in [
                (own, TerrainShader::RELAXATION),
                (own, 1.0),
                (Some(&other), TerrainShader::RELAXATION),
                (None, TerrainShader::RELAXATION),
            ] {
                let got = march_local_relaxed_x8(f, bounds, &r8, &far, &settings, omega, active);
                for i in 0..TERRAIN_LANES {
                    if active & (1 << i) == 0 {
                        assert_eq!((got[i].outcome, got[i].steps), (Outcome::Miss, 0));
                        continue;
                    }
                    let want = march_local_relaxed(f, bounds, &r8[i], far[i], &settings, omega);
                    assert_eq!(got[i], want, "t = {time}, span {k} lane {i}");
                    assert_eq!(
                        (got[i].t.to_bits(), got[i].distance.to_bits()),
                        (want.t.to_bits(), want.distance.to_bits()),
                        "t = {time}, span {k} lane {i}"
                    );
                    outcomes[want.outcome as usize] += 1;
                    walked += usize::from(bounds.is_some_and(|g| {
                        let p = r8[i].at(0.0);
                        p.y > g.top_at(p.x, p.z)
                    }));
                }
            }
        }
    }
    eprintln!("outcomes {outcomes:?}, {walked} starts above their tile");
    assert!(outcomes[Outcome::Hit as usize] > 10_000, "{outcomes:?}");
    assert!(outcomes[Outcome::Miss as usize] > 5_000, "{outcomes:?}");
    assert!(outcomes[Outcome::StepLimit as usize] > 100, "{outcomes:?}");
    assert!(outcomes[Outcome::Inside as usize] > 10, "{outcomes:?}");
    assert!(walked > 1_000, "{walked}");
}
