//! Solutions of ch04-1 (hard shadow) and ch04-2 (soft shadow).

use glam::Vec3;

use crate::common::{
    HARD_SHADOW_STEPS, SHADOW_EPSILON, SOFT_SHADOW_MIN_STEP, SOFT_SHADOW_STEPS, SOFT_SHADOW_T_MIN,
};

/// ch04-1: march toward the light; 0 when something is hit before it, else 1.
#[must_use]
pub fn hard_shadow<F: Fn(Vec3) -> f32>(
    sdf: F,
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
) -> f32 {
    let mut t = 0.0;
    for _ in 0..HARD_SHADOW_STEPS {
        let d = sdf(origin + t * to_light);
        if d < SHADOW_EPSILON {
            return 0.0;
        }
        t += d;
        if t >= light_distance {
            return 1.0;
        }
    }
    1.0
}

/// ch04-2: iq's `res = min(res, k·h/t)` along the march toward the light.
#[must_use]
pub fn soft_shadow<F: Fn(Vec3) -> f32>(
    sdf: F,
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
    k: f32,
) -> f32 {
    let mut res: f32 = 1.0;
    let mut t = SOFT_SHADOW_T_MIN;
    for _ in 0..SOFT_SHADOW_STEPS {
        if t >= light_distance {
            break;
        }
        let h = sdf(origin + t * to_light);
        if h < 0.0 {
            return 0.0;
        }
        res = res.min(k * h / t);
        if res < 0.001 {
            return 0.0;
        }
        t += h.max(SOFT_SHADOW_MIN_STEP);
    }
    res.clamp(0.0, 1.0)
}
