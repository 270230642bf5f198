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
//! `t`, and return the march's honest [`Outcome`].

use std::sync::Arc;

use glam::{Vec2, Vec3};

use crate::counters::Counters;
use crate::lighting::{fresnel_schlick, gamma, reinhard};
use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::noise::{value_noise, value_noise_value, Fbm, MAX_OCTAVES};
use crate::post::{height_fog_depth, vignette};
use crate::ray::Ray;
use crate::scene::{Fog, LightKind, Scene, Shadows};
use crate::scenes::TerrainScene;
use crate::sdf::MaterialId;
use crate::shading::PixelShader;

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

/// An fbm terrain: `h(x, z) = base + fbm(x, z)`, with the per-octave constants of its
/// octave-prefix distance bound precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FbmTerrain {
    fbm: Fbm,
    base: f32,
    /// `T_k`: amplitude still to come after the first `k + 1` octaves.
    tail: [f32; MAX_OCTAVES as usize],
    /// `1 / sqrt(1 + L_k²)`, `L_k` the Lipschitz bound of the first `k + 1` octaves.
    inv_slope: [f32; MAX_OCTAVES as usize],
}

impl FbmTerrain {
    /// The terrain `base + fbm` (the fbm should pass [`Fbm::validate`]; octaves are clamped
    /// to `1..=MAX_OCTAVES`).
    #[must_use]
    pub fn new(fbm: Fbm, base: f32) -> FbmTerrain {
        let fbm = Fbm {
            octaves: fbm.octaves.clamp(1, MAX_OCTAVES),
            ..fbm
        };
        let mut tail = [0.0; MAX_OCTAVES as usize];
        let mut inv_slope = [0.0; MAX_OCTAVES as usize];
        for k in 0..fbm.octaves as usize {
            let prefix = Fbm {
                octaves: k as u32 + 1,
                ..fbm
            };
            tail[k] = fbm.max_abs() - prefix.max_abs();
            let l = prefix.lipschitz_bound();
            inv_slope[k] = 1.0 / (1.0 + l * l).sqrt();
        }
        FbmTerrain {
            fbm,
            base,
            tail,
            inv_slope,
        }
    }

    /// The noise sum.
    #[must_use]
    pub fn fbm(&self) -> &Fbm {
        &self.fbm
    }

    /// The height offset.
    #[must_use]
    pub fn base(&self) -> f32 {
        self.base
    }
}

impl HeightField for FbmTerrain {
    #[inline]
    fn height(&self, x: f32, z: f32) -> f32 {
        self.base + self.fbm.height(Vec2::new(x, z))
    }

    #[inline]
    fn height_gradient(&self, x: f32, z: f32) -> (f32, Vec2) {
        let s = self.fbm.sample(Vec2::new(x, z));
        (self.base + s.value, s.gradient)
    }

    fn lipschitz(&self) -> f32 {
        self.fbm.lipschitz_bound()
    }

    fn max_height(&self) -> f32 {
        self.base + self.fbm.max_abs()
    }

    fn min_height(&self) -> f32 {
        self.base - self.fbm.max_abs()
    }

    /// The octave-prefix bound: after `k` octaves the surface lies in `H_k ± T_k`, so
    /// `(y − H_k − T_k) / sqrt(1 + L_k²)` is a lower bound of the distance for every `k`
    /// (the upper envelope `H_k + T_k` has slope at most `L_k`). The largest of them is
    /// returned; octaves stop as soon as no later one can beat it, so a point far above the
    /// ground costs one or two octaves, not all. The last term is the classic
    /// `(y − h) / sqrt(1 + L²)`.
    #[inline]
    fn distance_bound(&self, p: Vec3) -> f32 {
        let y = p.y - self.base;
        let mut best = y - self.fbm.max_abs();
        let mut q = Vec2::new(p.x, p.z) * self.fbm.frequency;
        let step = self.fbm.rotation * self.fbm.lacunarity;
        let mut a = self.fbm.amplitude;
        let mut h = 0.0;
        let n = self.fbm.octaves as usize;
        for k in 0..n {
            h += a * value_noise_value(q);
            let gap = y - h;
            best = best.max((gap - self.tail[k]) * self.inv_slope[k]);
            if k + 1 < n && (gap + self.tail[k]) * self.inv_slope[k + 1] <= best {
                // No later octave can give a larger bound.
                return best;
            }
            a *= self.fbm.gain;
            q = step * q;
        }
        best
    }
}

