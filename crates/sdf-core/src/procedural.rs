//! Procedural materials (outlook "Teil 2": *bessere Materialien: Holz, Leder, Marmor, Blech,
//! Plastik*), and the 3D value noise they and the clouds ([`crate::volume`]) are made of.
//!
//! Each material is a small function of the shading point `p` and the geometric normal `n`
//! that returns the PBR surface parameters ([`Surface`]: albedo, roughness, metallic, normal)
//! which Cook-Torrance ([`crate::lighting::cook_torrance`]) then lights:
//!
//! ```text
//! wood     r = |(p − o).xz| + 0.12 · fbm(2 q);  ring = ½ − ½ cos(2π · rings · r)
//!          albedo = mix(light, dark, ring^3),     roughness 0.55 … 0.7
//! marble   v = ½ + ½ sin(4 q.x + 6 · fbm(q));    albedo = mix(vein, white, v^0.35)
//! brushed  s = fbm(q.x, 60 q.y, 60 q.z)  (stretched: streaks along x)
//!          roughness = 0.38 + 0.2 s,  metallic 1
//! plastic  albedo as given, roughness 0.25, metallic 0 (a smooth dielectric)
//! leather  h = fbm(14 q) (the height of the grain);  n' = normalize(n − β (∇h − (∇h·n) n))
//! ```
//!
//! `q = (p − origin) · scale`. The bump normal tilts `n` by the tangential part of the
//! height's gradient; `|∇h| <= L` ([`fbm3_lipschitz`]), so the tilt is at most
//! `atan(β L)` ([`Procedural::max_bump_angle`]). Materials without a pattern
//! (`Material::procedural == None`) never reach this module.
//!
//! **3D value noise** ([`value_noise3`]): a hash gives a value in `[-1, 1)` at every integer
//! lattice point; the eight corners of a cell are blended trilinearly with the quintic fade,
//! as [`crate::noise::value_noise`] does in 2D. Each partial derivative is at most
//! `2 · 15/8`, so `|∇n| <= 2 · 15/8 · √3` ([`NOISE3_GRADIENT_BOUND`]).

use glam::Vec3;

use crate::accel::textbook;
use crate::noise::fade;
use crate::packet::Vec3x8;
use crate::scene::Material;
use crate::volume_x8::fbm3_x8;

/// Largest `|∇n|` of [`value_noise3`]: `2 · 15/8 · √3 ≈ 6.50`.
pub const NOISE3_GRADIENT_BOUND: f32 = 2.0 * 1.875 * 1.732_050_8;

/// The per-axis multipliers of [`hash3`].
const HASH_X: u32 = 0x8da6_b343;
const HASH_Y: u32 = 0xd816_3841;
const HASH_Z: u32 = 0xcb1a_b31f;

/// A deterministic hash of the lattice point `(x, y, z)` to a value in `[-1, 1)`.
#[inline]
#[must_use]
pub fn hash3(x: i32, y: i32, z: i32) -> f32 {
    finish_hash(
        (x as u32).wrapping_mul(HASH_X)
            ^ (y as u32).wrapping_mul(HASH_Y)
            ^ (z as u32).wrapping_mul(HASH_Z),
    )
}

/// The mixing rounds of [`hash3`] after the per-axis products are combined.
#[inline]
fn finish_hash(mut h: u32) -> f32 {
    h ^= h >> 15;
    h = h.wrapping_mul(0x2c1b_3c6d);
    h ^= h >> 12;
    h = h.wrapping_mul(0x297a_2d39);
    h ^= h >> 15;
    (h >> 8) as f32 * (2.0 / 16_777_216.0) - 1.0
}

