//! Lighting models (slide ⑥ "Beleuchtungsmodelle"): Lambert, Blinn-Phong and a
//! physically based Cook-Torrance BRDF (GGX, Smith/Schlick-GGX, Fresnel-Schlick), plus the
//! display transforms (Reinhard tone mapping, gamma).
//!
//! ## Conventions
//!
//! * `n` is the **unit** surface normal, `v` the **unit** direction from the surface point
//!   **to the viewer** (`-ray.dir` for a primary hit), `l` the **unit** direction from the
//!   surface point **to the light**. All dot products are clamped where the formula needs it;
//!   callers do not clamp.
//! * Every function returns a **factor to multiply by the light's colour × intensity**
//!   (its irradiance at normal incidence). The scale is irradiance-normalised: a white
//!   Lambert surface facing a unit light returns exactly 1. The physically based
//!   [`cook_torrance`] therefore returns `π · f_r · max(n·l, 0)` (the BRDF `f_r` times the
//!   cosine, times `π`), so a rough white dielectric (`metallic = 0`) is close to
//!   [`lambert`] and the two models can be swapped in a scene without re-tuning the lights.
//! * No function returns NaN for unit inputs (or for NaN inputs: a NaN cosine counts as 0,
//!   a NaN roughness as the minimum roughness, a NaN colour component as 0).
//!
//! ## What the talk's demos did differently
//!
//! One demo built the half vector as `normalize(ro + lDir)` (the camera *position*, not the
//! direction to the viewer): here [`half_vector`] is `normalize(l + v)`. The demos used the
//! LearnOpenGL form of Cook-Torrance with `k_d = 1 - F(v·h)`; that form creates energy at
//! grazing view angles (a white furnace test measures a directional albedo of up to 1.10 at
//! 80° on a smooth white dielectric), so [`cook_torrance`] gives the diffuse term what the
//! specular lobe does not reflect, `k_d = 1 - E_spec(n·v)` ([`specular_albedo`]; see there).

use std::f32::consts::PI;
use std::sync::OnceLock;

use glam::Vec3;
use wide::{CmpEq, CmpGt};

use crate::packet::{Vec3x8, F8};

/// Smallest roughness the GGX terms use: below it the lobe is a near-delta that no finite
/// sampling of lights can show, and `alpha = roughness²` would approach a division by zero.
pub const MIN_ROUGHNESS: f32 = 0.02;

/// Reflectance at normal incidence of a typical dielectric (glass, plastic, paint): `0.04`.
pub const DIELECTRIC_F0: f32 = 0.04;

/// Smallest cosine the Cook-Torrance denominator `4 (n·v)(n·l)` uses.
pub const COS_EPSILON: f32 = 1e-4;

/// Largest Blinn-Phong exponent used; larger (or infinite) values are clamped to it.
pub const MAX_SHININESS: f32 = 1e4;

/// Clamp `x` to `[0, 1]`; NaN becomes 0.
#[inline]
#[must_use]
pub fn saturate(x: f32) -> f32 {
    clamp_nan_low(x, 0.0, 1.0)
}

/// Clamp `x` to `[lo, hi]`, with NaN becoming `lo` (`f32::clamp` would keep the NaN).
#[inline]
#[must_use]
pub fn clamp_nan_low(x: f32, lo: f32, hi: f32) -> f32 {
    if x > lo {
        x.min(hi)
    } else {
        lo
    }
}

/// Replace NaN and negative components by 0 (infinite components are kept).
#[inline]
#[must_use]
pub fn sanitize_colour(c: Vec3) -> Vec3 {
    c.max(Vec3::ZERO)
}

/// Lambert's cosine law (the slide's `N·L`): `max(n·l, 0)`.
///
/// Multiply by the surface colour and the light's colour × intensity for the diffuse term.
#[inline]
#[must_use]
pub fn lambert(n: Vec3, l: Vec3) -> f32 {
    saturate(n.dot(l))
}

/// The Blinn half vector `h = normalize(l + v)`, halfway between the direction to the light
/// and the direction to the viewer.
///
/// When `l + v ≈ 0` (the light exactly behind the surface point as seen from the viewer) the
/// bisector is undefined; the result is then `v`, which does not depend on any normal (so the
/// caller gets `n·h = n·v`, and for Blinn-Phong and Cook-Torrance that case is unlit anyway).
#[inline]
#[must_use]
pub fn half_vector(v: Vec3, l: Vec3) -> Vec3 {
    let s = l + v;
    let len2 = s.length_squared();
    if len2 > 1e-12 && len2.is_finite() {
        s / len2.sqrt()
    } else {
        v
    }
}

/// `shininess` made safe: clamped to `[0, MAX_SHININESS]`, NaN becomes 0.
#[inline]
#[must_use]
pub(crate) fn sanitize_shininess(shininess: f32) -> f32 {
    clamp_nan_low(shininess, 0.0, MAX_SHININESS)
}

/// Blinn-Phong specular highlight (the slide's `(N·H)^shininess`):
/// `max(n·h, 0)^shininess` with `h` = [`half_vector`]`(v, l)`, and `0` when `n·l <= 0`
/// (no highlight on the side facing away from the light).
///
/// The peak (value 1) is where `n = h`, i.e. where `l` is the mirror image of `v` about `n`.
/// Multiply by the specular colour and the light's colour × intensity. `shininess` is clamped
/// to `[0, MAX_SHININESS]` (NaN counts as 0). The talk uses `shininess = 50`.
#[inline]
#[must_use]
pub fn blinn_phong(n: Vec3, v: Vec3, l: Vec3, shininess: f32) -> f32 {
    if !(n.dot(l) > 0.0) {
        return 0.0;
    }
    let n_dot_h = saturate(n.dot(half_vector(v, l)));
    n_dot_h.powf(sanitize_shininess(shininess))
}

/// The energy normalisation of the Blinn-Phong lobe as a BRDF: `(s + 8) / (8π)`, so that
/// `f_r = (s + 8) / (8π) · (n·h)^s` reflects about the same energy for every exponent `s`.
#[inline]
#[must_use]
pub fn blinn_phong_normalisation(shininess: f32) -> f32 {
    (sanitize_shininess(shininess) + 8.0) / (8.0 * PI)
}

