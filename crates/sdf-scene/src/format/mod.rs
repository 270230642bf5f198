//! The RON text format, as serde types: what a scene file may say, field by field.
//!
//! Every struct denies unknown fields, so a typo is an error naming the field instead of a
//! silently ignored setting. Defaults follow `sdf_core`'s (`MarchSettings::default()`,
//! `Effects::default()`, the materials' constructors). The types here are only the text
//! (`shapes.rs` has the shape tree); [`crate::build`] checks every value and turns them into
//! the `sdf_core` scene model.

mod shapes;

use serde::Deserialize;

pub use shapes::{Node, SmoothDef, SmoothKindDef};

/// A 3-vector written `(x, y, z)`.
pub type V3 = (f32, f32, f32);

/// A whole scene file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FileDef {
    /// Materials by name (ids 1.. in file order; id 0 is `default`).
    #[serde(default)]
    pub materials: Vec<MaterialDef>,
    /// Lights (at most `sdf_core::scene::MAX_LIGHTS`).
    #[serde(default)]
    pub lights: Vec<LightDef>,
    /// The view.
    pub camera: CameraDef,
    /// March settings (defaults: `MarchSettings::default()`).
    #[serde(default)]
    pub march: MarchDef,
    /// Normal estimation (default `Central`).
    #[serde(default)]
    pub normals: NormalsDef,
    /// Effects (defaults: `Effects::default()`).
    #[serde(default)]
    pub effects: EffectsDef,
    /// The shapes, united in order.
    pub shapes: Vec<Node>,
    /// Image size `(width, height)` used when the command line gives none.
    #[serde(default)]
    pub resolution: Option<(u32, u32)>,
}

/// A named material.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialDef {
    /// The name shapes refer to it by.
    pub name: String,
    /// Base colour, linear RGB in `[0, 1]`.
    pub albedo: V3,
    /// Blinn-Phong highlight colour (default none).
    #[serde(default)]
    pub specular: V3,
    /// Blinn-Phong exponent (default 0).
    #[serde(default)]
    pub shininess: f32,
    /// PBR roughness in `[0, 1]` (default 0.9).
    #[serde(default = "default_roughness")]
    pub roughness: f32,
    /// PBR metalness in `[0, 1]` (default 0).
    #[serde(default)]
    pub metallic: f32,
    /// Mirror reflectivity in `[0, 1]` (default 0).
    #[serde(default)]
    pub reflectivity: f32,
}

fn default_roughness() -> f32 {
    0.9
}

fn one() -> f32 {
    1.0
}

fn white() -> V3 {
    (1.0, 1.0, 1.0)
}

/// The shadows a light casts.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum ShadowsDef {
    /// No shadow rays.
    None,
    /// Hard shadow (default).
    #[default]
    Hard,
    /// Classic soft shadow with penumbra sharpness `k`.
    Soft {
        /// Penumbra sharpness.
        k: f32,
    },
    /// Improved soft shadow with penumbra sharpness `k`.
    Improved {
        /// Penumbra sharpness.
        k: f32,
    },
}

/// A light.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum LightDef {
    /// A point light.
    Point {
        /// Position.
        position: V3,
        /// Linear RGB colour (default white).
        #[serde(default = "white")]
        colour: V3,
        /// Brightness (default 1).
        #[serde(default = "one")]
        intensity: f32,
        /// Distance at which the intensity has halved.
        radius: f32,
        /// Shadows (default `Hard`).
        #[serde(default)]
        shadows: ShadowsDef,
    },
    /// A light infinitely far away, shining from `toward`.
    Directional {
        /// Direction toward the light (normalised on load).
        toward: V3,
        /// Linear RGB colour (default white).
        #[serde(default = "white")]
        colour: V3,
        /// Brightness (default 1).
        #[serde(default = "one")]
        intensity: f32,
        /// Shadows (default `Hard`).
        #[serde(default)]
        shadows: ShadowsDef,
    },
}

/// The camera: an orbit around `target`, starting at `eye` (the mouse turns it).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum CameraDef {
    /// `OrbitCamera::from_eye(eye, target, zoom)`.
    Orbit {
        /// Eye position.
        eye: V3,
        /// Point looked at.
        target: V3,
        /// Image-plane distance (default 1.5).
        #[serde(default = "default_zoom")]
        zoom: f32,
    },
}