/// 3D value noise at `p`, in `[-1, 1]`.
#[inline]
#[must_use]
pub fn value_noise3(p: Vec3) -> f32 {
    let i = p.floor();
    let f = p - i;
    let (x, y, z) = (i.x as i32 as u32, i.y as i32 as u32, i.z as i32 as u32);
    // The per-axis products of `hash3`, once per axis instead of once per corner.
    let (hx0, hx1) = (
        x.wrapping_mul(HASH_X),
        x.wrapping_add(1).wrapping_mul(HASH_X),
    );
    let (hy0, hy1) = (
        y.wrapping_mul(HASH_Y),
        y.wrapping_add(1).wrapping_mul(HASH_Y),
    );
    let (hz0, hz1) = (
        z.wrapping_mul(HASH_Z),
        z.wrapping_add(1).wrapping_mul(HASH_Z),
    );
    let u = fade(f.x).0;
    let v = fade(f.y).0;
    let w = fade(f.z).0;
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let h = |a: u32, b: u32, c: u32| finish_hash(a ^ b ^ c);
    let x00 = lerp(h(hx0, hy0, hz0), h(hx1, hy0, hz0), u);
    let x10 = lerp(h(hx0, hy1, hz0), h(hx1, hy1, hz0), u);
    let x01 = lerp(h(hx0, hy0, hz1), h(hx1, hy0, hz1), u);
    let x11 = lerp(h(hx0, hy1, hz1), h(hx1, hy1, hz1), u);
    lerp(lerp(x00, x10, v), lerp(x01, x11, v), w)
}

/// Offset between octaves of [`fbm3`] so their lattices do not line up.
const OCTAVE_SHIFT: Vec3 = Vec3::new(17.13, 31.71, 5.37);

/// Fractal sum of `octaves` of [`value_noise3`] (lacunarity 2, gain ½), normalised to
/// `[-1, 1]` (divided by the sum of the amplitudes).
#[inline]
#[must_use]
pub fn fbm3(p: Vec3, octaves: u32) -> f32 {
    let mut q = p;
    let mut a = 1.0;
    let mut sum = 0.0;
    let mut norm = 0.0;
    for _ in 0..octaves.max(1) {
        sum += a * value_noise3(q);
        norm += a;
        a *= 0.5;
        q = q * 2.0 + OCTAVE_SHIFT;
    }
    sum / norm
}

/// Lipschitz bound of [`fbm3`] with `octaves` octaves: `Σ ½ⁱ 2ⁱ / Σ ½ⁱ · NOISE3_GRADIENT_BOUND`.
#[must_use]
pub fn fbm3_lipschitz(octaves: u32) -> f32 {
    let n = octaves.max(1);
    let norm: f32 = (0..n).map(|i| 0.5_f32.powi(i as i32)).sum();
    n as f32 / norm * NOISE3_GRADIENT_BOUND
}

/// The procedural patterns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ProceduralKind {
    /// Growth rings around the local y axis, disturbed by noise.
    Wood,
    /// White stone with dark veins: a sine of position, turbulated by fbm.
    Marble,
    /// Metal with fine streaks along x (noise stretched 60:1) in its roughness.
    BrushedMetal,
    /// A smooth dielectric in the material's own colour.
    Plastic,
    /// Dark brown, rough, with a bump-mapped grain.
    Leather,
}

impl ProceduralKind {
    /// All kinds, in the order keys cycle them.
    pub const ALL: [ProceduralKind; 5] = [
        ProceduralKind::Wood,
        ProceduralKind::Marble,
        ProceduralKind::BrushedMetal,
        ProceduralKind::Plastic,
        ProceduralKind::Leather,
    ];

    /// The name in the status line and on the command line.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ProceduralKind::Wood => "wood",
            ProceduralKind::Marble => "marble",
            ProceduralKind::BrushedMetal => "brushed-metal",
            ProceduralKind::Plastic => "plastic",
            ProceduralKind::Leather => "leather",
        }
    }

    /// Parse a name; the error lists the known names.
    pub fn parse(name: &str) -> Result<ProceduralKind, String> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                format!("unknown material `{name}` (wood, marble, brushed-metal, plastic, leather)")
            })
    }

    /// The kind after this one in [`ProceduralKind::ALL`], wrapping around.
    #[must_use]
    pub fn next(self) -> ProceduralKind {
        let i = Self::ALL.iter().position(|&k| k == self).unwrap_or(0);
        Self::ALL[(i + 1) % Self::ALL.len()]
    }

    /// The bump strength this kind uses by default (only leather has a grain).
    #[must_use]
    pub const fn default_bump(self) -> f32 {
        match self {
            ProceduralKind::Leather => 0.012,
            _ => 0.0,
        }
    }
}

