//! Solutions of ch01-1 (circle and rectangle) and ch01-2 (the 2D march).

use glam::Vec2;

use crate::common::{March2d, March2dSettings, Stop};

/// ch01-1: `length(p) - r`. **Exact.**
#[must_use]
pub fn sd_circle(p: Vec2, r: f32) -> f32 {
    p.length() - r
}

/// ch01-1: with `q = |p| - b`, `length(max(q, 0)) + min(max(q.x, q.y), 0)`. **Exact.**
#[must_use]
pub fn sd_box_2d(p: Vec2, b: Vec2) -> f32 {
    let q = p.abs() - b;
    q.max(Vec2::ZERO).length() + q.max_element().min(0.0)
}

/// ch01-2: the sphere-tracing loop along `origin + t · dir`.
#[must_use]
pub fn march_2d<F: Fn(Vec2) -> f32>(
    sdf: F,
    origin: Vec2,
    dir: Vec2,
    settings: &March2dSettings,
) -> March2d {
    let mut t = 0.0;
    for i in 0..settings.max_steps {
        let d = sdf(origin + t * dir);
        if d < settings.epsilon {
            return March2d {
                stop: Stop::Hit,
                t,
                steps: i + 1,
            };
        }
        t += d;
        if t > settings.max_distance {
            return March2d {
                stop: Stop::Miss,
                t,
                steps: i + 1,
            };
        }
    }
    March2d {
        stop: Stop::StepLimit,
        t,
        steps: settings.max_steps,
    }
}
