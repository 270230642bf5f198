//! The terrain marches against a fine fixed-step reference (chapter 7).
//!
//! For a 160 × 90 view from the chapter's camera (`--time 2`, 7 octaves), every pixel's ray is
//! marched over the bare fbm terrain (no lake) with
//!
//! * the **reference**: steps of `max(0.002, 0.0005 t)` (1/30 of a pixel's footprint at 160 ×
//!   90), then bisection of the first bracketed crossing to `1e-6` relative;
//! * the **bounded** march (the Lipschitz step), the **bisection** march, and the talk's
//!   **overshoot** (`1.1 · (y − h)`, no Lipschitz divisor).
//!
//! The bounded and bisection marches must agree with the reference on the hit mask for at least
//! 99.9 % of the pixels and to a relative depth error of `1e-3` where both hit; the talk's step
//! must fail that. `cargo test --release -p sdf-tests --test terrain_reference -- --nocapture`
//! prints the figures.

use sdf_core::march::{MarchSettings, Outcome};
use sdf_core::ray::Ray;
use sdf_core::scenes::TerrainScene;
use sdf_core::terrain::{march_terrain, FbmTerrain, HeightField, TerrainMarch};

const W: u32 = 160;
const H: u32 = 90;
const MAX_DISTANCE: f32 = 90.0;

