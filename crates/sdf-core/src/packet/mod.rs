//! Packets: eight rays marched at once in SIMD lanes (the fast path of issue "interactive speed").
//!
//! A single sphere-traced ray is one long dependent chain: each step waits for the distance of
//! the last. Eight neighbouring pixels march side by side in the lanes of an [`F8`]
//! (`wide::f32x8`), so one evaluation of the scene serves eight rays.
//!
//! The plain functions stay the definition: [`crate::Sdf::distance_x8`] must equal
//! [`crate::Sdf::distance`] lane by lane, and [`march_x8`] performs, per lane, exactly the
//! arithmetic of [`crate::march::march_along`] in the same order, so a packet march returns
//! the same outcome, `t`, step count and last distance bit for bit (the tests hold them
//! equal). Lanes that have stopped are masked out; their evaluations are not counted.

mod domain;
mod march;
mod normals;
mod primitives;
mod shadows;
mod vec;

pub use domain::{
    dom_bend_x8, dom_twist_x8, op_fold_tetra_x8, op_mirror_x8, op_plane_fold_x8, op_polar_x8,
    op_repeat_limited_x8, op_repeat_x8, repeat_cell_x8, sd_capsule_x8, SampleX8,
};
pub use march::{march2_x8_between, march_x8, march_x8_between, MarchX8, Segments};
pub use normals::{gradient_x8, normal_x8};
pub use primitives::{
    sd_box_x8, sd_capped_cylinder_x8, sd_plane_x8, sd_round_box_x8, sd_sphere_x8, sd_spheres_x8,
    sd_torus_x8,
};
pub use shadows::{
    hard_shadows_lanes_x8, hard_shadows_x8, hard_visibility2_lanes_x8, hard_visibility_lanes_x8,
    soft_shadows_lanes_x8, soft_shadows_x8, HardVisibility, ShadowLanes, ShadowQuery,
};
pub use vec::{floor_small_x8, round_x8, Vec3x8, F8, LANES};

/// Look for a point where a scene's packet form disagrees with its plain one: sample `n`
/// groups of eight points in the box `region` and return the first point where
/// `distance_x8` differs from `distance` (in any bit) or `material_x8` from `sample`'s
/// material, with the two distances. `None` when every lane agrees. For the scenes' tests.
#[must_use]
pub fn lane_mismatch<S: crate::Sdf + ?Sized>(
    sdf: &S,
    region: crate::accel::Aabb,
    n: u32,
) -> Option<(glam::Vec3, f32, f32)> {
    let mut point = crate::accel::sample_points(region, 0x2545_f491);
    for _ in 0..n {
        let p: [glam::Vec3; LANES] = std::array::from_fn(|_| point());
        let v = Vec3x8::from_lanes(&p);
        let d = sdf.distance_x8(v).to_array();
        let m = sdf.material_x8(v);
        for i in 0..LANES {
            let want = sdf.sample(p[i]);
            if d[i].to_bits() != sdf.distance(p[i]).to_bits() || m[i] != want.material {
                return Some((p[i], d[i], sdf.distance(p[i])));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::Aabb;
    use glam::Vec3;

    /// A packet form that is off by one ulp in one lane's worth of cases.
    struct Drifting;
    impl crate::Sdf for Drifting {
        fn distance(&self, p: Vec3) -> f32 {
            p.length() - 1.0
        }
        const SIMD: bool = true;
        fn distance_x8(&self, p: Vec3x8) -> F8 {
            let d = p.length() - F8::splat(1.0);
            F8::from(d.to_array().map(|x| {
                if x > 2.0 {
                    f32::from_bits(x.to_bits() + 1)
                } else {
                    x
                }
            }))
        }
    }

    #[test]
    fn lane_mismatch_finds_a_one_ulp_difference() {
        let region = Aabb::new(Vec3::splat(-4.0), Vec3::splat(4.0));
        let (p, got, want) = lane_mismatch(&Drifting, region, 100).expect("a mismatch");
        assert!(got > 2.0 && got != want, "{p} {got} {want}");
        let tight = Aabb::new(Vec3::splat(-1.0), Vec3::splat(1.0));
        assert_eq!(lane_mismatch(&Drifting, tight, 100), None);
    }
}
