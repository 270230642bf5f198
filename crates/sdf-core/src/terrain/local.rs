//! Local bounds of an fbm terrain: a grid of square tiles over a finite region, each with a
//! proven upper bound of the height and of the slope over the tile.
//!
//! The global bound `(y − h) / sqrt(1 + L²)` uses the fbm's `L`, the sum of every octave's
//! largest slope, about twice the slope the sum reaches anywhere. Over one tile most octaves are
//! far from their steepest, and the low ones far from their highest, so per tile:
//!
//! - **Height.** Value noise in one lattice cell is `a + (b − a) u + (c − a) v + (a − b − c + d)
//!   u v` with `u = fade(fx)`, `v = fade(fz)`: bilinear in `(u, v)`, and `fade` is monotone, so
//!   over a box `[fx₀, fx₁] × [fz₀, fz₁]` of the cell the largest value is at one of the box's
//!   four corners. The tile's image in an octave's lattice (a rotated square) lies in its
//!   bounding box, so the octave's largest value over the tile is the largest corner value of
//!   that box clipped to each cell it crosses. Summed over the octaves (each times its
//!   amplitude), plus the base, that is a bound of `h` over the tile (`top`).
//! - **Slope.** In the same cell `∂n/∂x = u'(fx) · ((b − a) + (a − b − c + d) v)`: `u'` is
//!   largest at `fx = 1/2` or at the end of the box nearer to it, the second factor is linear in
//!   `v`, largest in magnitude at `v₀` or `v₁`; likewise `∂n/∂z`. `|∇n| <= sqrt(gx² + gz²)` and
//!   at most [`NOISE_GRADIENT_BOUND`]; times amplitude and frequency, summed over the octaves,
//!   a bound of `|∇h|` over the tile.
//!
//! An octave whose box crosses more than [`CELL_LIMIT`] cells takes the global values (1 and
//! [`NOISE_GRADIENT_BOUND`]). The boxes are widened by a margin for the float rounding of the
//! octave walk, the heights by [`HEIGHT_MARGIN`].
//!
//! [`LocalBounds::refine`] uses them as two more distance bounds at a point `p` over tile `T`,
//! with `N` the 3 × 3 tiles around `T` and `r` the horizontal distance from `p` to the edge of
//! `N` (at least one tile):
//!
//! ```text
//! d(p) >= min(y − top(N), r)                      (y above every tile of N)
//! d(p) >= min((y − h(p)) / sqrt(1 + L(N)²), r)    (y above the ground)
//! ```
//!
//! A surface point nearer than `r` lies over `N`, so it is below `top(N)` and within the cone of
//! slope `L(N)` from the ground under `p`. Outside the region (and in its border tiles) the
//! global bound stands alone.

use glam::Vec3;

use crate::noise::{hash2, NOISE_GRADIENT_BOUND};

use super::{FbmTerrain, HeightField};

mod lanes;
mod march;
mod walk;

pub use march::march_local_relaxed;
pub(crate) use march::RELAX_COOLDOWN;
pub use walk::TileRay;

/// Most lattice cells an octave's box may cross before the octave takes its global bounds.
pub const CELL_LIMIT: usize = 16;

/// Most tiles [`LocalBounds::clear_ahead`] walks through in one call.
pub const SKIP_TILES: usize = 16;

/// Added to every tile's height bound: far more than the float rounding of the octave sum.
pub const HEIGHT_MARGIN: f32 = 1e-4;

/// One tile's bounds over the 3 × 3 tiles around it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Tile {
    /// Upper bound of `h` over the 3 × 3 tiles around it (infinite at the region's border).
    top: f32,
    /// `1 / sqrt(1 + L²)`, `L` an upper bound of `|∇h|` over the 3 × 3 tiles around it (the
    /// global one at the border).
    inv_slope: f32,
}

