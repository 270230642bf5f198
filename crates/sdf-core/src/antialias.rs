//! Anti-aliasing strategies (part 2, "AA-Strategien"): supersampling patterns, adaptive
//! refinement, and the cone-coverage estimate of Hart's 1996 paper.
//!
//! One ray through a pixel's centre decides the whole pixel: a silhouette crossing the pixel
//! becomes a staircase. Three remedies, cheapest last:
//!
//! - **Supersampling** ([`Supersample`]): several rays per pixel, averaged. A regular
//!   `n × n` grid ([`Pattern::Grid`]) resolves `n` levels of a horizontal or vertical edge with
//!   `n²` rays; the rotated grid ([`Pattern::RotatedGrid`], "4 rooks": every row and column of
//!   a 4 × 4 grid holds one sample) resolves 4 levels of *both* with 4 rays.
//! - **Adaptive supersampling** ([`adaptive_mask`], [`Refine`]): one ray per pixel first, then
//!   extra samples only in pixels whose colour differs from a neighbour's by more than a
//!   threshold. Flat regions keep their single sample.
//! - **Cone coverage** ([`ConeShader`]): treat the ray as a cone of radius
//!   `t · pixel_angle / 2` (half the pixel's footprint at `t`).
//!   Where the march passes a surface closer than the cone's radius and moves on (a
//!   silhouette), that surface covers part of the pixel: `coverage = clamp(0.5 - 0.5 d / r, 0, 1)`
//!   with `d` the closest approach and `r` the cone radius there; the pixel blends that
//!   surface's colour over what the ray finds behind it. No extra rays; one extra shading.
//!
//! Extra rays are counted in `Counters::aa_samples` (and in `primary_rays`), pixels that got
//! more than one sample or a blend in `Counters::aa_pixels`.

use glam::{Vec2, Vec3};

use crate::camera::Camera;
use crate::counters::Counters;
use crate::march::{march_along, Outcome};
use crate::normals::{normal, DEFAULT_NORMAL_STEP};
use crate::packet::{normal_x8, Vec3x8, LANES};
use crate::ray::Ray;
use crate::render::SceneShader;
use crate::sdf::Sdf;
use crate::shading::PixelShader;

/// Sample positions inside a pixel, in `[0, 1)²` (x right, y down, `(0.5, 0.5)` the centre).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pattern {
    /// A regular `n × n` grid of cell centres (`n` in 1..=[`MAX_GRID`]).
    Grid(u32),
    /// The rotated grid of four samples, one per row and column of a 4 × 4 grid.
    RotatedGrid,
}

/// The largest grid side accepted (16 × 16 = 256 samples, the accuracy tool's reference).
pub const MAX_GRID: u32 = 16;

/// The rotated-grid ("4 rooks") offsets: no two share a row or a column.
pub const ROTATED_GRID: [Vec2; 4] = [
    Vec2::new(0.375, 0.125),
    Vec2::new(0.875, 0.375),
    Vec2::new(0.125, 0.625),
    Vec2::new(0.625, 0.875),
];

impl Pattern {
    /// The sample offsets inside the pixel.
    #[must_use]
    pub fn offsets(self) -> Vec<Vec2> {
        match self {
            Pattern::Grid(n) => {
                let n = n.clamp(1, MAX_GRID);
                let s = 1.0 / n as f32;
                (0..n * n)
                    .map(|i| Vec2::new(((i % n) as f32 + 0.5) * s, ((i / n) as f32 + 0.5) * s))
                    .collect()
            }
            Pattern::RotatedGrid => ROTATED_GRID.to_vec(),
        }
    }

    /// Samples per pixel.
    #[must_use]
    pub fn count(self) -> u32 {
        match self {
            Pattern::Grid(n) => n.clamp(1, MAX_GRID).pow(2),
            Pattern::RotatedGrid => 4,
        }
    }

    /// The name in flags and outputs (`grid2`, `grid3`, …, `rgss`).
    #[must_use]
    pub fn name(self) -> String {
        match self {
            Pattern::Grid(n) => format!("grid{n}"),
            Pattern::RotatedGrid => "rgss".into(),
        }
    }
}