/// A height map: a grid of samples in `[0, 1]`, bilinear between them, repeating in x and z.
/// `h = offset + scale · sample`; texel `(i, j)` sits at `(i · cell, j · cell)`.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureHeightField {
    width: usize,
    depth: usize,
    samples: Vec<f32>,
    /// World units per texel.
    pub cell: f32,
    /// Height of a sample of 1 above one of 0.
    pub scale: f32,
    /// Height of a sample of 0.
    pub offset: f32,
    lipschitz: f32,
    range: (f32, f32),
}

impl TextureHeightField {
    /// A height field from samples in `[0, 1]`, row-major (`width` per row, rows along z).
    pub fn new(
        width: usize,
        depth: usize,
        samples: Vec<f32>,
        cell: f32,
        scale: f32,
        offset: f32,
    ) -> Result<TextureHeightField, String> {
        if width < 2 || depth < 2 || samples.len() != width * depth {
            return Err(format!(
                "height map must be at least 2x2 with width*height samples, got {width}x{depth} and {}",
                samples.len()
            ));
        }
        if !samples.iter().all(|s| s.is_finite()) {
            return Err("height map samples must be finite".into());
        }
        for (name, v) in [("cell", cell), ("scale", scale)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("height map {name} must be positive, got {v}"));
            }
        }
        if !offset.is_finite() {
            return Err("height map offset must be finite".into());
        }
        // Bilinear: ∂h/∂x within a cell is a blend of the two x-differences of its rows, so
        // the largest neighbour difference (with wrapping) bounds it; likewise for z.
        let at = |i: usize, j: usize| samples[(j % depth) * width + (i % width)];
        let (mut mx, mut mz) = (0.0f32, 0.0f32);
        let (mut lo, mut hi) = (f32::MAX, f32::MIN);
        for j in 0..depth {
            for i in 0..width {
                let s = at(i, j);
                mx = mx.max((at(i + 1, j) - s).abs());
                mz = mz.max((at(i, j + 1) - s).abs());
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
        let lipschitz = scale / cell * (mx * mx + mz * mz).sqrt();
        Ok(TextureHeightField {
            width,
            depth,
            samples,
            cell,
            scale,
            offset,
            lipschitz,
            range: (offset + scale * lo, offset + scale * hi),
        })
    }

    /// From 8-bit luma bytes (0 → 0, 255 → 1).
    pub fn from_luma8(
        width: usize,
        depth: usize,
        luma: &[u8],
        cell: f32,
        scale: f32,
        offset: f32,
    ) -> Result<TextureHeightField, String> {
        let s = luma.iter().map(|&v| f32::from(v) / 255.0).collect();
        Self::new(width, depth, s, cell, scale, offset)
    }

    /// From 16-bit luma values (0 → 0, 65535 → 1): no terraces on gentle slopes.
    pub fn from_luma16(
        width: usize,
        depth: usize,
        luma: &[u16],
        cell: f32,
        scale: f32,
        offset: f32,
    ) -> Result<TextureHeightField, String> {
        let s = luma.iter().map(|&v| f32::from(v) / 65535.0).collect();
        Self::new(width, depth, s, cell, scale, offset)
    }

    /// Size in texels `(width, depth)`.
    #[must_use]
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.depth)
    }

    #[inline]
    fn texel(&self, i: i64, j: i64) -> f32 {
        let i = i.rem_euclid(self.width as i64) as usize;
        let j = j.rem_euclid(self.depth as i64) as usize;
        self.samples[j * self.width + i]
    }

    /// The four texels around `(x, z)` and the fractions within the cell.
    #[inline]
    fn cell_at(&self, x: f32, z: f32) -> ([f32; 4], Vec2) {
        let u = x / self.cell;
        let v = z / self.cell;
        let (fu, fv) = (u.floor(), v.floor());
        let (i, j) = (fu as i64, fv as i64);
        (
            [
                self.texel(i, j),
                self.texel(i + 1, j),
                self.texel(i, j + 1),
                self.texel(i + 1, j + 1),
            ],
            Vec2::new(u - fu, v - fv),
        )
    }
}