/// Proven upper bounds of the height and the slope of one [`FbmTerrain`] per square tile of a
/// finite region (see the module docs); built once per terrain.
#[derive(Clone, PartialEq)]
pub struct LocalBounds {
    terrain: FbmTerrain,
    x0: f32,
    z0: f32,
    tile: f32,
    inv_tile: f32,
    nx: usize,
    nz: usize,
    /// Each tile's own height bound (what the walk reads).
    tops: Vec<f32>,
    /// The terrain's highest ground ([`HeightField::max_height`]).
    top: f32,
    tiles: Vec<Tile>,
}

impl std::fmt::Debug for LocalBounds {
    /// The grid's placement, not its tiles.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LocalBounds")
            .field("x0", &self.x0)
            .field("z0", &self.z0)
            .field("tile", &self.tile)
            .field("nx", &self.nx)
            .field("nz", &self.nz)
            .finish_non_exhaustive()
    }
}

/// The bounds of one octave over one box of its lattice: the largest value and the largest
/// gradient length of the noise (in lattice units).
fn octave_box_bounds(lx: (f64, f64), lz: (f64, f64)) -> (f64, f64) {
    let (cx0, cx1) = (lx.0.floor() as i64, lx.1.floor() as i64);
    let (cz0, cz1) = (lz.0.floor() as i64, lz.1.floor() as i64);
    let cells = ((cx1 - cx0 + 1) * (cz1 - cz0 + 1)) as usize;
    let global = f64::from(NOISE_GRADIENT_BOUND);
    if cells > CELL_LIMIT || cx0 < i64::from(i32::MIN) || cx1 >= i64::from(i32::MAX) {
        return (1.0, global);
    }
    let fade = |f: f64| f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    let dfade = |f: f64| 30.0 * f * f * (1.0 - f) * (1.0 - f);
    // The largest u' over [f0, f1]: at 1/2 if inside, else at the end nearer to it.
    let dfade_max = |f0: f64, f1: f64| {
        if f0 <= 0.5 && 0.5 <= f1 {
            1.875
        } else {
            dfade(f0).max(dfade(f1))
        }
    };
    let (mut vmax, mut gmax) = (f64::NEG_INFINITY, 0.0_f64);
    for cz in cz0..=cz1 {
        let (fz0, fz1) = ((lz.0 - cz as f64).max(0.0), (lz.1 - cz as f64).min(1.0));
        let (v0, v1) = (fade(fz0), fade(fz1));
        let dv = dfade_max(fz0, fz1);
        for cx in cx0..=cx1 {
            let (fx0, fx1) = ((lx.0 - cx as f64).max(0.0), (lx.1 - cx as f64).min(1.0));
            let (u0, u1) = (fade(fx0), fade(fx1));
            let du = dfade_max(fx0, fx1);
            let (ix, iz) = (cx as i32, cz as i32);
            let a = f64::from(hash2(ix, iz));
            let b = f64::from(hash2(ix.wrapping_add(1), iz));
            let c = f64::from(hash2(ix, iz.wrapping_add(1)));
            let d = f64::from(hash2(ix.wrapping_add(1), iz.wrapping_add(1)));
            let (k1, k2, k4) = (b - a, c - a, a - b - c + d);
            let n = |u: f64, v: f64| a + k1 * u + k2 * v + k4 * u * v;
            vmax = vmax.max(n(u0, v0).max(n(u1, v0)).max(n(u0, v1)).max(n(u1, v1)));
            let gx = du * (k1 + k4 * v0).abs().max((k1 + k4 * v1).abs());
            let gz = dv * (k2 + k4 * u0).abs().max((k2 + k4 * u1).abs());
            gmax = gmax.max((gx * gx + gz * gz).sqrt());
        }
    }
    (vmax.min(1.0), gmax.min(global))
}