/// The anti-aliasing method of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AaMethod {
    /// One ray through the pixel centre.
    None,
    /// Every pixel sampled with the pattern.
    Supersample(Pattern),
    /// One ray per pixel, then the pattern's samples where a neighbour differs by more than
    /// `threshold` (in display units, 0..1, per channel).
    Adaptive {
        /// The refinement pattern.
        pattern: Pattern,
        /// Largest accepted channel difference to a 4-neighbour.
        threshold: f32,
    },
    /// One ray per pixel with Hart's cone coverage at silhouettes.
    Cone,
}

/// The default refinement threshold of adaptive supersampling: 6 % (15 of 255 levels).
pub const DEFAULT_THRESHOLD: f32 = 0.06;

impl AaMethod {
    /// The methods in the order keys 1-6 select them.
    pub const ALL: [AaMethod; 6] = [
        AaMethod::None,
        AaMethod::Supersample(Pattern::Grid(2)),
        AaMethod::Supersample(Pattern::Grid(3)),
        AaMethod::Supersample(Pattern::RotatedGrid),
        AaMethod::Adaptive {
            pattern: Pattern::RotatedGrid,
            threshold: DEFAULT_THRESHOLD,
        },
        AaMethod::Cone,
    ];

    /// The name in flags and outputs: `none`, `grid2`, `grid3`, `rgss`, `adaptive`, `cone`.
    #[must_use]
    pub fn name(self) -> String {
        match self {
            AaMethod::None => "none".into(),
            AaMethod::Supersample(p) => p.name(),
            AaMethod::Adaptive { .. } => "adaptive".into(),
            AaMethod::Cone => "cone".into(),
        }
    }

    /// Parse a name: the six of [`AaMethod::ALL`] or `gridN` for `N` in 1..=16; the error
    /// lists the known names.
    pub fn parse(name: &str) -> Result<AaMethod, String> {
        if let Some(m) = Self::ALL.into_iter().find(|m| m.name() == name) {
            return Ok(m);
        }
        if let Some(n) = name
            .strip_prefix("grid")
            .and_then(|n| n.parse::<u32>().ok())
        {
            if (1..=MAX_GRID).contains(&n) {
                return Ok(AaMethod::Supersample(Pattern::Grid(n)));
            }
        }
        Err(format!(
            "unknown anti-aliasing `{name}` (none, grid2 … grid16, rgss, adaptive, cone)"
        ))
    }
}

/// A shader that can colour any point of the image plane, not only pixel centres.
pub trait SubpixelShader: Sync {
    /// Display colour of the image point `(x, y)` (pixel `(i, j)` covers `[i, i+1) × [j, j+1)`)
    /// in a `width × height` image; adds the work to `c`.
    fn shade_at(&self, x: f32, y: f32, width: u32, height: u32, c: &mut Counters) -> Vec3;

    /// The primary step budget.
    fn step_budget(&self) -> u32;

    /// [`Self::shade_at`] of the first `n` (at most [`LANES`]) of `points` into `out`, and
    /// each one's primary step count into `steps`. The default shades them one by one; a
    /// shader with a packet path overrides it and must give the same colours and counts.
    #[allow(clippy::too_many_arguments)]
    fn shade_at_x8(
        &self,
        points: &[Vec2; LANES],
        n: usize,
        width: u32,
        height: u32,
        out: &mut [Vec3; LANES],
        steps: &mut [u32; LANES],
        c: &mut Counters,
    ) {
        shade_points_one_by_one(self, points, n, width, height, out, steps, c);
    }
}

/// [`SubpixelShader::shade_at_x8`]'s plain definition: each point by `shade_at`.
#[allow(clippy::too_many_arguments)]
fn shade_points_one_by_one<T: SubpixelShader + ?Sized>(
    shader: &T,
    points: &[Vec2; LANES],
    n: usize,
    width: u32,
    height: u32,
    out: &mut [Vec3; LANES],
    steps: &mut [u32; LANES],
    c: &mut Counters,
) {
    for i in 0..n.min(LANES) {
        let before = c.primary_steps;
        out[i] = shader.shade_at(points[i].x, points[i].y, width, height, c);
        steps[i] = (c.primary_steps - before) as u32;
    }
}