impl HeightField for TextureHeightField {
    #[inline]
    fn height(&self, x: f32, z: f32) -> f32 {
        let ([a, b, c, d], f) = self.cell_at(x, z);
        let s = a + (b - a) * f.x + (c - a) * f.y + (a - b - c + d) * f.x * f.y;
        self.offset + self.scale * s
    }

    #[inline]
    fn height_gradient(&self, x: f32, z: f32) -> (f32, Vec2) {
        let ([a, b, c, d], f) = self.cell_at(x, z);
        let k4 = a - b - c + d;
        let s = a + (b - a) * f.x + (c - a) * f.y + k4 * f.x * f.y;
        let g = Vec2::new((b - a) + k4 * f.y, (c - a) + k4 * f.x) * (self.scale / self.cell);
        (self.offset + self.scale * s, g)
    }

    fn shading_gradient(&self, x: f32, z: f32) -> Vec2 {
        let h = self.cell;
        Vec2::new(
            self.height(x + h, z) - self.height(x - h, z),
            self.height(x, z + h) - self.height(x, z - h),
        ) / (2.0 * h)
    }

    fn lipschitz(&self) -> f32 {
        self.lipschitz
    }

    fn max_height(&self) -> f32 {
        self.range.1
    }

    fn min_height(&self) -> f32 {
        self.range.0
    }
}

/// How [`march_terrain`] steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TerrainMarch {
    /// The safe step `max((y − h) / sqrt(1 + L²), y − max h)` (times the settings' step
    /// factor, which should be 1 or less): never steps through the surface.
    Bounded,
    /// Steps of `factor · (y − h)` (at least `min_step · t`), and when a step lands below the
    /// surface, bisection of `[t_above, t_below]`. Faster, but a ridge thinner than one step
    /// can be missed: the reference test measures how often.
    Bisection {
        /// Step as a fraction of the height difference.
        factor: f32,
        /// Smallest step as a fraction of `t`.
        min_step: f32,
    },
    /// The talk's texture-terrain step, `factor · (y − h)` with `factor = 1.1`, stepping back
    /// when below: overshoots through slopes and ridges (for comparison only).
    Overshoot {
        /// Step factor (the talk's 1.1).
        factor: f32,
    },
}

impl TerrainMarch {
    /// The faster variant with default parameters: half the height difference, at least
    /// `0.2 %` of `t`.
    pub const BISECTION: TerrainMarch = TerrainMarch::Bisection {
        factor: 0.5,
        min_step: 2e-3,
    };

    /// The talk's overshooting step (factor 1.1).
    pub const TALK: TerrainMarch = TerrainMarch::Overshoot { factor: 1.1 };

    /// The command-line name (`bounded`, `bisection`, `talk`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            TerrainMarch::Bounded => "bounded",
            TerrainMarch::Bisection { .. } => "bisection",
            TerrainMarch::Overshoot { .. } => "talk",
        }
    }

    /// Parse `bounded`, `bisection` or `talk`.
    pub fn parse(name: &str) -> Result<TerrainMarch, String> {
        match name {
            "bounded" => Ok(TerrainMarch::Bounded),
            "bisection" => Ok(TerrainMarch::BISECTION),
            "talk" => Ok(TerrainMarch::TALK),
            other => Err(format!(
                "unknown terrain march `{other}` (bounded, bisection, talk)"
            )),
        }
    }
}

/// Bisection iterations after a bracketed crossing: `2⁻³⁰` of the step, below f32 resolution.
const BISECTION_ITERATIONS: u32 = 30;