fn default_zoom() -> f32 {
    1.5
}

/// March settings; omitted fields take `MarchSettings::default()`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct MarchDef {
    /// Absolute surface threshold.
    pub epsilon: f32,
    /// Distance-relative threshold (0 = off).
    pub relative_epsilon: f32,
    /// Step budget per ray.
    pub max_steps: u32,
    /// Past this `t` a ray misses.
    pub max_distance: f32,
    /// Step factor in `(0, 2)`.
    pub step_factor: f32,
    /// Over-relaxation in `[1, 2)`.
    pub relaxation: f32,
}

impl Default for MarchDef {
    fn default() -> Self {
        let m = sdf_core::MarchSettings::default();
        MarchDef {
            epsilon: m.epsilon,
            relative_epsilon: m.relative_epsilon,
            max_steps: m.max_steps,
            max_distance: m.max_distance,
            step_factor: m.step_factor,
            relaxation: m.relaxation,
        }
    }
}

/// Normal estimation stencil.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum NormalsDef {
    /// Forward differences.
    Forward,
    /// Central differences (default).
    #[default]
    Central,
    /// Tetrahedron.
    Tetrahedron,
}

/// The lighting model.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum ShadingDef {
    /// Material colour only.
    Flat,
    /// Lambert.
    Lambert,
    /// Lambert plus Blinn-Phong highlight (default).
    #[default]
    BlinnPhong,
    /// Cook-Torrance.
    Pbr,
}

/// Fog.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum FogDef {
    /// `1 - exp(-density t)`.
    Exponential {
        /// Extinction per unit distance.
        density: f32,
        /// Fog colour (linear RGB).
        colour: V3,
    },
    /// Density `density · exp(-falloff · y)`.
    Height {
        /// Density at y = 0.
        density: f32,
        /// How fast it thins with height.
        falloff: f32,
        /// Fog colour (linear RGB).
        colour: V3,
    },
}

/// Reflections.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ReflectionsDef {
    /// Most bounces (0 = none).
    pub bounces: u32,
    /// Fresnel-Schlick weighting.
    pub fresnel: bool,
    /// Stop below this weight.
    pub min_weight: f32,
}

impl Default for ReflectionsDef {
    fn default() -> Self {
        let r = sdf_core::scene::Reflections::default();
        ReflectionsDef {
            bounces: r.bounces,
            fresnel: r.fresnel,
            min_weight: r.min_weight,
        }
    }
}

/// The sky gradient.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SkyDef {
    /// Colour at the horizon.
    pub horizon: V3,
    /// Colour straight up.
    pub zenith: V3,
}

impl Default for SkyDef {
    fn default() -> Self {
        let s = sdf_core::scene::Sky::default();
        SkyDef {
            horizon: s.horizon.into(),
            zenith: s.zenith.into(),
        }
    }
}

/// Effects; omitted fields take `Effects::default()`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct EffectsDef {
    /// Lighting model.
    pub shading: ShadingDef,
    /// Ambient light.
    pub ambient: V3,
    /// Fog, if any.
    pub fog: Option<FogDef>,
    /// Reflections.
    pub reflections: ReflectionsDef,
    /// Vignette strength, if any.
    pub vignette: Option<f32>,
    /// Reinhard tone mapping.
    pub tone_map: bool,
    /// Display gamma.
    pub gamma: f32,
    /// Background.
    pub sky: SkyDef,
    /// Step budget of each soft-shadow march.
    pub shadow_steps: u32,
}

impl Default for EffectsDef {
    fn default() -> Self {
        let e = sdf_core::scene::Effects::default();
        EffectsDef {
            shading: ShadingDef::default(),
            ambient: e.ambient.into(),
            fog: None,
            reflections: ReflectionsDef::default(),
            vignette: e.vignette,
            tone_map: e.tone_map,
            gamma: e.gamma,
            sky: SkyDef::default(),
            shadow_steps: e.shadow_steps,
        }
    }
}
