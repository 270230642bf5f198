//! Empty space is skipped: a hollow room needs no march through its middle.
//!
//! A [`crate::accel::Layout`] says where the surfaces *are* (inside a box). A room is the
//! other way round: its surfaces are the walls all around, and its middle is empty except for
//! a few objects. [`EmptySpace`] says that: inside the box `room` there is no surface except
//! inside `ball`. A ray crossing the room then needs no evaluation between where it enters
//! the room (or starts, inside it) and where it meets the ball (the analytic ray-sphere test)
//! or leaves the room (the slab test). It is marched only over the pieces of its segment that
//! may hold a surface: up to where it enters the room, through the ball, and from where it
//! leaves the room on ([`march_x8_skipping`]). A scene may also name a solid core inside the
//! ball: a shadow ray through it is blocked, and is not marched at all.
//!
//! A scene offers this with [`crate::Sdf::empty_space`]; the layout march of shadow rays
//! ([`crate::accel::march_layout_until_x8`], [`crate::accel::hard_shadow_layout`]) then skips
//! the empty pieces. Only shadow rays: their answer (blocked or not) is the same whether the
//! empty space is marched or not, while a camera or reflection ray's hit would move within the
//! march's epsilon, and in a room of mirrors that moves its normal, its reflection and so
//! visible pixels. The scene's own tests check the claim by sampling
//! ([`empty_space_violation`]), and the rendered image is tested against the plain loop.

use glam::Vec3;
use wide::{CmpGe, CmpGt, CmpLe, CmpLt};

use super::Aabb;
use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::packet::{march2_x8_between, march_x8_between, MarchX8, Segments, Vec3x8, F8, LANES};
use crate::sdf::Sdf;

/// A ball: the points within `radius` of `centre`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    /// Centre.
    pub centre: Vec3,
    /// Radius.
    pub radius: f32,
}

impl Ball {
    /// The part `t0 ..= t1` (with `t0 >= 0`) of eight rays `o + t·d` inside the ball, and the
    /// mask of the lanes that meet it: the roots of `|o + t·d - c|² = r²`.
    #[inline]
    #[must_use]
    pub fn ray_interval_x8(&self, o: Vec3x8, d: Vec3x8) -> (F8, F8, u32) {
        let q = o - self.centre;
        let a = d.dot(d);
        let b = q.dot(d);
        let c = q.dot(q) - F8::splat(self.radius * self.radius);
        let disc = b * b - a * c;
        let s = disc.fast_max(F8::ZERO).sqrt();
        let t0 = ((-b - s) / a).fast_max(F8::ZERO);
        let t1 = (-b + s) / a;
        let meets = disc.cmp_ge(F8::ZERO) & t1.cmp_ge(F8::ZERO) & a.cmp_ge(F8::splat(1e-30));
        (t0, t1, meets.move_mask() as u32)
    }

    /// Whether `p` is inside (or on) the ball.
    #[must_use]
    pub fn contains(&self, p: Vec3) -> bool {
        (p - self.centre).length() <= self.radius
    }
}

/// Space a scene knows to be empty: inside the box `room` every surface lies inside `ball`
/// (a radius of 0 for a room with nothing in it), and, where the scene knows one, a `core`
/// inside the ball that is solid throughout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmptySpace {
    /// The box; its inside, less the ball, holds no surface.
    pub room: Aabb,
    /// The one region inside the box that may hold surfaces.
    pub ball: Ball,
    /// A ball inside a solid: a segment that passes through it is blocked, whatever a march
    /// would meet first (a shadow ray's answer; [`march_x8_skipping`] marches no such ray).
    pub core: Option<Ball>,
}

