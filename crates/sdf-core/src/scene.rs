//! The scene model: distance function with material ids, materials, lights, camera, and the
//! effects the scene asks for (slides ⑥-⑧).
//!
//! Chapters build a [`Scene`] in Rust code that reads like the slides; [`crate::render`] turns
//! it into pixels, doing only the work its [`crate::render::RenderPlan`] says the scene needs.

use glam::Vec3;

use crate::camera::Camera;
use crate::march::MarchSettings;
use crate::normals::NormalMethod;

/// The largest number of lights a scene may have.
pub const MAX_LIGHTS: usize = 8;
/// The largest number of materials a scene may have.
pub const MAX_MATERIALS: usize = 64;

/// How a surface reflects light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Base (diffuse) colour, linear RGB in `[0, 1]`.
    pub albedo: Vec3,
    /// Blinn-Phong highlight colour; zero means no specular term is computed.
    pub specular: Vec3,
    /// Blinn-Phong exponent (the talk uses 50).
    pub shininess: f32,
    /// PBR roughness in `[0, 1]` (0 = mirror-smooth, 1 = chalk).
    pub roughness: f32,
    /// PBR metalness in `[0, 1]`.
    pub metallic: f32,
    /// Mirror reflectivity in `[0, 1]`; zero means no reflection ray is ever cast for it.
    pub reflectivity: f32,
}

impl Material {
    /// A matte surface of colour `albedo`: no highlight, no reflection, rough.
    #[must_use]
    pub const fn matte(albedo: Vec3) -> Material {
        Material {
            albedo,
            specular: Vec3::ZERO,
            shininess: 0.0,
            roughness: 0.9,
            metallic: 0.0,
            reflectivity: 0.0,
        }
    }

    /// A glossy plastic: white highlight with exponent `shininess`.
    #[must_use]
    pub const fn glossy(albedo: Vec3, shininess: f32) -> Material {
        Material {
            albedo,
            specular: Vec3::splat(0.6),
            shininess,
            roughness: 0.35,
            metallic: 0.0,
            reflectivity: 0.0,
        }
    }

    /// This material with PBR `roughness` and `metallic`.
    #[must_use]
    pub const fn with_pbr(mut self, roughness: f32, metallic: f32) -> Material {
        self.roughness = roughness;
        self.metallic = metallic;
        self
    }

    /// This material with mirror `reflectivity`.
    #[must_use]
    pub const fn with_reflectivity(mut self, reflectivity: f32) -> Material {
        self.reflectivity = reflectivity;
        self
    }

    /// Whether Blinn-Phong has a specular term to compute for this material.
    #[inline]
    #[must_use]
    pub fn has_specular(&self) -> bool {
        self.shininess > 0.0 && self.specular.max_element() > 0.0
    }

    fn validate(&self, i: usize) -> Result<(), String> {
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        let colour = |c: Vec3| c.is_finite() && c.min_element() >= 0.0;
        if !colour(self.albedo) || !colour(self.specular) {
            return Err(format!(
                "material {i}: colours must be finite and non-negative"
            ));
        }
        if !(self.shininess >= 0.0 && self.shininess <= 1e4) {
            return Err(format!(
                "material {i}: shininess must be in [0, 10000], got {}",
                self.shininess
            ));
        }
        for (name, v) in [
            ("roughness", self.roughness),
            ("metallic", self.metallic),
            ("reflectivity", self.reflectivity),
        ] {
            if !unit(v) {
                return Err(format!("material {i}: {name} must be in [0, 1], got {v}"));
            }
        }
        Ok(())
    }
}

/// Where a light is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// A point light at a real position. Its intensity falls off as
    /// `1 / (1 + (d / radius)²)`: inverse-square far away, finite up close.
    Point {
        /// Position in the scene.
        position: Vec3,
        /// Distance at which the intensity has halved.
        radius: f32,
    },
    /// A light infinitely far away (the sun), shining along `-direction`.
    Directional {
        /// Unit direction *toward* the light.
        direction: Vec3,
    },
}

