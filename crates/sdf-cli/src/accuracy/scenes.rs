//! The scenes `sdf accuracy` measures, their cameras and their reference intersections.

use super::measure::Method;
use sdf_core::analytic::{ray_plane, ray_sphere};
use sdf_core::march::march_along;
use sdf_core::primitives::{sd_plane, sd_sphere, sd_torus};
use sdf_core::scenes::{BasicObjects, BooleansScene, MirrorRoom, PbrPlayground};
use sdf_core::{normal, Camera, MarchSettings, NormalMethod, Outcome, Ray, Sdf, Vec3};

/// Centre of the sphere in `sphere-plane` (radius 1, resting on the plane y = 0).
const SPHERE_CENTRE: Vec3 = Vec3::new(0.0, 1.0, 0.0);

/// A scene of the sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AccScene {
    /// A unit sphere resting on the plane y = 0 (analytic reference).
    SpherePlane,
    /// The plane y = 0 seen from just above it, looking at the horizon (analytic reference).
    GrazingPlane,
    /// A torus of major radius 1 and minor radius 0.02 (reference: fine march).
    ThinTorus,
    /// Chapter 2's basic objects (reference: fine march).
    BasicObjects,
    /// Chapter 6's CSG scene with creases (reference: fine march).
    Booleans,
    /// The lighting chapter's PBR playground, default orbit camera (reference: fine march).
    Lighting,
    /// The mirror room at time 0, camera inside the room (reference: fine march).
    MirrorRoom,
    /// Chapter 7's fbm landscape and lake, marched as a height field (reference: bounded
    /// terrain march at epsilon 1e-6).
    Terrain,
}

impl AccScene {
    /// Every scene, in the order of the full sweep.
    pub const ALL: [AccScene; 8] = [
        AccScene::SpherePlane,
        AccScene::GrazingPlane,
        AccScene::ThinTorus,
        AccScene::BasicObjects,
        AccScene::Booleans,
        AccScene::Lighting,
        AccScene::MirrorRoom,
        AccScene::Terrain,
    ];

    /// The scenes of `--quick`.
    pub const QUICK: [AccScene; 2] = [AccScene::SpherePlane, AccScene::GrazingPlane];

    /// Name on the command line and in the outputs.
    pub const fn name(self) -> &'static str {
        match self {
            AccScene::SpherePlane => "sphere-plane",
            AccScene::GrazingPlane => "grazing-plane",
            AccScene::ThinTorus => "thin-torus",
            AccScene::BasicObjects => "basic-objects",
            AccScene::Booleans => "booleans",
            AccScene::Lighting => "lighting",
            AccScene::MirrorRoom => "mirror-room",
            AccScene::Terrain => "terrain",
        }
    }

    /// Look a scene up by name; the error lists the known names.
    pub fn from_name(name: &str) -> Result<AccScene, String> {
        Self::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|s| s.name()).collect();
                format!(
                    "unknown accuracy scene `{name}`; known scenes: {}",
                    names.join(", ")
                )
            })
    }

    /// The camera the scene is rendered with.
    pub fn camera(self) -> Camera {
        let cam = |eye: Vec3, target: Vec3, zoom: f32| {
            Camera::look_at(eye, target, Vec3::Y, zoom).expect("fixed cameras are valid")
        };
        match self {
            AccScene::SpherePlane => cam(Vec3::new(0.0, 1.6, -4.5), Vec3::new(0.0, 0.8, 0.0), 1.5),
            AccScene::GrazingPlane => {
                cam(Vec3::new(0.0, 0.25, 0.0), Vec3::new(0.0, 0.2, 10.0), 1.5)
            }
            AccScene::ThinTorus => cam(Vec3::new(0.0, 1.4, -2.6), Vec3::ZERO, 1.6),
            AccScene::BasicObjects => BasicObjects::camera(),
            AccScene::Booleans => BooleansScene::camera(),
            AccScene::Lighting => PbrPlayground::orbit()
                .camera()
                .expect("default orbit is valid"),
            AccScene::MirrorRoom => MirrorRoom::orbit()
                .camera()
                .expect("default orbit is valid"),
            AccScene::Terrain => super::terrain::camera(),
        }
    }

    /// True where the reference is a closed-form intersection.
    pub const fn is_analytic(self) -> bool {
        matches!(self, AccScene::SpherePlane | AccScene::GrazingPlane)
    }

    /// How the reference is computed, for the markdown headings.
    pub const fn reference_name(self) -> &'static str {
        match self {
            AccScene::SpherePlane | AccScene::GrazingPlane => "analytic",
            AccScene::Terrain => "bounded terrain march, epsilon 1e-6 + 1e-6·t, 200000 steps",
            _ => "fine march + bisection",
        }
    }

    /// The march methods measured on this scene: the terrain marches on `terrain`, the
    /// generic ones elsewhere.
    pub const fn methods(self) -> &'static [Method] {
        match self {
            AccScene::Terrain => &Method::TERRAIN,
            _ => &Method::ALL,
        }
    }

    /// Analytic hit `(t, normal)` within `max_distance`, for analytic scenes.
    fn analytic(self, ray: &Ray, max_distance: f32) -> Option<(f32, Vec3)> {
        let plane = ray_plane(ray, Vec3::Y, 0.0).map(|t| (t, Vec3::Y));
        let hit = match self {
            AccScene::SpherePlane => {
                let sphere = ray_sphere(ray, SPHERE_CENTRE, 1.0)
                    .map(|t| (t, (ray.at(t) - SPHERE_CENTRE).normalize()));
                match (sphere, plane) {
                    (Some(s), Some(p)) => Some(if s.0 <= p.0 { s } else { p }),
                    (s, p) => s.or(p),
                }
            }
            AccScene::GrazingPlane => plane,
            _ => None,
        };
        hit.filter(|(t, _)| *t <= max_distance)
    }

    /// The reference hit `(t, normal)` along `ray`, more accurate than anything measured:
    /// analytic where the scene allows, otherwise [`fine_reference`].
    pub fn reference(self, ray: &Ray, max_distance: f32) -> Option<(f32, Vec3)> {
        if self.is_analytic() {
            self.analytic(ray, max_distance)
        } else if self == AccScene::Terrain {
            super::terrain::reference(ray, max_distance)
        } else {
            fine_reference(&self, ray, max_distance)
        }
    }
}

