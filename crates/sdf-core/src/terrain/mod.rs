//! Height fields and how to march them (slide ⑨ "Von der Ebene zur Landschaft").
//!
//! A terrain is `y = h(x, z)`. The vertical difference `y − h(x, z)` is **not a distance**:
//! on a slope the surface is nearer than the point below, so stepping by it (or by 1.1 times
//! it, as the talk's texture terrain does) can step through a ridge. If `|∇h| <= L` (the
//! Lipschitz constant of the height field), the cone `y = h(q) + L·|p − q|` around every
//! surface point stays above the surface, and
//!
//! ```text
//! distance(p, surface) >= (p.y − h(p.x, p.z)) / sqrt(1 + L²)
//! ```
//!
//! is a safe step ([`bound_distance`]; together with `p.y − max h`, which is also a lower
//! bound, so rays far above the mountains move fast). [`march_terrain`] marches that bound
//! ([`TerrainMarch::Bounded`]), or larger steps with bisection of the bracketed crossing
//! ([`TerrainMarch::Bisection`]), or the talk's overshooting step ([`TerrainMarch::Overshoot`],
//! for comparison). All stop on the *height difference* `|y − h| < max(ε, ε_rel · t)`, never on
//! `t`, and return the march's honest [`Outcome`](crate::Outcome).

use std::sync::Arc;

use glam::{Vec2, Vec3};

mod fbm;
mod local;
mod march;
mod packet;
mod shader;
mod texture;

pub use fbm::FbmTerrain;
pub use local::{
    march_local_relaxed, LocalBounds, TileCell, TileRay, CELL_LIMIT, HEIGHT_MARGIN, SKIP_TILES,
};
pub use march::{march_terrain, TerrainMarch};
pub use packet::{
    march_bisection_x8, march_bounded_relaxed_x8, march_bounded_x8, march_local_relaxed_x8,
    terrain_shadow_x8, BoundX8, TERRAIN_LANES,
};
pub use shader::{terrain_shadow, TerrainShader};
pub use texture::TextureHeightField;

/// A terrain `y = h(x, z)` with a known bound on its slope.
pub trait HeightField: Sync {
    /// Height at `(x, z)`.
    fn height(&self, x: f32, z: f32) -> f32;

    /// Height and gradient `(∂h/∂x, ∂h/∂z)` at `(x, z)`.
    fn height_gradient(&self, x: f32, z: f32) -> (f32, Vec2);

    /// Gradient used for shading normals (default: [`HeightField::height_gradient`]); a
    /// texture smooths it over a texel so bilinear facets do not show.
    fn shading_gradient(&self, x: f32, z: f32) -> Vec2 {
        self.height_gradient(x, z).1
    }

    /// Lipschitz constant: `|∇h| <= lipschitz()` everywhere.
    fn lipschitz(&self) -> f32;

    /// Largest height anywhere (a bound).
    fn max_height(&self) -> f32;

    /// Smallest height anywhere (a bound).
    fn min_height(&self) -> f32;

    /// A lower bound of the distance from `p` to the surface (negative below it). Default:
    /// `max((y − h) / sqrt(1 + L²), y − max h)`; any tighter bound that never exceeds the true
    /// distance and never exceeds `y − h` may replace it.
    #[inline]
    fn distance_bound(&self, p: Vec3) -> f32 {
        let l = self.lipschitz();
        let gap = p.y - self.height(p.x, p.z);
        (gap / (1.0 + l * l).sqrt()).max(p.y - self.max_height())
    }
}

/// The unit normal of a height field from its gradient: `normalize(−∂h/∂x, 1, −∂h/∂z)`.
#[inline]
#[must_use]
pub fn height_normal(gradient: Vec2) -> Vec3 {
    Vec3::new(-gradient.x, 1.0, -gradient.y).normalize_or(Vec3::Y)
}

/// A lower bound of the distance from `p` to the terrain (negative below it):
/// [`HeightField::distance_bound`], at least `max((y − h) / sqrt(1 + L²), y − max_height)`.
#[inline]
#[must_use]
pub fn bound_distance<H: HeightField + ?Sized>(field: &H, p: Vec3) -> f32 {
    field.distance_bound(p)
}