/// What shadows a light casts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shadows {
    /// None: no shadow ray is marched for this light.
    None,
    /// The slide's hard shadow: lit or not.
    Hard,
    /// Soft shadow, the classic penumbra estimate `min(k h / t)`; larger `k` is harder.
    Soft {
        /// Penumbra sharpness.
        k: f32,
    },
    /// Soft shadow with the improved estimate that uses the previous step (Aaltonen / iq).
    Improved {
        /// Penumbra sharpness.
        k: f32,
    },
}

impl Shadows {
    /// The command-line name (`none`, `hard`, `soft`, `improved`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            Shadows::None => "none",
            Shadows::Hard => "hard",
            Shadows::Soft { .. } => "soft",
            Shadows::Improved { .. } => "improved",
        }
    }

    /// The mode called `name`, with penumbra sharpness `k` for the soft ones.
    pub fn parse(name: &str, k: f32) -> Result<Shadows, String> {
        match name {
            "none" => Ok(Shadows::None),
            "hard" => Ok(Shadows::Hard),
            "soft" => Ok(Shadows::Soft { k }),
            "improved" => Ok(Shadows::Improved { k }),
            other => Err(format!(
                "unknown shadows `{other}` (none, hard, soft, improved)"
            )),
        }
    }

    /// Whether any shadow ray is marched.
    #[inline]
    #[must_use]
    pub fn casts(&self) -> bool {
        !matches!(self, Shadows::None)
    }
}

/// A light source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Where it is.
    pub kind: LightKind,
    /// Linear RGB colour.
    pub colour: Vec3,
    /// Brightness multiplier.
    pub intensity: f32,
    /// The shadows it casts.
    pub shadows: Shadows,
}

/// Light arriving at a point from one light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// Unit direction from the point toward the light.
    pub dir: Vec3,
    /// Distance to the light (`f32::INFINITY` for a directional light).
    pub distance: f32,
    /// Colour × intensity × falloff.
    pub radiance: Vec3,
}

impl Light {
    /// A point light at `position` of `colour` and `intensity`, falloff radius `radius`.
    #[must_use]
    pub fn point(
        position: Vec3,
        colour: Vec3,
        intensity: f32,
        radius: f32,
        shadows: Shadows,
    ) -> Light {
        Light {
            kind: LightKind::Point { position, radius },
            colour,
            intensity,
            shadows,
        }
    }

    /// A directional light shining from `toward` (normalised here).
    #[must_use]
    pub fn directional(toward: Vec3, colour: Vec3, intensity: f32, shadows: Shadows) -> Light {
        Light {
            kind: LightKind::Directional {
                direction: toward.normalize_or(Vec3::Y),
            },
            colour,
            intensity,
            shadows,
        }
    }

    /// The light arriving at point `p`.
    #[inline]
    #[must_use]
    pub fn incident(&self, p: Vec3) -> Incident {
        match self.kind {
            LightKind::Point { position, radius } => {
                let to = position - p;
                let d = to.length();
                let dir = if d > 1e-6 { to / d } else { Vec3::Y };
                let falloff = 1.0 / (1.0 + (d / radius) * (d / radius));
                Incident {
                    dir,
                    distance: d,
                    radiance: self.colour * (self.intensity * falloff),
                }
            }
            LightKind::Directional { direction } => Incident {
                dir: direction,
                distance: f32::INFINITY,
                radiance: self.colour * self.intensity,
            },
        }
    }

    fn validate(&self, i: usize) -> Result<(), String> {
        if !(self.colour.is_finite() && self.colour.min_element() >= 0.0) {
            return Err(format!("light {i}: colour must be finite and non-negative"));
        }
        if !(self.intensity >= 0.0 && self.intensity.is_finite()) {
            return Err(format!(
                "light {i}: intensity must be finite and non-negative, got {}",
                self.intensity
            ));
        }
        match self.kind {
            LightKind::Point { position, radius } => {
                if !position.is_finite() {
                    return Err(format!(
                        "light {i}: position must be finite, got {position}"
                    ));
                }
                if !(radius > 0.0 && radius.is_finite()) {
                    return Err(format!(
                        "light {i}: falloff radius must be positive, got {radius}"
                    ));
                }
            }
            LightKind::Directional { direction } => {
                if !(direction.is_finite() && (direction.length() - 1.0).abs() < 1e-3) {
                    return Err(format!(
                        "light {i}: direction must be a finite unit vector, got {direction}"
                    ));
                }
            }
        }
        match self.shadows {
            Shadows::Soft { k } | Shadows::Improved { k } if !(k > 0.0 && k.is_finite()) => Err(
                format!("light {i}: soft-shadow k must be positive, got {k}"),
            ),
            _ => Ok(()),
        }
    }
}

