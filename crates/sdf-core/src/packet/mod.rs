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

mod march;
mod normals;
mod primitives;
mod shadows;
mod vec;

pub use march::{march_x8, march_x8_between, MarchX8};
pub use normals::{gradient_x8, normal_x8};
pub use primitives::{
    sd_box_x8, sd_capped_cylinder_x8, sd_plane_x8, sd_round_box_x8, sd_sphere_x8, sd_torus_x8,
};
pub use shadows::{hard_shadows_x8, soft_shadows_x8, ShadowQuery};
pub use vec::{round_x8, Vec3x8, F8, LANES};
