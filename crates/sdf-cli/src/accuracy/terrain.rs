//! The `terrain` scene: chapter 7's fbm landscape and lake, marched with
//! [`march_terrain`] instead of the generic sphere tracer.
//!
//! Measured: [`TerrainMarch::Bounded`] (the Lipschitz-bounded step) and
//! [`TerrainMarch::BISECTION`] (half the height difference, at least 0.2 % of `t`, then
//! bisection of the bracketed crossing), with a budget of [`TERRAIN_MAX_STEPS`] height
//! evaluations. Reference: the bounded march at `ε = 1e-6`, `ε_rel = 1e-6` with a budget of
//! [`REFERENCE_STEPS`] (no fixed-step API exists). Normals are the analytic
//! `normalize(−∂h/∂x, 1, −∂h/∂z)` of the fbm gradient (one evaluation), `+Y` on the water, so
//! the normal error reflects only where the hit lies.

use std::sync::OnceLock;

use sdf_core::scenes::TerrainScene;
use sdf_core::terrain::{height_normal, march_terrain, HeightField, TerrainMarch};
use sdf_core::{Camera, MarchResult, MarchSettings, Outcome, Ray, Vec3};

/// Height-evaluation budget of the measured terrain marches.
pub const TERRAIN_MAX_STEPS: u32 = 1024;
/// Budget of the reference march.
pub const REFERENCE_STEPS: u32 = 200_000;
/// Evaluations of the analytic normal (one height-and-gradient call).
pub const NORMAL_EVALS: u32 = 1;

/// The landscape, built once.
pub fn landscape() -> &'static TerrainScene {
    static LAND: OnceLock<TerrainScene> = OnceLock::new();
    LAND.get_or_init(|| TerrainScene::with_octaves(TerrainScene::DEFAULT_OCTAVES))
}

/// The chapter's flight camera at time 2, looking ahead.
pub fn camera() -> Camera {
    landscape().flight_camera(2.0, 0.0, 0.0)
}

/// March `ray` against the height field and the lake (like the chapter's `TerrainShader`):
/// the march result and the hit `(t, normal)`.
pub fn trace(
    ray: &Ray,
    settings: &MarchSettings,
    method: TerrainMarch,
) -> (MarchResult, Option<(f32, Vec3)>) {
    let land = landscape();
    let water_t = if ray.dir.y < 0.0 && ray.origin.y > land.water_level {
        (ray.origin.y - land.water_level) / -ray.dir.y
    } else {
        f32::INFINITY
    };
    let limited = MarchSettings {
        max_distance: settings.max_distance.min(water_t),
        ..*settings
    };
    let mut r = march_terrain(&land.terrain, ray, &limited, method);
    if r.outcome == Outcome::Miss && water_t <= settings.max_distance {
        r.outcome = Outcome::Hit;
        r.t = water_t;
        return (r, Some((water_t, Vec3::Y)));
    }
    let hit = r.is_hit().then(|| {
        let p = ray.at(r.t);
        let (_, g) = land.terrain.height_gradient(p.x, p.z);
        (r.t, height_normal(g))
    });
    (r, hit)
}

/// The reference hit along `ray`: the bounded march at `ε = 1e-6 + 1e-6·t`,
/// [`REFERENCE_STEPS`] evaluations.
pub fn reference(ray: &Ray, max_distance: f32) -> Option<(f32, Vec3)> {
    let settings = MarchSettings {
        epsilon: 1e-6,
        relative_epsilon: 1e-6,
        max_steps: REFERENCE_STEPS,
        max_distance,
        step_factor: 1.0,
        relaxation: 1.0,
    };
    trace(ray, &settings, TerrainMarch::Bounded).1
}