impl EmptySpace {
    /// The pieces of the segments `start ..= end` of eight rays that may hold a surface, in
    /// the order the rays meet them: before the room, through the ball, after the room. A
    /// piece `(lo, hi)` is empty in the lanes where `!(lo < hi)`.
    #[inline]
    #[must_use]
    pub fn pieces_x8(&self, o: Vec3x8, d: Vec3x8, start: F8, end: F8) -> [(F8, F8); 3] {
        let inf = F8::splat(f32::INFINITY);
        let (ra, rb, _) = self.room.ray_interval_x8(o, d);
        let in_room = ra.cmp_le(rb);
        let (ra, rb) = (in_room.blend(ra, inf), in_room.blend(rb, inf));
        let (ba, bb, _) = self.ball.ray_interval_x8(o, d);
        let in_ball = ba.cmp_lt(bb);
        let (ba, bb) = (in_ball.blend(ba, inf), in_ball.blend(bb, -inf));
        [
            (start, ra.fast_min(end)),
            (
                ba.fast_max(ra).fast_max(start),
                bb.fast_min(rb).fast_min(end),
            ),
            (rb.fast_max(start), end),
        ]
    }

    /// Look for a ray that a plain march stops on inside this space: `n` packets of eight rays from
    /// points of its room outside its ball, in directions toward random points around the room,
    /// each marched ([`march_x8_between`] with `settings`) over the part that
    /// [`march_x8_skipping`] would skip: from its origin until it leaves the room or meets the
    /// ball. Returns the first ray whose march hits (or starts inside) there, as `(origin, dir,
    /// t)`; `None` when every one passes (a miss, or out of steps: a shadow ray's answer is the
    /// same). This is what skipping relies on, and unlike [`empty_space_violation`] it holds for
    /// a field that is only a bound near the room's boundary (a cut, `max(a, b)`). For tests.
    #[must_use]
    pub fn march_violation<S: Sdf + ?Sized>(
        &self,
        sdf: &S,
        n: u32,
        settings: &MarchSettings,
    ) -> Option<(Vec3, Vec3, f32)> {
        let (room, ball) = (self.room, self.ball);
        let mut origin = super::sample_points(room, 0x68e3_1da4);
        let mut target = super::sample_points(room.grown(1.0), 0x1b87_3593);
        for _ in 0..n {
            let o: [Vec3; LANES] = std::array::from_fn(|_| loop {
                let p = origin();
                if !ball.contains(p) {
                    break p;
                }
            });
            let d: [Vec3; LANES] =
                std::array::from_fn(|i| (target() - o[i]).try_normalize().unwrap_or(Vec3::X));
            let (ox, dx) = (Vec3x8::from_lanes(&o), Vec3x8::from_lanes(&d));
            let (_, leaves, _) = room.ray_interval_x8(ox, dx);
            let (enters_ball, _, meets) = ball.ray_interval_x8(ox, dx);
            let (leaves, enters_ball) = (leaves.to_array(), enters_ball.to_array());
            let end = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                if meets & (1 << i) != 0 {
                    enters_ball[i].min(leaves[i])
                } else {
                    leaves[i]
                }
            }));
            let marched = march_x8_between(sdf, ox, dx, F8::ZERO, end, 0xff, settings);
            for (i, r) in marched.results.iter().enumerate() {
                if matches!(r.outcome, Outcome::Hit | Outcome::Inside) {
                    return Some((o[i], d[i], r.t));
                }
            }
        }
        None
    }

    /// Look for a point of `core` outside the solid: `n` points drawn from the core's
    /// bounding box; the first inside the core where the scene's distance is not below
    /// `-margin`, as `(point, distance)`. `None` when every one is inside (or without a
    /// core). For tests.
    #[must_use]
    pub fn core_violation<S: Sdf + ?Sized>(
        &self,
        sdf: &S,
        n: u32,
        margin: f32,
    ) -> Option<(Vec3, f32)> {
        let core = self.core?;
        let r = Vec3::splat(core.radius);
        let mut point =
            super::sample_points(Aabb::new(core.centre - r, core.centre + r), 0x27d4_eb2f);
        (0..n)
            .map(|_| point())
            .filter(|&p| core.contains(p))
            .find_map(|p| {
                let d = sdf.distance(p);
                (!(d < -margin)).then_some((p, d))
            })
    }
}