/// March `ray` against the height field, up to `settings.max_distance` and at most
/// `settings.max_steps` height evaluations (bisection's evaluations included). A hit is
/// `y − h < max(ε, ε_rel · t)` (the height difference, not `t`); `t` is where it was found (for
/// bisection, the end of the bracket nearer the surface). `Inside` when the ray starts below the
/// terrain; `StepLimit` when the budget runs out or `t` stops moving; `Invalid` on a NaN
/// height. `distance` is the last height difference `y − h`.
#[must_use]
pub fn march_terrain<H: HeightField + ?Sized>(
    field: &H,
    ray: &Ray,
    settings: &MarchSettings,
    method: TerrainMarch,
) -> MarchResult {
    let l = field.lipschitz();
    let inv_slope = 1.0 / (1.0 + l * l).sqrt();
    let h_max = field.max_height();
    let gap_at = |t: f32| {
        let p = ray.at(t);
        p.y - field.height(p.x, p.z)
    };
    let result = |outcome, t: f32, steps: u32, distance: f32| MarchResult {
        outcome,
        t,
        steps,
        evals: steps,
        distance: distance.clamp(-f32::MAX, f32::MAX),
    };
    let mut t = 0.0_f32;
    let mut t_above = 0.0_f32;
    let mut last = f32::MAX;
    let mut steps = 0;
    if method == TerrainMarch::Bounded {
        return march_bounded(field, ray, settings);
    }
    while steps < settings.max_steps {
        steps += 1;
        let gap = gap_at(t);
        if gap.is_nan() {
            return result(Outcome::Invalid, t, steps, last);
        }
        last = gap;
        let threshold = settings.threshold(t);
        if steps == 1 && gap <= -threshold {
            return result(Outcome::Inside, t, steps, gap);
        }
        let above_top = ray.at(t).y - h_max;
        let step = match method {
            TerrainMarch::Bounded => {
                // Handled by march_bounded; kept for the classic formula.
                if gap < threshold {
                    return result(Outcome::Hit, t, steps, gap);
                }
                (gap * inv_slope).max(above_top) * settings.step_factor
            }
            TerrainMarch::Overshoot { factor } => {
                // The talk's loop (with the termination fixed to test |d|, not |t|).
                if gap.abs() < threshold {
                    return result(Outcome::Hit, t, steps, gap);
                }
                factor * gap
            }
            TerrainMarch::Bisection { factor, min_step } => {
                if gap >= 0.0 && gap < threshold {
                    return result(Outcome::Hit, t, steps, gap);
                }
                if gap < 0.0 {
                    // Bracketed: t_above is above the surface, t below it.
                    let (mut lo, mut hi) = (t_above, t);
                    let mut lo_gap = f32::MAX;
                    for _ in 0..BISECTION_ITERATIONS {
                        if steps >= settings.max_steps || hi - lo <= 1e-7 * hi.max(1.0) {
                            break;
                        }
                        steps += 1;
                        let mid = 0.5 * (lo + hi);
                        let g = gap_at(mid);
                        if g >= 0.0 {
                            lo = mid;
                            lo_gap = g;
                        } else {
                            hi = mid;
                        }
                    }
                    return result(Outcome::Hit, lo, steps, lo_gap.min(last.abs()));
                }
                t_above = t;
                (factor * gap).max(min_step * t).max(above_top)
            }
        };
        let next = t + step;
        if !(next <= settings.max_distance) {
            let t = if next.is_finite() {
                next
            } else {
                settings.max_distance
            };
            return result(Outcome::Miss, t, steps, last);
        }
        if next == t {
            return result(Outcome::StepLimit, t, steps, last);
        }
        t = next.max(0.0);
    }
    result(Outcome::StepLimit, t, steps, last)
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

/// Visibility of the sun from `origin` over `field` toward `to_light`: iq's terrain penumbra
/// `min(k · (y − h) / t)`, stepping `max(0.5 (y − h), 0.02 + 0.005 t)` (larger than the
/// Lipschitz step: a shadow is an estimate, a ridge thinner than a step may leak) until the
/// ray is above the highest ground. Returns `(visibility in [0, 1], evaluations)`.
#[must_use]
pub fn terrain_shadow<H: HeightField + ?Sized>(
    field: &H,
    origin: Vec3,
    to_light: Vec3,
    k: f32,
    max_steps: u32,
) -> (f32, u32) {
    let top = field.max_height();
    let mut res = 1.0_f32;
    let mut t = 0.02_f32;
    let mut evals = 0;
    for _ in 0..max_steps {
        let p = origin + to_light * t;
        if p.y > top {
            break;
        }
        evals += 1;
        let gap = p.y - field.height(p.x, p.z);
        if gap < 0.0 {
            return (0.0, evals);
        }
        res = res.min(k * gap / t);
        if res < 1e-3 {
            return (0.0, evals);
        }
        t += (0.5 * gap).max(0.02 + 0.005 * t);
    }
    (smoothstep(0.0, 1.0, res), evals)
}

/// The chapter's renderer of a [`Scene<TerrainScene>`]: the height-field march, analytic
/// normals, blended ground colours, terrain shadows, a reflecting lake, sky and fog.
#[derive(Clone, Debug)]
pub struct TerrainShader<'a> {
    /// The scene.
    pub scene: &'a Scene<TerrainScene>,
    /// How primary (and lake reflection) rays march the height field.
    pub method: TerrainMarch,
}

