//! The scene model: distance function with material ids, materials, lights, camera, and the
//! effects the scene asks for (slides ⑥-⑧).
//!
//! Chapters build a [`Scene`] in Rust code that reads like the slides; [`crate::render`] turns
//! it into pixels, doing only the work its [`crate::render::RenderPlan`] says the scene needs.

use crate::camera::Camera;
use crate::march::MarchSettings;
use crate::normals::NormalMethod;

mod effects;
mod light;
mod material;

pub use effects::{Effects, Fog, Reflections, ShadingModel, Sky, MAX_BOUNCES};
pub use light::{Incident, Light, LightKind, Shadows};
pub use material::Material;

/// The largest number of lights a scene may have.
pub const MAX_LIGHTS: usize = 8;
/// The largest number of materials a scene may have.
pub const MAX_MATERIALS: usize = 64;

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
        if let Some(ao) = &e.ambient_occlusion {
            ao.validate()?;
        }
        e.validate_part2()?;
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

#[cfg(test)]
mod validate_tests {
    use crate::bloom::Bloom;
    use crate::scene::{ShadingModel, Shadows};
    use crate::scenes::BasicObjects;

    #[test]
    fn part_two_effects_are_checked_with_the_scene() {
        let mut scene = BasicObjects::scene(ShadingModel::BlinnPhong, Shadows::Hard);
        assert_eq!(scene.validate(), Ok(()));
        scene.effects.bloom = Some(Bloom {
            threshold: 1.0,
            radius: 0.5,
            intensity: 0.5,
        });
        let err = scene.validate().unwrap_err();
        assert!(err.contains("bloom") && err.contains("radius"), "{err}");
    }
}