impl Sdf for AccScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        match self {
            AccScene::SpherePlane => sd_sphere(p - SPHERE_CENTRE, 1.0).min(sd_plane(p, 0.0)),
            AccScene::GrazingPlane => sd_plane(p, 0.0),
            AccScene::ThinTorus => sd_torus(p, 1.0, 0.02),
            AccScene::BasicObjects => BasicObjects.distance(p),
            AccScene::Booleans => BooleansScene::default().distance(p),
            AccScene::Lighting => PbrPlayground.distance(p),
            AccScene::MirrorRoom => MirrorRoom { time: 0.0 }.distance(p),
            AccScene::Terrain => super::terrain::landscape().distance(p),
        }
    }
}

/// Reference march where no closed form exists: epsilon 1e-7, 20000 steps, step factor 0.5
/// (safe for bound SDFs), then bisection on the sign of the SDF to the f32 resolution.
///
/// In f32 the march usually stalls (the step drops below one ulp of t) before `d < 1e-7`;
/// a stall with `|d| < 1e-5 · max(1, t)` counts as a hit.
pub fn fine_reference<S: Sdf + ?Sized>(
    sdf: &S,
    ray: &Ray,
    max_distance: f32,
) -> Option<(f32, Vec3)> {
    let settings = MarchSettings {
        epsilon: 1e-7,
        relative_epsilon: 0.0,
        max_steps: 20_000,
        max_distance,
        step_factor: 0.5,
        relaxation: 1.0,
    };
    let f = |t: f32| sdf.distance(ray.at(t));
    let r = march_along(f, &settings, |_, _| {});
    let close = r.distance.abs() < 1e-5 * r.t.max(1.0);
    let hit = r.outcome == Outcome::Hit || (r.outcome == Outcome::StepLimit && close);
    if !hit {
        return None;
    }
    // Bracket the sign change just beyond t, then bisect.
    let mut a = r.t;
    let mut t = a;
    let mut h = r.distance.abs().max(1e-6 * a.max(1.0));
    let mut found = None;
    for _ in 0..8 {
        let b = a + h;
        if f(b) < 0.0 {
            found = Some(b);
            break;
        }
        h *= 2.0;
    }
    if let Some(mut b) = found {
        if f(a) >= 0.0 {
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if m <= a || m >= b {
                    break;
                }
                if f(m) >= 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            t = a;
        }
    }
    let n = normal(sdf, ray.at(t), NormalMethod::Central, 2e-4, -ray.dir);
    Some((t, n))
}