/// What a pattern says about one shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Base colour, linear RGB in `[0, 1]`.
    pub albedo: Vec3,
    /// PBR roughness in `(0, 1]`.
    pub roughness: f32,
    /// PBR metalness in `[0, 1]`.
    pub metallic: f32,
    /// Unit shading normal (the geometric one, or bumped).
    pub normal: Vec3,
}

impl Surface {
    /// `m` with this surface's albedo, roughness and metallic (no pattern left on it).
    #[inline]
    #[must_use]
    pub fn apply(&self, m: &Material) -> Material {
        Material {
            albedo: self.albedo,
            roughness: self.roughness,
            metallic: self.metallic,
            procedural: None,
            ..*m
        }
    }
}

/// A pattern on a material: its kind, where it is centred and how large it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Procedural {
    /// Which pattern.
    pub kind: ProceduralKind,
    /// The pattern's origin (wood rings circle the vertical axis through it).
    pub origin: Vec3,
    /// Pattern frequency: cells per world unit.
    pub scale: f32,
    /// Base colour (used by plastic, tints the others).
    pub tint: Vec3,
    /// Bump strength β (0: the geometric normal is kept).
    pub bump: f32,
}

/// Octaves of the patterns' noise.
pub const PATTERN_OCTAVES: u32 = 4;
/// Octaves of the leather grain's height.
pub const BUMP_OCTAVES: u32 = 3;
/// Frequency of the leather grain relative to the pattern scale.
pub const BUMP_FREQUENCY: f32 = 14.0;
/// Step of the central differences of the bump height (in pattern units).
const BUMP_H: f32 = 2e-3;

/// Wood's ring profile at radius `r` with `rings` rings per unit: `½ − ½ cos(2π rings r)`,
/// periodic in `r` with period `1 / rings`, in `[0, 1]`.
#[inline]
#[must_use]
pub fn wood_ring(r: f32, rings: f32) -> f32 {
    0.5 - 0.5 * (std::f32::consts::TAU * rings * r).cos()
}

/// Rings per pattern unit of [`ProceduralKind::Wood`].
pub const WOOD_RINGS: f32 = 6.0;

impl Procedural {
    /// The pattern `kind` at `origin`, `scale` cells per unit, tinted `tint`, with the kind's
    /// default bump.
    #[must_use]
    pub const fn new(kind: ProceduralKind, origin: Vec3, scale: f32, tint: Vec3) -> Procedural {
        Procedural {
            kind,
            origin,
            scale,
            tint,
            bump: kind.default_bump(),
        }
    }

