//! Materials: how a surface reflects light (slide ⑥).

use glam::Vec3;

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
    /// A procedural pattern that replaces albedo, roughness, metallic and the normal per
    /// shading point (`crate::procedural`); `None` is the plain material.
    pub procedural: Option<crate::procedural::Procedural>,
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
            procedural: None,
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
            procedural: None,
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

    /// This material with the procedural pattern `p`.
    #[must_use]
    pub const fn with_procedural(mut self, p: crate::procedural::Procedural) -> Material {
        self.procedural = Some(p);
        self
    }

    /// Whether Blinn-Phong has a specular term to compute for this material.
    #[inline]
    #[must_use]
    pub fn has_specular(&self) -> bool {
        self.shininess > 0.0 && self.specular.max_element() > 0.0
    }

    pub(crate) fn validate(&self, i: usize) -> Result<(), String> {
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
        if let Some(p) = &self.procedural {
            p.validate().map_err(|e| format!("material {i}: {e}"))?;
        }
        Ok(())
    }
}