/// Energy-normalised Blinn-Phong on this module's scale:
/// `π · (s + 8)/(8π) · (n·h)^s · max(n·l, 0) = (s + 8)/8 · (n·h)^s · max(n·l, 0)`.
///
/// Unlike [`blinn_phong`] (the slide's unnormalised highlight, peak 1 whatever `s`), a higher
/// exponent makes the highlight smaller *and* brighter, as the same reflected energy is
/// concentrated; its directional albedo stays near 1 (a white mirror-like lobe).
#[inline]
#[must_use]
pub fn blinn_phong_normalised(n: Vec3, v: Vec3, l: Vec3, shininess: f32) -> f32 {
    let s = sanitize_shininess(shininess);
    PI * blinn_phong_normalisation(s) * blinn_phong(n, v, l, s) * lambert(n, l)
}

/// The GGX width `alpha = r²` for perceptual roughness `r`, with `r` clamped to
/// `[MIN_ROUGHNESS, 1]` (NaN counts as the minimum).
#[inline]
#[must_use]
pub fn ggx_alpha(roughness: f32) -> f32 {
    let r = clamp_roughness(roughness);
    r * r
}

/// Roughness clamped to `[MIN_ROUGHNESS, 1]`; NaN becomes `MIN_ROUGHNESS`.
#[inline]
#[must_use]
pub fn clamp_roughness(roughness: f32) -> f32 {
    clamp_nan_low(roughness, MIN_ROUGHNESS, 1.0)
}

/// GGX / Trowbridge-Reitz normal distribution:
/// `D = α² / (π ((n·h)² (α² - 1) + 1)²)` with `α = roughness²` ([`ggx_alpha`]).
///
/// `n_dot_h` is clamped to `[0, 1]`. The denominator is at least `π α⁴ > 0` because the
/// roughness is clamped to at least [`MIN_ROUGHNESS`], so `D` is finite (at most `1/(π α²)`).
/// `D` is normalised over the projected hemisphere: `∫ D(h) (n·h) dω_h = 1`.
#[inline]
#[must_use]
pub fn d_ggx(n_dot_h: f32, roughness: f32) -> f32 {
    let a = ggx_alpha(roughness);
    let a2 = a * a;
    let c = saturate(n_dot_h);
    let denom = c * c * (a2 - 1.0) + 1.0;
    a2 / (PI * denom * denom)
}

/// [`d_ggx`] evaluated from the vectors: the denominator `(n·h)² (α² - 1) + 1` is rewritten
/// as `(n·h)² α² + |n × h|²`, which keeps its precision when `n·h ≈ 1` (in f32,
/// `1 - (n·h)²` cancels to a few ulps for smooth surfaces, where `α² ≈ 1.6e-7`, and the
/// highlight of a near-mirror would be noise). `n`, `h` unit; the result is 0 when `n·h <= 0`.
#[inline]
#[must_use]
pub fn d_ggx_vectors(n: Vec3, h: Vec3, roughness: f32) -> f32 {
    let c = n.dot(h);
    if !(c > 0.0) {
        return d_ggx(0.0, roughness);
    }
    let c = c.min(1.0);
    let a = ggx_alpha(roughness);
    let a2 = a * a;
    let s2 = n.cross(h).length_squared().min(1.0);
    let denom = c * c * a2 + s2;
    if !(denom > 0.0) {
        return d_ggx(c, roughness);
    }
    a2 / (PI * denom * denom)
}

/// The Schlick-GGX remapping for *direct* (analytic) lights: `k = (r + 1)² / 8`
/// (Karis 2013; image-based lighting would use `k = α / 2` instead).
#[inline]
#[must_use]
pub fn schlick_k_direct(roughness: f32) -> f32 {
    let r = clamp_roughness(roughness);
    (r + 1.0) * (r + 1.0) / 8.0
}

/// Schlick-GGX masking for one direction: `G1(x) = x / (x (1 - k) + k)`, `x` clamped to
/// `[0, 1]`, `k` from [`schlick_k_direct`] (so `k >= 1/8` and the denominator is positive).
#[inline]
#[must_use]
pub fn g1_schlick(n_dot_x: f32, roughness: f32) -> f32 {
    let k = schlick_k_direct(roughness);
    let x = saturate(n_dot_x);
    x / (x * (1.0 - k) + k)
}

/// Smith's shadowing-masking with Schlick-GGX: `G = G1(n·v) · G1(n·l)`,
/// `G1(x) = x / (x (1 - k) + k)`, `k = (r + 1)² / 8` (the direct-lighting remapping).
/// In `[0, 1]`.
#[inline]
#[must_use]
pub fn g_smith_schlick(n_dot_v: f32, n_dot_l: f32, roughness: f32) -> f32 {
    g1_schlick(n_dot_v, roughness) * g1_schlick(n_dot_l, roughness)
}

/// Schlick's Fresnel approximation: `F = F0 + (1 - F0) (1 - cos θ)⁵`, `cos θ` clamped to
/// `[0, 1]`. `F(1) = F0` (normal incidence), `F(0) = 1` (grazing).
#[inline]
#[must_use]
pub fn fresnel_schlick(cos_theta: f32, f0: Vec3) -> Vec3 {
    let m = 1.0 - saturate(cos_theta);
    let m2 = m * m;
    f0 + (Vec3::ONE - f0) * (m2 * m2 * m)
}