/// Shade the sub-samples of a span's pixels eight at a time through
/// [`SubpixelShader::shade_at_x8`]: pixel `i` of the span (for `i < len` where `take(i)`)
/// gets `offsets` added to `sums[i]` in order, and their steps to `steps[i]`.
#[allow(clippy::too_many_arguments)]
fn shade_span_samples<T: SubpixelShader>(
    shader: &T,
    offsets: &[Vec2],
    x0: u32,
    y: u32,
    width: u32,
    height: u32,
    len: usize,
    take: impl Fn(usize) -> bool,
    sums: &mut [Vec3; LANES],
    steps: &mut [u32; LANES],
    c: &mut Counters,
) {
    let mut points = [Vec2::ZERO; LANES];
    let mut owner = [0usize; LANES];
    let mut n = 0;
    let mut flush = |points: &[Vec2; LANES], owner: &[usize; LANES], n: usize, c: &mut Counters| {
        let mut colours = [Vec3::ZERO; LANES];
        let mut st = [0u32; LANES];
        shader.shade_at_x8(points, n, width, height, &mut colours, &mut st, c);
        for l in 0..n {
            sums[owner[l]] += colours[l];
            steps[owner[l]] += st[l];
        }
    };
    for i in (0..len.min(LANES)).filter(|&i| take(i)) {
        for o in offsets {
            points[n] = Vec2::new((x0 + i as u32) as f32 + o.x, y as f32 + o.y);
            owner[n] = i;
            n += 1;
            if n == LANES {
                flush(&points, &owner, n, c);
                n = 0;
            }
        }
    }
    if n > 0 {
        flush(&points, &owner, n, c);
    }
}

/// The ray through the image point `(x, y)` (continuous pixel coordinates).
#[inline]
#[must_use]
pub fn ray_at(camera: &Camera, x: f32, y: f32, width: u32, height: u32) -> Ray {
    camera.ray(Camera::pixel_uv(x - 0.5, y - 0.5, width, height))
}

impl<S: Sdf> SubpixelShader for SceneShader<'_, S> {
    #[inline]
    fn shade_at(&self, x: f32, y: f32, width: u32, height: u32, c: &mut Counters) -> Vec3 {
        let ray = ray_at(self.camera(), x, y, width, height);
        let linear = self.radiance(&ray, c);
        self.display(linear, Vec2::new(x / width as f32, y / height as f32))
    }

    fn step_budget(&self) -> u32 {
        self.scene.march.max_steps
    }

    /// The points' rays march as one packet (through the layout when the shader marches
    /// less), their normals and materials eight at once; each is then shaded by the plain
    /// `radiance` from its marched hit. Bit-equal to `shade_at` point by point (the packet
    /// march, `normal_x8` and `material_x8` are); off without a packet form or under
    /// [`crate::accel::textbook`].
    #[allow(clippy::too_many_arguments)]
    fn shade_at_x8(
        &self,
        points: &[Vec2; LANES],
        n: usize,
        width: u32,
        height: u32,
        out: &mut [Vec3; LANES],
        steps: &mut [u32; LANES],
        c: &mut Counters,
    ) {
        let scene = self.scene;
        let n = n.min(LANES);
        if !S::SIMD || scene.march.relaxation > 1.0 || crate::accel::textbook() || n == 0 {
            shade_points_one_by_one(self, points, n, width, height, out, steps, c);
            return;
        }
        let rays: [Ray; LANES] = std::array::from_fn(|i| {
            let q = points[i.min(n - 1)];
            ray_at(self.camera(), q.x, q.y, width, height)
        });
        let active = (1u32 << n) - 1;
        let results = match self.layout() {
            Some(layout) => {
                crate::accel::march_layout_x8(&scene.sdf, &layout, &rays, active, &scene.march)
            }
            None => {
                let (o, d) = crate::shading::packet_of(&rays);
                crate::packet::march_x8(&scene.sdf, o, d, active, &scene.march).results
            }
        };
        // Normals and materials where some ray stopped at (or next to) a surface; the plain
        // shading decides per ray whether it is one.
        let surfaces = results[..n]
            .iter()
            .any(|r| matches!(r.outcome, Outcome::Hit | Outcome::StepLimit));
        let at = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].at(results[i].t)));
        let wants_normal = scene.effects.shading.uses_lights() || self.plan.bounces > 0;
        let normals = (surfaces && wants_normal).then(|| {
            let back = Vec3x8::from_lanes(&std::array::from_fn(|i| -rays[i].dir));
            normal_x8(&scene.sdf, at, scene.normals, DEFAULT_NORMAL_STEP, back).to_lanes()
        });
        let materials = surfaces.then(|| scene.sdf.material_x8(at));
        for i in 0..n {
            let linear = self.radiance_marched(
                &rays[i],
                results[i],
                normals.map(|v| v[i]),
                materials.map(|m| m[i]),
                c,
            );
            let q = points[i];
            out[i] = self.display(linear, Vec2::new(q.x / width as f32, q.y / height as f32));
            steps[i] = results[i].steps;
        }
    }
}