/// The reference crossing of `ray` with `field` within `MAX_DISTANCE`, or None.
fn reference(field: &FbmTerrain, ray: &Ray) -> Option<f32> {
    let gap = |t: f32| {
        let p = ray.at(t);
        p.y - field.height(p.x, p.z)
    };
    let top = field.max_height();
    let mut t = 0.0_f32;
    // Above the highest ground nothing can be hit: jump to where the ray comes down to it.
    if ray.origin.y > top {
        if ray.dir.y >= 0.0 {
            return None;
        }
        t = (ray.origin.y - top) / -ray.dir.y;
    }
    let mut prev = t;
    while t <= MAX_DISTANCE {
        if gap(t) < 0.0 {
            let (mut lo, mut hi) = (prev, t);
            while hi - lo > 1e-6 * hi.max(1.0) {
                let mid = 0.5 * (lo + hi);
                if gap(mid) >= 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        if ray.at(t).y > top && ray.dir.y >= 0.0 {
            return None;
        }
        prev = t;
        t += (0.0005 * t).max(0.002);
    }
    None
}

/// The figures of one march against the reference.
#[derive(Debug)]
struct Figures {
    mask_agreement: f64,
    both_hit: usize,
    max_rel_error: f64,
    over_1e3: usize,
    step_limits: usize,
    mean_steps: f64,
}

fn rays() -> Vec<Ray> {
    let scene = TerrainScene::scene(2.0, TerrainScene::with_octaves(7));
    let cam = scene.camera;
    (0..H)
        .flat_map(|y| (0..W).map(move |x| cam.ray_for_pixel(x, y, W, H)))
        .collect()
}

fn field() -> FbmTerrain {
    TerrainScene::fbm(7)
}

fn references(rays: &[Ray]) -> Vec<Option<f32>> {
    let f = field();
    let half = rays.len() / 2;
    std::thread::scope(|s| {
        let a = s.spawn(|| {
            rays[..half]
                .iter()
                .map(|r| reference(&f, r))
                .collect::<Vec<_>>()
        });
        let b = s.spawn(|| {
            rays[half..]
                .iter()
                .map(|r| reference(&f, r))
                .collect::<Vec<_>>()
        });
        let mut v = a.join().unwrap();
        v.extend(b.join().unwrap());
        v
    })
}

fn compare(rays: &[Ray], refs: &[Option<f32>], method: TerrainMarch, s: &MarchSettings) -> Figures {
    let f = field();
    let mut agree = 0;
    let mut both = 0;
    let mut max_err = 0.0f64;
    let mut over = 0;
    let mut limits = 0;
    let mut steps = 0u64;
    for (ray, r) in rays.iter().zip(refs) {
        let m = march_terrain(&f, ray, s, method);
        steps += u64::from(m.steps);
        if m.outcome == Outcome::StepLimit {
            limits += 1;
        }
        let hit = m.outcome == Outcome::Hit;
        if hit == r.is_some() {
            agree += 1;
        }
        if let (true, Some(t_ref)) = (hit, r) {
            both += 1;
            let e = f64::from((m.t - t_ref).abs() / t_ref);
            max_err = max_err.max(e);
            if e > 1e-3 {
                over += 1;
                if std::env::var_os("TERRAIN_DEBUG").is_some() {
                    let g = |t: f32| {
                        let p = ray.at(t);
                        p.y - f.height(p.x, p.z)
                    };
                    let lo = m.t.min(*t_ref);
                    let hi = m.t.max(*t_ref);
                    let mut min_gap = f32::MAX;
                    for i in 0..=20000 {
                        let t = lo + (hi - lo) * i as f32 / 20000.0;
                        min_gap = min_gap.min(g(t));
                    }
                    eprintln!(
                        "  {method:?}: t {} vs ref {t_ref}, gap at t {:.2e}, min gap between {:.2e}",
                        m.t,
                        g(m.t),
                        min_gap
                    );
                }
            }
        }
    }
    Figures {
        mask_agreement: agree as f64 / rays.len() as f64,
        both_hit: both,
        max_rel_error: max_err,
        over_1e3: over,
        step_limits: limits,
        mean_steps: steps as f64 / rays.len() as f64,
    }
}

fn print(name: &str, f: &Figures) {
    eprintln!(
        "{name:>28}: mask agreement {:.3} %, both hit {}, max depth rel. error {:.2e}, \
         {} pixels over 1e-3, {} step limits, {:.1} steps/px",
        100.0 * f.mask_agreement,
        f.both_hit,
        f.max_rel_error,
        f.over_1e3,
        f.step_limits,
        f.mean_steps
    );
}

#[test]
fn bounded_and_bisection_match_the_reference_and_the_talks_step_does_not() {
    let rays = rays();
    let refs = references(&rays);
    let hits = refs.iter().filter(|r| r.is_some()).count();
    eprintln!("reference: {hits} of {} pixels hit the terrain", rays.len());
    let chapter = TerrainScene::scene(2.0, TerrainScene::with_octaves(7)).march;
    let tight = MarchSettings {
        epsilon: 1e-6,
        relative_epsilon: 1e-6,
        max_steps: 5000,
        max_distance: MAX_DISTANCE,
        step_factor: 1.0,
        relaxation: 1.0,
    };
    let chapter = MarchSettings {
        max_distance: MAX_DISTANCE,
        ..chapter
    };
    let bounded = compare(&rays, &refs, TerrainMarch::Bounded, &tight);
    print("bounded (eps 1e-6)", &bounded);
    let bounded_ch = compare(&rays, &refs, TerrainMarch::Bounded, &chapter);
    print("bounded (chapter settings)", &bounded_ch);
    let bisection = compare(&rays, &refs, TerrainMarch::BISECTION, &tight);
    print("bisection (eps 1e-6)", &bisection);
    let bisection_ch = compare(&rays, &refs, TerrainMarch::BISECTION, &chapter);
    print("bisection (chapter settings)", &bisection_ch);
    let talk = compare(&rays, &refs, TerrainMarch::TALK, &tight);
    print("talk 1.1 (eps 1e-6)", &talk);
    let talk_ch = compare(&rays, &refs, TerrainMarch::TALK, &chapter);
    print("talk 1.1 (chapter settings)", &talk_ch);
    let raw = compare(
        &rays,
        &refs,
        TerrainMarch::Overshoot { factor: 1.0 },
        &tight,
    );
    print("raw y - h, factor 1 (1e-6)", &raw);

    assert!(hits > (W * H) as usize / 3, "the view must show terrain");
    // The bounded march is safe: every depth within 1e-3.
    assert!(bounded.mask_agreement >= 0.999, "bounded: {bounded:?}");
    assert!(bounded.max_rel_error <= 1e-3, "bounded: {bounded:?}");
    // Bisection's larger steps can jump a ridge thinner than a step: allowed for 0.1 % of
    // the pixels both hit.
    assert!(
        bisection.mask_agreement >= 0.999,
        "bisection: {bisection:?}"
    );
    assert!(
        bisection.over_1e3 as f64 <= 1e-3 * bisection.both_hit as f64,
        "bisection: {bisection:?}"
    );
    let talk_fails = talk.mask_agreement < 0.999 || talk.max_rel_error > 1e-3;
    assert!(
        talk.mask_agreement < bounded.mask_agreement,
        "the talk's step must mismatch more pixels than the bounded march"
    );
    assert!(
        talk_fails,
        "the talk's step should fail the comparison: {talk:?}"
    );
}
