//! [`cook_torrance`](crate::lighting::cook_torrance) for eight shading points at once, in
//! SIMD lanes.
//!
//! The scalar function stays the definition: each lane repeats its operations in the same
//! order (the same products, quotients, clamps and fall-backs), so lane `i` equals
//! `cook_torrance(n[i], v[i], l[i], albedo[i], roughness[i], metallic[i])` bit for bit, NaN
//! and infinite inputs included (tested below). The material's constants (the clamped albedo,
//! `f0`, `α²`, Schlick's `k`) are worked out per lane by the scalar functions themselves, the
//! split-sum table's look-up by [`specular_albedo_x8`].

use std::f32::consts::PI;

use glam::Vec3;
use wide::CmpGt;

use crate::lighting::{
    ggx_alpha, saturate, saturate_x8, schlick_k_direct, specular_albedo_x8, COS_EPSILON,
    DIELECTRIC_F0,
};
use crate::packet::{Vec3x8, F8, LANES};

/// `clamp_nan_low(x, lo, 1)` lane-wise: `x.min(1)` where `x > lo`, else `lo`.
#[inline]
fn clamp_low8(x: F8, lo: f32) -> F8 {
    let lo = F8::splat(lo);
    x.cmp_gt(lo).blend(x.fast_min(F8::ONE), lo)
}

/// [`half_vector`](crate::lighting::half_vector)`(v, l)` lane-wise, bit for bit: `v` where
/// `|l + v|²` is not in `(1e-12, ∞)`.
#[inline]
#[must_use]
pub fn half_vector_x8(v: Vec3x8, l: Vec3x8) -> Vec3x8 {
    (l + v).normalized_or(v)
}

/// `d_ggx(c, roughness)` lane-wise for `c` in `[0, 1]`, from `α²`.
#[inline]
fn d_ggx8(c: F8, a2: F8) -> F8 {
    let c = saturate_x8(c);
    let denom = c * c * (a2 - F8::ONE) + F8::ONE;
    a2 / (F8::splat(PI) * denom * denom)
}

/// `g1_schlick(x, roughness)` lane-wise, from Schlick's `k`.
#[inline]
fn g1_schlick8(x: F8, k: F8) -> F8 {
    let x = saturate_x8(x);
    x / (x * (F8::ONE - k) + k)
}

/// [`cook_torrance`](crate::lighting::cook_torrance) of eight points: lane `i` equals the
/// scalar function of lane `i`'s inputs bit for bit.
#[must_use]
pub fn cook_torrance_x8(
    n: Vec3x8,
    v: Vec3x8,
    l: Vec3x8,
    albedo: &[Vec3; LANES],
    roughness: &[f32; LANES],
    metallic: &[f32; LANES],
) -> Vec3x8 {
    CookTorranceLanes::new(n, v, albedo, roughness, metallic).eval(l)
}

/// What [`cook_torrance_x8`] needs of eight surface points before the light: the clamped
/// albedo and metalness, `f0`, `α²`, Schlick's `k`, and from the normal and the view `n·v`
/// and the diffuse weight `k_d` (the split-sum table's look-up), worked out once for every
/// light.
#[derive(Clone, Copy, Debug)]
pub struct CookTorranceLanes {
    n: Vec3x8,
    v: Vec3x8,
    n_dot_v: F8,
    albedo: Vec3x8,
    f0: Vec3x8,
    a2: F8,
    k: F8,
    k_d: Vec3x8,
}

impl CookTorranceLanes {
    /// The lanes' constants at normals `n` seen from `v`, the material's per lane by the
    /// scalar functions.
    #[must_use]
    pub fn new(
        n: Vec3x8,
        v: Vec3x8,
        albedo: &[Vec3; LANES],
        roughness: &[f32; LANES],
        metallic: &[f32; LANES],
    ) -> CookTorranceLanes {
        let albedo: [Vec3; LANES] = albedo.map(|a| a.max(Vec3::ZERO).min(Vec3::ONE));
        let metallic: [f32; LANES] = metallic.map(saturate);
        let f0: [Vec3; LANES] =
            std::array::from_fn(|i| Vec3::splat(DIELECTRIC_F0).lerp(albedo[i], metallic[i]));
        let f0 = Vec3x8::from_lanes(&f0);
        let n_dot_v = clamp_low8(n.dot(v), COS_EPSILON);
        let e_spec = specular_albedo_x8(n_dot_v, roughness, f0);
        let k_d = (Vec3x8::splat(Vec3::ONE) - e_spec) * (F8::ONE - F8::from(metallic));
        CookTorranceLanes {
            n,
            v,
            n_dot_v,
            albedo: Vec3x8::from_lanes(&albedo),
            f0,
            a2: F8::from(roughness.map(|r| {
                let a = ggx_alpha(r);
                a * a
            })),
            k: F8::from(roughness.map(schlick_k_direct)),
            k_d,
        }
    }

