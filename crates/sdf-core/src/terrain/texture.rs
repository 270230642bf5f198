//! A height field sampled from a height-map image (bilinear, wrapping).

use glam::Vec2;

use super::*;

/// A height map: a grid of samples in `[0, 1]`, bilinear between them, repeating in x and z.
/// `h = offset + scale · sample`; texel `(i, j)` sits at `(i · cell, j · cell)`.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureHeightField {
    width: usize,
    depth: usize,
    samples: Vec<f32>,
    /// World units per texel.
    pub cell: f32,
    /// Height of a sample of 1 above one of 0.
    pub scale: f32,
    /// Height of a sample of 0.
    pub offset: f32,
    lipschitz: f32,
    range: (f32, f32),
}

impl TextureHeightField {
    /// A height field from samples in `[0, 1]`, row-major (`width` per row, rows along z).
    pub fn new(
        width: usize,
        depth: usize,
        samples: Vec<f32>,
        cell: f32,
        scale: f32,
        offset: f32,
    ) -> Result<TextureHeightField, String> {
        if width < 2 || depth < 2 || samples.len() != width * depth {
            return Err(format!(
                "height map must be at least 2x2 with width*height samples, got {width}x{depth} and {}",
                samples.len()
            ));
        }
        if !samples.iter().all(|s| s.is_finite()) {
            return Err("height map samples must be finite".into());
        }
        for (name, v) in [("cell", cell), ("scale", scale)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("height map {name} must be positive, got {v}"));
            }
        }
        if !offset.is_finite() {
            return Err("height map offset must be finite".into());
        }
        // Bilinear: ∂h/∂x within a cell is a blend of the two x-differences of its rows, so
        // the largest neighbour difference (with wrapping) bounds it; likewise for z.
        let at = |i: usize, j: usize| samples[(j % depth) * width + (i % width)];
        let (mut mx, mut mz) = (0.0f32, 0.0f32);
        let (mut lo, mut hi) = (f32::MAX, f32::MIN);
        for j in 0..depth {
            for i in 0..width {
                let s = at(i, j);
                mx = mx.max((at(i + 1, j) - s).abs());
                mz = mz.max((at(i, j + 1) - s).abs());
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
        let lipschitz = scale / cell * (mx * mx + mz * mz).sqrt();
        Ok(TextureHeightField {
            width,
            depth,
            samples,
            cell,
            scale,
            offset,
            lipschitz,
            range: (offset + scale * lo, offset + scale * hi),
        })
    }

    /// From 8-bit luma bytes (0 → 0, 255 → 1).
    pub fn from_luma8(
        width: usize,
        depth: usize,
        luma: &[u8],
        cell: f32,
        scale: f32,
        offset: f32,
    ) -> Result<TextureHeightField, String> {
        let s = luma.iter().map(|&v| f32::from(v) / 255.0).collect();
        Self::new(width, depth, s, cell, scale, offset)
    }

    /// From 16-bit luma values (0 → 0, 65535 → 1): no terraces on gentle slopes.
    pub fn from_luma16(
        width: usize,
        depth: usize,
        luma: &[u16],
        cell: f32,
        scale: f32,
        offset: f32,
    ) -> Result<TextureHeightField, String> {
        let s = luma.iter().map(|&v| f32::from(v) / 65535.0).collect();
        Self::new(width, depth, s, cell, scale, offset)
    }

    /// Size in texels `(width, depth)`.
    #[must_use]
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.depth)
    }

    #[inline]
    fn texel(&self, i: i64, j: i64) -> f32 {
        let i = i.rem_euclid(self.width as i64) as usize;
        let j = j.rem_euclid(self.depth as i64) as usize;
        self.samples[j * self.width + i]
    }

    /// The four texels around `(x, z)` and the fractions within the cell.
    #[inline]
    fn cell_at(&self, x: f32, z: f32) -> ([f32; 4], Vec2) {
        let u = x / self.cell;
        let v = z / self.cell;
        let (fu, fv) = (u.floor(), v.floor());
        let (i, j) = (fu as i64, fv as i64);
        (
            [
                self.texel(i, j),
                self.texel(i + 1, j),
                self.texel(i, j + 1),
                self.texel(i + 1, j + 1),
            ],
            Vec2::new(u - fu, v - fv),
        )
    }
}

impl HeightField for TextureHeightField {
    #[inline]
    fn height(&self, x: f32, z: f32) -> f32 {
        let ([a, b, c, d], f) = self.cell_at(x, z);
        let s = a + (b - a) * f.x + (c - a) * f.y + (a - b - c + d) * f.x * f.y;
        self.offset + self.scale * s
    }

    #[inline]
    fn height_gradient(&self, x: f32, z: f32) -> (f32, Vec2) {
        let ([a, b, c, d], f) = self.cell_at(x, z);
        let k4 = a - b - c + d;
        let s = a + (b - a) * f.x + (c - a) * f.y + k4 * f.x * f.y;
        let g = Vec2::new((b - a) + k4 * f.y, (c - a) + k4 * f.x) * (self.scale / self.cell);
        (self.offset + self.scale * s, g)
    }

    fn shading_gradient(&self, x: f32, z: f32) -> Vec2 {
        let h = self.cell;
        Vec2::new(
            self.height(x + h, z) - self.height(x - h, z),
            self.height(x, z + h) - self.height(x, z - h),
        ) / (2.0 * h)
    }

    fn lipschitz(&self) -> f32 {
        self.lipschitz
    }

    fn max_height(&self) -> f32 {
        self.range.1
    }

    fn min_height(&self) -> f32 {
        self.range.0
    }
}