/// Cook-Torrance microfacet BRDF on this module's scale: `π · f_r · max(n·l, 0)` with
///
/// ```text
/// f0       = mix(0.04, albedo, metallic)
/// F        = fresnel_schlick(v·h, f0)
/// f_spec   = D(n·h) G(n·v, n·l) F / (4 (n·v) (n·l))
/// k_d      = (1 - E_spec(n·v, f0)) (1 - metallic)
/// result   = (k_d albedo / π + f_spec) (n·l) π
/// ```
///
/// `D` is [`d_ggx`] (evaluated as [`d_ggx_vectors`] for precision), `G` is
/// [`g_smith_schlick`], `h` is [`half_vector`] and `E_spec` is [`specular_albedo`]. The result
/// is `0` when `n·l <= 0`; `n·v` is clamped to `[COS_EPSILON, 1]` (a view from below the
/// surface, which estimated normals can produce at silhouettes, is treated as grazing) and
/// `n·l` is at least `COS_EPSILON` in the denominator, so the result is finite for all unit
/// inputs. `albedo` is clamped to `[0, 1]` per channel, `metallic` to `[0, 1]`, roughness to
/// `[MIN_ROUGHNESS, 1]`.
///
/// **Diffuse weight.** `k_d = (1 - F)(1 - metallic)` needs *some* Fresnel value for the light
/// that is not reflected specularly. The LearnOpenGL form the talk's demo uses takes
/// `F(v·h)`: at grazing view angles that is small for most light directions while the
/// specular lobe already reflects a large share, so the sum reflects more than arrives (up to
/// 1.10 in the white furnace test). `F(n·v)` never creates energy but, because Smith's `G`
/// loses much of the grazing specular energy, it darkens rims to a few percent. Here `F` is
/// the specular lobe's own directional albedo `E_spec(n·v) = ∫ f_spec (n·l) dω_l`, so a white
/// dielectric reflects exactly what arrives at every angle (diffuse + specular = 1 within the
/// table's accuracy, tested) and a rough one stays close to Lambert. At normal incidence it
/// is `≈ f0`, like the other forms.
#[inline]
#[must_use]
pub fn cook_torrance(
    n: Vec3,
    v: Vec3,
    l: Vec3,
    albedo: Vec3,
    roughness: f32,
    metallic: f32,
) -> Vec3 {
    let n_dot_l = n.dot(l);
    if !(n_dot_l > 0.0) {
        return Vec3::ZERO;
    }
    let n_dot_l = n_dot_l.min(1.0);
    let n_dot_v = clamp_nan_low(n.dot(v), COS_EPSILON, 1.0);
    let h = half_vector(v, l);
    let v_dot_h = saturate(v.dot(h));
    let albedo = albedo.max(Vec3::ZERO).min(Vec3::ONE);
    let metallic = saturate(metallic);

    let f0 = Vec3::splat(DIELECTRIC_F0).lerp(albedo, metallic);
    let f = fresnel_schlick(v_dot_h, f0);
    let d = d_ggx_vectors(n, h, roughness);
    let g = g_smith_schlick(n_dot_v, n_dot_l, roughness);
    let specular = f * (d * g / (4.0 * n_dot_v * n_dot_l.max(COS_EPSILON)));
    let k_d = (Vec3::ONE - specular_albedo(n_dot_v, roughness, f0)) * (1.0 - metallic);
    (k_d * albedo / PI + specular) * (n_dot_l * PI)
}

/// Rows (roughness) and columns (`sqrt(n·v)`) of the [`specular_albedo`] table.
const ALBEDO_LUT_ROUGHNESS: usize = 16;
const ALBEDO_LUT_COS: usize = 32;
/// Stratified GGX samples per table entry, per axis.
const ALBEDO_LUT_SAMPLES: usize = 64;

/// The split-sum table: for each entry, `(A, B)` with `E_spec = f0 A + B`.
struct AlbedoLut {
    entries: Vec<(f32, f32)>,
}

/// `∫ f_spec (n·l) dω_l = f0 A + B` for the Cook-Torrance specular lobe (GGX `D`, Schlick-GGX
/// `G`, Schlick `F`), at `n·v` and roughness `r`, by stratified GGX importance sampling of the
/// half vector in f64 (`tan²θ_h = α² u / (1 - u)`). With that pdf the sample weight is
/// `G (v·h) / ((n·v)(n·h))`; `(1 - (1 - v·h)⁵)` of it goes to `A`, `(1 - v·h)⁵` to `B`.
fn split_sum_integral(n_dot_v: f32, roughness: f32, samples: usize) -> (f64, f64) {
    let nv = f64::from(clamp_nan_low(n_dot_v, COS_EPSILON, 1.0));
    let v = (f64::sqrt(1.0 - nv * nv), nv); // (x, y) in the plane of incidence, n = +y
    let a = f64::from(ggx_alpha(roughness));
    let a2 = a * a;
    let (mut sum_a, mut sum_b) = (0.0_f64, 0.0_f64);
    for i in 0..samples {
        let u = (i as f64 + 0.5) / samples as f64;
        let tan2 = a2 * u / (1.0 - u);
        let cos_h = 1.0 / (1.0 + tan2).sqrt();
        let sin_h = tan2.sqrt() * cos_h;
        for j in 0..samples {
            let phi = std::f64::consts::TAU * (j as f64 + 0.5) / samples as f64;
            let hx = sin_h * phi.cos();
            let v_dot_h = v.0 * hx + v.1 * cos_h;
            if v_dot_h <= 0.0 {
                continue;
            }
            let n_dot_l = 2.0 * v_dot_h * cos_h - v.1;
            if n_dot_l <= 0.0 {
                continue;
            }
            let g = f64::from(g_smith_schlick(nv as f32, n_dot_l as f32, roughness));
            let w = g * v_dot_h / (nv * cos_h);
            let fc = (1.0 - v_dot_h).powi(5);
            sum_a += (1.0 - fc) * w;
            sum_b += fc * w;
        }
    }
    let count = (samples * samples) as f64;
    (sum_a / count, sum_b / count)
}

fn albedo_lut() -> &'static AlbedoLut {
    static LUT: OnceLock<AlbedoLut> = OnceLock::new();
    LUT.get_or_init(|| {
        let mut entries = Vec::with_capacity(ALBEDO_LUT_ROUGHNESS * ALBEDO_LUT_COS);
        for i in 0..ALBEDO_LUT_ROUGHNESS {
            let r = MIN_ROUGHNESS
                + (1.0 - MIN_ROUGHNESS) * i as f32 / (ALBEDO_LUT_ROUGHNESS - 1) as f32;
            for j in 0..ALBEDO_LUT_COS {
                let s = j as f32 / (ALBEDO_LUT_COS - 1) as f32;
                let (a, b) = split_sum_integral(s * s, r, ALBEDO_LUT_SAMPLES);
                entries.push((a as f32, b as f32));
            }
        }
        AlbedoLut { entries }
    })
}