/// Every pixel sampled at the pattern's offsets and averaged (in display space).
#[derive(Clone, Debug)]
pub struct Supersample<'a, T> {
    /// The shader sampled.
    pub inner: &'a T,
    /// Sample offsets in the pixel (owned, or borrowed from a buffer kept across frames).
    pub offsets: std::borrow::Cow<'a, [Vec2]>,
}

impl<'a, T: SubpixelShader> Supersample<'a, T> {
    /// Supersample `inner` with `pattern`.
    #[must_use]
    pub fn new(inner: &'a T, pattern: Pattern) -> Supersample<'a, T> {
        Supersample {
            inner,
            offsets: pattern.offsets().into(),
        }
    }

    /// Supersample `inner` at `offsets` (a pattern's [`Pattern::offsets`] kept by the caller,
    /// so that a frame allocates nothing).
    #[must_use]
    pub fn with_offsets(inner: &'a T, offsets: &'a [Vec2]) -> Supersample<'a, T> {
        Supersample {
            inner,
            offsets: offsets.into(),
        }
    }
}

/// The mean display colour of pixel `(x, y)` sampled at `offsets`; counts the samples past
/// the first in `aa_samples` and the pixel in `aa_pixels` when there is more than one.
#[inline]
pub fn sample_pixel<T: SubpixelShader>(
    shader: &T,
    offsets: &[Vec2],
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    c: &mut Counters,
) -> Vec3 {
    let mut sum = Vec3::ZERO;
    for o in offsets {
        sum += shader.shade_at(x as f32 + o.x, y as f32 + o.y, width, height, c);
    }
    if offsets.len() > 1 {
        c.aa_samples += offsets.len() as u64 - 1;
        c.aa_pixels += 1;
    }
    sum / offsets.len().max(1) as f32
}

impl<T: SubpixelShader> PixelShader for Supersample<'_, T> {
    #[inline]
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, c: &mut Counters) -> Vec3 {
        sample_pixel(self.inner, &self.offsets, x, y, width, height, c)
    }

    fn max_steps(&self) -> u32 {
        self.inner.step_budget()
    }

    /// The span's samples eight at a time ([`SubpixelShader::shade_at_x8`]), summed per
    /// pixel in the order of the offsets: the same colours and counts as `shade`.
    fn shade_span(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        out: &mut [Vec3],
        steps: &mut [u32],
        c: &mut Counters,
    ) {
        let mut sums = [Vec3::ZERO; LANES];
        let mut counts = [0u32; LANES];
        let len = out.len().min(LANES);
        let offsets = &self.offsets;
        shade_span_samples(
            self.inner,
            offsets,
            x0,
            y,
            width,
            height,
            len,
            |_| true,
            &mut sums,
            &mut counts,
            c,
        );
        for i in 0..len {
            if offsets.len() > 1 {
                c.aa_samples += offsets.len() as u64 - 1;
                c.aa_pixels += 1;
            }
            out[i] = sums[i] / offsets.len().max(1) as f32;
            steps[i] = counts[i];
        }
    }
}

#[inline]
fn channels(p: u32) -> [i32; 3] {
    [
        ((p >> 16) & 0xFF) as i32,
        ((p >> 8) & 0xFF) as i32,
        (p & 0xFF) as i32,
    ]
}

/// Whether two packed `0x00RRGGBB` colours differ in some channel by more than `levels`.
#[inline]
#[must_use]
pub fn differs(a: u32, b: u32, levels: i32) -> bool {
    let (a, b) = (channels(a), channels(b));
    (0..3).any(|i| (a[i] - b[i]).abs() > levels)
}

