//! The view: world units to pixels and back ([`VIEW_WIDTH`] wide, y up, origin centred).

use glam::Vec2;

use crate::scene::VIEW_WIDTH;

/// The view: which world point each pixel shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// World units per pixel.
    pub scale: f32,
}

impl View {
    /// The view of a `width × height` image, [`VIEW_WIDTH`] units wide.
    #[must_use]
    pub fn new(width: u32, height: u32) -> View {
        View {
            width,
            height,
            scale: VIEW_WIDTH / width.max(1) as f32,
        }
    }

    /// Half the view's size in world units.
    #[must_use]
    pub fn half_extent(&self) -> Vec2 {
        0.5 * self.scale * Vec2::new(self.width as f32, self.height as f32)
    }

    /// World point at pixel coordinates `(x, y)` (x right, y down; a pixel's centre is +0.5).
    #[inline]
    #[must_use]
    pub fn to_world(&self, x: f32, y: f32) -> Vec2 {
        let h = self.half_extent();
        Vec2::new(x * self.scale - h.x, h.y - y * self.scale)
    }

    /// Pixel coordinates of the world point `p`.
    #[inline]
    #[must_use]
    pub fn to_pixel(&self, p: Vec2) -> (f32, f32) {
        let h = self.half_extent();
        ((p.x + h.x) / self.scale, (h.y - p.y) / self.scale)
    }

    /// True when `p` is inside the view.
    #[must_use]
    pub fn contains(&self, p: Vec2) -> bool {
        let h = self.half_extent();
        p.x.abs() <= h.x && p.y.abs() <= h.y
    }

    /// `p` moved into the view, `margin` world units from its edges (or to its centre line).
    #[must_use]
    pub fn clamp(&self, p: Vec2, margin: f32) -> Vec2 {
        let h = (self.half_extent() - Vec2::splat(margin)).max(Vec2::ZERO);
        p.clamp(-h, h)
    }

    /// Ray parameter at which the ray `origin + t dir` (origin inside) leaves the view.
    #[must_use]
    pub fn exit_distance(&self, origin: Vec2, dir: Vec2) -> f32 {
        let h = self.half_extent();
        let axis = |o: f32, d: f32, h: f32| {
            if d > 0.0 {
                (h - o) / d
            } else if d < 0.0 {
                (-h - o) / d
            } else {
                f32::INFINITY
            }
        };
        let t = axis(origin.x, dir.x, h.x).min(axis(origin.y, dir.y, h.y));
        if t.is_finite() {
            t.max(1e-3)
        } else {
            1e-3
        }
    }
}