impl LocalBounds {
    /// The bounds of `terrain` over `nx × nz` tiles of side `tile`, the first one's corner at
    /// `(x0, z0)`. `None` unless the sizes are positive and finite.
    #[must_use]
    pub fn new(
        terrain: &FbmTerrain,
        x0: f32,
        z0: f32,
        tile: f32,
        nx: usize,
        nz: usize,
    ) -> Option<LocalBounds> {
        if !(tile > 0.0 && tile.is_finite() && x0.is_finite() && z0.is_finite()) || nx < 3 || nz < 3
        {
            return None;
        }
        let own: Vec<(f32, f32)> = (0..nx * nz)
            .map(|i| {
                let (ix, iz) = (i % nx, i / nx);
                let x = f64::from(x0) + ix as f64 * f64::from(tile);
                let z = f64::from(z0) + iz as f64 * f64::from(tile);
                tile_bounds(terrain, (x, x + f64::from(tile)), (z, z + f64::from(tile)))
            })
            .collect();
        let global_inv = {
            let l = terrain.lipschitz();
            1.0 / (1.0 + l * l).sqrt()
        };
        let mut tiles = Vec::with_capacity(nx * nz);
        for iz in 0..nz {
            for ix in 0..nx {
                let border = ix == 0 || iz == 0 || ix + 1 == nx || iz + 1 == nz;
                let (top, inv_slope) = if border {
                    (f32::INFINITY, global_inv)
                } else {
                    let mut top = f32::NEG_INFINITY;
                    let mut slope = 0.0_f32;
                    for jz in iz - 1..=iz + 1 {
                        for jx in ix - 1..=ix + 1 {
                            let (t, s) = own[jz * nx + jx];
                            top = top.max(t);
                            slope = slope.max(s);
                        }
                    }
                    (top, 1.0 / (1.0 + slope * slope).sqrt())
                };
                tiles.push(Tile { top, inv_slope });
            }
        }
        Some(LocalBounds {
            tops: own.iter().map(|o| o.0).collect(),
            top: terrain.max_height(),
            terrain: *terrain,
            x0,
            z0,
            tile,
            inv_tile: 1.0 / tile,
            nx,
            nz,
            tiles,
        })
    }

    /// The terrain the bounds were built for.
    #[must_use]
    pub fn terrain(&self) -> &FbmTerrain {
        &self.terrain
    }

    /// The tile side.
    #[must_use]
    pub fn tile(&self) -> f32 {
        self.tile
    }

    /// The tile under `(x, z)`, or `None` outside the grid (or at a NaN).
    #[inline]
    #[must_use]
    pub fn locate(&self, x: f32, z: f32) -> Option<TileCell> {
        let fx = (x - self.x0) * self.inv_tile;
        let fz = (z - self.z0) * self.inv_tile;
        // Also false for NaN.
        if !(fx >= 0.0 && fz >= 0.0 && fx < self.nx as f32 && fz < self.nz as f32) {
            return None;
        }
        let (ix, iz) = (
            (fx as usize).min(self.nx - 1),
            (fz as usize).min(self.nz - 1),
        );
        let (rx, rz) = (fx - ix as f32, fz - iz as f32);
        let edge = 1.0 + rx.min(1.0 - rx).min(rz).min(1.0 - rz).max(0.0);
        Some(TileCell {
            ix,
            iz,
            edge: edge * self.tile,
        })
    }

    /// The upper bound of `h` over the tile under `(x, z)` (the global one outside the grid).
    #[must_use]
    pub fn top_at(&self, x: f32, z: f32) -> f32 {
        match self.locate(x, z) {
            Some(c) => self.tops[c.iz * self.nx + c.ix],
            None => self.terrain.max_height(),
        }
    }

    /// The upper bound of `|∇h|` over the 3 × 3 tiles around `(x, z)` (the global `L`
    /// outside the grid and at its border).
    #[must_use]
    pub fn slope_at(&self, x: f32, z: f32) -> f32 {
        let inv = match self.locate(x, z) {
            Some(c) => self.tiles[c.iz * self.nx + c.ix].inv_slope,
            None => return self.terrain.lipschitz(),
        };
        (1.0 / (inv * inv) - 1.0).max(0.0).sqrt()
    }

