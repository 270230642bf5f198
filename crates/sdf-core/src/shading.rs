//! Chapter 2's simple shading (lighting proper is chapter 3), the sky, and the heat map.
//!
//! [`PixelShader`] is what a renderer asks of a 3D chapter: the colour of one pixel, with the
//! work counted. [`SimpleShader`] is chapter 2's: march the primary ray, then colour a hit by
//! its normal or by one directional light, and a miss by the sky (never the floor: the march
//! says *miss*, it does not return a distance that happens to land on the floor).

use glam::Vec3;

use crate::accel::march_layout_x8;
use crate::camera::Camera;
use crate::counters::Counters;
use crate::march::{march, MarchResult, MarchSettings, Outcome};
use crate::normals::{normal, NormalMethod, DEFAULT_NORMAL_STEP};
use crate::packet::{march_x8, normal_x8, Vec3x8, LANES};
use crate::ray::Ray;
use crate::sdf::Sdf;

/// The colour of one pixel of a 3D chapter.
pub trait PixelShader: Sync {
    /// Display colour (gamma-encoded, components in `[0, 1]`) of pixel `(x, y)` in a
    /// `width × height` image; adds the work done to `counters`.
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, counters: &mut Counters) -> Vec3;

    /// The primary step budget, the top of the heat-map scale.
    fn max_steps(&self) -> u32;

    /// Shade pixels `x0 .. x0 + out.len()` of row `y` (at most [`LANES`] of them) into
    /// `out`, and each one's primary step count into `steps` (for the heat map). The default
    /// calls [`PixelShader::shade`] pixel by pixel; a shader with a packet path overrides it
    /// and must give the same colours and counts.
    #[allow(clippy::too_many_arguments)]
    fn shade_span(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        out: &mut [Vec3],
        steps: &mut [u32],
        counters: &mut Counters,
    ) {
        for (i, (o, s)) in out.iter_mut().zip(steps.iter_mut()).enumerate() {
            let before = counters.primary_steps;
            *o = self.shade(x0 + i as u32, y, width, height, counters);
            *s = (counters.primary_steps - before) as u32;
        }
    }

    /// [`PixelShader::shade_span`] of two spans of row `y` (starting at `x0[0]` and
    /// `x0[1]`), which a shader may work on together; the same colours and counts.
    #[allow(clippy::too_many_arguments)]
    fn shade_spans2(
        &self,
        x0: [u32; 2],
        y: u32,
        width: u32,
        height: u32,
        out: [&mut [Vec3]; 2],
        steps: [&mut [u32]; 2],
        counters: &mut Counters,
    ) {
        let ([oa, ob], [sa, sb]) = (out, steps);
        self.shade_span(x0[0], y, width, height, oa, sa, counters);
        self.shade_span(x0[1], y, width, height, ob, sb, counters);
    }
}

/// Rays of the pixels `x0 ..` (up to [`LANES`]) of row `y`, as a packet, with the mask of
/// the lanes that are inside the image.
#[must_use]
pub fn span_rays(
    camera: &Camera,
    x0: u32,
    y: u32,
    width: u32,
    height: u32,
    n: usize,
) -> ([Ray; LANES], u32) {
    let n = n.min(LANES);
    // `Camera::ray_for_pixel` for each lane, the directions in SIMD lanes (bit-equal).
    let xs = std::array::from_fn(|i| x0 + i.min(n.max(1) - 1) as u32);
    let dirs = camera.dirs_x8(xs, y, width, height).to_lanes();
    let mut rays = [Ray {
        origin: camera.eye,
        dir: Vec3::Z,
    }; LANES];
    for (ray, dir) in rays.iter_mut().zip(dirs) {
        ray.dir = dir;
    }
    (rays, (1u32 << n) - 1)
}

/// The packet of `rays`: origins and directions lane by lane.
#[must_use]
pub fn packet_of(rays: &[Ray; LANES]) -> (Vec3x8, Vec3x8) {
    (
        Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].origin)),
        Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].dir)),
    )
}

/// How [`SimpleShader`] colours a hit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SimpleMode {
    /// The normal as a colour, `0.5 + 0.5 n`: shows what the gradient says.
    Normals,
    /// Material colour lit by one directional light, `albedo (ambient + max(n·l, 0))`.
    #[default]
    Light,
}

/// Colour of the sky seen along `dir`: a gradient from a pale horizon to a deeper zenith.
#[inline]
#[must_use]
pub fn sky(dir: Vec3) -> Vec3 {
    let up = dir.y.clamp(-1.0, 1.0).max(0.0);
    let horizon = Vec3::new(0.75, 0.82, 0.90);
    let zenith = Vec3::new(0.25, 0.45, 0.80);
    horizon.lerp(zenith, up.sqrt())
}

/// Gamma-encode a linear colour for display: `c^(1/2.2)`, clamped to `[0, 1]`.
#[inline]
#[must_use]
pub fn gamma_encode(c: Vec3) -> Vec3 {
    crate::lighting::gamma(c, 2.2)
}