/// `smoothstep(e0, e1, x)`: 0 below `e0`, 1 above `e1`, `3t² − 2t³` between.
#[inline]
#[must_use]
pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The terrain's height source.
#[derive(Clone, Debug)]
pub enum Terrain {
    /// Procedural fbm of value noise.
    Fbm(FbmTerrain),
    /// A height map (shared, it is large).
    Texture(Arc<TextureHeightField>),
}

impl Terrain {
    /// The command-line name (`fbm`, `texture`).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Terrain::Fbm(_) => "fbm",
            Terrain::Texture(_) => "texture",
        }
    }
}

impl HeightField for Terrain {
    #[inline]
    fn height(&self, x: f32, z: f32) -> f32 {
        match self {
            Terrain::Fbm(f) => f.height(x, z),
            Terrain::Texture(t) => t.height(x, z),
        }
    }

    #[inline]
    fn height_gradient(&self, x: f32, z: f32) -> (f32, Vec2) {
        match self {
            Terrain::Fbm(f) => f.height_gradient(x, z),
            Terrain::Texture(t) => t.height_gradient(x, z),
        }
    }

    #[inline]
    fn shading_gradient(&self, x: f32, z: f32) -> Vec2 {
        match self {
            Terrain::Fbm(f) => f.shading_gradient(x, z),
            Terrain::Texture(t) => t.shading_gradient(x, z),
        }
    }

    fn lipschitz(&self) -> f32 {
        match self {
            Terrain::Fbm(f) => f.lipschitz(),
            Terrain::Texture(t) => t.lipschitz(),
        }
    }

    fn max_height(&self) -> f32 {
        match self {
            Terrain::Fbm(f) => f.max_height(),
            Terrain::Texture(t) => t.max_height(),
        }
    }

    fn min_height(&self) -> f32 {
        match self {
            Terrain::Fbm(f) => f.min_height(),
            Terrain::Texture(t) => t.min_height(),
        }
    }