    /// A distance bound at `p` at least `d` (the terrain's own bound there): `d` raised by the
    /// local bounds of the module docs. `height` is `h(p)` if known (else `None`). A NaN `d`
    /// stays NaN; below the ground, or outside the grid, `d` is returned as it is. Never more
    /// than `y − h(p)` above the ground.
    #[inline]
    #[must_use]
    pub fn refine(&self, p: Vec3, d: f32, height: Option<f32>) -> f32 {
        match self.locate(p.x, p.z) {
            Some(cell) => self.refine_in(cell, p, d, height),
            None => d,
        }
    }

    /// [`LocalBounds::refine`] with the tile under `p` already located.
    #[inline]
    #[must_use]
    pub fn refine_in(&self, cell: TileCell, p: Vec3, d: f32, height: Option<f32>) -> f32 {
        if d.is_nan() {
            return d;
        }
        let t = self.tiles[cell.iz * self.nx + cell.ix];
        let edge = cell.edge;
        let mut best = d;
        if p.y > t.top {
            best = best.max((p.y - t.top).min(edge));
        }
        if let Some(h) = height {
            if p.y > h {
                best = best.max(((p.y - h) * t.inv_slope).min(edge));
            }
        }
        best
    }
}

/// A tile of a [`LocalBounds`] grid under a point ([`LocalBounds::locate`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TileCell {
    ix: usize,
    iz: usize,
    /// The horizontal distance from the point to the edge of the 3 × 3 tiles around it.
    edge: f32,
}

/// `(upper bound of h, upper bound of |∇h|)` over the world box `x × z`.
fn tile_bounds(terrain: &FbmTerrain, x: (f64, f64), z: (f64, f64)) -> (f32, f32) {
    let fbm = terrain.fbm();
    let step = fbm.rotation * fbm.lacunarity;
    let (m00, m10) = (f64::from(step.x_axis.x), f64::from(step.x_axis.y));
    let (m01, m11) = (f64::from(step.y_axis.x), f64::from(step.y_axis.y));
    let freq = f64::from(fbm.frequency);
    let mut corners =
        [(x.0, z.0), (x.1, z.0), (x.0, z.1), (x.1, z.1)].map(|(a, b)| (a * freq, b * freq));
    let mut amplitude = f64::from(fbm.amplitude);
    let mut frequency = freq;
    let (mut top, mut slope) = (0.0_f64, 0.0_f64);
    for _ in 0..fbm.octaves {
        let (mut lx, mut lz) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
        for &(a, b) in &corners {
            lx = (lx.0.min(a), lx.1.max(a));
            lz = (lz.0.min(b), lz.1.max(b));
        }
        // The f32 walk's rounding: far below 1e-5 of |q| after 12 octaves.
        let reach = lx.0.abs().max(lx.1.abs()).max(lz.0.abs()).max(lz.1.abs());
        let margin = 1e-4 + 1e-5 * reach;
        let (v, g) = octave_box_bounds(
            (lx.0 - margin, lx.1 + margin),
            (lz.0 - margin, lz.1 + margin),
        );
        top += amplitude * v;
        slope += amplitude * frequency * g;
        amplitude *= f64::from(fbm.gain);
        frequency *= f64::from(fbm.lacunarity);
        corners = corners.map(|(a, b)| (m00 * a + m01 * b, m10 * a + m11 * b));
    }
    let top = (f64::from(terrain.base()) + top) as f32 + HEIGHT_MARGIN;
    let slope = (slope * (1.0 + 1e-5)) as f32;
    (
        top.min(terrain.max_height() + HEIGHT_MARGIN),
        slope.min(terrain.lipschitz()),
    )
}
