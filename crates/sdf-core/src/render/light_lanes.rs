//! The direct light of eight surface points in SIMD lanes: each light's term before shadowing
//! ([`SceneShader::light_terms`] lane-wise), its shadow rays as one packet march, and the sum
//! `ambient (· occlusion) + Σ term · visibility` kept in lanes, with the same operations in the
//! same order per lane as the plain path (`direct_with`), so every lane is bit for bit the
//! plain one. The span (`span.rs`) sums in lanes where nothing follows the direct light; the
//! reflection and fog paths take the terms written out per lane ([`LightTerms`]).

use glam::Vec3;
use wide::{CmpGt, CmpLt};

use super::{LightTerms, RenderPlan, SceneShader};
use crate::counters::Counters;
use crate::lighting::sanitize_shininess;
use crate::lighting_x8::{half_vector_x8, CookTorranceLanes};
use crate::packet::{
    hard_shadows_lanes_x8, hard_visibility_lanes_x8, soft_shadows_lanes_x8, ShadowLanes, Vec3x8,
    F8, LANES,
};
use crate::scene::{LightKind, Material, ShadingModel, Shadows, Sky, MAX_LIGHTS};
use crate::sdf::Sdf;
use crate::shadows::{Penumbra, SoftShadowSettings};

/// What the light terms of eight surface points share across the lights: the points,
/// normals and views in lanes and the materials' parts the models read.
pub(super) struct TermLanes<'m> {
    p: Vec3x8,
    n: Vec3x8,
    v: Vec3x8,
    albedo: Vec3x8,
    specular: Vec3x8,
    /// Bit `i`: lane `i` has a Blinn-Phong highlight (as `light_terms` decides per
    /// material).
    shiny: u32,
    /// `shiny` as a lane mask.
    shiny_mask: F8,
    /// Cook-Torrance's constants, borrowed ([`SceneShader::pbr_lanes`] owned by the caller:
    /// built into `TermLanes` they were copied whole, a `memcpy` per span).
    pbr: Option<&'m CookTorranceLanes>,
    mats: &'m [&'m Material; LANES],
}

/// One light's term at eight surface points before its shadow.
pub(super) struct LightLane {
    /// The lanes the light reaches (`n·l > 0` and a non-zero BRDF).
    pub reaches: u32,
    /// BRDF times the light's radiance (meaningful in `reaches` only).
    pub term: Vec3x8,
    /// Unit direction toward the light.
    pub dir: Vec3x8,
    /// Distance to the light.
    pub distance: F8,
}

/// A lane mask (all bits set where bit `i` of `mask` is) as an `F8` for `blend`.
#[inline]
pub(super) fn lane_mask(mask: u32) -> F8 {
    F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
        f32::from_bits(if mask & (1 << i) != 0 { u32::MAX } else { 0 })
    }))
}

/// `sum + term · vis` where `mask` is set, `sum` elsewhere.
#[inline]
fn add_where(mask: F8, sum: Vec3x8, term: Vec3x8, vis: F8) -> Vec3x8 {
    let with = sum + term * vis;
    Vec3x8 {
        x: mask.blend(with.x, sum.x),
        y: mask.blend(with.y, sum.y),
        z: mask.blend(with.z, sum.z),
    }
}

/// [`Sky::colour`] of eight directions, lane-wise with its operations in its order
/// (`clamp` keeps a NaN, as `f32::clamp` does; the lerp is glam's `a · (1 − s) + b · s`).
#[inline]
#[must_use]
pub(super) fn sky_colour_x8(sky: &Sky, dir: &Vec3x8) -> Vec3x8 {
    let y = dir.y;
    let y = y.cmp_lt(F8::ZERO).blend(F8::ZERO, y);
    let up = y.cmp_gt(F8::ONE).blend(F8::ONE, y);
    let s = up.sqrt();
    let r = F8::ONE - s;
    let (h, z) = (sky.horizon, sky.zenith);
    let lerp = |a: f32, b: f32| F8::splat(a) * r + F8::splat(b) * s;
    Vec3x8 {
        x: lerp(h.x, z.x),
        y: lerp(h.y, z.y),
        z: lerp(h.z, z.z),
    }
}

