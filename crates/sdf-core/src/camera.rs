//! Matrix-free 3D projection (slide ④ "Schritt nach 3D").
//!
//! A look-at camera is three unit vectors and a zoom: `forward` from the eye to the target,
//! `right = normalize(world_up × forward)` and `up = forward × right` (looking along +z with
//! y up, +x is on the right, as in the talk's shaders). The image plane sits at
//! distance `zoom` in front of the eye; a pixel's normalised coordinate `uv` (x in
//! `[-aspect, aspect]`, y in `[-1, 1]`) gives the ray direction
//! `normalize(forward * zoom + uv.x * right + uv.y * up)`. No matrices, no normalising of
//! positions (the talk's demo normalised `ro + f * zoom`, which skews the view).

use glam::{Vec2, Vec3};

use crate::packet::{Vec3x8, F8, LANES};
use crate::ray::Ray;

/// Why a camera could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraError {
    /// Eye, target, up or zoom is NaN or infinite.
    NotFinite,
    /// Eye and target coincide, so there is no viewing direction.
    EyeAtTarget,
    /// The zoom (image-plane distance) must be positive.
    BadZoom,
}

impl std::fmt::Display for CameraError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            CameraError::NotFinite => "camera eye, target, up and zoom must be finite numbers",
            CameraError::EyeAtTarget => "camera eye and target must differ",
            CameraError::BadZoom => "camera zoom must be positive",
        })
    }
}

impl std::error::Error for CameraError {}

/// A pinhole camera: an eye and an orthonormal frame, plus the image-plane distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, the origin of every primary ray.
    pub eye: Vec3,
    /// Unit viewing direction.
    pub forward: Vec3,
    /// Unit vector to the right of the image.
    pub right: Vec3,
    /// Unit vector to the top of the image.
    pub up: Vec3,
    /// Distance of the image plane (`1 / tan(fov_y / 2)`): larger zooms in.
    pub zoom: f32,
}

impl Camera {
    /// A camera at `eye` looking at `target`; `world_up` picks the roll (use `Vec3::Y`). When
    /// the view is parallel to `world_up` another up vector is chosen, so any two distinct
    /// points give a valid camera.
    pub fn look_at(
        eye: Vec3,
        target: Vec3,
        world_up: Vec3,
        zoom: f32,
    ) -> Result<Camera, CameraError> {
        if !eye.is_finite() || !target.is_finite() || !world_up.is_finite() || !zoom.is_finite() {
            return Err(CameraError::NotFinite);
        }
        if !(zoom > 0.0) {
            return Err(CameraError::BadZoom);
        }
        let forward = (target - eye)
            .try_normalize()
            .ok_or(CameraError::EyeAtTarget)?;
        // Near-parallel up and forward give a tiny, inaccurate cross product: pick another
        // up vector before the frame skews.
        let world_up = world_up.try_normalize().ok_or(CameraError::NotFinite)?;
        let usable = |v: Vec3| {
            let c = v.cross(forward);
            (c.length() > 1e-3).then(|| c.normalize())
        };
        let right = usable(world_up)
            .or_else(|| usable(Vec3::Z))
            .or_else(|| usable(Vec3::X))
            .ok_or(CameraError::NotFinite)?;
        let up = forward.cross(right);
        Ok(Camera {
            eye,
            forward,
            right,
            up,
            zoom,
        })
    }

    /// Normalised coordinate of the centre of pixel `(x, y)` in a `width × height` image
    /// (row 0 at the top): x in `[-aspect, aspect]`, y in `[-1, 1]`, up positive.
    #[inline]
    #[must_use]
    pub fn pixel_uv(x: f32, y: f32, width: u32, height: u32) -> Vec2 {
        let w = width as f32;
        let h = height as f32;
        Vec2::new((2.0 * (x + 0.5) - w) / h, (h - 2.0 * (y + 0.5)) / h)
    }