    /// Check every field; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        if !self.origin.is_finite() {
            return Err("procedural origin must be finite".into());
        }
        if !(self.scale > 0.0 && self.scale.is_finite()) {
            return Err(format!(
                "procedural scale must be positive, got {}",
                self.scale
            ));
        }
        if !(self.tint.is_finite()
            && self.tint.min_element() >= 0.0
            && self.tint.max_element() <= 1.0)
        {
            return Err("procedural tint must be in [0, 1]".into());
        }
        if !(self.bump >= 0.0 && self.bump <= 1.0) {
            return Err(format!(
                "procedural bump must be in [0, 1], got {}",
                self.bump
            ));
        }
        Ok(())
    }

    /// Largest angle (radians) between the bumped and the geometric normal: `atan(β L)`,
    /// `L` the Lipschitz bound of the grain's height in world units.
    #[must_use]
    pub fn max_bump_angle(&self) -> f32 {
        let l = fbm3_lipschitz(BUMP_OCTAVES) * BUMP_FREQUENCY * self.scale;
        (self.bump * l).atan()
    }

    /// The grain height `h(p)` of the bump map (in `[-1, 1]`).
    #[inline]
    #[must_use]
    pub fn bump_height(&self, p: Vec3) -> f32 {
        fbm3(
            (p - self.origin) * (self.scale * BUMP_FREQUENCY),
            BUMP_OCTAVES,
        )
    }

    /// `n` tilted by the tangential gradient of [`Procedural::bump_height`] times `bump`
    /// (central differences, 6 noise evaluations); `n` itself when `bump` is 0.
    #[inline]
    #[must_use]
    pub fn bumped_normal(&self, p: Vec3, n: Vec3) -> Vec3 {
        if !(self.bump > 0.0) {
            return n;
        }
        let heights = self.bump_samples(p).map(|q| self.bump_height(q));
        self.normal_from_heights(n, &heights)
    }

    /// Where [`Procedural::bumped_normal`]'s central differences sample the height: `p ± h e`
    /// for `e` = x, y, z in that order.
    #[inline]
    fn bump_samples(&self, p: Vec3) -> [Vec3; 6] {
        let h = BUMP_H / self.scale;
        let (x, y, z) = (Vec3::X * h, Vec3::Y * h, Vec3::Z * h);
        [p + x, p - x, p + y, p - y, p + z, p - z]
    }

    /// The bumped normal from the heights at [`Procedural::bump_samples`].
    #[inline]
    fn normal_from_heights(&self, n: Vec3, heights: &[f32; 6]) -> Vec3 {
        let h = BUMP_H / self.scale;
        let d = |i: usize| (heights[2 * i] - heights[2 * i + 1]) / (2.0 * h);
        let g = Vec3::new(d(0), d(1), d(2));
        let tangential = g - g.dot(n) * n;
        (n - self.bump * tangential).normalize_or(n)
    }

    /// The grain height at `p` and the bumped normal there, as [`Procedural::bump_height`]
    /// and [`Procedural::bumped_normal`] give them bit for bit, with the seven heights in the
    /// lanes of one [`fbm3_x8`]; `None` without a bump or under [`textbook`] (the plain
    /// functions then).
    #[inline]
    #[must_use]
    pub fn bumped_x8(&self, p: Vec3, n: Vec3) -> Option<(f32, Vec3)> {
        if textbook() || !(self.bump > 0.0) {
            return None;
        }
        let s = self.bump_samples(p);
        let points = [p, s[0], s[1], s[2], s[3], s[4], s[5], p];
        let scale = self.scale * BUMP_FREQUENCY;
        let q = Vec3x8::from_lanes(&points.map(|x| (x - self.origin) * scale));
        let h = fbm3_x8(q, BUMP_OCTAVES).to_array();
        let heights = [h[1], h[2], h[3], h[4], h[5], h[6]];
        Some((h[0], self.normal_from_heights(n, &heights)))
    }

    /// The surface parameters at `p` with geometric normal `n`.
    #[inline]
    #[must_use]
    pub fn surface(&self, p: Vec3, n: Vec3) -> Surface {
        let q = (p - self.origin) * self.scale;
        let noise = self.noise_points(q).map(
            |(x, octaves)| {
                if octaves > 0 {
                    fbm3(x, octaves)
                } else {
                    0.0
                }
            },
        );
        self.surface_from(p, n, q, noise, self.bumped_x8(p, n))
    }

    /// [`Procedural::surface`] at eight points, each lane's bit for bit: the pattern's noise
    /// (wood's two fbm, marble's and brushed metal's one) of the eight points in the lanes of
    /// one [`fbm3_x8`] each. `None` under [`textbook`] (the plain function then).
    #[must_use]
    pub fn surfaces_x8(&self, p: &[Vec3; 8], n: &[Vec3; 8]) -> Option<[Surface; 8]> {
        if textbook() {
            return None;
        }
        let q = p.map(|p| (p - self.origin) * self.scale);
        let at = q.map(|q| self.noise_points(q));
        let mut noise = [[0.0_f32; 2]; 8];
        for j in 0..2 {
            let octaves = at[0][j].1;
            if octaves > 0 {
                let x = Vec3x8::from_lanes(&std::array::from_fn(|i| at[i][j].0));
                for (v, f) in noise.iter_mut().zip(fbm3_x8(x, octaves).to_array()) {
                    v[j] = f;
                }
            }
        }
        Some(std::array::from_fn(|i| {
            self.surface_from(p[i], n[i], q[i], noise[i], self.bumped_x8(p[i], n[i]))
        }))
    }

    /// Where the pattern at `q` (pattern space) samples [`fbm3`], and with how many octaves
    /// (0: not at all): wood's rings and grain, marble's turbulence, brushed metal's
    /// streaks; plastic and leather (its grain is the bump's) none.
    #[inline]
    fn noise_points(&self, q: Vec3) -> [(Vec3, u32); 2] {
        let none = (Vec3::ZERO, 0);
        match self.kind {
            ProceduralKind::Wood => [
                (q * 2.0, PATTERN_OCTAVES),
                (Vec3::new(q.x * 3.0, q.y * 40.0, q.z * 3.0), 2),
            ],
            ProceduralKind::Marble => [(q, PATTERN_OCTAVES), none],
            ProceduralKind::BrushedMetal => [(Vec3::new(q.x, q.y * 60.0, q.z * 60.0), 3), none],
            ProceduralKind::Plastic | ProceduralKind::Leather => [none, none],
        }
    }

    /// The surface at `p` (`q` in pattern space) with geometric normal `n`, given the noise
    /// at [`Procedural::noise_points`] and [`Procedural::bumped_x8`]'s answer.
    #[inline]
    fn surface_from(
        &self,
        p: Vec3,
        n: Vec3,
        q: Vec3,
        noise: [f32; 2],
        bumped: Option<(f32, Vec3)>,
    ) -> Surface {
        let (albedo, roughness, metallic): (Vec3, f32, f32) = match self.kind {
            ProceduralKind::Wood => {
                let r = Vec3::new(q.x, 0.0, q.z).length() + 0.12 * noise[0];
                let ring = wood_ring(r, WOOD_RINGS).powi(3);
                let grain = 0.5 + 0.5 * noise[1];
                let light = Vec3::new(0.62, 0.40, 0.20);
                let dark = Vec3::new(0.30, 0.16, 0.07);
                let albedo = light.lerp(dark, ring) * (0.9 + 0.1 * grain);
                (albedo, 0.55 + 0.15 * ring, 0.0)
            }
            ProceduralKind::Marble => {
                let v = 0.5 + 0.5 * (4.0 * q.x + 6.0 * noise[0]).sin();
                let vein = Vec3::new(0.22, 0.22, 0.26);
                let white = Vec3::new(0.92, 0.91, 0.88);
                (vein.lerp(white, v.max(0.0).powf(0.35)), 0.18, 0.0)
            }
            ProceduralKind::BrushedMetal => {
                let s = noise[0];
                let albedo = Vec3::new(0.91, 0.92, 0.92) * (0.95 + 0.05 * s);
                (albedo, 0.38 + 0.2 * s, 1.0)
            }
            ProceduralKind::Plastic => (self.tint, 0.25, 0.0),
            ProceduralKind::Leather => {
                let h = bumped.map_or_else(|| self.bump_height(p), |(h, _)| h);
                let albedo = Vec3::new(0.30, 0.16, 0.08) * (0.8 + 0.2 * h);
                (albedo, 0.72 - 0.1 * h, 0.0)
            }
        };
        let tint = if self.kind == ProceduralKind::Plastic {
            Vec3::ONE
        } else {
            Vec3::ONE.lerp(self.tint, 0.25)
        };
        Surface {
            albedo: (albedo * tint).clamp(Vec3::ZERO, Vec3::ONE),
            roughness: roughness.clamp(0.02, 1.0),
            metallic: metallic.clamp(0.0, 1.0),
            normal: bumped.map_or_else(|| self.bumped_normal(p, n), |(_, n)| n),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points() -> impl Iterator<Item = (Vec3, Vec3)> {
        (0..400).map(|i| {
            let f = i as f32;
            let p = Vec3::new(
                (f * 0.37).sin() * 3.0,
                (f * 0.11).cos() * 2.0,
                f * 0.013 - 2.0,
            );
            let n = Vec3::new((f * 1.3).sin(), (f * 0.7).cos(), (f * 2.1).sin() + 0.1).normalize();
            (p, n)
        })
    }

    fn all() -> impl Iterator<Item = Procedural> {
        ProceduralKind::ALL.into_iter().map(|k| Procedural {
            bump: 0.05,
            ..Procedural::new(k, Vec3::new(0.5, 0.0, -1.0), 1.5, Vec3::new(0.8, 0.1, 0.1))
        })
    }

    #[test]
    fn noise_is_in_range_deterministic_and_within_its_lipschitz_bound() {
        let l = fbm3_lipschitz(4);
        let mut lo: f32 = 1.0;
        let mut hi: f32 = -1.0;
        for (p, n) in points() {
            let v = fbm3(p * 3.0, 4);
            assert_eq!(v, fbm3(p * 3.0, 4));
            assert!((-1.0..=1.0).contains(&v));
            lo = lo.min(v);
            hi = hi.max(v);
            let h = 1e-2;
            let slope = (fbm3(p * 3.0 + n * h, 4) - v).abs() / h;
            assert!(slope <= l, "{slope} > {l}");
            let n3 = value_noise3(p * 5.0);
            assert!((-1.0..=1.0).contains(&n3));
        }
        assert!(hi - lo > 0.5, "the noise varies: {lo}..{hi}");
    }

    #[test]
    fn value_noise3_blends_the_corner_hashes() {
        // At lattice points the noise is the hash itself; the factored hashing agrees.
        for (x, y, z) in [(0, 0, 0), (3, -7, 12), (-1, -1, -1), (100_000, 5, -99_999)] {
            let p = Vec3::new(x as f32, y as f32, z as f32);
            assert_eq!(value_noise3(p), hash3(x, y, z));
        }
        // Half-way along x between two lattice points: the mean of the two hashes.
        let mid = value_noise3(Vec3::new(2.5, 1.0, -4.0));
        assert!((mid - 0.5 * (hash3(2, 1, -4) + hash3(3, 1, -4))).abs() < 1e-6);
    }

    #[test]
    fn every_pattern_is_deterministic_and_in_range() {
        for m in all() {
            for (p, n) in points() {
                let s = m.surface(p, n);
                assert_eq!(s, m.surface(p, n), "{:?}", m.kind);
                assert!(s.albedo.min_element() >= 0.0 && s.albedo.max_element() <= 1.0);
                assert!(s.roughness > 0.0 && s.roughness <= 1.0, "{:?}", m.kind);
                assert!((0.0..=1.0).contains(&s.metallic));
                assert!((s.normal.length() - 1.0).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn the_bumped_normal_is_unit_and_tilted_by_a_bounded_angle() {
        let m = Procedural::new(ProceduralKind::Leather, Vec3::ZERO, 1.0, Vec3::ONE);
        let max = m.max_bump_angle();
        assert!(max > 0.0 && max < 1.5);
        let mut largest: f32 = 0.0;
        for (p, n) in points() {
            let b = m.bumped_normal(p, n);
            assert!((b.length() - 1.0).abs() < 1e-5);
            let angle = b.dot(n).clamp(-1.0, 1.0).acos();
            assert!(angle <= max + 1e-3, "{angle} > {max}");
            largest = largest.max(angle);
        }
        eprintln!(
            "largest tilt {:.1}° of the bound {:.1}°",
            largest.to_degrees(),
            max.to_degrees()
        );
        assert!(largest > 0.05, "the bump tilts the normal: {largest}");
        let flat = Procedural { bump: 0.0, ..m };
        for (p, n) in points() {
            assert_eq!(flat.bumped_normal(p, n), n);
        }
    }

    #[test]
    fn the_bump_in_lanes_equals_the_plain_functions_bit_for_bit() {
        let far = Procedural {
            origin: Vec3::new(3e5, -2e4, 7.0),
            ..Procedural::new(ProceduralKind::Leather, Vec3::ZERO, 1.0, Vec3::ONE)
        };
        let mut checked = 0;
        for m in all().chain([far]) {
            for (p, n) in points() {
                let (h, b) = m.bumped_x8(p, n).expect("a bump");
                assert_eq!(h.to_bits(), m.bump_height(p).to_bits(), "{:?} {p}", m.kind);
                let want = m.bumped_normal(p, n);
                assert_eq!(
                    b.to_array().map(f32::to_bits),
                    want.to_array().map(f32::to_bits)
                );
                checked += 1;
            }
            let flat = Procedural { bump: 0.0, ..m };
            assert_eq!(flat.bumped_x8(Vec3::ONE, Vec3::Y), None);
        }
        assert_eq!(checked, 6 * 400);
    }

    #[test]
    fn patterns_in_lanes_equal_the_plain_surface_bit_for_bit() {
        let bits = |s: &Surface| {
            let v = |v: Vec3| v.to_array().map(f32::to_bits);
            (
                v(s.albedo),
                s.roughness.to_bits(),
                s.metallic.to_bits(),
                v(s.normal),
            )
        };
        // Near and far from the pattern's origin (where `fbm3_x8` goes lane by lane), with
        // and without a bump; one packet with NaN and infinite lanes.
        let far = all().map(|m| Procedural {
            origin: Vec3::new(3e5, -2e4, 7.0),
            bump: 0.0,
            ..m
        });
        let points: Vec<(Vec3, Vec3)> = points().collect();
        let mut packets: Vec<[(Vec3, Vec3); 8]> = points
            .chunks_exact(8)
            .map(|c| std::array::from_fn(|i| c[i]))
            .collect();
        let mut odd = packets[3];
        for (i, v) in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1e30]
            .iter()
            .enumerate()
        {
            odd[2 * i].0[i % 3] = *v;
        }
        packets.push(odd);
        let mut checked = 0;
        for m in all().chain(far) {
            for packet in &packets {
                let (p, n) = (packet.map(|x| x.0), packet.map(|x| x.1));
                let lanes = m.surfaces_x8(&p, &n).expect("not textbook");
                for i in 0..8 {
                    let want = m.surface(p[i], n[i]);
                    assert_eq!(bits(&lanes[i]), bits(&want), "{:?} {}", m.kind, p[i]);
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 10 * 51 * 8);
    }

    #[test]
    fn wood_rings_are_periodic_in_radius() {
        let period = 1.0 / WOOD_RINGS;
        for i in 0..200 {
            let r = i as f32 * 0.0137;
            for k in 1..4 {
                let d = wood_ring(r + k as f32 * period, WOOD_RINGS) - wood_ring(r, WOOD_RINGS);
                assert!(d.abs() < 1e-4, "r {r}, k {k}: {d}");
            }
            assert!((0.0..=1.0).contains(&wood_ring(r, WOOD_RINGS)));
        }
        // Half a period away the profile is mirrored: a light ring between two dark ones.
        assert!((wood_ring(0.0, WOOD_RINGS) - 0.0).abs() < 1e-6);
        assert!((wood_ring(period / 2.0, WOOD_RINGS) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn patterns_differ_and_kinds_cycle() {
        let p = Vec3::new(0.3, 0.2, 0.1);
        let n = Vec3::Y;
        let a: Vec<Surface> = all().map(|m| m.surface(p, n)).collect();
        for i in 0..a.len() {
            for j in i + 1..a.len() {
                assert_ne!(a[i], a[j]);
            }
        }
        let mut k = ProceduralKind::Wood;
        for _ in 0..5 {
            k = k.next();
        }
        assert_eq!(k, ProceduralKind::Wood);
        assert!(Procedural {
            scale: 0.0,
            ..all().next().unwrap()
        }
        .validate()
        .unwrap_err()
        .contains("scale"));
    }
}