/// Directional albedo of the Cook-Torrance specular lobe, `E_spec = ∫ f_spec (n·l) dω_l`: the
/// fraction of light arriving from all directions that the lobe reflects toward `v`
/// (equivalently, by reciprocity of its terms, the fraction of light from `v` it reflects).
///
/// Linear in `f0` (Schlick's `F` is): `E_spec = f0 A(n·v, r) + B(n·v, r)`, the "split sum".
/// `A` and `B` come from a 16 × 32 table over roughness and `sqrt(n·v)`, integrated once on
/// first use (about 2 million samples) and interpolated bilinearly. In `[0, 1]`; below 1 even
/// for `f0 = 1` because Smith's `G` drops the light that scatters between microfacets.
#[must_use]
pub fn specular_albedo(n_dot_v: f32, roughness: f32, f0: Vec3) -> Vec3 {
    let lut = albedo_lut();
    let x = saturate(n_dot_v).sqrt() * (ALBEDO_LUT_COS - 1) as f32;
    let y = (clamp_roughness(roughness) - MIN_ROUGHNESS) / (1.0 - MIN_ROUGHNESS)
        * (ALBEDO_LUT_ROUGHNESS - 1) as f32;
    let (x0, y0) = (
        (x as usize).min(ALBEDO_LUT_COS - 2),
        (y as usize).min(ALBEDO_LUT_ROUGHNESS - 2),
    );
    let (fx, fy) = (x - x0 as f32, y - y0 as f32);
    let at = |i: usize, j: usize| lut.entries[i * ALBEDO_LUT_COS + j];
    let lerp =
        |p: (f32, f32), q: (f32, f32), t: f32| (p.0 + (q.0 - p.0) * t, p.1 + (q.1 - p.1) * t);
    let lo = lerp(at(y0, x0), at(y0, x0 + 1), fx);
    let hi = lerp(at(y0 + 1, x0), at(y0 + 1, x0 + 1), fx);
    let (a, b) = lerp(lo, hi, fy);
    (f0 * a + Vec3::splat(b)).max(Vec3::ZERO).min(Vec3::ONE)
}

/// [`specular_albedo`] of eight lanes, bit for bit: the table coordinates lane-wise (the
/// roughness row per lane, by the same expression), the four entries of each lane's cell
/// gathered, the bilinear blend and the clamp lane-wise in the same order.
#[must_use]
pub fn specular_albedo_x8(n_dot_v: F8, roughness: &[f32; 8], f0: Vec3x8) -> Vec3x8 {
    let lut = albedo_lut();
    let x = saturate_x8(n_dot_v).sqrt() * F8::splat((ALBEDO_LUT_COS - 1) as f32);
    let xs = x.to_array();
    let (mut fx, mut fy) = ([0.0_f32; 8], [0.0_f32; 8]);
    // The cell's corners: (row, column) = (y0, x0), (y0, x0 + 1), (y0 + 1, x0), (y0 + 1,
    // x0 + 1), each an (A, B) pair.
    let mut a = [[0.0_f32; 8]; 4];
    let mut b = [[0.0_f32; 8]; 4];
    for i in 0..8 {
        let y = (clamp_roughness(roughness[i]) - MIN_ROUGHNESS) / (1.0 - MIN_ROUGHNESS)
            * (ALBEDO_LUT_ROUGHNESS - 1) as f32;
        let (x0, y0) = (
            (xs[i] as usize).min(ALBEDO_LUT_COS - 2),
            (y as usize).min(ALBEDO_LUT_ROUGHNESS - 2),
        );
        (fx[i], fy[i]) = (xs[i] - x0 as f32, y - y0 as f32);
        let row = &lut.entries[y0 * ALBEDO_LUT_COS + x0..];
        let next = &row[ALBEDO_LUT_COS..];
        for (k, e) in [row[0], row[1], next[0], next[1]].into_iter().enumerate() {
            (a[k][i], b[k][i]) = e;
        }
    }
    let entry = |k: usize| (F8::from(a[k]), F8::from(b[k]));
    let lerp = |p: (F8, F8), q: (F8, F8), t: F8| (p.0 + (q.0 - p.0) * t, p.1 + (q.1 - p.1) * t);
    let (fx, fy) = (F8::from(fx), F8::from(fy));
    let lo = lerp(entry(0), entry(1), fx);
    let hi = lerp(entry(2), entry(3), fx);
    let (a, b) = lerp(lo, hi, fy);
    let e = f0 * a + Vec3x8 { x: b, y: b, z: b };
    let clamp = |c: F8| c.fast_max(F8::ZERO).fast_min(F8::ONE);
    Vec3x8 {
        x: clamp(e.x),
        y: clamp(e.y),
        z: clamp(e.z),
    }
}

/// Reinhard tone mapping `c / (1 + c)` per channel: maps `[0, ∞)` to `[0, 1)`.
/// NaN and negative components become 0, `+∞` becomes 1.
#[inline]
#[must_use]
pub fn reinhard(c: Vec3) -> Vec3 {
    let f = |x: f32| {
        if x == f32::INFINITY {
            1.0
        } else if x > 0.0 {
            x / (1.0 + x)
        } else {
            0.0
        }
    };
    Vec3::new(f(c.x), f(c.y), f(c.z))
}

/// Bits dropped from an `f32` to index [`gamma_22`]'s table (the rest interpolates).
const GAMMA_SHIFT: u32 = 14;

/// `x^(1/2.2)` at the start of each table bucket, for the bit patterns of `[0, 1]`.
fn gamma_table() -> &'static [f32] {
    static TABLE: std::sync::OnceLock<Box<[f32]>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let n = (1.0f32.to_bits() >> GAMMA_SHIFT) as usize + 2;
        (0..n)
            .map(|i| {
                let x = f32::from_bits((i as u32) << GAMMA_SHIFT).min(1.0);
                (f64::from(x)).powf(1.0 / 2.2) as f32
            })
            .collect()
    })
}

/// `saturate(x)^(1/2.2)`, the display encoding of every chapter, from a table on the float's
/// bits with linear interpolation: within `2e-6` of `powf` over `[0, 1]` (tested), about ten
/// times faster (a `powf` per channel was a quarter of chapter 2's frame time).
#[inline]
#[must_use]
pub fn gamma_22(x: f32) -> f32 {
    let x = saturate(x);
    let bits = x.to_bits();
    let i = (bits >> GAMMA_SHIFT) as usize;
    let table = gamma_table();
    let (a, b) = (table[i], table[i + 1]);
    // A bucket lies within one binade, where the mantissa is linear in x: the low bits are
    // the position inside the bucket.
    let f = (bits & ((1 << GAMMA_SHIFT) - 1)) as f32 * (1.0 / (1 << GAMMA_SHIFT) as f32);
    a + (b - a) * f
}