    /// The primary ray through the image-plane point `uv`.
    #[inline]
    #[must_use]
    pub fn ray(&self, uv: Vec2) -> Ray {
        let d = self.forward * self.zoom + uv.x * self.right + uv.y * self.up;
        Ray {
            origin: self.eye,
            dir: d.normalize(),
        }
    }

    /// The directions of [`Camera::ray_for_pixel`] for the pixels `x0 + i` (lane `i`) of row
    /// `y`, eight at once: the same operations in the same order, so each lane equals the
    /// scalar ray's direction bit for bit (tested).
    #[must_use]
    pub fn dirs_x8(&self, xs: [u32; LANES], y: u32, width: u32, height: u32) -> Vec3x8 {
        let (w, h) = (F8::splat(width as f32), F8::splat(height as f32));
        let mut x = [0.0; LANES];
        for (x, &px) in x.iter_mut().zip(&xs) {
            *x = px as f32;
        }
        let x = F8::from(x);
        let u = (F8::splat(2.0) * (x + F8::splat(0.5)) - w) / h;
        let v = Self::pixel_uv(0.0, y as f32, width, height).y;
        let a = self.forward * self.zoom;
        let c = v * self.up;
        let r = self.right;
        let d = Vec3x8 {
            x: F8::splat(a.x) + u * F8::splat(r.x) + F8::splat(c.x),
            y: F8::splat(a.y) + u * F8::splat(r.y) + F8::splat(c.y),
            z: F8::splat(a.z) + u * F8::splat(r.z) + F8::splat(c.z),
        };
        // glam's `normalize`: `self * (1 / length)`.
        let inv = F8::ONE / d.length();
        d * inv
    }

    /// The primary ray through the centre of pixel `(x, y)`.
    #[inline]
    #[must_use]
    pub fn ray_for_pixel(&self, x: u32, y: u32, width: u32, height: u32) -> Ray {
        self.ray(Self::pixel_uv(x as f32, y as f32, width, height))
    }
}

/// A camera that orbits a target: yaw and pitch in radians, a distance, and a zoom. Mouse
/// drags change yaw and pitch; pitch stays within ±89° so the view never flips.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at.
    pub target: Vec3,
    /// Rotation around the y axis (radians); 0 looks along +z.
    pub yaw: f32,
    /// Elevation above the horizon (radians); positive looks down from above.
    pub pitch: f32,
    /// Eye distance from the target.
    pub distance: f32,
    /// Image-plane distance of the resulting [`Camera`].
    pub zoom: f32,
}

/// Largest pitch magnitude an [`OrbitCamera`] allows (89°).
pub const MAX_PITCH: f32 = 89.0 * std::f32::consts::PI / 180.0;

impl OrbitCamera {
    /// The orbit that puts the eye at `eye` looking at `target`.
    #[must_use]
    pub fn from_eye(eye: Vec3, target: Vec3, zoom: f32) -> OrbitCamera {
        let d = eye - target;
        let distance = d.length().max(1e-3);
        let pitch = (d.y / distance)
            .clamp(-1.0, 1.0)
            .asin()
            .clamp(-MAX_PITCH, MAX_PITCH);
        let yaw = d.x.atan2(-d.z);
        OrbitCamera {
            target,
            yaw,
            pitch,
            distance,
            zoom,
        }
    }