/// The pixels of a `width × height` frame of packed colours whose colour differs from one of
/// their 4-neighbours by more than `threshold` (display units, 0..1) in some channel.
#[must_use]
pub fn adaptive_mask(pixels: &[u32], width: u32, height: u32, threshold: f32) -> Vec<bool> {
    let (w, h) = (width as usize, height as usize);
    let levels = (threshold.clamp(0.0, 1.0) * 255.0).round() as i32;
    let mut mask = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let p = pixels[i];
            mask[i] = (x > 0 && differs(p, pixels[i - 1], levels))
                || (x + 1 < w && differs(p, pixels[i + 1], levels))
                || (y > 0 && differs(p, pixels[i - w], levels))
                || (y + 1 < h && differs(p, pixels[i + w], levels));
        }
    }
    mask
}

/// [`adaptive_mask`] into `mask` (resized to the frame; its allocation is kept from frame to
/// frame), each pair of 4-neighbours compared once: [`differs`] is symmetric, so a pair that
/// differs marks both of its pixels. The same mask as `adaptive_mask` with half the
/// comparisons (a test holds them equal); under [`crate::accel::textbook`] it is
/// `adaptive_mask` itself.
pub fn adaptive_mask_into(
    pixels: &[u32],
    width: u32,
    height: u32,
    threshold: f32,
    mask: &mut Vec<bool>,
) {
    if crate::accel::textbook() {
        *mask = adaptive_mask(pixels, width, height, threshold);
        return;
    }
    let (w, h) = (width as usize, height as usize);
    let levels = (threshold.clamp(0.0, 1.0) * 255.0).round() as i32;
    mask.clear();
    mask.resize(w * h, false);
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let p = pixels[i];
            if x + 1 < w && p != pixels[i + 1] && differs(p, pixels[i + 1], levels) {
                mask[i] = true;
                mask[i + 1] = true;
            }
            if y + 1 < h && p != pixels[i + w] && differs(p, pixels[i + w], levels) {
                mask[i] = true;
                mask[i + w] = true;
            }
        }
    }
}

/// The second pass of adaptive supersampling: pixels outside the mask keep their first-pass
/// colour (no work); pixels in it average that centre sample with the pattern's samples.
#[derive(Clone, Debug)]
pub struct Refine<'a, T> {
    /// The shader sampled.
    pub inner: &'a T,
    /// The first pass, packed `0x00RRGGBB`, row-major.
    pub first: &'a [u32],
    /// Which pixels to refine.
    pub mask: &'a [bool],
    /// The extra samples' offsets.
    pub offsets: &'a [Vec2],
}

impl<T: SubpixelShader> PixelShader for Refine<'_, T> {
    #[inline]
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, c: &mut Counters) -> Vec3 {
        let i = y as usize * width as usize + x as usize;
        let [r, g, b] = channels(self.first[i]);
        let centre = Vec3::new(r as f32, g as f32, b as f32) / 255.0;
        if !self.mask[i] {
            return centre;
        }
        let mut sum = centre;
        for o in self.offsets {
            sum += self
                .inner
                .shade_at(x as f32 + o.x, y as f32 + o.y, width, height, c);
        }
        c.aa_samples += self.offsets.len() as u64;
        c.aa_pixels += 1;
        sum / (self.offsets.len() + 1) as f32
    }

    fn max_steps(&self) -> u32 {
        self.inner.step_budget()
    }

    /// The refined pixels' samples eight at a time ([`SubpixelShader::shade_at_x8`]), each
    /// pixel's added to its centre in the order of the offsets: the same colours and counts
    /// as `shade`.
    fn shade_span(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        out: &mut [Vec3],
        steps: &mut [u32],
        c: &mut Counters,
    ) {
        let len = out.len().min(LANES);
        let row = y as usize * width as usize + x0 as usize;
        let refined = |i: usize| self.mask[row + i];
        let mut sums: [Vec3; LANES] = std::array::from_fn(|i| {
            if i < len {
                let [r, g, b] = channels(self.first[row + i]);
                Vec3::new(r as f32, g as f32, b as f32) / 255.0
            } else {
                Vec3::ZERO
            }
        });
        let mut counts = [0u32; LANES];
        if (0..len).any(refined) {
            shade_span_samples(
                self.inner,
                self.offsets,
                x0,
                y,
                width,
                height,
                len,
                refined,
                &mut sums,
                &mut counts,
                c,
            );
        }
        for i in 0..len {
            if refined(i) {
                c.aa_samples += self.offsets.len() as u64;
                c.aa_pixels += 1;
                out[i] = sums[i] / (self.offsets.len() + 1) as f32;
            } else {
                out[i] = sums[i];
            }
            steps[i] = counts[i];
        }
    }
}