/// [`gamma_22`] of eight values, the table looked up once for all of them (bit-equal).
#[inline]
#[must_use]
pub fn gamma_22_x8(x: F8) -> F8 {
    let table = gamma_table();
    let mut x = saturate_x8(x).to_array();
    for x in &mut x {
        let bits = x.to_bits();
        let i = (bits >> GAMMA_SHIFT) as usize;
        let (a, b) = (table[i], table[i + 1]);
        let f = (bits & ((1 << GAMMA_SHIFT) - 1)) as f32 * (1.0 / (1 << GAMMA_SHIFT) as f32);
        *x = a + (b - a) * f;
    }
    F8::from(x)
}

/// [`saturate`] lane-wise: clamp to `[0, 1]`, NaN becomes 0 (bit-equal).
#[inline]
#[must_use]
pub fn saturate_x8(x: F8) -> F8 {
    x.cmp_gt(F8::ZERO).blend(x.fast_min(F8::ONE), F8::ZERO)
}

/// [`reinhard`] lane-wise (bit-equal): NaN and negative become 0, `+∞` becomes 1.
#[inline]
#[must_use]
pub fn reinhard_x8(c: Vec3x8) -> Vec3x8 {
    let f = |x: F8| {
        let mapped = x.cmp_gt(F8::ZERO).blend(x / (F8::ONE + x), F8::ZERO);
        x.cmp_eq(F8::splat(f32::INFINITY)).blend(F8::ONE, mapped)
    };
    Vec3x8 {
        x: f(c.x),
        y: f(c.y),
        z: f(c.z),
    }
}

/// [`gamma`] lane-wise (bit-equal): the table for 2.2, `powf` per lane otherwise.
#[inline]
#[must_use]
pub fn gamma_x8(c: Vec3x8, g: f32) -> Vec3x8 {
    if g == 2.2 {
        return Vec3x8 {
            x: gamma_22_x8(c.x),
            y: gamma_22_x8(c.y),
            z: gamma_22_x8(c.z),
        };
    }
    Vec3x8::from_lanes(&c.to_lanes().map(|c| gamma(c, g)))
}