impl<'a> TerrainShader<'a> {
    /// A shader for `scene` marching with `method`.
    #[must_use]
    pub fn new(scene: &'a Scene<TerrainScene>, method: TerrainMarch) -> TerrainShader<'a> {
        TerrainShader { scene, method }
    }

    fn sun(&self) -> (Vec3, Vec3, Shadows) {
        match self.scene.lights.first() {
            Some(l) => match l.kind {
                LightKind::Directional { direction } => {
                    (direction, l.colour * l.intensity, l.shadows)
                }
                LightKind::Point { position, .. } => (
                    position.normalize_or(Vec3::Y),
                    l.colour * l.intensity,
                    l.shadows,
                ),
            },
            None => (Vec3::Y, Vec3::ZERO, Shadows::None),
        }
    }

    /// Sky seen along `dir`: the scene's gradient plus a sun disc and glow.
    #[must_use]
    pub fn sky(&self, dir: Vec3) -> Vec3 {
        let (sun, colour, _) = self.sun();
        let s = dir.dot(sun).max(0.0);
        self.scene.effects.sky.colour(dir) + colour * (0.06 * s.powi(8) + 0.5 * s.powi(600))
    }

    /// March `ray` over the terrain, stopping at the lake: the march result, and whether it
    /// ended on the water (then `t` is the water's).
    #[must_use]
    pub fn trace(&self, ray: &Ray, settings: &MarchSettings) -> (MarchResult, bool) {
        let land = &self.scene.sdf;
        let water_t = if ray.dir.y < 0.0 && ray.origin.y > land.water_level {
            (ray.origin.y - land.water_level) / -ray.dir.y
        } else {
            f32::INFINITY
        };
        let limited = MarchSettings {
            max_distance: settings.max_distance.min(water_t),
            ..*settings
        };
        let r = march_terrain(&land.terrain, ray, &limited, self.method);
        if r.outcome == Outcome::Miss && water_t <= settings.max_distance {
            let water = MarchResult {
                outcome: Outcome::Hit,
                t: water_t,
                distance: 0.0,
                ..r
            };
            return (water, true);
        }
        (r, false)
    }

    /// Linear colour of the ground at `p` seen from direction `v` (toward the eye).
    fn ground(&self, p: Vec3, v: Vec3, shadows: bool, c: &mut Counters) -> Vec3 {
        let land = &self.scene.sdf;
        let g = land.terrain.shading_gradient(p.x, p.z);
        let n = height_normal(g);
        let w = land.ground_weights(Vec2::new(p.x, p.z), p.y, n);
        let m = &self.scene.materials;
        let albedo_of = |id: MaterialId| self.scene.material(id).albedo;
        let _ = m;
        let albedo = albedo_of(TerrainScene::ROCK) * w[0]
            + albedo_of(TerrainScene::GRASS) * w[1]
            + albedo_of(TerrainScene::SNOW) * w[2]
            + albedo_of(TerrainScene::SAND) * w[3];
        let (sun, sun_colour, mode) = self.sun();
        let ndl = n.dot(sun).max(0.0);
        let mut vis = 1.0;
        if ndl > 0.0 && shadows && mode.casts() {
            let k = match mode {
                Shadows::Soft { k } | Shadows::Improved { k } => k,
                _ => 1e4,
            };
            let origin = p + n * (2.0 * self.scene.march.threshold(0.0));
            let (s, evals) = terrain_shadow(
                &land.terrain,
                origin,
                sun,
                k,
                self.scene.effects.shadow_steps,
            );
            c.shadow_rays += 1;
            c.sdf_evals += u64::from(evals);
            c.shadow_evals += u64::from(evals);
            vis = s;
        }
        let e = &self.scene.effects;
        let sky_light = e.ambient * (0.6 + 0.4 * n.y);
        let bounce = Vec3::new(0.05, 0.04, 0.03) * (1.0 - n.y).max(0.0);
        let mut light = sun_colour * ndl * vis + sky_light + bounce;
        // A little sheen on snow toward the sun.
        let h = (sun + v).normalize_or(n);
        light += sun_colour * w[2] * 0.15 * n.dot(h).max(0.0).powi(24) * vis;
        albedo * light
    }

    /// Fog over `0..t` of `ray`: `(transmittance, fog colour with sun glare)`.
    fn fog(&self, ray: &Ray, t: f32) -> (f32, Vec3) {
        match self.scene.effects.fog {
            Some(Fog::Height {
                density,
                falloff,
                colour,
            }) => {
                let (sun, sun_colour, _) = self.sun();
                let glare = ray.dir.dot(sun).max(0.0).powi(8);
                let tint = colour + sun_colour * 0.08 * glare;
                let depth = height_fog_depth(ray.origin, ray.dir, t, density, falloff);
                ((-depth).exp(), tint)
            }
            Some(Fog::Exponential { density, colour }) => ((-density * t).exp(), colour),
            None => (1.0, Vec3::ZERO),
        }
    }

    /// Linear radiance along a primary `ray`.
    pub fn radiance(&self, ray: &Ray, c: &mut Counters) -> Vec3 {
        let settings = self.scene.march;
        let (r, water) = self.trace(ray, &settings);
        c.primary(&r);
        let hit = r.outcome == Outcome::Hit
            || (r.outcome == Outcome::StepLimit && r.distance.abs() <= 0.01 * r.t.max(1.0));
        if !hit {
            // The sky's horizon colour is the fog's: no fog over the sky itself.
            return self.sky(ray.dir);
        }
        if r.outcome == Outcome::StepLimit {
            c.near_hits += 1;
        }
        let p = ray.at(r.t);
        let v = -ray.dir;
        let local = if water {
            self.water(p, ray, c)
        } else {
            c.sdf_evals += 1;
            self.ground(p, v, true, c)
        };
        let (through, fog) = self.fog(ray, r.t);
        local * through + fog * (1.0 - through)
    }

    /// The lake at `p`: deep colour, Fresnel-weighted reflection of the terrain and sky, a
    /// sun glint.
    fn water(&self, p: Vec3, ray: &Ray, c: &mut Counters) -> Vec3 {
        let ripple = value_noise(Vec2::new(p.x, p.z) * 3.0).gradient * 0.015;
        let n = Vec3::new(-ripple.x, 1.0, -ripple.y).normalize();
        let v = -ray.dir;
        let m = self.scene.material(TerrainScene::WATER);
        let refl_dir = (ray.dir - 2.0 * ray.dir.dot(n) * n).normalize_or(Vec3::Y);
        let refl_dir = Vec3::new(refl_dir.x, refl_dir.y.abs().max(1e-3), refl_dir.z);
        let origin = p + Vec3::Y * 1e-3;
        let rray = Ray {
            origin,
            dir: refl_dir,
        };
        // Reflections are rippled and dim: the faster bisection march, a coarser epsilon.
        let settings = MarchSettings {
            max_steps: 96,
            relative_epsilon: 4.0 * self.scene.march.relative_epsilon,
            ..self.scene.march
        };
        let r = march_terrain(
            &self.scene.sdf.terrain,
            &rray,
            &settings,
            TerrainMarch::BISECTION,
        );
        c.reflection_rays += 1;
        c.sdf_evals += u64::from(r.evals);
        c.reflection_evals += u64::from(r.evals);
        let reflected = if r.outcome == Outcome::Hit {
            let q = rray.at(r.t);
            c.sdf_evals += 1;
            c.reflection_evals += 1;
            let col = self.ground(q, -refl_dir, false, c);
            let (through, fog) = self.fog(&rray, r.t);
            col * through + fog * (1.0 - through)
        } else {
            self.sky(refl_dir)
        };
        let fresnel = fresnel_schlick(n.dot(v).max(0.0), Vec3::splat(0.02));
        let weight = (fresnel + Vec3::splat(m.reflectivity)).min(Vec3::ONE);
        let (sun, sun_colour, _) = self.sun();
        let h = (sun + v).normalize_or(n);
        let glint = sun_colour * n.dot(h).max(0.0).powf(m.shininess.max(1.0)) * 0.6;
        let body = m.albedo * (self.scene.effects.ambient * 2.0 + sun_colour * 0.1 * sun.y);
        body * (Vec3::ONE - weight) + reflected * weight + glint
    }

    /// Tone map, gamma and vignette of a linear colour.
    #[must_use]
    pub fn display(&self, linear: Vec3, uv01: Vec2) -> Vec3 {
        let e = &self.scene.effects;
        let mapped = if e.tone_map { reinhard(linear) } else { linear };
        let encoded = gamma(mapped, e.gamma);
        match e.vignette {
            Some(s) => vignette(encoded, uv01, s),
            None => encoded,
        }
    }
}

impl PixelShader for TerrainShader<'_> {
    #[inline]
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, c: &mut Counters) -> Vec3 {
        let ray = self.scene.camera.ray_for_pixel(x, y, width, height);
        let linear = self.radiance(&ray, c);
        let uv01 = Vec2::new(
            (x as f32 + 0.5) / width as f32,
            (y as f32 + 0.5) / height as f32,
        );
        self.display(linear, uv01)
    }

    fn max_steps(&self) -> u32 {
        self.scene.march.max_steps
    }
}