/// [`march_x8_between`] over `start ..= end` of each lane's ray, skipping the pieces that
/// `space` says are empty ([`EmptySpace::pieces_x8`]): each piece that may hold a surface is
/// marched in turn until one stops the ray; a ray that passes all of them is a
/// [`Outcome::Miss`]. A ray whose segment passes through `space.core` is blocked: a
/// [`Outcome::Hit`] where it enters the core, with no step (only whether it is blocked is
/// meant: a march would stop at the first surface on the way, which is not marched for).
/// Steps and evaluations are the sums over the pieces, and the pieces
/// share one budget of `settings.max_steps` steps per ray: a ray that has used it up is a
/// [`Outcome::StepLimit`] where it stands, as in the plain loop. Each lane's result depends on
/// its own ray only.
#[allow(clippy::too_many_arguments)]
#[must_use]
pub fn march_x8_skipping<S: Sdf + ?Sized>(
    sdf: &S,
    space: &EmptySpace,
    o: Vec3x8,
    d: Vec3x8,
    start: F8,
    end: F8,
    active: u32,
    settings: &MarchSettings,
) -> MarchX8 {
    let segments = Segments {
        origin: o,
        dir: d,
        start,
        end,
        active,
    };
    let mut m = Skipping::new(space, &segments, settings);
    for k in 0..PIECES {
        if let Some((segments, budget)) = m.piece(k) {
            m.march(sdf, &segments, budget, settings);
        }
    }
    m.finish()
}

/// How many pieces [`EmptySpace::pieces_x8`] cuts a segment into.
const PIECES: usize = 3;

/// The state of [`march_x8_skipping`] between its pieces, so that two packets' pieces can be
/// marched at once ([`march2_x8_skipping`]).
struct Skipping {
    /// The rays.
    o: Vec3x8,
    d: Vec3x8,
    /// Each lane's end of its segment.
    ends: [f32; LANES],
    /// The pieces that may hold a surface.
    pieces: [(F8, F8); PIECES],
    /// Each lane's result so far.
    results: [MarchResult; LANES],
    /// The lanes not stopped yet.
    going: u32,
    /// Steps each lane has left of its one budget.
    left: [u32; LANES],
    packet_evals: u32,
}

impl Skipping {
    /// Before the first piece: the rays through `space.core` answered.
    #[inline]
    fn new(space: &EmptySpace, segments: &Segments, settings: &MarchSettings) -> Skipping {
        let Segments {
            origin: o,
            dir: d,
            start,
            end,
            active,
        } = *segments;
        let ends = end.to_array();
        let mut results: [MarchResult; LANES] =
            std::array::from_fn(|i| MarchResult::stopped(Outcome::Miss, ends[i], 0, f32::MAX));
        let mut going = active & ((1 << LANES) - 1);
        if let Some(core) = &space.core {
            let (ca, cb, meets) = core.ray_interval_x8(o, d);
            let through = ca.cmp_lt(cb) & ca.cmp_lt(end) & cb.cmp_gt(start);
            let blocked = going & meets & through.move_mask() as u32;
            if blocked != 0 {
                let at = ca.fast_max(start).to_array();
                for (i, r) in results.iter_mut().enumerate() {
                    if blocked & (1 << i) != 0 {
                        *r = MarchResult::stopped(Outcome::Hit, at[i], 0, 0.0);
                    }
                }
                going &= !blocked;
            }
        }
        Skipping {
            o,
            d,
            ends,
            pieces: space.pieces_x8(o, d, start, end),
            results,
            going,
            left: [settings.max_steps; LANES],
            packet_evals: 0,
        }
    }