/// Gamma encoding: clamp to `[0, 1]` (NaN and negative become 0), then `c^(1/g)` per channel.
/// `gamma(c, 2.2)` is the talk's `pow(c, 1/2.2)`. A `g` that is not positive and finite is
/// treated as `1` (clamp only).
#[inline]
#[must_use]
pub fn gamma(c: Vec3, g: f32) -> Vec3 {
    let inv = if g > 0.0 && g.is_finite() {
        1.0 / g
    } else {
        1.0
    };
    if g == 2.2 {
        return Vec3::new(gamma_22(c.x), gamma_22(c.y), gamma_22(c.z));
    }
    let f = |x: f32| saturate(x).powf(inv);
    Vec3::new(f(c.x), f(c.y), f(c.z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normals::{normal, NormalMethod, DEFAULT_NORMAL_STEP};
    use crate::primitives::sd_sphere;

    /// Points of a Fibonacci sphere (deterministic, nearly uniform).
    fn fibonacci_sphere(count: usize) -> Vec<Vec3> {
        let golden = PI * (3.0 - 5.0_f32.sqrt());
        (0..count)
            .map(|i| {
                let y = 1.0 - 2.0 * (i as f32 + 0.5) / count as f32;
                let r = (1.0 - y * y).max(0.0).sqrt();
                let phi = golden * i as f32;
                Vec3::new(r * phi.cos(), y, r * phi.sin())
            })
            .collect()
    }

    /// A deterministic pseudo-random number in `[0, 1)` (64-bit LCG).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        fn unit(&mut self) -> Vec3 {
            loop {
                let p = Vec3::new(self.next(), self.next(), self.next()) * 2.0 - Vec3::ONE;
                let l2 = p.length_squared();
                if l2 > 1e-4 && l2 <= 1.0 {
                    return p / l2.sqrt();
                }
            }
        }
    }

    /// View direction at `theta` from the normal +y, in the xy plane.
    fn view_at(theta_deg: f32) -> Vec3 {
        let t = theta_deg.to_radians();
        Vec3::new(t.sin(), t.cos(), 0.0)
    }

    /// Directional albedo `∫ f_r (n·l) dω_l = (1/π) ∫ cook_torrance dω_l` over the
    /// hemisphere around n = +y, with a stratified grid uniform in solid angle
    /// (`cos θ` and `φ` uniform; pdf `1/(2π)`).
    fn albedo_uniform(f: impl Fn(Vec3) -> Vec3, grid: usize) -> Vec3 {
        let mut sum = Vec3::ZERO;
        for i in 0..grid {
            let cos_t = (i as f32 + 0.5) / grid as f32;
            let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
            for j in 0..grid {
                let phi = 2.0 * PI * (j as f32 + 0.5) / grid as f32;
                sum += f(Vec3::new(sin_t * phi.cos(), cos_t, sin_t * phi.sin()));
            }
        }
        // (1/π) · mean(f) · 2π
        sum * (2.0 / (grid * grid) as f32)
    }

    /// The same integral, importance-sampling GGX half vectors (pdf of `l`:
    /// `D (n·h) / (4 v·h)`), for the sharp specular lobe at low roughness.
    fn albedo_ggx(v: Vec3, roughness: f32, f: impl Fn(Vec3) -> Vec3, grid: usize) -> Vec3 {
        // Sampled in f64 from tan²θ_h = α² u / (1 - u), so that h keeps its precision for
        // near-mirror lobes; the pdf is the exact GGX density, independent of `d_ggx`.
        let a2 = f64::from(ggx_alpha(roughness)).powi(2);
        let mut sum = Vec3::ZERO;
        for i in 0..grid {
            let u1 = (i as f64 + 0.5) / grid as f64;
            let tan2 = a2 * u1 / (1.0 - u1);
            let cos_h = 1.0 / (1.0 + tan2).sqrt();
            let sin_h = tan2.sqrt() * cos_h;
            let c2 = cos_h * cos_h;
            let d = a2 / (std::f64::consts::PI * (c2 * a2 + sin_h * sin_h).powi(2));
            for j in 0..grid {
                let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / grid as f64;
                let h = Vec3::new(
                    (sin_h * phi.cos()) as f32,
                    cos_h as f32,
                    (sin_h * phi.sin()) as f32,
                );
                let v_dot_h = v.dot(h);
                if v_dot_h <= 0.0 {
                    continue;
                }
                let l = (2.0 * v_dot_h * h - v).normalize();
                if l.y <= 0.0 {
                    continue;
                }
                let pdf = d * cos_h / (4.0 * f64::from(v_dot_h));
                sum += f(l) / (PI * pdf as f32);
            }
        }
        sum / (grid * grid) as f32
    }

    #[test]
    fn lambert_on_a_lit_sphere_is_the_cosine() {
        let sphere = |p: Vec3| sd_sphere(p, 1.0);
        let l = Vec3::new(1.0, 2.0, -0.5).normalize();
        for p in fibonacci_sphere(200) {
            let n = normal(
                &sphere,
                p,
                NormalMethod::Central,
                DEFAULT_NORMAL_STEP,
                Vec3::Y,
            );
            let cos = p.dot(l);
            let expected = cos.max(0.0);
            assert!(
                (lambert(n, l) - expected).abs() < 1e-3,
                "p {p}: lambert {} vs cos {expected}",
                lambert(n, l)
            );
        }
        // Facing the light: exactly 1; facing away: exactly 0.
        assert_eq!(lambert(Vec3::Y, Vec3::Y), 1.0);
        assert_eq!(lambert(Vec3::Y, -Vec3::Y), 0.0);
    }

    #[test]
    fn half_vector_bisects_and_falls_back_to_v() {
        let v = Vec3::new(0.3, 0.8, -0.2).normalize();
        let l = Vec3::new(-0.6, 0.5, 0.4).normalize();
        let h = half_vector(v, l);
        assert!((h.length() - 1.0).abs() < 1e-6);
        assert!((h.dot(v) - h.dot(l)).abs() < 1e-6, "h must bisect v and l");
        assert!(
            h.dot(v.cross(l)).abs() < 1e-6,
            "h lies in the plane of v and l"
        );
        // Opposite directions: undefined bisector, documented fallback.
        assert_eq!(half_vector(v, -v), v);
        // The talk's bug normalize(ro + l) depends on the camera position; ours does not.
        let ro = Vec3::new(0.0, 2.0, -5.0);
        assert!(half_vector(v, l).dot((ro + l).normalize()) < 0.99);
    }

    #[test]
    fn blinn_phong_peaks_at_the_mirror_direction_and_falls_off() {
        let n = Vec3::Y;
        let v = view_at(40.0);
        let mirror = 2.0 * n.dot(v) * n - v; // reflect(-v, n): 40° on the other side
        assert!((blinn_phong(n, v, mirror, 50.0) - 1.0).abs() < 1e-5);
        // Scan l in the plane of n and v, from -89° to 89° from the normal.
        let mut best = (f32::MIN, 0.0_f32);
        let mut values = Vec::new();
        for i in 0..=1780 {
            let deg = -89.0 + i as f32 * 0.1;
            let l = view_at(deg);
            let s = blinn_phong(n, v, l, 50.0);
            values.push((deg, s));
            if s > best.0 {
                best = (s, deg);
            }
        }
        assert!((best.1 - -40.0).abs() < 0.15, "peak at {}°", best.1);
        // Strictly falls off on both sides of the peak.
        for w in values.windows(2) {
            let ((d0, s0), (d1, s1)) = (w[0], w[1]);
            if d1 <= -40.0 {
                assert!(s1 >= s0, "rising towards the peak at {d1}°");
            } else if d0 >= -40.0 {
                assert!(s1 <= s0, "falling after the peak at {d1}°");
            }
        }
        assert!(blinn_phong(n, v, view_at(-10.0), 50.0) < 0.2);
        // No highlight on the unlit side, even where n·h > 0.
        let below = Vec3::new(-1.0, -0.01, 0.0).normalize();
        assert!(n.dot(half_vector(v, below)) > 0.0);
        assert_eq!(blinn_phong(n, v, below, 50.0), 0.0);
        // Fixing v and l instead, the best normal is h.
        let l = Vec3::new(-0.2, 0.7, 0.6).normalize();
        let h = half_vector(v, l);
        let best_n = fibonacci_sphere(20_000)
            .into_iter()
            .max_by(|a, b| {
                blinn_phong(*a, v, l, 200.0)
                    .partial_cmp(&blinn_phong(*b, v, l, 200.0))
                    .unwrap()
            })
            .unwrap();
        assert!(best_n.dot(h) > 0.999, "best normal {best_n}, h {h}");
    }

    #[test]
    fn normalised_blinn_phong_keeps_its_energy_across_exponents() {
        let n = Vec3::Y;
        for s in [10.0, 50.0, 200.0] {
            let v = view_at(0.0);
            let a = albedo_uniform(|l| Vec3::splat(blinn_phong_normalised(n, v, l, s)), 600).x;
            assert!(a > 0.8 && a < 1.1, "s {s}: directional albedo {a}");
        }
        // Peak value (s + 8)/8 at n = h = l = v.
        assert!((blinn_phong_normalised(n, n, n, 50.0) - 58.0 / 8.0).abs() < 1e-4);
    }

    #[test]
    fn fresnel_schlick_limits() {
        let f0 = Vec3::new(0.04, 0.5, 0.9);
        assert!((fresnel_schlick(1.0, f0) - f0).abs().max_element() < 1e-7);
        assert!((fresnel_schlick(0.0, f0) - Vec3::ONE).abs().max_element() < 1e-7);
        // Monotone in the angle, and clamped outside [0, 1].
        let mut last = fresnel_schlick(1.0, f0);
        for i in (0..100).rev() {
            let f = fresnel_schlick(i as f32 / 100.0, f0);
            assert!(f.cmpge(last).all());
            last = f;
        }
        assert_eq!(fresnel_schlick(-0.5, f0), Vec3::ONE);
        assert_eq!(fresnel_schlick(2.0, f0), f0);
        assert_eq!(fresnel_schlick(f32::NAN, f0), Vec3::ONE);
    }

    #[test]
    fn ggx_is_normalised_and_finite_at_zero_roughness() {
        // ∫ D(h) (n·h) dω_h = 1 over the hemisphere (cos θ uniform, pdf 1/(2π)).
        for r in [0.3, 0.5, 1.0] {
            let grid = 2000;
            let sum: f32 = (0..grid)
                .map(|i| {
                    let c = (i as f32 + 0.5) / grid as f32;
                    d_ggx(c, r) * c
                })
                .sum();
            let integral = sum / grid as f32 * 2.0 * PI;
            assert!((integral - 1.0).abs() < 0.01, "r {r}: ∫ D cos = {integral}");
        }
        for r in [0.0, -1.0, f32::NAN, MIN_ROUGHNESS] {
            let d = d_ggx(1.0, r);
            assert!(d.is_finite() && d > 0.0, "r {r}: D {d}");
        }
        assert!(g_smith_schlick(0.0, 0.5, 0.0) == 0.0);
        assert!((g_smith_schlick(1.0, 1.0, 0.5) - 1.0).abs() < 1e-6);
        // k for direct light: (r + 1)² / 8.
        assert!((schlick_k_direct(1.0) - 0.5).abs() < 1e-7);
    }

    #[test]
    fn white_furnace_never_creates_energy() {
        let n = Vec3::Y;
        let white = Vec3::ONE;
        for theta in [0.0_f32, 30.0, 60.0, 75.0, 80.0, 85.0, 87.0, 89.0, 89.7] {
            let v = view_at(theta);
            // Pure specular with F = 1: a white metal, importance-sampled, every roughness.
            for r in [0.0, 0.05, 0.1, 0.25, 0.5, 0.75, 1.0] {
                let a = albedo_ggx(v, r, |l| cook_torrance(n, v, l, white, r, 1.0), 256).x;
                assert!(a <= 1.01, "metal θv {theta} r {r}: albedo {a}");
                assert!(
                    a > 0.2 || theta > 80.0,
                    "metal θv {theta} r {r}: albedo {a}"
                );
            }
            // A white dielectric = specular (albedo 0, sharp) + diffuse (smooth): cook_torrance
            // is linear in albedo when metallic = 0, so each part uses its own sampling.
            for r in [0.0, 0.1, 0.25, 0.5, 0.75, 1.0] {
                let spec = albedo_ggx(v, r, |l| cook_torrance(n, v, l, Vec3::ZERO, r, 0.0), 256);
                let diffuse = albedo_uniform(
                    |l| {
                        cook_torrance(n, v, l, white, r, 0.0)
                            - cook_torrance(n, v, l, Vec3::ZERO, r, 0.0)
                    },
                    256,
                );
                let a = (spec + diffuse).x;
                assert!(a <= 1.01, "dielectric θv {theta} r {r}: albedo {a}");
                // k_d = 1 - E_spec: what the lobe does not reflect goes to the diffuse term,
                // so a white dielectric is a (near) perfect furnace at every angle.
                assert!(a > 0.98, "dielectric θv {theta} r {r}: albedo {a}");
            }
            // Half-metallic rough surfaces: the whole lobe is broad enough for a uniform grid.
            for r in [0.5, 1.0] {
                let a = albedo_uniform(|l| cook_torrance(n, v, l, white, r, 0.5), 400).x;
                assert!(a <= 1.01, "half metal θv {theta} r {r}: albedo {a}");
            }
        }
    }

    #[test]
    fn rough_white_dielectric_is_close_to_lambert() {
        let n = Vec3::Y;
        let v = view_at(20.0);
        for deg in [-60.0, -30.0, 0.0, 30.0, 60.0] {
            let l = view_at(deg);
            let ct = cook_torrance(n, v, l, Vec3::ONE, 1.0, 0.0).x;
            let lam = lambert(n, l);
            assert!(
                (ct - lam).abs() < 0.15 * lam.max(0.1),
                "l {deg}°: {ct} vs {lam}"
            );
        }
    }

    #[test]
    fn specular_albedo_table_matches_direct_integration() {
        let n = Vec3::Y;
        // Off the table's grid points.
        for theta in [7.0_f32, 41.0, 66.0, 79.0, 86.5, 88.8] {
            let v = view_at(theta);
            for r in [0.03, 0.13, 0.37, 0.61, 0.94] {
                for f0 in [DIELECTRIC_F0, 1.0] {
                    let f0 = Vec3::splat(f0);
                    let direct = albedo_ggx(
                        v,
                        r,
                        |l| {
                            let h = half_vector(v, l);
                            let d = d_ggx_vectors(n, h, r);
                            let g = g_smith_schlick(v.y, l.y, r);
                            fresnel_schlick(v.dot(h), f0) * (d * g / (4.0 * v.y * l.y)) * l.y * PI
                        },
                        256,
                    )
                    .x;
                    let table = specular_albedo(v.y, r, f0).x;
                    assert!(
                        (direct - table).abs() < 0.01,
                        "θv {theta} r {r} f0 {}: table {table} vs {direct}",
                        f0.x
                    );
                }
            }
        }
        // Normal incidence, smooth: E = f0 (G = 1, F = f0 there).
        assert!((specular_albedo(1.0, 0.0, Vec3::splat(0.04)).x - 0.04).abs() < 1e-3);
        assert!(specular_albedo(f32::NAN, f32::NAN, Vec3::ONE).is_finite());
    }

    #[test]
    fn learnopengl_diffuse_weight_would_create_energy() {
        // Documents why cook_torrance does not use k_d = 1 - F(v·h): the furnace exceeds 1.
        let n = Vec3::Y;
        let v = view_at(80.0);
        let r = 0.0;
        let lo = |l: Vec3| {
            let h = half_vector(v, l);
            let f = fresnel_schlick(v.dot(h), Vec3::splat(DIELECTRIC_F0));
            (Vec3::ONE - f) * lambert(n, l)
        };
        let diffuse = albedo_uniform(lo, 256).x;
        let spec = albedo_ggx(v, r, |l| cook_torrance(n, v, l, Vec3::ZERO, r, 0.0), 256).x;
        assert!(diffuse + spec > 1.08, "{diffuse} + {spec}");
    }

    #[test]
    fn no_nan_anywhere() {
        let mut rng = Lcg(7);
        let mut cases = Vec::new();
        for _ in 0..20_000 {
            cases.push((rng.unit(), rng.unit(), rng.unit()));
        }
        // Degenerate geometry: n·v = 0, n·l = 0, l = -v, l = v = n.
        let n = Vec3::Y;
        cases.push((n, Vec3::X, Vec3::Y));
        cases.push((n, Vec3::X, -Vec3::X));
        cases.push((n, Vec3::Y, Vec3::Y));
        cases.push((n, Vec3::X, Vec3::X));
        cases.push((n, -Vec3::Y, Vec3::Y));
        cases.push((n, view_at(60.0), -view_at(60.0)));
        for (i, (n, v, l)) in cases.iter().copied().enumerate() {
            let r = [0.0, 0.02, 0.3, 1.0][i % 4];
            let m = [0.0, 0.5, 1.0][i % 3];
            let albedo = Vec3::new(1.0, 0.5, 0.0);
            let c = cook_torrance(n, v, l, albedo, r, m);
            assert!(
                c.is_finite() && c.cmpge(Vec3::ZERO).all(),
                "{n} {v} {l} r {r} m {m}: {c}"
            );
            for s in [0.0, 1.0, 50.0, f32::INFINITY, f32::NAN, -3.0] {
                assert!(blinn_phong(n, v, l, s).is_finite());
                assert!(blinn_phong_normalised(n, v, l, s).is_finite());
            }
            assert!(lambert(n, l).is_finite());
            assert!(half_vector(v, l).is_finite());
        }
        let nan = Vec3::splat(f32::NAN);
        assert!(cook_torrance(nan, Vec3::Y, Vec3::Y, Vec3::ONE, 0.5, 0.0).is_finite());
        assert!(cook_torrance(Vec3::Y, nan, Vec3::Y, Vec3::ONE, 0.5, 0.0).is_finite());
        assert!(cook_torrance(Vec3::Y, Vec3::Y, Vec3::Y, nan, f32::NAN, f32::NAN).is_finite());
        assert_eq!(lambert(nan, Vec3::Y), 0.0);
    }

    #[test]
    fn display_lanes_equal_the_scalar_functions_bit_for_bit() {
        let specials = [
            0.0,
            -0.0,
            -1.0,
            1.0,
            7.0,
            f32::NAN,
            f32::INFINITY,
            -f32::INFINITY,
        ];
        let mut values: Vec<f32> = specials.to_vec();
        values.extend((0..4000).map(|k| (k as f32 / 1000.0).powi(3) - 0.01));
        for chunk in values.chunks(8).filter(|c| c.len() == 8) {
            let lanes: [f32; 8] = std::array::from_fn(|i| chunk[i]);
            let v = Vec3x8 {
                x: F8::from(lanes),
                y: F8::from(lanes.map(|x| x * 0.5)),
                z: F8::from(lanes.map(|x| x * 3.0)),
            };
            let scalar = v.to_lanes();
            for g in [2.2, 1.8] {
                let got = gamma_x8(reinhard_x8(v), g).to_lanes();
                for i in 0..8 {
                    let want = gamma(reinhard(scalar[i]), g);
                    assert_eq!(
                        got[i].to_array().map(f32::to_bits),
                        want.to_array().map(f32::to_bits),
                        "{:?} gamma {g}",
                        scalar[i]
                    );
                }
            }
        }
    }

    #[test]
    fn specular_albedo_lanes_equal_the_scalar_table_bit_for_bit() {
        let specials = [
            f32::NAN,
            f32::INFINITY,
            -1.0,
            0.0,
            1.0,
            2.0,
            1e-9,
            0.999_999_9,
        ];
        for round in 0..2000 {
            let f = |k: usize| ((round * 8 + k) as f32 * 0.618_034).fract();
            let mut ndv: [f32; 8] = std::array::from_fn(f);
            let mut rough: [f32; 8] = std::array::from_fn(|k| f(k + 3) * 1.2 - 0.1);
            if round % 5 == 0 {
                ndv[round % 8] = specials[round / 5 % 8];
                rough[(round + 3) % 8] = specials[(round / 5 + 1) % 8];
            }
            let f0: [Vec3; 8] = std::array::from_fn(|k| Vec3::new(f(k + 1), f(k + 2), 0.04));
            let got = specular_albedo_x8(F8::from(ndv), &rough, Vec3x8::from_lanes(&f0));
            for (k, g) in got.to_lanes().iter().enumerate() {
                let want = specular_albedo(ndv[k], rough[k], f0[k]);
                assert_eq!(
                    g.to_array().map(f32::to_bits),
                    want.to_array().map(f32::to_bits)
                );
            }
        }
    }

    #[test]
    fn gamma_table_matches_powf() {
        let mut worst = 0.0f32;
        for k in 0..=200_000u32 {
            // Dense near 0, where x^(1/2.2) is steepest, and uniform up to 1.
            let x = if k % 2 == 0 {
                (k as f32 / 200_000.0).powi(6)
            } else {
                k as f32 / 200_000.0
            };
            let want = (f64::from(x)).powf(1.0 / 2.2) as f32;
            worst = worst.max((gamma_22(x) - want).abs());
        }
        assert!(worst < 2e-6, "worst error {worst}");
        assert_eq!(gamma_22(0.0), 0.0);
        assert_eq!(gamma_22(1.0), 1.0);
        assert_eq!(gamma_22(f32::NAN), 0.0);
        assert_eq!(gamma_22(7.0), 1.0);
    }

    #[test]
    fn tone_map_and_gamma() {
        let c = Vec3::new(0.0, 1.0, 3.0);
        assert_eq!(reinhard(c), Vec3::new(0.0, 0.5, 0.75));
        let weird = Vec3::new(f32::NAN, -1.0, f32::INFINITY);
        assert_eq!(reinhard(weird), Vec3::new(0.0, 0.0, 1.0));
        assert!(reinhard(Vec3::splat(f32::MAX)).is_finite());
        let g = gamma(Vec3::new(0.25, 1.5, f32::NAN), 2.0);
        assert_eq!(g, Vec3::new(0.5, 1.0, 0.0));
        assert_eq!(gamma(Vec3::splat(-2.0), 2.2), Vec3::ZERO);
        let x = Vec3::new(0.1, 0.5, 0.9);
        let enc = gamma(x, 2.2);
        let reference = crate::shading::gamma_encode(x);
        assert!((enc - reference).abs().max_element() < 1e-6);
        assert_eq!(gamma(x, 0.0), x);
        assert_eq!(gamma(x, f32::NAN), x);
    }
}