    /// The BRDF term toward the light `l`.
    #[must_use]
    pub fn eval(&self, l: Vec3x8) -> Vec3x8 {
        let (zero, one) = (F8::ZERO, F8::ONE);
        let (n, v, n_dot_v) = (self.n, self.v, self.n_dot_v);
        let (a2, k, f08) = (self.a2, self.k, self.f0);
        let n_dot_l = n.dot(l);
        let lit = n_dot_l.cmp_gt(zero);
        let n_dot_l = n_dot_l.fast_min(one);
        let h = half_vector_x8(v, l);
        let v_dot_h = saturate_x8(v.dot(h));
        // `fresnel_schlick(v·h, f0)`.
        let m = one - saturate_x8(v_dot_h);
        let m2 = m * m;
        let f = f08 + (Vec3x8::splat(Vec3::ONE) - f08) * (m2 * m2 * m);
        // `d_ggx_vectors(n, h, roughness)`: the precise form where `n·h > 0` and its
        // denominator is positive, `d_ggx` otherwise.
        let c = n.dot(h);
        let facing = c.cmp_gt(zero);
        let c = c.fast_min(one);
        let cross = Vec3x8 {
            x: n.y * h.z - h.y * n.z,
            y: n.z * h.x - h.z * n.x,
            z: n.x * h.y - h.x * n.y,
        };
        let s2 = cross.dot(cross).fast_min(one);
        let denom = c * c * a2 + s2;
        let precise = facing & denom.cmp_gt(zero);
        let d = precise.blend(
            a2 / (F8::splat(PI) * denom * denom),
            d_ggx8(facing.blend(c, zero), a2),
        );
        let g = g1_schlick8(n_dot_v, k) * g1_schlick8(n_dot_l, k);
        let cos_l = n_dot_l.fast_max(F8::splat(COS_EPSILON));
        let specular = f * (d * g / (F8::splat(4.0) * n_dot_v * cos_l));
        let pi = F8::splat(PI);
        let diffuse = self.k_d * self.albedo;
        let out = Vec3x8 {
            x: diffuse.x / pi,
            y: diffuse.y / pi,
            z: diffuse.z / pi,
        } + specular;
        let out = out * (n_dot_l * pi);
        Vec3x8 {
            x: lit.blend(out.x, zero),
            y: lit.blend(out.y, zero),
            z: lit.blend(out.z, zero),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lighting::cook_torrance;

    /// A repeatable stream of values in `[0, 1)`.
    fn stream(mut seed: u32) -> impl FnMut() -> f32 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            (seed >> 8) as f32 / 16_777_216.0
        }
    }

    fn same(a: Vec3, b: Vec3) -> bool {
        let bits = |x: f32, y: f32| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
        bits(a.x, b.x) && bits(a.y, b.y) && bits(a.z, b.z)
    }

    /// Eight random cases per packet: unit vectors (some near the horizon, some exactly
    /// opposite), and now and then a NaN, infinite or zero component, out-of-range albedo,
    /// roughness and metalness.
    #[test]
    fn lanes_equal_the_scalar_function_bit_for_bit() {
        let mut r = stream(0x1234_5678);
        let specials = [
            f32::NAN,
            f32::INFINITY,
            -f32::INFINITY,
            0.0,
            -0.0,
            1e-20,
            2.0,
            -1.0,
        ];
        let unit = |r: &mut dyn FnMut() -> f32| {
            Vec3::new(r() * 2.0 - 1.0, r() * 2.0 - 1.0, r() * 2.0 - 1.0).normalize_or(Vec3::Y)
        };
        let (mut lit, mut checked) = (0, 0);
        for round in 0..20_000 {
            let mut lanes = [(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 0.0, 0.0); LANES];
            for lane in lanes.iter_mut() {
                let n = unit(&mut r);
                let mut v = unit(&mut r);
                let mut l = unit(&mut r);
                if r() < 0.3 {
                    v = (v + n).normalize_or(n); // facing the viewer
                    l = (l + n * 1.2).normalize_or(n);
                }
                if r() < 0.02 {
                    l = -v; // the half vector's fall-back
                }
                if r() < 0.02 {
                    l = (l - n * n.dot(l)).normalize_or(l); // on the horizon
                }
                let mut albedo = Vec3::new(r() * 1.4 - 0.2, r(), r() * 1.2);
                let mut rough = r() * 1.2 - 0.1;
                let mut metal = r() * 1.2 - 0.1;
                let (mut n, mut v, mut l) = (n, v, l);
                if round % 7 == 0 {
                    let s = specials[(r() * 8.0) as usize % 8];
                    match (r() * 9.0) as usize {
                        0 => n.x = s,
                        1 => v.y = s,
                        2 => l.z = s,
                        3 => albedo.y = s,
                        4 => rough = s,
                        5 => metal = s,
                        6 => n = Vec3::splat(s),
                        7 => l = Vec3::splat(s),
                        _ => v = Vec3::splat(s),
                    }
                }
                *lane = (n, v, l, albedo, rough, metal);
            }
            let got = cook_torrance_x8(
                Vec3x8::from_lanes(&lanes.map(|c| c.0)),
                Vec3x8::from_lanes(&lanes.map(|c| c.1)),
                Vec3x8::from_lanes(&lanes.map(|c| c.2)),
                &lanes.map(|c| c.3),
                &lanes.map(|c| c.4),
                &lanes.map(|c| c.5),
            )
            .to_lanes();
            for (g, (n, v, l, a, ro, m)) in got.iter().zip(lanes) {
                let want = cook_torrance(n, v, l, a, ro, m);
                assert!(
                    same(*g, want),
                    "n {n} v {v} l {l} albedo {a} r {ro} m {m}: {g} != {want}"
                );
                checked += 1;
                lit += usize::from(want.max_element() > 0.0);
            }
        }
        // Most cases are lit, some are not: both sides are exercised.
        assert!(lit > checked / 4 && lit < checked, "{lit} of {checked}");
    }
}