    /// Piece `k`'s march: its segments and the budget to march them with (the most any of
    /// its lanes has left); `None` when no lane crosses it. A lane out of steps with the
    /// piece still to cross stops where it is.
    #[inline]
    fn piece(&mut self, k: usize) -> Option<(Segments, u32)> {
        let (lo, hi) = self.pieces[k];
        let mut marched = self.going & lo.cmp_lt(hi).move_mask() as u32;
        let los = lo.to_array();
        for (i, r) in self.results.iter_mut().enumerate() {
            if marched & (1 << i) != 0 && self.left[i] == 0 {
                // Out of steps with a piece still to cross: it stops where it is.
                *r = MarchResult::stopped(Outcome::StepLimit, los[i], r.steps, r.distance);
                marched &= !(1 << i);
                self.going &= !(1 << i);
            }
        }
        if marched == 0 {
            return None;
        }
        let budget = (0..LANES)
            .filter(|i| marched & (1 << i) != 0)
            .map(|i| self.left[i])
            .max()
            .unwrap_or(0);
        let segments = Segments {
            origin: self.o,
            dir: self.d,
            start: lo,
            end: hi,
            active: marched,
        };
        Some((segments, budget))
    }

    /// March `segments` (one of [`Self::piece`]'s) alone with `budget` steps, and take it.
    #[inline]
    fn march<S: Sdf + ?Sized>(
        &mut self,
        sdf: &S,
        s: &Segments,
        budget: u32,
        settings: &MarchSettings,
    ) {
        let alone = MarchSettings {
            max_steps: budget,
            ..*settings
        };
        let piece = march_x8_between(sdf, s.origin, s.dir, s.start, s.end, s.active, &alone);
        self.take(sdf, s, &piece, settings);
    }

    /// Take the march `piece` of `segments` (one of [`Self::piece`]'s, with its budget or
    /// more): a lane that went past its own budget is marched again alone.
    #[inline]
    #[allow(clippy::needless_range_loop)]
    fn take<S: Sdf + ?Sized>(
        &mut self,
        sdf: &S,
        segments: &Segments,
        piece: &MarchX8,
        settings: &MarchSettings,
    ) {
        let (o, d, lo, hi, marched) = (
            self.o,
            self.d,
            segments.start,
            segments.end,
            segments.active,
        );
        self.packet_evals += piece.packet_evals;
        let mut found = piece.results;
        for i in 0..LANES {
            if marched & (1 << i) != 0 && found[i].steps > self.left[i] {
                // This lane went past its own budget in the shared march: march it again,
                // alone, with what it has left (rare: a lane's answer depends on its ray only).
                let alone = MarchSettings {
                    max_steps: self.left[i],
                    ..*settings
                };
                let again = march_x8_between(sdf, o, d, lo, hi, 1 << i, &alone);
                self.packet_evals += again.packet_evals;
                found[i] = again.results[i];
            }
        }
        for (i, (r, p)) in self.results.iter_mut().zip(&found).enumerate() {
            if marched & (1 << i) == 0 {
                continue;
            }
            let (steps, evals) = (r.steps + p.steps, r.evals + p.evals);
            self.left[i] -= p.steps;
            *r = *p;
            r.steps = steps;
            r.evals = evals;
            if p.outcome != Outcome::Miss {
                self.going &= !(1 << i);
            }
        }
    }

    /// The results: a ray that passed every piece is a miss at the end of its segment.
    #[inline]
    fn finish(mut self) -> MarchX8 {
        for (i, r) in self.results.iter_mut().enumerate() {
            if self.going & (1 << i) != 0 && r.outcome == Outcome::Miss {
                r.t = self.ends[i];
            }
        }
        MarchX8 {
            results: self.results,
            packet_evals: self.packet_evals,
        }
    }
}

