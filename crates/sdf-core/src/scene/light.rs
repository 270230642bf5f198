//! Lights and the shadows they cast (slides ⑥ and ⑦).

use glam::Vec3;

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

    /// A directional light shining from `toward` (normalised here). A zero, NaN or infinite
    /// `toward` is kept as given, so [`crate::scene::Scene::validate`] rejects it.
    #[must_use]
    pub fn directional(toward: Vec3, colour: Vec3, intensity: f32, shadows: Shadows) -> Light {
        Light {
            kind: LightKind::Directional {
                direction: toward.try_normalize().unwrap_or(toward),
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

    pub(crate) fn validate(&self, i: usize) -> Result<(), String> {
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
