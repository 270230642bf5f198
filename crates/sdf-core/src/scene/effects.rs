//! The effects a scene asks for: lighting model, fog, sky, reflections, post effects.

use glam::{Vec2, Vec3};

use crate::lighting::{gamma, gamma_x8, reinhard, reinhard_x8};
use crate::packet::{Vec3x8, F8};
use crate::post::vignette_factor;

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
    /// Ambient occlusion of the ambient term, if asked for (`None`: no AO work at all).
    pub ambient_occlusion: Option<crate::occlusion::AmbientOcclusion>,
    /// Thin-lens depth of field, if any (`crate::camera_effects`; drawn by chapter 11).
    pub depth_of_field: Option<crate::camera_effects::DepthOfField>,
    /// Bloom on the linear HDR image, if any (`crate::bloom`; drawn by chapter 11).
    pub bloom: Option<crate::bloom::Bloom>,
    /// A participating medium (clouds), if any (`crate::volume`; drawn by chapter 12).
    pub volume: Option<crate::volume::Volume>,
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
            ambient_occlusion: None,
            depth_of_field: None,
            bloom: None,
            volume: None,
        }
    }
}

impl Effects {
    /// The display steps on a linear colour, in order: Reinhard tone map (if asked for),
    /// gamma encoding, vignette (if asked for; `uv01` is the pixel in `[0, 1]²`).
    #[inline]
    #[must_use]
    pub fn display(&self, linear: Vec3, uv01: Vec2) -> Vec3 {
        let factor = self.vignette.map(|s| vignette_factor(uv01, s));
        self.display_with(linear, factor)
    }

    /// [`Self::display`] with the vignette's factor at the pixel already known (`None`
    /// without a vignette): the packet path reuses each column's factor down the image.
    #[inline]
    #[must_use]
    pub fn display_with(&self, linear: Vec3, vignette: Option<f32>) -> Vec3 {
        let mapped = if self.tone_map {
            reinhard(linear)
        } else {
            linear
        };
        let encoded = gamma(mapped, self.gamma);
        match vignette {
            Some(factor) => encoded * factor,
            None => encoded,
        }
    }

    /// [`Self::display_with`] of eight colours at once, lane by lane bit-equal to it.
    #[inline]
    #[must_use]
    pub fn display_with_x8(&self, linear: Vec3x8, vignette: Option<F8>) -> Vec3x8 {
        let mapped = if self.tone_map {
            reinhard_x8(linear)
        } else {
            linear
        };
        let encoded = gamma_x8(mapped, self.gamma);
        match vignette {
            Some(factor) => encoded * factor,
            None => encoded,
        }
    }
}

impl Effects {
    /// Check the part-2 effects (depth of field, bloom, volume); the error names the field.
    pub fn validate_part2(&self) -> Result<(), String> {
        if let Some(d) = &self.depth_of_field {
            d.validate()?;
        }
        if let Some(b) = &self.bloom {
            b.validate()?;
        }
        if let Some(v) = &self.volume {
            v.validate()?;
        }
        Ok(())
    }
}
