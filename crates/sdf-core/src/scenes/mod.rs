//! The chapters' scenes, and the simple shapes the tools and tests trace by name.
//!
//! A scene is a struct implementing [`Sdf`] whose [`Sdf::sample`] returns the material id with
//! the distance. [`NamedScene`] lists every scene `sdf trace` (and later tools) know by name.

use glam::Vec3;

use crate::camera::{Camera, OrbitCamera};
use crate::operators::op_union;
use crate::primitives::{sd_box, sd_capped_cylinder, sd_cylinder, sd_plane, sd_sphere, sd_torus};
use crate::sdf::{MaterialId, Sample, Sdf};

/// Chapter 2's scene, the slide "Basic Objects": a floor plane, a sphere, a (capped)
/// cylinder and a box, each with its own material id.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BasicObjects;

impl BasicObjects {
    /// Material id of the floor.
    pub const FLOOR: MaterialId = 1;
    /// Material id of the sphere.
    pub const SPHERE: MaterialId = 2;
    /// Material id of the cylinder.
    pub const CYLINDER: MaterialId = 3;
    /// Material id of the box.
    pub const BOX: MaterialId = 4;
    /// Centre and radius of the sphere.
    pub const SPHERE_CENTRE: Vec3 = Vec3::new(-2.3, 1.0, 0.6);
    /// Sphere radius.
    pub const SPHERE_RADIUS: f32 = 1.0;
    /// Centre of the cylinder (radius 0.45, half height 1.4).
    pub const CYLINDER_CENTRE: Vec3 = Vec3::new(0.0, 1.4, 1.3);
    /// Centre of the box (half extents 0.65).
    pub const BOX_CENTRE: Vec3 = Vec3::new(2.2, 0.65, 0.0);
    /// Half extents of the box.
    pub const BOX_HALF: Vec3 = Vec3::splat(0.65);

    /// The view of the talk's screenshot: slightly above, looking at the three objects.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(0.0, 2.4, -5.2), Vec3::new(0.0, 0.9, 0.6), 1.5)
    }

    /// [`Self::orbit`] as a camera.
    #[must_use]
    pub fn camera() -> Camera {
        Self::orbit()
            .camera()
            .expect("the default orbit is a valid camera")
    }

    /// The base colour of each material id (linear RGB), index = id.
    pub const PALETTE: [Vec3; 5] = [
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(0.55, 0.50, 0.45),
        Vec3::new(0.80, 0.18, 0.12),
        Vec3::new(0.15, 0.55, 0.20),
        Vec3::new(0.15, 0.30, 0.75),
    ];
}

impl Sdf for BasicObjects {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        let floor = sd_plane(p, 0.0);
        let sphere = sd_sphere(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS);
        let cylinder = sd_capped_cylinder(p - Self::CYLINDER_CENTRE, 0.45, 1.4);
        let cube = sd_box(p - Self::BOX_CENTRE, Self::BOX_HALF);
        op_union(op_union(floor, sphere), op_union(cylinder, cube))
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        Sample::new(sd_plane(p, 0.0), Self::FLOOR)
            .union(Sample::new(
                sd_sphere(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS),
                Self::SPHERE,
            ))
            .union(Sample::new(
                sd_capped_cylinder(p - Self::CYLINDER_CENTRE, 0.45, 1.4),
                Self::CYLINDER,
            ))
            .union(Sample::new(
                sd_box(p - Self::BOX_CENTRE, Self::BOX_HALF),
                Self::BOX,
            ))
    }
}

/// Every scene known by name to `sdf trace` and the tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NamedScene {
    /// Sphere of radius 1 at the origin.
    Sphere,
    /// The plane y = 0, normal +y.
    Plane,
    /// Box with half extents (1, 1, 1) at the origin.
    Box,
    /// Infinite cylinder of radius 1 around the y axis.
    Cylinder,
    /// Torus in the xz plane, major radius 1, minor radius 0.25.
    Torus,
    /// Chapter 2's [`BasicObjects`].
    BasicObjects,
}

impl NamedScene {
    /// All named scenes, in the order `--help` lists them.
    pub const ALL: [NamedScene; 6] = [
        NamedScene::Sphere,
        NamedScene::Plane,
        NamedScene::Box,
        NamedScene::Cylinder,
        NamedScene::Torus,
        NamedScene::BasicObjects,
    ];

    /// The name used on the command line.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            NamedScene::Sphere => "sphere",
            NamedScene::Plane => "plane",
            NamedScene::Box => "box",
            NamedScene::Cylinder => "cylinder",
            NamedScene::Torus => "torus",
            NamedScene::BasicObjects => "basic-objects",
        }
    }

    /// Look a scene up by its name; the error lists the known names.
    pub fn from_name(name: &str) -> Result<NamedScene, String> {
        Self::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|s| s.name()).collect();
                format!("unknown scene `{name}`; known scenes: {}", names.join(", "))
            })
    }
}

impl Sdf for NamedScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        match self {
            NamedScene::Sphere => sd_sphere(p, 1.0),
            NamedScene::Plane => sd_plane(p, 0.0),
            NamedScene::Box => sd_box(p, Vec3::ONE),
            NamedScene::Cylinder => sd_cylinder(p, 1.0),
            NamedScene::Torus => sd_torus(p, 1.0, 0.25),
            NamedScene::BasicObjects => BasicObjects.distance(p),
        }
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        match self {
            NamedScene::BasicObjects => BasicObjects.sample(p),
            _ => Sample::new(self.distance(p), 0),
        }
    }
}