/// Heat-map colour for `f` in `[0, 1]` (0 = few steps, dark blue; 1 = the step budget, red
/// to white). Values outside are clamped; NaN maps to 0.
#[must_use]
pub fn heat_colour(f: f32) -> Vec3 {
    let f = if f.is_nan() { 0.0 } else { f.clamp(0.0, 1.0) };
    const STOPS: [Vec3; 5] = [
        Vec3::new(0.02, 0.02, 0.20),
        Vec3::new(0.05, 0.35, 0.85),
        Vec3::new(0.10, 0.80, 0.40),
        Vec3::new(0.95, 0.80, 0.10),
        Vec3::new(0.90, 0.10, 0.05),
    ];
    let x = f * (STOPS.len() - 1) as f32;
    let i = (x as usize).min(STOPS.len() - 2);
    STOPS[i].lerp(STOPS[i + 1], x - i as f32)
}

/// Chapter 2's renderer: march, then colour by normal or by one light; sky on a miss.
#[derive(Clone, Debug)]
pub struct SimpleShader<S> {
    /// The scene.
    pub sdf: S,
    /// The view.
    pub camera: Camera,
    /// March settings of the primary rays.
    pub march: MarchSettings,
    /// How normals are estimated.
    pub normals: NormalMethod,
    /// Normal colours or a light.
    pub mode: SimpleMode,
    /// Unit direction *toward* the light.
    pub light_dir: Vec3,
    /// Linear base colour per material id (ids past the end use the last entry).
    pub palette: Vec<Vec3>,
    /// March less where the scene allows it ([`Sdf::layout`]: the floor analytically, a
    /// bounding box around the rest; see [`crate::accel`]).
    pub march_less: bool,
}

impl<S: Sdf> SimpleShader<S> {
    /// Colour of a primary ray (counted in `counters`).
    #[inline]
    pub fn shade_ray(&self, ray: &Ray, counters: &mut Counters) -> Vec3 {
        let r = march(&self.sdf, ray, &self.march);
        self.shade_marched(ray, &r, None, counters)
    }

    /// Colour of a primary ray whose march ended with `r` (counted in `counters`).
    #[inline]
    /// `normal`: the surface normal at the hit if the caller has it already (the packet path
    /// computes eight at once), else it is estimated here.
    fn shade_marched(
        &self,
        ray: &Ray,
        r: &MarchResult,
        normal_at_hit: Option<Vec3>,
        counters: &mut Counters,
    ) -> Vec3 {
        counters.primary(r);
        match r.outcome {
            Outcome::Hit => {
                let p = ray.at(r.t);
                let n = normal_at_hit.unwrap_or_else(|| {
                    normal(&self.sdf, p, self.normals, DEFAULT_NORMAL_STEP, -ray.dir)
                });
                counters.sdf_evals += u64::from(self.normals.evals());
                let lin = match self.mode {
                    SimpleMode::Normals => return 0.5 + 0.5 * n,
                    SimpleMode::Light => {
                        let id = self.sdf.sample(p).material as usize;
                        counters.sdf_evals += 1;
                        let albedo = self
                            .palette
                            .get(id)
                            .or(self.palette.last())
                            .copied()
                            .unwrap_or(Vec3::ONE);
                        let diffuse = n.dot(self.light_dir).max(0.0);
                        let sky_light = 0.5 + 0.5 * n.y;
                        albedo * (0.9 * diffuse + 0.15 * sky_light)
                    }
                };
                gamma_encode(lin)
            }
            // The march cannot tell what lies beyond its budget; the heat map shows these
            // pixels at full scale, the image shows sky.
            Outcome::Miss | Outcome::StepLimit => gamma_encode(sky(ray.dir)),
            // The eye is inside a solid: nothing visible.
            Outcome::Inside => Vec3::ZERO,
            // A NaN distance: a bug in the SDF, shown loudly.
            Outcome::Invalid => Vec3::new(1.0, 0.0, 1.0),
        }
    }
}

impl<S: Sdf> PixelShader for SimpleShader<S> {
    #[inline]
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, counters: &mut Counters) -> Vec3 {
        let ray = self.camera.ray_for_pixel(x, y, width, height);
        self.shade_ray(&ray, counters)
    }

    fn max_steps(&self) -> u32 {
        self.march.max_steps
    }

    fn shade_span(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        out: &mut [Vec3],
        steps: &mut [u32],
        counters: &mut Counters,
    ) {
        let (rays, active) = span_rays(&self.camera, x0, y, width, height, out.len());
        let packet = S::SIMD && !(self.march.relaxation > 1.0) && !crate::accel::textbook();
        let results = packet.then(|| match self.sdf.layout() {
            Some(layout) if self.march_less => {
                march_layout_x8(&self.sdf, &layout, &rays, active, &self.march)
            }
            _ => {
                let (o, d) = packet_of(&rays);
                march_x8(&self.sdf, o, d, active, &self.march).results
            }
        });
        // Normals of the hits, eight at once (bit-equal to `normal`, tested).
        let normals = results.as_ref().and_then(|r| {
            r.iter().any(|r| r.outcome == Outcome::Hit).then(|| {
                let p = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].at(r[i].t)));
                let back = Vec3x8::from_lanes(&std::array::from_fn(|i| -rays[i].dir));
                normal_x8(&self.sdf, p, self.normals, DEFAULT_NORMAL_STEP, back).to_lanes()
            })
        });
        for (i, (o, s)) in out.iter_mut().zip(steps.iter_mut()).enumerate() {
            let r = match &results {
                Some(r) => r[i],
                None => march(&self.sdf, &rays[i], &self.march),
            };
            *o = self.shade_marched(&rays[i], &r, normals.map(|n| n[i]), counters);
            *s = r.steps;
        }
    }
}