/// The lighting model of the talk's sequence (slide ⑥).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ShadingModel {
    /// The material colour, no light at all.
    Flat,
    /// Lambert: `albedo · max(n·l, 0)` per light.
    Lambert,
    /// Lambert plus the Blinn-Phong highlight `(n·h)^shininess`.
    #[default]
    BlinnPhong,
    /// Cook-Torrance (GGX, Smith-Schlick, Fresnel-Schlick).
    Pbr,
}

impl ShadingModel {
    /// All models in the talk's order (keys 1-4).
    pub const ALL: [ShadingModel; 4] = [
        ShadingModel::Flat,
        ShadingModel::Lambert,
        ShadingModel::BlinnPhong,
        ShadingModel::Pbr,
    ];

    /// The command-line name (`flat`, `lambert`, `blinn-phong`, `pbr`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ShadingModel::Flat => "flat",
            ShadingModel::Lambert => "lambert",
            ShadingModel::BlinnPhong => "blinn-phong",
            ShadingModel::Pbr => "pbr",
        }
    }

    /// Parse a command-line name; the error lists the known names.
    pub fn parse(name: &str) -> Result<ShadingModel, String> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| format!("unknown shading `{name}` (flat, lambert, blinn-phong, pbr)"))
    }

    /// Whether the model uses lights at all (flat does not, so it casts no shadow rays).
    #[must_use]
    pub const fn uses_lights(self) -> bool {
        !matches!(self, ShadingModel::Flat)
    }
}

/// Fog between the eye and a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fog {
    /// `1 - exp(-density · t)` of the fog colour.
    Exponential {
        /// Extinction per unit distance.
        density: f32,
        /// Linear RGB fog colour.
        colour: Vec3,
    },
    /// Fog whose density falls off with height, `density · exp(-falloff · y)`, integrated
    /// analytically along the ray (finite for horizontal rays too).
    Height {
        /// Density at y = 0.
        density: f32,
        /// How fast it thins with height.
        falloff: f32,
        /// Linear RGB fog colour.
        colour: Vec3,
    },
}

/// The sky seen by rays that miss: a vertical gradient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sky {
    /// Colour at the horizon (and below).
    pub horizon: Vec3,
    /// Colour straight up.
    pub zenith: Vec3,
}

impl Default for Sky {
    fn default() -> Self {
        Sky {
            horizon: Vec3::new(0.75, 0.82, 0.90),
            zenith: Vec3::new(0.25, 0.45, 0.80),
        }
    }
}

impl Sky {
    /// Sky colour along the unit direction `dir`.
    #[inline]
    #[must_use]
    pub fn colour(&self, dir: Vec3) -> Vec3 {
        let up = dir.y.clamp(0.0, 1.0);
        self.horizon.lerp(self.zenith, up.sqrt())
    }
}

/// Mirror reflections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reflections {
    /// Most bounces after the primary hit (0 = none).
    pub bounces: u32,
    /// Scale reflectivity by Fresnel-Schlick (more mirror at grazing angles).
    pub fresnel: bool,
    /// Stop bouncing when the remaining weight drops below this.
    pub min_weight: f32,
}

impl Default for Reflections {
    fn default() -> Self {
        Reflections {
            bounces: 0,
            fresnel: false,
            min_weight: 0.02,
        }
    }
}

/// The largest number of reflection bounces accepted.
pub const MAX_BOUNCES: u32 = 16;