/// [`march_x8_skipping`] of two packets (`segments` with their own `start ..= end` and lanes)
/// at once, each lane's result bit for bit that of its packet's own call: piece by piece,
/// where both packets have lanes crossing the piece, the two marches take their steps in turn
/// ([`march2_x8_between`], with the larger of the two budgets: a lane that goes past its own
/// is marched again alone, as [`march_x8_skipping`] does with the lanes of one packet).
/// `packet_evals` may differ from the single calls' (the shared budget).
#[must_use]
pub fn march2_x8_skipping<S: Sdf + ?Sized>(
    sdf: &S,
    space: &EmptySpace,
    segments: [&Segments; 2],
    settings: &MarchSettings,
) -> [MarchX8; 2] {
    let new = |s: &Segments| Skipping::new(space, s, settings);
    let (mut a, mut b) = (new(segments[0]), new(segments[1]));
    for k in 0..PIECES {
        let (a, b) = (&mut a, &mut b);
        match (a.piece(k), b.piece(k)) {
            (Some((sa, ba)), Some((sb, bb))) => {
                let both = MarchSettings {
                    max_steps: ba.max(bb),
                    ..*settings
                };
                let [pa, pb] = march2_x8_between(sdf, &sa, &sb, &both);
                a.take(sdf, &sa, &pa, settings);
                b.take(sdf, &sb, &pb, settings);
            }
            (pa, pb) => {
                for (m, p) in [(a, pa), (b, pb)] {
                    if let Some((s, budget)) = p {
                        m.march(sdf, &s, budget, settings);
                    }
                }
            }
        }
    }
    [a.finish(), b.finish()]
}

/// Look for a point that breaks `space` as a claim about `sdf`: sample `n` points of its room
/// outside its ball and return the first where the scene's distance times `lipschitz` (the
/// factor a scene divides its field by, 1 for an exact field) is smaller than the distance to
/// the nearest place a surface may be (the room's boundary or the ball), i.e. where a surface
/// could lie in the empty space. `None` when every sample is consistent. For tests.
#[must_use]
pub fn empty_space_violation<S: Sdf + ?Sized>(
    sdf: &S,
    space: &EmptySpace,
    n: u32,
    lipschitz: f32,
) -> Option<(Vec3, f32, f32)> {
    let (room, ball) = (space.room, space.ball);
    let point = super::sample_points(room, 0x85eb_ca6b);
    super::first_violation(sdf, n, lipschitz, point, |p| {
        if ball.contains(p) {
            return None;
        }
        let to_wall = (p - room.min).min(room.max - p).min_element();
        let to_ball = (p - ball.centre).length() - ball.radius;
        Some(to_wall.min(to_ball))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ball_interval_matches_sampling() {
        let ball = Ball {
            centre: Vec3::new(0.5, -0.2, 1.0),
            radius: 1.3,
        };
        let mut point =
            super::super::sample_points(Aabb::new(Vec3::splat(-3.0), Vec3::splat(3.0)), 3);
        for _ in 0..500 {
            let o: [Vec3; LANES] = std::array::from_fn(|_| point());
            let d: [Vec3; LANES] =
                std::array::from_fn(|_| (point() + Vec3::splat(1e-3)).normalize());
            let (t0, t1, meets) =
                ball.ray_interval_x8(Vec3x8::from_lanes(&o), Vec3x8::from_lanes(&d));
            let (t0, t1) = (t0.to_array(), t1.to_array());
            for i in 0..LANES {
                for k in 0..200 {
                    let t = k as f32 * 0.05;
                    let p = o[i] + d[i] * t;
                    if (p - ball.centre).length() < ball.radius - 1e-4 {
                        assert!(meets & (1 << i) != 0, "{i}: {} {}", o[i], d[i]);
                        assert!(
                            t >= t0[i] - 1e-4 && t <= t1[i] + 1e-4,
                            "t={t} {} {}",
                            t0[i],
                            t1[i]
                        );
                    } else if (p - ball.centre).length() > ball.radius + 1e-4
                        && meets & (1 << i) != 0
                    {
                        assert!(!(t > t0[i] + 1e-4 && t < t1[i] - 1e-4), "t={t} outside");
                    }
                }
            }
        }
    }
}