/// Hart's coverage of a pixel cone of radius `r` by a surface its axis passes at distance
/// `d`: `clamp(0.5 - 0.5 d / r, 0, 1)` (one half when the axis grazes the surface, none at
/// `d >= r`). A linear stand-in for the area of a disc cut by a straight edge.
#[inline]
#[must_use]
pub fn coverage(d: f32, r: f32) -> f32 {
    if !(r > 0.0) {
        return 0.0;
    }
    let c = 0.5 - 0.5 * d / r;
    if c.is_nan() {
        0.0
    } else {
        c.clamp(0.0, 1.0)
    }
}

/// The angle one pixel subtends at the image centre: `2 / (height · zoom)`.
#[inline]
#[must_use]
pub fn pixel_angle(camera: &Camera, height: u32) -> f32 {
    2.0 / (height.max(1) as f32 * camera.zoom)
}

/// Where a cone march passed a surface: the closest approach `d` at `t`, below the cone's
/// radius, after which the distance grew again (a silhouette, not the surface hit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassBy {
    /// Ray parameter of the closest approach.
    pub t: f32,
    /// Distance there.
    pub d: f32,
    /// Cone radius there, `t · pixel_angle / 2` (half the pixel's footprint).
    pub radius: f32,
}

/// Tracks the ratio `d / r` of distance to cone radius `r = t · pixel_angle / 2` (half the
/// pixel's footprint) along a march and records the first local minimum below 1 that the
/// march leaves again.
#[derive(Clone, Copy, Debug)]
pub struct PassByTracker {
    /// The pixel angle.
    pub pixel_angle: f32,
    best: (f32, f32, f32),
    /// The first pass-by found.
    pub found: Option<PassBy>,
}

impl PassByTracker {
    /// A tracker for cones of `pixel_angle`.
    #[must_use]
    pub fn new(pixel_angle: f32) -> PassByTracker {
        PassByTracker {
            pixel_angle,
            best: (f32::INFINITY, 0.0, 0.0),
            found: None,
        }
    }

    /// Observe one march step: distance `d` at `t`.
    #[inline]
    pub fn observe(&mut self, t: f32, d: f32) {
        if self.found.is_some() || !(t > 0.0) {
            return;
        }
        let radius = 0.5 * t * self.pixel_angle;
        let ratio = d / radius;
        if ratio < self.best.0 {
            self.best = (ratio, t, d);
        } else if self.best.0 < 1.0 && ratio > self.best.0 {
            let (_, t, d) = self.best;
            self.found = Some(PassBy {
                t,
                d,
                radius: 0.5 * t * self.pixel_angle,
            });
        }
    }
}

/// One ray per pixel with cone coverage at silhouettes (see the module docs).
///
/// The primary march is Hart's loop with the scene's step factor (no over-relaxation) and
/// observes every step. Surfaces are shaded directly (lights, shadows, ambient occlusion);
/// when the scene has reflections or fog the background falls back to the full
/// [`SceneShader::radiance`], a second march.
#[derive(Clone, Debug)]
pub struct ConeShader<'a, S> {
    /// The scene's shader.
    pub shader: SceneShader<'a, S>,
}

