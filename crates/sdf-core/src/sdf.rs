//! The SDF abstraction: a signed distance function, statically dispatched.
//!
//! A scene is anything that implements [`Sdf`]: a plain closure `Fn(Vec3) -> f32` (the blanket
//! impl), a struct, or [`with_materials`] around a closure that also returns a material id
//! (the talk's `HitResult` struct: the id comes back *with* the distance, it is never found by
//! comparing floats). The march, the normals and the shading are generic over `S: Sdf`, so
//! each evaluation is an inlined call, not a virtual one.

use glam::Vec3;

use crate::accel::{Aabb, EmptySpace, Layout};
use crate::packet::{Vec3x8, F8, LANES};

/// Index of a material in a scene's material table; `0` is the default material.
pub type MaterialId = u16;

/// A distance together with the material of the nearest surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Signed distance to the nearest surface (negative inside).
    pub distance: f32,
    /// Material of that surface.
    pub material: MaterialId,
}

impl Sample {
    /// A sample with distance `distance` and material `material`.
    #[inline]
    #[must_use]
    pub const fn new(distance: f32, material: MaterialId) -> Sample {
        Sample { distance, material }
    }

    /// Union of two samples: the nearer one, with its material (`min` on distances).
    #[inline]
    #[must_use]
    pub fn union(self, other: Sample) -> Sample {
        if other.distance < self.distance {
            other
        } else {
            self
        }
    }
}

/// A signed distance function: negative inside, zero on the surface, positive outside.
pub trait Sdf: Sync {
    /// Signed distance from `p` to the surface.
    fn distance(&self, p: Vec3) -> f32;

    /// Distance and material at `p`; scenes without materials report material 0.
    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        Sample::new(self.distance(p), 0)
    }

    /// How the scene can be marched less (an analytic floor and a box around the rest; see
    /// [`crate::accel`]), or `None` (the default): march every ray through the whole scene.
    #[inline]
    fn layout(&self) -> Option<Layout> {
        None
    }

    /// Boxes that hold every surface but the floor between them, or none (the default: the
    /// layout's box itself). A ray is marched from where it enters the first of them to where
    /// it leaves the last, and not at all when it meets none, so rays that pass between the
    /// objects cost no evaluation. They may reach past the layout's box (chapter 6's smooth
    /// parts hold the largest blend whatever the current one): a surface lies in both, and
    /// marching a longer stretch of a ray only costs steps.
    #[inline]
    fn layout_parts(&self) -> &[Aabb] {
        &[]
    }

    /// Space inside the layout's box known to hold no surface (a room's middle, less a ball
    /// around what stands in it; see [`crate::accel::EmptySpace`]), or `None` (the default).
    /// Shadow rays through the layout evaluate nothing there.
    #[inline]
    fn empty_space(&self) -> Option<EmptySpace> {
        None
    }

    /// The lanes where, everywhere within `radius` of `p`, the scene's distance is the layout
    /// floor's `p.y - floor` bit for bit (every other surface is farther than the floor), and
    /// the floor's material: a floor point's normal is then the plane's, and the rest of the
    /// scene need not be evaluated for it. The default knows no such lane (`0`).
    #[inline]
    fn floor_alone_x8(&self, p: Vec3x8, radius: f32) -> (u32, MaterialId) {
        let _ = (p, radius);
        (0, 0)
    }

    /// The materials at eight points (lane `i` equals `sample(p[i]).material`). The default
    /// samples lane by lane; scenes with a packet form override it.
    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [MaterialId; LANES] {
        let lanes = p.to_lanes();
        std::array::from_fn(|i| self.sample(lanes[i]).material)
    }

    /// The height `h` of a floor plane the packet field splits off, or `None` (the default):
    /// with `Some(h)`, [`Sdf::distance_x8`] must be `sd_plane_x8(p, h).fast_min(objects_x8(p))`
    /// bit for bit and [`Sdf::objects_x8`] 1-Lipschitz (exact distances are). The packet march
    /// then evaluates only the plane while every live lane's objects are certainly farther
    /// (`packet::march_x8_between`): the same distances, fewer evaluated.
    const SPLIT_FLOOR: Option<f32> = None;

    /// The packet field without the floor [`Sdf::SPLIT_FLOOR`] splits off (the default: the
    /// whole field, for scenes that split none).
    #[inline]
    fn objects_x8(&self, p: Vec3x8) -> F8 {
        self.distance_x8(p)
    }

    /// Whether [`Sdf::distance_x8`] is a real SIMD evaluation. Renderers march packets of
    /// eight rays only then; otherwise they march ray by ray (a lane-by-lane fallback would
    /// also evaluate the lanes that have already stopped).
    const SIMD: bool = false;

    /// The distance at eight points at once; lane `i` must equal `distance(p[i])` bit for
    /// bit. The default evaluates the lanes one by one; scenes with [`Sdf::SIMD`] override it.
    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        let lanes = p.to_lanes();
        F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
            self.distance(lanes[i])
        }))
    }
}

impl<F> Sdf for F
where
    F: Fn(Vec3) -> f32 + Sync,
{
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self(p)
    }
}

/// An [`Sdf`] built from a closure that returns a [`Sample`] (distance and material).
#[derive(Clone, Copy, Debug)]
pub struct WithMaterials<F>(pub F);

impl<F> Sdf for WithMaterials<F>
where
    F: Fn(Vec3) -> Sample + Sync,
{
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        (self.0)(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        (self.0)(p)
    }
}

/// Wrap a closure returning [`Sample`] so it can be marched as an [`Sdf`].
#[inline]
#[must_use]
pub fn with_materials<F>(f: F) -> WithMaterials<F>
where
    F: Fn(Vec3) -> Sample + Sync,
{
    WithMaterials(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closures_and_material_closures_are_sdfs() {
        let sphere = |p: Vec3| p.length() - 1.0;
        assert_eq!(sphere.distance(Vec3::new(2.0, 0.0, 0.0)), 1.0);
        assert_eq!(sphere.sample(Vec3::ZERO).material, 0);
        let two = with_materials(|p: Vec3| {
            Sample::new(p.y, 1).union(Sample::new((p - Vec3::Y * 3.0).length() - 1.0, 2))
        });
        assert_eq!(two.sample(Vec3::new(0.0, 0.5, 0.0)).material, 1);
        assert_eq!(two.sample(Vec3::new(0.0, 2.5, 0.0)).material, 2);
        assert_eq!(two.distance(Vec3::new(0.0, 2.5, 0.0)), -0.5);
    }
}