/// The effects a scene asks for; everything not asked for is not computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effects {
    /// Lighting model.
    pub shading: ShadingModel,
    /// Ambient light (added once per hit, not once per light).
    pub ambient: Vec3,
    /// Fog, if any.
    pub fog: Option<Fog>,
    /// Reflections.
    pub reflections: Reflections,
    /// Vignette strength (darkened corners), if any.
    pub vignette: Option<f32>,
    /// Reinhard tone mapping `c / (1 + c)` before gamma.
    pub tone_map: bool,
    /// Display gamma (2.2).
    pub gamma: f32,
    /// The background.
    pub sky: Sky,
    /// Step budget of each soft-shadow march (a quality knob).
    pub shadow_steps: u32,
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            shading: ShadingModel::BlinnPhong,
            ambient: Vec3::splat(0.03),
            fog: None,
            reflections: Reflections::default(),
            vignette: None,
            tone_map: true,
            gamma: 2.2,
            sky: Sky::default(),
            shadow_steps: 64,
        }
    }
}

/// A complete scene: what to render and how.
#[derive(Clone, Debug)]
pub struct Scene<S> {
    /// Distance function; its [`crate::Sdf::sample`] gives the material id.
    pub sdf: S,
    /// Material table, indexed by material id (ids past the end use the last entry).
    pub materials: Vec<Material>,
    /// Lights (at most [`MAX_LIGHTS`]).
    pub lights: Vec<Light>,
    /// The view.
    pub camera: Camera,
    /// Settings of primary and reflection marches.
    pub march: MarchSettings,
    /// Normal estimation.
    pub normals: NormalMethod,
    /// Effects asked for.
    pub effects: Effects,
}

impl<S> Scene<S> {
    /// Check every value; the error names the offending field.
    pub fn validate(&self) -> Result<(), String> {
        self.march.validate()?;
        if self.materials.is_empty() || self.materials.len() > MAX_MATERIALS {
            return Err(format!(
                "a scene needs 1 to {MAX_MATERIALS} materials, got {}",
                self.materials.len()
            ));
        }
        if self.lights.len() > MAX_LIGHTS {
            return Err(format!(
                "a scene may have at most {MAX_LIGHTS} lights, got {}",
                self.lights.len()
            ));
        }
        for (i, m) in self.materials.iter().enumerate() {
            m.validate(i)?;
        }
        for (i, l) in self.lights.iter().enumerate() {
            l.validate(i)?;
        }
        let e = &self.effects;
        if e.reflections.bounces > MAX_BOUNCES {
            return Err(format!(
                "reflection bounces must be at most {MAX_BOUNCES}, got {}",
                e.reflections.bounces
            ));
        }
        if e.shadow_steps == 0 || e.shadow_steps > 10_000 {
            return Err(format!(
                "shadow steps must be in 1..=10000, got {}",
                e.shadow_steps
            ));
        }
        if !(e.gamma > 0.0 && e.gamma.is_finite()) {
            return Err(format!("gamma must be positive, got {}", e.gamma));
        }
        if !(e.ambient.is_finite() && e.ambient.min_element() >= 0.0) {
            return Err("ambient must be finite and non-negative".into());
        }
        if let Some(v) = e.vignette {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!("vignette strength must be non-negative, got {v}"));
            }
        }
        match e.fog {
            Some(Fog::Exponential { density, .. }) if !(density >= 0.0 && density.is_finite()) => {
                Err(format!("fog density must be non-negative, got {density}"))
            }
            Some(Fog::Height {
                density, falloff, ..
            }) if !(density >= 0.0
                && density.is_finite()
                && falloff > 0.0
                && falloff.is_finite()) =>
            {
                Err(format!(
                    "height fog needs density >= 0 and falloff > 0, got {density}, {falloff}"
                ))
            }
            _ => Ok(()),
        }
    }

    /// The material of id `id` (the last one for ids past the end).
    #[inline]
    #[must_use]
    pub fn material(&self, id: u16) -> &Material {
        let i = (id as usize).min(self.materials.len().saturating_sub(1));
        &self.materials[i]
    }
}