    #[inline]
    fn distance_bound(&self, p: Vec3) -> f32 {
        match self {
            Terrain::Fbm(f) => f.distance_bound(p),
            Terrain::Texture(t) => t.distance_bound(p),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::march::{MarchSettings, Outcome};
    use crate::noise::Fbm;
    use crate::ray::Ray;

    fn terrain(octaves: u32) -> FbmTerrain {
        FbmTerrain::new(
            Fbm {
                octaves,
                frequency: 0.1,
                amplitude: 3.0,
                gain: 0.47,
                lacunarity: 1.97,
                ..Fbm::default()
            },
            0.0,
        )
    }

    fn settings() -> MarchSettings {
        MarchSettings {
            epsilon: 1e-4,
            relative_epsilon: 1e-4,
            max_steps: 2000,
            max_distance: 80.0,
            step_factor: 1.0,
            relaxation: 1.0,
        }
    }

    #[test]
    fn bound_distance_never_exceeds_the_true_distance() {
        // Sample points above the terrain; the bound must be <= the distance to any surface
        // point nearby (a dense set of surface points around the foot).
        let f = terrain(5);
        let mut s = 11u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 40) as f32) / (1u64 << 24) as f32
        };
        for _ in 0..300 {
            let (x, z) = (rnd() * 60.0 - 30.0, rnd() * 60.0 - 30.0);
            let p = Vec3::new(x, f.height(x, z) + rnd() * 3.0, z);
            let d = bound_distance(&f, p);
            let mut nearest = f32::MAX;
            for i in -40..=40 {
                for j in -40..=40 {
                    let (qx, qz) = (x + i as f32 * 0.05, z + j as f32 * 0.05);
                    let q = Vec3::new(qx, f.height(qx, qz), qz);
                    nearest = nearest.min((p - q).length());
                }
            }
            assert!(d <= nearest + 1e-4, "{p}: bound {d} > distance {nearest}");
        }
    }

    #[test]
    fn prefix_bound_is_between_the_classic_bound_and_the_height_difference() {
        let f = terrain(8);
        let l = f.lipschitz();
        for i in 0..2000 {
            let x = (i as f32 * 0.37).sin() * 40.0;
            let z = (i as f32 * 0.71).cos() * 40.0;
            let y = -8.0 + (i % 97) as f32 * 0.2;
            let p = Vec3::new(x, y, z);
            let gap = y - f.height(x, z);
            let classic = (gap / (1.0 + l * l).sqrt()).max(y - f.max_height());
            let d = f.distance_bound(p);
            assert!(d >= classic - 1e-4, "{p}: {d} < classic {classic}");
            assert!(
                d <= gap.max(0.0) + 1e-4 || gap < 0.0,
                "{p}: {d} > gap {gap}"
            );
            if gap < 0.0 {
                assert!(d <= 0.0, "below the surface the bound is negative: {d}");
            }
        }
    }

    #[test]
    fn bounded_and_bisection_agree_on_a_downward_ray() {
        let f = terrain(6);
        let ray = Ray::new(Vec3::new(0.0, 8.0, 0.0), Vec3::new(0.3, -0.25, 1.0)).unwrap();
        let a = march_terrain(&f, &ray, &settings(), TerrainMarch::Bounded);
        let b = march_terrain(&f, &ray, &settings(), TerrainMarch::BISECTION);
        assert_eq!(a.outcome, Outcome::Hit);
        assert_eq!(b.outcome, Outcome::Hit);
        assert!((a.t - b.t).abs() < 1e-2 * a.t, "{} vs {}", a.t, b.t);
        assert!(
            b.steps < a.steps,
            "bisection is faster: {} vs {}",
            b.steps,
            a.steps
        );
        let p = ray.at(a.t);
        assert!((p.y - f.height(p.x, p.z)).abs() < 1e-2);
    }

    #[test]
    fn honest_outcomes() {
        let f = terrain(4);
        let up = Ray::new(Vec3::new(0.0, 8.0, 0.0), Vec3::new(0.0, 1.0, 1.0)).unwrap();
        assert_eq!(
            march_terrain(&f, &up, &settings(), TerrainMarch::Bounded).outcome,
            Outcome::Miss
        );
        let below = Ray::new(Vec3::new(0.0, -20.0, 0.0), Vec3::Z).unwrap();
        assert_eq!(
            march_terrain(&f, &below, &settings(), TerrainMarch::Bounded).outcome,
            Outcome::Inside
        );
        let graze = Ray::new(Vec3::new(0.0, 8.0, 0.0), Vec3::new(0.0, -0.2, 1.0)).unwrap();
        let short = MarchSettings {
            max_steps: 3,
            ..settings()
        };
        let r = march_terrain(&f, &graze, &short, TerrainMarch::Bounded);
        assert_eq!(r.outcome, Outcome::StepLimit);
        assert_eq!(r.steps, 3);
        for m in [
            TerrainMarch::Bounded,
            TerrainMarch::BISECTION,
            TerrainMarch::TALK,
        ] {
            let r = march_terrain(&f, &graze, &settings(), m);
            assert!(r.t.is_finite() && r.distance.is_finite(), "{m:?}");
        }
    }

    #[test]
    fn texture_height_field_wraps_and_bounds_its_slope() {
        let (w, d) = (8, 8);
        let luma: Vec<u16> = (0..w * d).map(|i| ((i * 7919) % 65536) as u16).collect();
        let f = TextureHeightField::from_luma16(w, d, &luma, 0.5, 2.0, -1.0).unwrap();
        assert!((f.height(0.0, 0.0) - (-1.0 + 2.0 * f32::from(luma[0]) / 65535.0)).abs() < 1e-5);
        assert!((f.height(1.3, 2.1) - f.height(1.3 + 4.0, 2.1 - 4.0)).abs() < 1e-5);
        let mut max = 0.0f32;
        for i in 0..400 {
            for j in 0..400 {
                let (x, z) = (i as f32 * 0.01 + 0.0005, j as f32 * 0.01 + 0.0005);
                let (h, g) = f.height_gradient(x, z);
                assert!((h - f.height(x, z)).abs() < 1e-5);
                max = max.max(g.length());
            }
        }
        assert!(max <= f.lipschitz() * 1.0001, "{max} > {}", f.lipschitz());
        assert!(f.max_height() <= 1.0 + 1e-5 && f.min_height() >= -1.0 - 1e-5);
        assert!(TextureHeightField::from_luma8(1, 1, &[0], 1.0, 1.0, 0.0).is_err());
    }

    #[test]
    fn march_names_parse() {
        for n in ["bounded", "bisection", "talk"] {
            assert_eq!(TerrainMarch::parse(n).unwrap().name(), n);
        }
        assert!(TerrainMarch::parse("fast").is_err());
    }
}