impl<S: Sdf> SceneShader<'_, S> {
    /// Whether [`Self::light_terms_x8`] can stand in for `light_terms` (Lambert, Blinn-Phong
    /// and Cook-Torrance).
    #[inline]
    pub(super) fn light_terms_have_packet_form(&self) -> bool {
        matches!(
            self.scene.effects.shading,
            ShadingModel::Lambert | ShadingModel::BlinnPhong | ShadingModel::Pbr
        )
    }

    /// [`Self::light_terms_with_x8`] of plain (not procedural) materials, from their ids.
    pub(super) fn light_terms_x8(
        &self,
        points: &[Vec3; LANES],
        normals: &[Vec3; LANES],
        views: &[Vec3; LANES],
        ids: &[u16; LANES],
        out: &mut [LightTerms; LANES],
    ) {
        let mats = ids.map(|id| self.scene.material(id));
        self.light_terms_with_x8(points, normals, views, ids, &mats, out);
    }

    /// [`SceneShader::light_terms`] of eight surface points in SIMD lanes
    /// ([`Self::light_lane_x8`] of each light), written out per lane. `mats` are the lanes'
    /// materials as `light_terms` gets them (a procedural lane's with its pattern applied),
    /// `ids` their ids.
    pub(super) fn light_terms_with_x8(
        &self,
        points: &[Vec3; LANES],
        normals: &[Vec3; LANES],
        views: &[Vec3; LANES],
        ids: &[u16; LANES],
        mats: &[&Material; LANES],
        out: &mut [LightTerms; LANES],
    ) {
        let (p, n, v) = (
            Vec3x8::from_lanes(points),
            Vec3x8::from_lanes(normals),
            Vec3x8::from_lanes(views),
        );
        let pbr = self.pbr_lanes(n, v, mats);
        let lanes = self.term_lanes(p, n, v, ids, mats, u32::MAX, pbr.as_ref());
        let ambient = self.ambient_x8(&lanes).to_lanes();
        for (t, &a) in out.iter_mut().zip(&ambient) {
            *t = LightTerms {
                ambient: a,
                ..LightTerms::default()
            };
        }
        for l in 0..self.plan.lights {
            let Some(light) = self.light_lane_x8(&lanes, l) else {
                continue;
            };
            let (terms, dirs, d) = (
                light.term.to_lanes(),
                light.dir.to_lanes(),
                light.distance.to_array(),
            );
            for (i, t) in out.iter_mut().enumerate() {
                if light.reaches & (1 << i) != 0 {
                    t.lit |= 1 << l;
                    t.light[l] = terms[i];
                    t.dir[l] = dirs[i];
                    t.distance[l] = d[i];
                }
            }
        }
    }

    /// The direct light of the `lit` lanes in lanes, `direct_with` of each bit for bit (its
    /// ambient term times `occlusion` where given, then each light's term times its
    /// visibility in light order), with every light's shadow rays as one packet march
    /// (counted). Lanes outside `lit` hold no meaningful value.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn direct_x8(
        &self,
        (p, n, v): (Vec3x8, Vec3x8, Vec3x8),
        ids: &[u16; LANES],
        mats: &[&Material; LANES],
        lit: u32,
        occlusion: Option<&[f32; LANES]>,
        c: &mut Counters,
    ) -> Vec3x8 {
        let pbr = self.pbr_lanes(n, v, mats);
        let lanes = self.term_lanes(p, n, v, ids, mats, lit, pbr.as_ref());
        let mut sum = self.ambient_x8(&lanes);
        if let Some(occ) = occlusion {
            sum = sum * F8::from(*occ);
        }
        for l in 0..self.plan.lights {
            let Some(light) = self.light_lane_x8(&lanes, l) else {
                continue;
            };
            let reaches = light.reaches & lit;
            if reaches == 0 {
                continue;
            }
            let vis = self.shadow_visibility_x8(l, p, n, reaches, light.dir, light.distance, c);
            let vis = vis.unwrap_or(F8::ONE);
            sum = add_where(lane_mask(reaches), sum, light.term, vis);
        }
        sum
    }

    /// Cook-Torrance's constants of eight points (normals `n`, views `v`) where the scene
    /// shades with it, for [`Self::term_lanes`].
    #[inline(always)]
    fn pbr_lanes(
        &self,
        n: Vec3x8,
        v: Vec3x8,
        mats: &[&Material; LANES],
    ) -> Option<CookTorranceLanes> {
        (self.scene.effects.shading == ShadingModel::Pbr).then(|| {
            let albedos = mats.each_ref().map(|m| m.albedo);
            let (rough, metal) = (mats.map(|m| m.roughness), mats.map(|m| m.metallic));
            CookTorranceLanes::new(n, v, &albedos, &rough, &metal)
        })
    }

    /// The shared parts of eight points' light terms, for the lanes in `wanted` (the others'
    /// highlights are left out: their terms are not used), with `pbr` ([`Self::pbr_lanes`]).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn term_lanes<'m>(
        &self,
        p: Vec3x8,
        n: Vec3x8,
        v: Vec3x8,
        ids: &[u16; LANES],
        mats: &'m [&'m Material; LANES],
        wanted: u32,
        pbr: Option<&'m CookTorranceLanes>,
    ) -> TermLanes<'m> {
        let e = &self.scene.effects;
        let blinn_phong = e.shading == ShadingModel::BlinnPhong;
        let specular = |i: usize| {
            blinn_phong && RenderPlan::bit(self.plan.specular, self.material_index(ids[i]))
        };
        // Lanes on one material (a sphere, the floor) take its parts once, splatted.
        let one = (1..LANES).all(|i| ids[i] == ids[0] && std::ptr::eq(mats[i], mats[0]));
        let (albedo, spec, shiny_bits) = if one {
            let bits = if specular(0) { wanted & 0xff } else { 0 };
            (
                Vec3x8::splat(mats[0].albedo),
                Vec3x8::splat(mats[0].specular),
                bits,
            )
        } else {
            let bits = (0..LANES)
                .filter(|&i| wanted & (1 << i) != 0 && specular(i))
                .fold(0u32, |m, i| m | 1 << i);
            (
                Vec3x8::from_lanes(&std::array::from_fn(|i| mats[i].albedo)),
                Vec3x8::from_lanes(&std::array::from_fn(|i| mats[i].specular)),
                bits,
            )
        };
        TermLanes {
            p,
            n,
            v,
            albedo,
            specular: spec,
            shiny: shiny_bits,
            shiny_mask: lane_mask(shiny_bits),
            pbr,
            mats,
        }
    }

    /// `ambient · albedo` of the lanes.
    #[inline]
    fn ambient_x8(&self, lanes: &TermLanes<'_>) -> Vec3x8 {
        Vec3x8::splat(self.scene.effects.ambient) * lanes.albedo
    }

    /// Light `l`'s term at the lanes' points, `light_terms` lane-wise: the incident light,
    /// Lambert, the Blinn-Phong half vector and Cook-Torrance ([`CookTorranceLanes`]) with
    /// the same operations in the same order (the highlight's `powf` per lane); `None` where
    /// it reaches no lane.
    fn light_lane_x8(&self, lanes: &TermLanes<'_>, l: usize) -> Option<LightLane> {
        let light = &self.scene.lights[l];
        let (p, n, v, albedo) = (lanes.p, lanes.n, lanes.v, lanes.albedo);
        let (zero, one) = (F8::ZERO, F8::ONE);
        let saturate = |x: F8| x.cmp_gt(zero).blend(x.fast_min(one), zero);
        // `Light::incident`, lane-wise.
        let (dir, distance, radiance) = match light.kind {
            LightKind::Point { position, radius } => {
                let to = Vec3x8::splat(position) - p;
                let d = to.length();
                let far = d.cmp_gt(F8::splat(1e-6));
                let dir = Vec3x8 {
                    x: far.blend(to.x / d, zero),
                    y: far.blend(to.y / d, one),
                    z: far.blend(to.z / d, zero),
                };
                let q = d / F8::splat(radius);
                let s = F8::splat(light.intensity) * (one / (one + q * q));
                let c = light.colour;
                let rad = Vec3x8 {
                    x: F8::splat(c.x) * s,
                    y: F8::splat(c.y) * s,
                    z: F8::splat(c.z) * s,
                };
                (dir, d, rad)
            }
            LightKind::Directional { direction } => (
                Vec3x8::splat(direction),
                F8::splat(f32::INFINITY),
                Vec3x8::splat(light.colour * light.intensity),
            ),
        };
        let n_dot_l = n.dot(dir);
        let lambert = saturate(n_dot_l);
        let diffuse = albedo * lambert;
        let f = if let Some(pbr) = lanes.pbr {
            pbr.eval(dir)
        } else if lanes.shiny != 0 {
            // `blinn_phong`: the half vector and n·h lane-wise, the power per lane.
            let h = half_vector_x8(v, dir);
            let (ndh, ndl) = (saturate(n.dot(h)).to_array(), n_dot_l.to_array());
            let mut highlight = [0.0; LANES];
            for (i, h) in highlight.iter_mut().enumerate() {
                if lanes.shiny & (1 << i) != 0 && ndl[i] > 0.0 {
                    *h = ndh[i].powf(sanitize_shininess(lanes.mats[i].shininess));
                }
            }
            let with = diffuse + lanes.specular * F8::from(highlight);
            let mask = lanes.shiny_mask;
            Vec3x8 {
                x: mask.blend(with.x, diffuse.x),
                y: mask.blend(with.y, diffuse.y),
                z: mask.blend(with.z, diffuse.z),
            }
        } else {
            diffuse
        };
        let reaches = n_dot_l.cmp_gt(zero) & f.max_element().cmp_gt(zero);
        let reaches = reaches.move_mask() as u32;
        (reaches != 0).then(|| LightLane {
            reaches,
            term: f * radiance,
            dir,
            distance,
        })
    }

    /// Answer the shadow rays a span's shading asks for, one packet march per light, and
    /// count the rays as the scalar path would: `answers[i][l]` is lane `i`'s visibility of
    /// light `l` where a ray was answered.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn packet_shadows(
        &self,
        points: &[Vec3; LANES],
        normals: &[Vec3; LANES],
        terms: &[LightTerms; LANES],
        lit: u32,
        answers: &mut [[f32; MAX_LIGHTS]; LANES],
        c: &mut Counters,
    ) {
        let (p, n) = (Vec3x8::from_lanes(points), Vec3x8::from_lanes(normals));
        for light in 0..self.plan.lights {
            let asked = (0..LANES)
                .filter(|&i| lit & (1 << i) != 0 && terms[i].lit & (1 << light) != 0)
                .fold(0u32, |a, i| a | 1 << i);
            let dir = Vec3x8::from_lanes(&std::array::from_fn(|i| terms[i].dir[light]));
            let distance = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                terms[i].distance[light]
            }));
            if let Some((answered, vis)) =
                self.shadow_lanes_x8(light, p, n, asked, dir, distance, c)
            {
                for i in 0..LANES {
                    if answered & (1 << i) != 0 {
                        answers[i][light] = vis[i];
                    }
                }
            }
        }
    }

    /// Light `light`'s shadow rays from the `asked` lanes' surface points `p` (normals `n`)
    /// toward `dir`, `distance` away (`shadow_query` lane-wise), as one packet march, counted
    /// as the scalar path counts them: the lanes answered and each one's visibility (1
    /// elsewhere); `None` where the light casts no shadow or no lane asks.
    #[allow(clippy::too_many_arguments)]
    fn shadow_lanes_x8(
        &self,
        light: usize,
        p: Vec3x8,
        n: Vec3x8,
        asked: u32,
        dir: Vec3x8,
        distance: F8,
        c: &mut Counters,
    ) -> Option<(u32, [f32; LANES])> {
        let mode = self.plan.shadows[light];
        if asked == 0 || !mode.casts() {
            return None;
        }
        let scene = self.scene;
        let m = &scene.march;
        let lane = self.shadow_query_lanes(p, n, asked, dir, distance);
        let (sdf, steps) = (&scene.sdf, scene.effects.shadow_steps);
        let rules = SoftShadowSettings::default();
        let rays = match mode {
            Shadows::None => return None,
            Shadows::Hard => hard_shadows_lanes_x8(sdf, self.layout().as_ref(), &lane, m),
            Shadows::Soft { k } => {
                soft_shadows_lanes_x8(sdf, &lane, k, steps, Penumbra::Classic, &rules)
            }
            Shadows::Improved { k } => {
                soft_shadows_lanes_x8(sdf, &lane, k, steps, Penumbra::Improved, &rules)
            }
        };
        let (mut answered, mut vis) = (0u32, [1.0_f32; LANES]);
        for (i, r) in rays.iter().enumerate() {
            if let Some(r) = r {
                r.record(c);
                answered |= 1 << i;
                vis[i] = r.visibility;
            }
        }
        Some((answered, vis))
    }

    /// [`Self::shadow_lanes_x8`]'s visibilities in lanes (1 in the lanes not answered), the
    /// rays counted: hard shadows answered in lanes ([`hard_visibility_lanes_x8`], the same
    /// bits and counts), soft ones through `shadow_lanes_x8`.
    #[allow(clippy::too_many_arguments)]
    fn shadow_visibility_x8(
        &self,
        light: usize,
        p: Vec3x8,
        n: Vec3x8,
        asked: u32,
        dir: Vec3x8,
        distance: F8,
        c: &mut Counters,
    ) -> Option<F8> {
        if self.plan.shadows[light] != Shadows::Hard {
            let answers = self.shadow_lanes_x8(light, p, n, asked, dir, distance, c);
            return answers.map(|(_, vis)| F8::from(vis));
        }
        if asked == 0 {
            return None;
        }
        let lane = self.shadow_query_lanes(p, n, asked, dir, distance);
        let (sdf, m) = (&self.scene.sdf, &self.scene.march);
        let answers = hard_visibility_lanes_x8(sdf, self.layout().as_ref(), &lane, m);
        answers.record(c);
        Some(answers.visibility)
    }

    /// The shadow queries of the `asked` lanes' surface points `p` (normals `n`) toward
    /// `dir`, `distance` away, in lanes (`shadow_query` lane-wise).
    #[inline]
    fn shadow_query_lanes(
        &self,
        p: Vec3x8,
        n: Vec3x8,
        asked: u32,
        dir: Vec3x8,
        distance: F8,
    ) -> ShadowLanes {
        let m = &self.scene.march;
        // `distance.min(max_distance)` per lane (`f32::min`: a NaN distance gives the reach).
        let far = F8::from(distance.to_array().map(|d| d.min(m.max_distance)));
        ShadowLanes::from_surfaces(asked, p, n, m.epsilon, dir, far)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same bits, or both NaN (a NaN's payload is not part of the definition).
    fn same(a: f32, b: f32) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn the_sky_in_lanes_is_the_sky_of_each_direction() {
        let sky = Sky {
            horizon: Vec3::new(0.75, 0.82, 0.9),
            zenith: Vec3::new(0.2, 0.35, 0.8),
        };
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let ys = [
            0.0,
            -0.0,
            1e-39,
            -1e-39,
            0.3,
            1.0,
            1.0 + f32::EPSILON,
            3e38,
            inf,
            -inf,
            nan,
            -0.7,
            0.999_999_9,
            0.25,
            2.0,
            -2.0,
        ];
        for chunk in ys.chunks(LANES) {
            let dirs: [Vec3; LANES] = std::array::from_fn(|i| Vec3::new(0.1, chunk[i], nan));
            let lanes = sky_colour_x8(&sky, &Vec3x8::from_lanes(&dirs)).to_lanes();
            for (d, got) in dirs.iter().zip(lanes) {
                let want = sky.colour(*d);
                assert!(
                    (0..3).all(|c| same(got[c], want[c])),
                    "{d}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_lane_mask_sets_every_bit_of_the_lanes_asked_for() {
        for mask in [0u32, 1, 0x80, 0xa5, 0xff] {
            let m = lane_mask(mask).to_array();
            for (i, v) in m.iter().enumerate() {
                let want = if mask & (1 << i) != 0 { u32::MAX } else { 0 };
                assert_eq!(v.to_bits(), want, "{mask:#x} lane {i}");
            }
            let sum = Vec3x8::splat(Vec3::ONE);
            let term = Vec3x8::splat(Vec3::new(2.0, f32::NAN, -0.0));
            let out = add_where(lane_mask(mask), sum, term, F8::splat(0.5)).to_lanes();
            for (i, v) in out.iter().enumerate() {
                let want = if mask & (1 << i) != 0 {
                    Vec3::ONE + Vec3::new(2.0, f32::NAN, -0.0) * 0.5
                } else {
                    Vec3::ONE
                };
                assert!((0..3).all(|c| same(v[c], want[c])), "{mask:#x} lane {i}");
            }
        }
    }
}
