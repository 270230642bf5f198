//! Two spans' reflections at once: [`SceneShader::radiance2_x8`].
//!
//! A packet march is one dependent chain (each step's point needs the last step's distance),
//! so a core runs it well below its width. Two spans' reflection rays of the same bounce are
//! independent: marched in turn, a step of each per round ([`march2_x8_between`]), the two
//! chains overlap. Everything else is [`SceneShader::radiance_x8`]'s own code, span by span,
//! and each lane's march is the one it would have alone, so both spans' pixels and counters
//! equal two calls of `radiance_x8` bit for bit (tested below).

use glam::Vec3;
use wide::CmpLt;

use super::{Paths, Surfaces};
use crate::counters::Counters;
use crate::march::{MarchResult, Outcome};
use crate::packet::{
    hard_visibility2_lanes_x8, march2_x8_between, MarchX8, Segments, ShadowLanes, Vec3x8, F8, LANES,
};
use crate::ray::Ray;
use crate::render::SceneShader;
use crate::scene::Shadows;
use crate::sdf::Sdf;
use crate::shading::packet_of;

/// A span's camera rays and what their marches found: what [`SceneShader::radiance_x8`]
/// takes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SpanHits<'a> {
    /// The camera rays.
    pub rays: &'a [Ray; LANES],
    /// The span's lanes.
    pub active: u32,
    /// Their primary marches.
    pub first: &'a [MarchResult; LANES],
    /// The normals at the primary hits, where known.
    pub normals: Option<[Vec3; LANES]>,
    /// The materials there, where known.
    pub materials: Option<[u16; LANES]>,
}

