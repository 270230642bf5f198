//! The chapters' scenes, and the simple shapes the tools and tests trace by name.
//!
//! A scene is a struct implementing [`Sdf`] whose [`Sdf::sample`] returns the material id with
//! the distance. [`NamedScene`] lists every scene `sdf trace` (and later tools) know by name.

use glam::Vec3;

use crate::primitives::{sd_box, sd_cylinder, sd_plane, sd_sphere, sd_torus};
use crate::sdf::{Sample, Sdf};

mod antialias;
mod basic_objects;
mod booleans;
mod camera_effects;
mod clouds;
mod domain;
mod materials;
mod mirror_room;
mod occlusion;
mod pbr_playground;
mod terrain;

pub use antialias::AntialiasScene;
pub use basic_objects::BasicObjects;
pub use booleans::BooleansScene;
pub use camera_effects::CameraEffectsScene;
pub use clouds::CloudsScene;
pub use domain::{DomainMode, DomainScene};
pub use materials::MaterialsScene;
pub use mirror_room::MirrorRoom;
pub use occlusion::OcclusionScene;
pub use pbr_playground::PbrPlayground;
pub use terrain::TerrainScene;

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
    /// Chapter 3's [`PbrPlayground`].
    Lighting,
    /// Chapter 4's scene: the basic objects under a soft-shadowing light.
    Shadows,
    /// Chapter 5's [`MirrorRoom`] at time 0.
    MirrorRoom,
    /// Chapter 6's [`BooleansScene`] (union, sharp).
    Booleans,
    /// Chapter 7's fbm landscape (7 octaves) with its lake: a Lipschitz bound, not an exact
    /// distance.
    Terrain,
    /// Chapter 8's [`DomainScene`] (the twisted column, Lipschitz-corrected).
    Domain,
    /// Chapter 9's [`OcclusionScene`].
    Occlusion,
    /// Chapter 10's [`AntialiasScene`].
    Antialias,
    /// Chapter 11's [`CameraEffectsScene`] (the solids; depth of field and bloom are not
    /// part of the distance).
    CameraEffects,
    /// Chapter 12's [`CloudsScene`]: the solids only (the clouds are a density, not an SDF).
    Clouds,
    /// Chapter 13's [`MaterialsScene`].
    Materials,
}

impl NamedScene {
    /// All named scenes, in the order `--help` lists them.
    pub const ALL: [NamedScene; 17] = [
        NamedScene::Sphere,
        NamedScene::Plane,
        NamedScene::Box,
        NamedScene::Cylinder,
        NamedScene::Torus,
        NamedScene::BasicObjects,
        NamedScene::Lighting,
        NamedScene::Shadows,
        NamedScene::MirrorRoom,
        NamedScene::Booleans,
        NamedScene::Terrain,
        NamedScene::Domain,
        NamedScene::Occlusion,
        NamedScene::Antialias,
        NamedScene::CameraEffects,
        NamedScene::Clouds,
        NamedScene::Materials,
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
            NamedScene::Lighting => "lighting",
            NamedScene::Shadows => "shadows",
            NamedScene::MirrorRoom => "mirror-room",
            NamedScene::Booleans => "booleans",
            NamedScene::Terrain => "terrain",
            NamedScene::Domain => "domain",
            NamedScene::Occlusion => "occlusion",
            NamedScene::Antialias => "antialias",
            NamedScene::CameraEffects => "camera-effects",
            NamedScene::Clouds => "clouds",
            NamedScene::Materials => "materials",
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
            NamedScene::BasicObjects | NamedScene::Shadows => BasicObjects.distance(p),
            NamedScene::Lighting => PbrPlayground.distance(p),
            NamedScene::MirrorRoom => MirrorRoom { time: 0.0 }.distance(p),
            NamedScene::Booleans => BooleansScene::default().distance(p),
            NamedScene::Terrain => {
                TerrainScene::with_octaves(TerrainScene::DEFAULT_OCTAVES).distance(p)
            }
            NamedScene::Domain => domain_default().distance(p),
            NamedScene::Occlusion => OcclusionScene.distance(p),
            NamedScene::Antialias => AntialiasScene.distance(p),
            NamedScene::CameraEffects => CameraEffectsScene.distance(p),
            NamedScene::Clouds => CloudsScene.distance(p),
            NamedScene::Materials => MaterialsScene.distance(p),
        }
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        match self {
            NamedScene::BasicObjects | NamedScene::Shadows => BasicObjects.sample(p),
            NamedScene::Lighting => PbrPlayground.sample(p),
            NamedScene::MirrorRoom => MirrorRoom { time: 0.0 }.sample(p),
            NamedScene::Booleans => BooleansScene::default().sample(p),
            NamedScene::Terrain => {
                TerrainScene::with_octaves(TerrainScene::DEFAULT_OCTAVES).sample(p)
            }
            NamedScene::Domain => domain_default().sample(p),
            NamedScene::Occlusion => OcclusionScene.sample(p),
            NamedScene::Antialias => AntialiasScene.sample(p),
            NamedScene::CameraEffects => CameraEffectsScene.sample(p),
            NamedScene::Clouds => CloudsScene.sample(p),
            NamedScene::Materials => MaterialsScene.sample(p),
            _ => Sample::new(self.distance(p), 0),
        }
    }
}

/// Chapter 8's default scene, its Lipschitz constant measured once.
fn domain_default() -> &'static DomainScene {
    static SCENE: std::sync::OnceLock<DomainScene> = std::sync::OnceLock::new();
    SCENE.get_or_init(DomainScene::default)
}