    /// Eye position on the orbit.
    #[must_use]
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(sy * cp, sp, -cy * cp)
    }

    /// Turn the orbit by a mouse drag of `dx`, `dy` pixels (`radians_per_pixel` each).
    pub fn drag(&mut self, dx: f32, dy: f32, radians_per_pixel: f32) {
        if !(dx.is_finite() && dy.is_finite()) {
            return;
        }
        self.yaw = (self.yaw - dx * radians_per_pixel) % std::f32::consts::TAU;
        self.pitch = (self.pitch + dy * radians_per_pixel).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// The look-at camera of this orbit.
    pub fn camera(&self) -> Result<Camera, CameraError> {
        Camera::look_at(self.eye(), self.target, Vec3::Y, self.zoom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_centre_ray_is_forward() {
        let c = Camera::look_at(Vec3::new(1.0, 2.0, -5.0), Vec3::ZERO, Vec3::Y, 1.5).unwrap();
        assert!(c.forward.dot(c.right).abs() < 1e-6);
        assert!(c.forward.dot(c.up).abs() < 1e-6);
        assert!((c.right.length() - 1.0).abs() < 1e-6 && (c.up.length() - 1.0).abs() < 1e-6);
        assert!(c.up.y > 0.0, "up points up");
        let c = Camera::look_at(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y, 1.0).unwrap();
        assert!(
            (c.right - Vec3::X).length() < 1e-6,
            "+x is right when looking along +z"
        );
        let r = c.ray(Vec2::ZERO);
        assert!(r.dir.dot(c.forward) > 0.999_999);
    }

    #[test]
    fn packet_directions_equal_ray_for_pixel_bit_for_bit() {
        let cams = [
            Camera::look_at(Vec3::new(1.0, 2.0, -5.0), Vec3::ZERO, Vec3::Y, 1.5).unwrap(),
            Camera::look_at(
                Vec3::new(-3.3, 0.7, 4.1),
                Vec3::new(0.2, 1.0, 0.0),
                Vec3::Y,
                0.8,
            )
            .unwrap(),
            Camera::look_at(Vec3::new(0.0, 9.0, 0.01), Vec3::ZERO, Vec3::Y, 2.0).unwrap(),
        ];
        for cam in &cams {
            for (w, h) in [(640, 360), (1280, 720), (37, 19)] {
                for y in [0, h / 3, h - 1] {
                    for x0 in (0..w).step_by(8) {
                        let xs: [u32; LANES] = std::array::from_fn(|i| (x0 + i as u32).min(w - 1));
                        let got = cam.dirs_x8(xs, y, w, h).to_lanes();
                        for i in 0..LANES {
                            let want = cam.ray_for_pixel(xs[i], y, w, h).dir;
                            assert_eq!(
                                got[i].to_array().map(f32::to_bits),
                                want.to_array().map(f32::to_bits),
                                "pixel ({}, {y}) of {w}x{h}",
                                xs[i]
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn aspect_ratio_keeps_pixels_square() {
        // In a 2:1 image the right edge is at uv.x = 2 (for pixel centres, just inside).
        let uv = Camera::pixel_uv(199.5, 99.5, 200, 100);
        assert!(
            (uv.x - 2.0).abs() < 1e-5 && (uv.y + 1.0).abs() < 1e-5,
            "{uv}"
        );
        let uv = Camera::pixel_uv(-0.5, -0.5, 200, 100);
        assert!(
            (uv.x + 2.0).abs() < 1e-5 && (uv.y - 1.0).abs() < 1e-5,
            "{uv}"
        );
    }

    #[test]
    fn degenerate_cameras_are_errors_or_valid() {
        assert_eq!(
            Camera::look_at(Vec3::ONE, Vec3::ONE, Vec3::Y, 1.0),
            Err(CameraError::EyeAtTarget)
        );
        assert_eq!(
            Camera::look_at(Vec3::NAN, Vec3::ONE, Vec3::Y, 1.0),
            Err(CameraError::NotFinite)
        );
        assert_eq!(
            Camera::look_at(Vec3::ZERO, Vec3::X, Vec3::Y, 0.0),
            Err(CameraError::BadZoom)
        );
        // Looking straight down still works.
        let c = Camera::look_at(Vec3::Y * 5.0, Vec3::ZERO, Vec3::Y, 1.0).unwrap();
        assert!(c.right.is_finite() && c.up.is_finite());
    }

    #[test]
    fn orbit_round_trips_its_eye() {
        let eye = Vec3::new(3.0, 2.0, -6.0);
        let o = OrbitCamera::from_eye(eye, Vec3::new(0.0, 0.5, 0.0), 1.5);
        assert!((o.eye() - eye).length() < 1e-4, "{}", o.eye());
        let mut o2 = o;
        o2.drag(0.0, 1e6, 0.01);
        assert!(o2.pitch <= MAX_PITCH && o2.camera().is_ok());
    }
}