impl<S: Sdf> SceneShader<'_, S> {
    /// [`Self::radiance_x8`] of two spans, their reflection rays of each bounce marched two
    /// packets at once: each span's colours and counts as its own call gives them. Call only
    /// where [`Self::reflections_have_packet_form`].
    pub(crate) fn radiance2_x8(
        &self,
        spans: [SpanHits<'_>; 2],
        c: &mut Counters,
    ) -> [[Vec3; LANES]; 2] {
        let mut paths = spans.map(|s| Paths::new(s.rays, s.active, s.first));
        for depth in 0..=self.plan.bounces {
            if paths.iter().all(|p| p.live == 0) {
                break;
            }
            if depth > 0 {
                let [a, b] = &mut paths;
                match (a.live, b.live) {
                    (0, _) => b.r = self.trace_x8(&b.ray, b.live),
                    (_, 0) => a.r = self.trace_x8(&a.ray, a.live),
                    _ => [a.r, b.r] = self.trace2_x8([(&a.ray, a.live), (&b.ray, b.live)]),
                }
            }
            let [a, b] = &mut paths;
            let mut hits: [Surfaces; 2] = Default::default();
            let [ha, hb] = &mut hits;
            let mut found = |p: &mut Paths, s: &SpanHits<'_>, h: &mut Surfaces| {
                p.live != 0 && self.surfaces(depth, p, s.normals, s.materials, h, c)
            };
            let (fa, fb) = (found(a, &spans[0], ha), found(b, &spans[1], hb));
            if self.plan.shadow_lights() > 0 {
                let pair = [
                    (fa.then_some(&mut *ha), a.live),
                    (fb.then_some(&mut *hb), b.live),
                ];
                self.packet_shadows2(pair, c);
            }
            for (p, h, f) in [(a, &*ha, fa), (b, &*hb, fb)] {
                if f {
                    self.shade_surfaces(depth, p, h, c);
                }
            }
        }
        paths.map(|p| p.colour)
    }

    /// [`Self::packet_shadows`] of two spans' surfaces (with their live lanes), the answers
    /// into each one's `answers`: where every light that casts a shadow casts a hard one
    /// through the scene's layout, both spans' shadow rays of a light are marched at once
    /// ([`hard_visibility2_lanes_x8`]); otherwise span by span.
    fn packet_shadows2(&self, spans: [(Option<&mut Surfaces>, u32); 2], c: &mut Counters) {
        let lights = 0..self.plan.lights;
        let hard = lights
            .clone()
            .all(|l| matches!(self.plan.shadows[l], Shadows::Hard | Shadows::None));
        let [(Some(a), la), (Some(b), lb)] = spans else {
            for (h, live) in spans {
                if let Some(h) = h {
                    self.packet_shadows(&h.points, &h.normals, &h.terms, live, &mut h.answers, c);
                }
            }
            return;
        };
        let layout = self.layout();
        let (Some(layout), true) = (layout, hard) else {
            for (h, live) in [(a, la), (b, lb)] {
                self.packet_shadows(&h.points, &h.normals, &h.terms, live, &mut h.answers, c);
            }
            return;
        };
        let scene = self.scene;
        let m = &scene.march;
        for light in lights.filter(|&l| self.plan.shadows[l].casts()) {
            let lanes = [(&*a, la), (&*b, lb)].map(|(h, live)| {
                let p = Vec3x8::from_lanes(&h.points);
                let n = Vec3x8::from_lanes(&h.normals);
                let asked = (0..LANES)
                    .filter(|&i| live & (1 << i) != 0 && h.terms[i].lit & (1 << light) != 0)
                    .fold(0u32, |a, i| a | 1 << i);
                let dir = Vec3x8::from_lanes(&std::array::from_fn(|i| h.terms[i].dir[light]));
                let far = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                    h.terms[i].distance[light].min(m.max_distance)
                }));
                ShadowLanes::from_surfaces(asked, p, n, m.epsilon, dir, far)
            });
            let answers = hard_visibility2_lanes_x8(&scene.sdf, &layout, [&lanes[0], &lanes[1]], m);
            for (h, got) in [(&mut *a, &answers[0]), (&mut *b, &answers[1])] {
                got.record(c);
                let vis = got.visibility.to_array();
                for (i, answer) in h.answers.iter_mut().enumerate() {
                    if got.answered & (1 << i) != 0 {
                        answer[light] = vis[i];
                    }
                }
            }
        }
    }

    /// [`Self::trace_x8`] of two packets (rays, live lanes), marched at once where the march
    /// is one [`crate::packet::march_x8_between`] call per packet: without a layout, or
    /// through one with no floor and no parts (`march_layout_lanes_x8` then marches each
    /// ray over its part inside the layout's box, and a ray that leaves it is a miss at the
    /// maximum distance). Otherwise one after the other.
    pub(crate) fn trace2_x8(
        &self,
        packets: [(&[Ray; LANES], u32); 2],
    ) -> [[MarchResult; LANES]; 2] {
        let scene = self.scene;
        let m = &scene.march;
        let reach = F8::splat(m.max_distance);
        let layout = self.layout();
        if layout.is_some_and(|l| l.floor.is_some() || !scene.sdf.layout_parts().is_empty()) {
            return packets.map(|(rays, live)| self.trace_x8(rays, live));
        }
        let segments = packets.map(|(rays, live)| {
            let (origin, dir) = packet_of(rays);
            let live = live & ((1 << LANES) - 1);
            match layout {
                None => Segments {
                    origin,
                    dir,
                    start: F8::ZERO,
                    end: reach,
                    active: live,
                },
                Some(l) => {
                    let (t0, t1, through) = l.bounds.ray_interval_x8(origin, dir);
                    let enters = through & t0.cmp_lt(reach).move_mask() as u32;
                    Segments {
                        origin,
                        dir,
                        start: t0,
                        end: t1.fast_min(reach),
                        active: live & enters,
                    }
                }
            }
        });
        let marched = march2_x8_between(&scene.sdf, &segments[0], &segments[1], m);
        let mut out =
            [[MarchResult::stopped(Outcome::Miss, m.max_distance, 0, f32::MAX); LANES]; 2];
        for (k, (o, (MarchX8 { results, .. }, s))) in out
            .iter_mut()
            .zip(marched.iter().zip(&segments))
            .enumerate()
        {
            let live = packets[k].1;
            if layout.is_none() {
                *o = *results;
                continue;
            }
            for i in 0..LANES {
                if live & (1 << i) == 0 {
                    continue;
                }
                let r = results[i];
                o[i] = if s.active & (1 << i) == 0 {
                    // It does not enter the box: nothing is met.
                    layout_miss(0, m.max_distance)
                } else if r.outcome == Outcome::Miss {
                    layout_miss(r.steps, m.max_distance)
                } else {
                    r
                };
            }
        }
        out
    }
}

