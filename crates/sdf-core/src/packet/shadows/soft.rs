//! Soft shadows of eight pixels at once: [`soft_shadows_x8`], the
//! [`crate::shadows::SoftShadowMarch`] steps lane-wise.

use glam::Vec3;

use super::{follow_live, starts_x8, ShadowLanes, ShadowQuery};
use crate::march::Outcome;
use crate::packet::primitives::sd_plane_x8;
use crate::packet::vec::{F8, LANES};
use crate::ray::Ray;
use crate::sdf::Sdf;
use crate::shadows::{Penumbra, ShadowRay, SoftShadowMarch, SoftShadowSettings, RES_BLOCKED};
use wide::{CmpEq, CmpGt, CmpLt};

/// [`crate::shadows::soft_shadow_with`] for up to eight queries, in SIMD lanes: the
/// [`SoftShadowMarch`] steps with the same operations in the same order, lane-wise, so each
/// lane's answer equals the scalar one bit for bit (tested).
#[must_use]
pub fn soft_shadows_x8<S: Sdf + ?Sized>(
    sdf: &S,
    queries: &[Option<ShadowQuery>; LANES],
    k: f32,
    max_steps: u32,
    method: Penumbra,
    rules: &SoftShadowSettings,
) -> [Option<ShadowRay>; LANES] {
    let queries = ShadowLanes::of(queries);
    soft_shadows_lanes_x8(sdf, &queries, k, max_steps, method, rules)
}

/// [`soft_shadows_x8`] of queries in lanes: lanes not asked stay `None`.
#[must_use]
pub fn soft_shadows_lanes_x8<S: Sdf + ?Sized>(
    sdf: &S,
    queries: &ShadowLanes,
    k: f32,
    max_steps: u32,
    method: Penumbra,
    rules: &SoftShadowSettings,
) -> [Option<ShadowRay>; LANES] {
    let mut out = [None; LANES];
    // `SoftShadowMarch::start` of every lane at once: each live lane's ray and reach; lanes
    // without a march repeat the first live one. The other rules (k, the step bounds, the
    // first `t`) depend on `k` and `rules` alone.
    let Some((mut live, mut o, mut d, reach)) = starts_x8(queries, f32::MAX, &mut out) else {
        return out;
    };
    let axis = Ray {
        origin: Vec3::ZERO,
        dir: Vec3::Y,
    };
    let any = SoftShadowMarch::along(axis, 1.0, k, method, rules);
    let (kk, min_step, max_step) = (
        F8::splat(any.k),
        F8::splat(any.min_step),
        F8::splat(any.max_step),
    );
    let mut t = F8::splat(any.t);
    let started = live;
    let mut followed = live;
    let mut res = F8::ONE;
    let mut ph = F8::ZERO;
    let mut ps = F8::ZERO;
    let mut has_prev = F8::ZERO;
    let improved = method == Penumbra::Improved;
    let floor = sdf.layout().and_then(|l| l.floor);
    let (zero, two) = (F8::ZERO, F8::splat(2.0));
    let blocked = F8::splat(RES_BLOCKED);
    let mut outcome = [Outcome::StepLimit; LANES];
    let mut steps = [0u32; LANES];
    let mut res_final = [1.0f32; LANES];
    let mut finish = |mask: u32, why: Outcome, res: F8, live: &mut u32, steps_now: u32| {
        let r = res.to_array();
        for i in 0..LANES {
            if mask & (1 << i) != 0 {
                outcome[i] = why;
                res_final[i] = r[i];
                steps[i] = steps_now;
                *live &= !(1 << i);
            }
        }
    };
    let mut step = 0u32;
    while live != 0 {
        if step >= max_steps {
            finish(live, Outcome::StepLimit, res, &mut live, step);
            break;
        }
        let past = (!t.cmp_lt(reach)).move_mask() as u32 & live;
        if past != 0 {
            finish(past, Outcome::Miss, res, &mut live, step);
            if live == 0 {
                break;
            }
        }
        if live != followed {
            follow_live(live, &mut o, &mut d, &mut t);
            followed = live;
        }
        // Where every live lane's point has the floor nearer than all else, the field is
        // the floor's bit for bit (`Sdf::floor_alone_x8`): the plane stands in for the scene.
        let at = o + d * t;
        let h = match floor {
            Some(y) if sdf.floor_alone_x8(at, 0.0).0 & live == live => sd_plane_x8(at, y),
            _ => sdf.distance_x8(at),
        };
        step += 1;
        // (`!cmp_eq`: `cmp_ne` is the ordered comparison with AVX, false for NaN.)
        let nan = (!h.cmp_eq(h)).move_mask() as u32 & live;
        if nan != 0 {
            finish(nan, Outcome::Invalid, res, &mut live, step);
        }
        let neg = h.cmp_lt(zero).move_mask() as u32 & live;
        if neg != 0 {
            finish(neg, Outcome::Hit, zero, &mut live, step);
        }
        let inf = h.cmp_eq(F8::splat(f32::INFINITY)).move_mask() as u32 & live;
        if inf != 0 {
            finish(inf, Outcome::Miss, res, &mut live, step);
        }
        if live == 0 {
            break;
        }
        let classic = || kk * h / t;
        let estimate = if improved {
            // closest_approach(h, ph, s), then k·d / (t - y) where it applies.
            let s = ps;
            let meets = has_prev
                & s.cmp_gt(zero)
                & h.cmp_gt(zero)
                & ph.cmp_gt(zero)
                & s.cmp_lt(h + ph)
                & s.cmp_gt((h - ph).abs());
            let y = (h * h - ph * ph + s * s) / (two * s);
            let d2 = (h - y) * (h + y);
            let fine = meets
                & d2.cmp_gt(zero)
                & d2.cmp_lt(F8::splat(f32::INFINITY))
                & (t - y).cmp_gt(zero);
            let closest = kk * d2.sqrt() / (t - y);
            // The classic estimate only where a live lane needs it (dead lanes' `res` is
            // never read).
            if fine.move_mask() as u32 & live == live {
                closest
            } else {
                fine.blend(closest, classic())
            }
        } else {
            classic()
        };
        res = res.fast_min(estimate);
        let gone = res.cmp_lt(blocked).move_mask() as u32 & live;
        if gone != 0 {
            finish(gone, Outcome::Hit, zero, &mut live, step);
        }
        let st = h.fast_max(min_step).fast_min(max_step);
        ph = h;
        ps = st;
        has_prev = F8::from(f32::from_bits(u32::MAX));
        t += st;
    }
    for i in (0..LANES).filter(|i| started & (1 << i) != 0) {
        {
            let mut m = any;
            m.res = res_final[i];
            m.steps = steps[i];
            m.outcome = outcome[i];
            out[i] = Some(m.finish());
        }
    }
    out
}