/// The bounded march: step by [`HeightField::distance_bound`] (times the step factor); the
/// height difference `y − h` is evaluated only where the bound is below the threshold (a bound
/// never exceeds `y − h`, so no hit is missed), and is the hit test.
fn march_bounded<H: HeightField + ?Sized>(
    field: &H,
    ray: &Ray,
    settings: &MarchSettings,
) -> MarchResult {
    let result = |outcome, t: f32, evals: u32, steps: u32, distance: f32| MarchResult {
        outcome,
        t,
        steps,
        evals,
        distance: distance.clamp(-f32::MAX, f32::MAX),
    };
    let mut t = 0.0_f32;
    let mut last = f32::MAX;
    let mut evals = 0;
    for step in 1..=settings.max_steps {
        let p = ray.at(t);
        let d = field.distance_bound(p);
        evals += 1;
        if d.is_nan() {
            return result(Outcome::Invalid, t, evals, step, last);
        }
        last = d;
        let threshold = settings.threshold(t);
        if d < threshold {
            let gap = p.y - field.height(p.x, p.z);
            evals += 1;
            if gap.is_nan() {
                return result(Outcome::Invalid, t, evals, step, last);
            }
            last = gap;
            if step == 1 && gap <= -threshold {
                return result(Outcome::Inside, t, evals, step, gap);
            }
            if gap < threshold {
                return result(Outcome::Hit, t, evals, step, gap);
            }
        }
        let next = t + d.max(0.0) * settings.step_factor;
        if !(next <= settings.max_distance) {
            let t = if next.is_finite() {
                next
            } else {
                settings.max_distance
            };
            return result(Outcome::Miss, t, evals, step, last);
        }
        if next == t {
            return result(Outcome::StepLimit, t, evals, step, last);
        }
        t = next;
    }
    result(Outcome::StepLimit, t, evals, settings.max_steps, last)
}

#[cfg(test)]
mod tests {
    use super::*;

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