/// What the layout march reports for a ray that leaves a floorless layout's box (or never
/// enters it) after `steps` steps: the floor's analytic answer with the floor at infinity.
fn layout_miss(steps: u32, max_distance: f32) -> MarchResult {
    let hit = f32::INFINITY <= max_distance;
    MarchResult {
        outcome: if hit { Outcome::Hit } else { Outcome::Miss },
        t: if hit { f32::INFINITY } else { max_distance },
        steps,
        evals: steps,
        distance: if hit { 0.0 } else { f32::MAX },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::sample_points;
    use crate::accel::Aabb;
    use crate::normals::DEFAULT_NORMAL_STEP;
    use crate::packet::{normal_x8, Vec3x8};
    use crate::scenes::MirrorRoom;
    use crate::shading::span_rays;

    /// Results compared bit for bit (`PartialEq` compares `t` as a float).
    fn bits(r: &[MarchResult; LANES]) -> [(Outcome, u32, u32, u32, u32); LANES] {
        r.map(|r| {
            (
                r.outcome,
                r.t.to_bits(),
                r.steps,
                r.evals,
                r.distance.to_bits(),
            )
        })
    }

    #[test]
    fn two_packets_trace_as_each_alone() {
        let mut traced = [0u32; 2];
        for (time, max_distance) in [(0.0, 40.0), (2.7, 6.0), (1.0, f32::INFINITY)] {
            let mut scene = MirrorRoom::scene(time, 2);
            scene.march.max_distance = max_distance;
            let room = Aabb::new(-MirrorRoom::HALF, MirrorRoom::HALF);
            let mut point = sample_points(room.grown(1.0), 0x9e37_79b9);
            for march_less in [true, false] {
                let shader = SceneShader::new(&scene).with_march_less(march_less);
                for k in 0..300u32 {
                    let rays: [[Ray; LANES]; 2] = std::array::from_fn(|_| {
                        std::array::from_fn(|_| {
                            let o = point();
                            let dir = (point() - o).normalize_or(Vec3::Y);
                            Ray { origin: o, dir }
                        })
                    });
                    let live = [k.wrapping_mul(0x9e37) & 0xff | 1, (k * 7) & 0xff];
                    let got = shader.trace2_x8([(&rays[0], live[0]), (&rays[1], live[1])]);
                    for j in 0..2 {
                        let want = shader.trace_x8(&rays[j], live[j]);
                        for i in (0..LANES).filter(|i| live[j] & (1 << i) != 0) {
                            assert_eq!(bits(&got[j])[i], bits(&want)[i], "lane {i} of {j}");
                            traced[usize::from(got[j][i].outcome == Outcome::Miss)] += 1;
                        }
                    }
                }
            }
        }
        // Both hits and misses (rays from outside the walls, a short reach) were traced.
        assert!(traced[0] > 1000 && traced[1] > 1000, "{traced:?}");
    }

    #[test]
    fn two_spans_shade_as_each_alone() {
        let (w, h) = (96, 54);
        for (time, bounces) in [(0.0, 2), (2.7, 2), (1.3, 1)] {
            let scene = MirrorRoom::scene(time, bounces);
            let shader = SceneShader::new(&scene);
            assert!(shader.reflections_have_packet_form());
            // A span's inputs as the span path finds them (some spans cut short).
            let span = |x0: u32, y: u32, n: usize| {
                let (rays, active) = span_rays(&scene.camera, x0, y, w, h, n);
                let first = shader.trace_x8(&rays, active);
                let at = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].at(first[i].t)));
                let back = Vec3x8::from_lanes(&rays.map(|r| -r.dir));
                let normals = normal_x8(&scene.sdf, at, scene.normals, DEFAULT_NORMAL_STEP, back);
                let given = (x0 / 8) % 2 == 0;
                let normals = given.then(|| normals.to_lanes());
                let materials = given.then(|| scene.sdf.material_x8(at));
                (rays, active, first, normals, materials)
            };
            for y in (0..h).step_by(5) {
                for x0 in (0..w).step_by(16) {
                    let a = span(x0, y, 8);
                    let b = span(x0 + 8, (y * 7 + 3) % h, 1 + (x0 as usize / 16) % 8);
                    let ha = SpanHits {
                        rays: &a.0,
                        active: a.1,
                        first: &a.2,
                        normals: a.3,
                        materials: a.4,
                    };
                    let hb = SpanHits {
                        rays: &b.0,
                        active: b.1,
                        first: &b.2,
                        normals: b.3,
                        materials: b.4,
                    };
                    let mut pair = Counters::default();
                    let got = shader.radiance2_x8([ha, hb], &mut pair);
                    let (mut ca, mut cb) = (Counters::default(), Counters::default());
                    let wa = shader.radiance_x8(&a.0, a.1, &a.2, a.3, a.4, &mut ca);
                    let wb = shader.radiance_x8(&b.0, b.1, &b.2, b.3, b.4, &mut cb);
                    for (g, w) in got.iter().zip([wa, wb]) {
                        let bits = |v: [Vec3; LANES]| v.map(|c| c.to_array().map(f32::to_bits));
                        assert_eq!(bits(*g), bits(w), "span at {x0}, {y}");
                    }
                    assert_eq!(pair, ca.merge(cb), "span at {x0}, {y}");
                    assert!(ca.reflection_rays > 0);
                }
            }
        }
    }
}