impl<'a, S: Sdf> ConeShader<'a, S> {
    /// The cone shader of `shader`'s scene.
    #[must_use]
    pub fn new(shader: SceneShader<'a, S>) -> ConeShader<'a, S> {
        ConeShader { shader }
    }

    /// Linear colour of the surface near `p` (unit normal estimated there), seen along `dir`.
    fn surface(&self, p: Vec3, dir: Vec3, c: &mut Counters) -> (Vec3, Vec3) {
        let scene = self.shader.scene;
        let n = normal(&scene.sdf, p, scene.normals, DEFAULT_NORMAL_STEP, -dir);
        let id = scene.sdf.sample(p).material;
        c.sdf_evals += 1 + u64::from(scene.normals.evals());
        (self.shader.direct(p, n, -dir, id, c), n)
    }

    /// Linear radiance along `ray` with the coverage blend, for cones of `pixel_angle`.
    pub fn radiance(&self, ray: &Ray, pixel_angle: f32, c: &mut Counters) -> Vec3 {
        let scene = self.shader.scene;
        let mut tracker = PassByTracker::new(pixel_angle);
        let r = march_along(
            |t| scene.sdf.distance(ray.at(t)),
            &scene.march,
            |t, d| tracker.observe(t, d),
        );
        let simple = self.shader.plan.bounces == 0 && !self.shader.plan.fog;
        let background = if !simple {
            self.shader.radiance(ray, c)
        } else {
            c.primary(&r);
            let shaded_hit = r.outcome == Outcome::Hit
                || (r.outcome == Outcome::StepLimit && r.distance.abs() <= 0.01 * r.t.max(1.0));
            if shaded_hit {
                if r.outcome == Outcome::StepLimit {
                    c.near_hits += 1;
                }
                self.surface(ray.at(r.t), ray.dir, c).0
            } else {
                match r.outcome {
                    Outcome::Inside => Vec3::ZERO,
                    Outcome::Invalid => Vec3::new(1.0, 0.0, 1.0),
                    _ => scene.effects.sky.colour(ray.dir),
                }
            }
        };
        match tracker.found {
            Some(pass) => {
                let alpha = coverage(pass.d, pass.radius);
                if alpha <= 0.0 {
                    return background;
                }
                c.aa_pixels += 1;
                let near = ray.at(pass.t);
                // Project the closest approach onto the surface it passed.
                let n = normal(
                    &scene.sdf,
                    near,
                    scene.normals,
                    DEFAULT_NORMAL_STEP,
                    -ray.dir,
                );
                c.sdf_evals += u64::from(scene.normals.evals());
                let (front, _) = self.surface(near - n * pass.d, ray.dir, c);
                background.lerp(front, alpha)
            }
            None => background,
        }
    }
}

impl<S: Sdf> PixelShader for ConeShader<'_, S> {
    #[inline]
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, c: &mut Counters) -> Vec3 {
        let camera = self.shader.camera();
        let ray = camera.ray_for_pixel(x, y, width, height);
        let linear = self.radiance(&ray, pixel_angle(camera, height), c);
        let uv01 = Vec2::new(
            (x as f32 + 0.5) / width as f32,
            (y as f32 + 0.5) / height as f32,
        );
        self.shader.display(linear, uv01)
    }

    fn max_steps(&self) -> u32 {
        self.shader.scene.march.max_steps
    }
}

/// The edge pixels of a reference frame: those whose 3 × 3 neighbourhood spans more than
/// `threshold` (display units) in some channel, i.e. pixels on or next to a visible edge.
#[must_use]
pub fn edge_pixels(reference: &[u32], width: u32, height: u32, threshold: f32) -> Vec<bool> {
    let (w, h) = (width as usize, height as usize);
    let levels = (threshold.clamp(0.0, 1.0) * 255.0).round() as i32;
    let mut edges = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            let (mut lo, mut hi) = ([255i32; 3], [0i32; 3]);
            for yy in y.saturating_sub(1)..=(y + 1).min(h - 1) {
                for xx in x.saturating_sub(1)..=(x + 1).min(w - 1) {
                    let c = channels(reference[yy * w + xx]);
                    for i in 0..3 {
                        lo[i] = lo[i].min(c[i]);
                        hi[i] = hi[i].max(c[i]);
                    }
                }
            }
            edges[y * w + x] = (0..3).any(|i| hi[i] - lo[i] > levels);
        }
    }
    edges
}

/// Mean absolute channel difference (in levels of 255) between two packed frames over the
/// pixels where `mask` holds (0 when it holds nowhere).
#[must_use]
pub fn mean_abs_error(a: &[u32], b: &[u32], mask: &[bool]) -> f64 {
    let (mut sum, mut n) = (0u64, 0u64);
    for ((&p, &q), &m) in a.iter().zip(b).zip(mask) {
        if m {
            let (p, q) = (channels(p), channels(q));
            sum += (0..3)
                .map(|i| (p[i] - q[i]).unsigned_abs() as u64)
                .sum::<u64>();
            n += 3;
        }
    }
    if n == 0 {
        0.0
    } else {
        sum as f64 / n as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotated_grid_has_distinct_rows_and_columns() {
        let o = Pattern::RotatedGrid.offsets();
        assert_eq!(o.len(), 4);
        for i in 0..4 {
            for j in 0..4 {
                if i != j {
                    assert_ne!(o[i].x, o[j].x);
                    assert_ne!(o[i].y, o[j].y);
                }
            }
            // Each sample sits in its own column and row of a 4 × 4 grid.
            assert!((0.0..1.0).contains(&o[i].x) && (0.0..1.0).contains(&o[i].y));
        }
        let mut cols: Vec<u32> = o.iter().map(|v| (v.x * 4.0) as u32).collect();
        let mut rows: Vec<u32> = o.iter().map(|v| (v.y * 4.0) as u32).collect();
        cols.sort_unstable();
        rows.sort_unstable();
        assert_eq!(cols, [0, 1, 2, 3]);
        assert_eq!(rows, [0, 1, 2, 3]);
    }

    #[test]
    fn grid_offsets_are_cell_centres() {
        let o = Pattern::Grid(3).offsets();
        assert_eq!(o.len(), 9);
        assert_eq!(Pattern::Grid(3).count(), 9);
        assert!((o[4] - Vec2::splat(0.5)).length() < 1e-6);
        assert!((o[0] - Vec2::splat(1.0 / 6.0)).length() < 1e-6);
        assert_eq!(Pattern::Grid(1).offsets(), vec![Vec2::splat(0.5)]);
    }

    #[test]
    fn names_parse_back_and_bad_names_are_errors() {
        for m in AaMethod::ALL {
            assert_eq!(AaMethod::parse(&m.name()), Ok(m));
        }
        assert_eq!(
            AaMethod::parse("grid16"),
            Ok(AaMethod::Supersample(Pattern::Grid(16)))
        );
        for bad in ["grid0", "grid17", "msaa", ""] {
            assert!(AaMethod::parse(bad).unwrap_err().contains("rgss"), "{bad}");
        }
    }

    #[test]
    fn coverage_is_half_at_the_edge_and_zero_outside_the_cone() {
        assert_eq!(coverage(0.0, 1.0), 0.5);
        assert_eq!(coverage(1.0, 1.0), 0.0);
        assert_eq!(coverage(2.0, 1.0), 0.0);
        assert_eq!(coverage(-1.0, 1.0), 1.0);
        assert!((coverage(0.5, 1.0) - 0.25).abs() < 1e-6);
        assert_eq!(coverage(f32::NAN, 1.0), 0.0);
        assert_eq!(coverage(0.1, 0.0), 0.0);
    }

    #[test]
    fn mask_marks_both_sides_of_an_edge_only() {
        let (w, h) = (6u32, 4u32);
        // Left half black, right half white.
        let px: Vec<u32> = (0..w * h)
            .map(|i| if i % w < 3 { 0 } else { 0x00FF_FFFF })
            .collect();
        let mask = adaptive_mask(&px, w, h, 0.1);
        let mut fast = vec![true; 3];
        adaptive_mask_into(&px, w, h, 0.1, &mut fast);
        assert_eq!(fast, mask);
        for y in 0..h as usize {
            for x in 0..w as usize {
                assert_eq!(mask[y * w as usize + x], x == 2 || x == 3, "({x}, {y})");
            }
        }
        assert!(!differs(0x0010_1010, 0x0012_1010, 2));
        assert!(differs(0x0010_1010, 0x0013_1010, 2));
    }

    #[test]
    fn the_tracker_finds_a_pass_by_and_not_a_head_on_approach() {
        let mut t = PassByTracker::new(0.01);
        // Head on: d shrinks to 0.
        for (tt, d) in [(0.0, 5.0), (5.0, 2.0), (7.0, 0.5), (7.5, 0.001)] {
            t.observe(tt, d);
        }
        assert_eq!(t.found, None);
        let mut t = PassByTracker::new(0.01);
        // Past an edge: d dips to 0.01 at t = 4 (cone radius 4 · 0.01 / 2 = 0.02), then grows.
        for (tt, d) in [(0.0, 3.0), (3.0, 1.0), (4.0, 0.01), (4.02, 0.5), (4.5, 2.0)] {
            t.observe(tt, d);
        }
        let p = t.found.unwrap();
        assert_eq!((p.t, p.d), (4.0, 0.01));
        assert!((p.radius - 0.02).abs() < 1e-6);
    }
}
