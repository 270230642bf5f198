//! Post effects on a shaded colour: distance fog (exponential, the talk's, and iq's analytic
//! height fog) and a vignette.
//!
//! Fog works on **linear** colour, before tone mapping and gamma ([`crate::lighting`]); the
//! vignette on the final (display) colour, as the talk's demos do. Every function is finite
//! for finite inputs and maps NaN parameters to "no effect" or "full effect" as documented,
//! never to NaN. `t` is the ray parameter of the hit (its distance from the eye for a unit
//! direction); for a sky pixel pass the march's maximum distance (or `+∞`: full fog).
//!
//! The talk's demos darken by the fog factor, `c *= 1 / (1 + 0.1 d²)` (the reference notes
//! round it to `0.2`): fog toward black. [`fog_talk`] is that curve toward any fog colour.

use glam::{Vec2, Vec3};

use crate::lighting::saturate;

/// Mix `colour` toward `fog_colour` by `amount` in `[0, 1]`:
/// `colour (1 - amount) + fog_colour · amount`. NaN counts as 1 (the fog wins).
#[inline]
#[must_use]
pub fn fog_mix(colour: Vec3, fog_colour: Vec3, amount: f32) -> Vec3 {
    let a = if amount.is_nan() {
        1.0
    } else {
        amount.clamp(0.0, 1.0)
    };
    colour * (1.0 - a) + fog_colour * a
}

/// Amount of exponential fog after distance `t` through density `density`:
/// `1 - exp(-density · t)` (Beer-Lambert: the light scattered out, replaced by fog colour).
/// Negative `t` or `density` count as 0; NaN parameters give no fog.
#[inline]
#[must_use]
pub fn fog_exponential_amount(t: f32, density: f32) -> f32 {
    let optical_depth = density.max(0.0) * t.max(0.0);
    if optical_depth.is_nan() {
        // 0 · ∞: no fog (zero density or zero distance).
        return 0.0;
    }
    -(-optical_depth).exp_m1()
}

/// Exponential distance fog: `mix(colour, fog_colour, 1 - exp(-density · t))`.
#[inline]
#[must_use]
pub fn fog_exponential(colour: Vec3, fog_colour: Vec3, t: f32, density: f32) -> Vec3 {
    fog_mix(colour, fog_colour, fog_exponential_amount(t, density))
}

/// The talk's fog curve: the colour keeps the fraction `1 / (1 + k t²)` and the rest is fog,
/// `mix(fog_colour, colour, 1 / (1 + k t²))`. With a black fog colour this is the demos'
/// `c *= 1 / (1 + k d²)` (`k = 0.1` in basic-3d-raymarching, `0.2` in the reference notes).
/// Negative `k` or `t` count as 0; NaN parameters give no fog.
#[inline]
#[must_use]
pub fn fog_talk(colour: Vec3, fog_colour: Vec3, t: f32, k: f32) -> Vec3 {
    let t = t.max(0.0);
    let x = k.max(0.0) * t * t;
    let keep = if x.is_nan() { 1.0 } else { 1.0 / (1.0 + x) };
    fog_mix(colour, fog_colour, 1.0 - keep)
}

/// `(1 - exp(-x)) / x`, with its limit `1 - x/2 + x²/6` near 0 (where the quotient is 0/0 or
/// loses digits). Positive, finite for finite `x` unless `exp(-x)` overflows (`x < -88`).
#[inline]
#[must_use]
fn one_minus_exp_over_x(x: f32) -> f32 {
    if x.abs() < 1e-3 {
        1.0 - x * (0.5 - x / 6.0)
    } else {
        -(-x).exp_m1() / x
    }
}

/// Optical depth of iq's height fog along `ro + s·rd`, `s` in `[0, t]`, for a fog density
/// `density · exp(-falloff · y)` that thins out with height `y`:
///
/// ```text
/// ∫ density · exp(-falloff (ro.y + s rd.y)) ds
///   = (density / falloff) · exp(-ro.y · falloff) · (1 - exp(-t · rd.y · falloff)) / rd.y
///   = density · exp(-ro.y · falloff) · t · (1 - exp(-x)) / x,   x = t · rd.y · falloff
/// ```
///
/// The second form (used here) has no division by `rd.y` or `falloff`: for a horizontal ray
/// (`rd.y = 0`) or uniform fog (`falloff = 0`) `x = 0` and `(1 - e^{-x})/x = 1`, giving the
/// limit `density · exp(-ro.y · falloff) · t`. `t` and `density` below 0 count as 0. The result
/// is `>= 0`, possibly `+∞` (a ray deep below the fog's base: full fog), never NaN (an
/// undefined `0 · ∞` counts as `+∞`: full fog).
#[inline]
#[must_use]
pub fn height_fog_depth(ro: Vec3, rd: Vec3, t: f32, density: f32, falloff: f32) -> f32 {
    let t = t.max(0.0);
    let density = density.max(0.0);
    if t == 0.0 || density == 0.0 {
        return 0.0;
    }
    let x = t * rd.y * falloff;
    let depth = density * (-ro.y * falloff).exp() * t * one_minus_exp_over_x(x);
    if depth.is_nan() {
        f32::INFINITY
    } else {
        depth
    }
}

/// iq's analytic height fog: `mix(colour, fog_colour, 1 - exp(-depth))` with `depth` from
/// [`height_fog_depth`] (fog density `density · exp(-falloff · y)`, thick near the ground).
///
/// iq's article mixes by the optical depth itself, which is the same for thin fog but
/// exceeds 1 (and over-extrapolates the mix) for thick fog; `1 - exp(-depth)` is the
/// Beer-Lambert amount and stays in `[0, 1]`. Finite for horizontal rays (`rd.y = 0`), tiny
/// `rd.y` and huge `t`.
#[inline]
#[must_use]
pub fn height_fog(
    colour: Vec3,
    fog_colour: Vec3,
    ro: Vec3,
    rd: Vec3,
    t: f32,
    density: f32,
    falloff: f32,
) -> Vec3 {
    let depth = height_fog_depth(ro, rd, t, density, falloff);
    fog_mix(colour, fog_colour, -(-depth).exp_m1())
}

/// The vignette factor `(16 u v (1 - u)(1 - v))^strength` for `uv01 = (u, v)` in `[0, 1]²`:
/// 1 at the centre, falling to 0 at the border (for `strength > 0`). Coordinates are clamped
/// to `[0, 1]` (NaN counts as the centre); `strength` below 0 or NaN counts as 0 (no
/// vignette). In `[0, 1]`. Computed as the product of its two axes,
/// `vignette_axis(u) · vignette_axis(v)` (the same number: both factors are in `[0, 1]`), so a
/// renderer can reuse a column's factor down the image.
#[inline]
#[must_use]
pub fn vignette_factor(uv01: Vec2, strength: f32) -> f32 {
    vignette_axis(uv01.x, strength) * vignette_axis(uv01.y, strength)
}

/// One axis of [`vignette_factor`]: `(4 x (1 - x))^strength`, `x` clamped to `[0, 1]` (NaN
/// counts as the centre), `strength` below 0 or NaN as 0.
#[inline]
#[must_use]
pub fn vignette_axis(x: f32, strength: f32) -> f32 {
    let x = if x.is_nan() { 0.5 } else { x.clamp(0.0, 1.0) };
    (4.0 * x * (1.0 - x))
        .clamp(0.0, 1.0)
        .powf(strength.max(0.0))
}

/// Darken the corners: `colour · (16 u v (1 - u)(1 - v))^strength` ([`vignette_factor`]).
/// The talk's demos use `0.2 + 0.8 · (...)^0.3` (a floor of 0.2, strength 0.3); see
/// [`vignette_with_floor`]. Typical strengths: 0.1–0.3.
#[inline]
#[must_use]
pub fn vignette(colour: Vec3, uv01: Vec2, strength: f32) -> Vec3 {
    colour * vignette_factor(uv01, strength)
}

/// The talk's vignette: `colour · (floor + (1 - floor) · (16 u v (1 - u)(1 - v))^strength)`;
/// the corners keep `floor` (clamped to `[0, 1]`; NaN counts as 0) of their colour. The
/// demos use `floor = 0.2`, `strength = 0.3`.
#[inline]
#[must_use]
pub fn vignette_with_floor(colour: Vec3, uv01: Vec2, strength: f32, floor: f32) -> Vec3 {
    let floor = saturate(floor);
    colour * (floor + (1.0 - floor) * vignette_factor(uv01, strength))
}

#[cfg(test)]
mod tests {
    use super::*;

    const RED: Vec3 = Vec3::new(1.0, 0.0, 0.0);
    const GREY: Vec3 = Vec3::new(0.5, 0.6, 0.7);

    fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
        (a - b).abs().max_element() <= tol
    }

    #[test]
    fn exponential_fog_follows_beer_lambert() {
        assert_eq!(fog_exponential(RED, GREY, 0.0, 0.5), RED);
        // After one mean free path, 1 - 1/e of the colour is fog.
        let a = 1.0 - (-1.0_f32).exp();
        assert!(close(
            fog_exponential(RED, GREY, 2.0, 0.5),
            RED.lerp(GREY, a),
            1e-6
        ));
        assert!(close(fog_exponential(RED, GREY, 1e30, 0.5), GREY, 1e-6));
        assert_eq!(fog_exponential(RED, GREY, f32::INFINITY, 0.5), GREY);
        // More distance, more fog.
        let mut last = 0.0;
        for i in 0..100 {
            let f = fog_exponential_amount(i as f32 * 0.3, 0.2);
            assert!(f >= last && (0.0..=1.0).contains(&f));
            last = f;
        }
        // Degenerate parameters: no NaN.
        for (t, d) in [
            (f32::INFINITY, 0.0),
            (-1.0, 1.0),
            (1.0, -1.0),
            (f32::NAN, 1.0),
            (1.0, f32::NAN),
        ] {
            let c = fog_exponential(RED, GREY, t, d);
            assert!(c.is_finite(), "t {t} density {d}: {c}");
        }
        assert_eq!(fog_exponential(RED, GREY, f32::INFINITY, 0.0), RED);
    }

    #[test]
    fn talk_fog_keeps_one_over_one_plus_k_d_squared() {
        // k = 0.2, d = 5: keeps 1/6 of the colour.
        let c = fog_talk(RED, Vec3::ZERO, 5.0, 0.2);
        assert!(close(c, RED / 6.0, 1e-6), "{c}");
        assert_eq!(fog_talk(RED, GREY, 0.0, 0.2), RED);
        assert!(close(fog_talk(RED, GREY, 1e20, 0.2), GREY, 1e-6));
        assert!(fog_talk(RED, GREY, f32::INFINITY, 0.2).is_finite());
        assert!(fog_talk(RED, GREY, f32::INFINITY, 0.0).is_finite());
        assert!(fog_talk(RED, GREY, f32::NAN, f32::NAN).is_finite());
    }

    #[test]
    fn height_fog_matches_numeric_integration() {
        let (density, falloff) = (0.3, 0.8);
        let ro = Vec3::new(0.0, 1.5, 0.0);
        for rd in [
            Vec3::new(0.0, 0.3, 1.0).normalize(),
            Vec3::new(0.0, -0.2, 1.0).normalize(),
            Vec3::new(1.0, 0.0, 0.0),
        ] {
            let t = 12.0;
            let n = 100_000;
            let ds = t / n as f32;
            let numeric: f32 = (0..n)
                .map(|i| {
                    let y = ro.y + (i as f32 + 0.5) * ds * rd.y;
                    density * (-falloff * y).exp() * ds
                })
                .sum();
            let analytic = height_fog_depth(ro, rd, t, density, falloff);
            assert!(
                (analytic - numeric).abs() < 1e-3 * numeric.max(1.0),
                "rd {rd}: {analytic} vs {numeric}"
            );
        }
        // Uniform fog (falloff 0) is exponential fog.
        let rd = Vec3::new(0.0, 0.6, 0.8);
        let uniform = height_fog(RED, GREY, ro, rd, 7.0, 0.25, 0.0);
        assert!(close(uniform, fog_exponential(RED, GREY, 7.0, 0.25), 1e-6));
    }

    #[test]
    fn height_fog_is_finite_for_horizontal_rays_and_large_t() {
        let ro = Vec3::new(0.0, 2.0, 0.0);
        let (density, falloff) = (0.1, 0.5);
        let limit = |t: f32| density * (-ro.y * falloff).exp() * t;
        for y in [0.0, 1e-8, -1e-8, 1e-6, -1e-6] {
            let rd = Vec3::new(1.0, y, 0.0).normalize();
            for t in [0.0, 1.0, 10.0, 1e3, 1e6, 1e20, f32::MAX] {
                let depth = height_fog_depth(ro, rd, t, density, falloff);
                assert!(!depth.is_nan() && depth >= 0.0, "rd.y {y} t {t}: {depth}");
                if t <= 1e3 {
                    // Near-horizontal: the limit density · exp(-ro.y · falloff) · t, off by
                    // the relative first-order term x/2, x = t · rd.y · falloff.
                    let l = limit(t);
                    let tol = l * (t * rd.y.abs() * falloff + 1e-5);
                    assert!((depth - l).abs() <= tol, "rd.y {y} t {t}: {depth} vs {l}");
                }
                let c = height_fog(RED, GREY, ro, rd, t, density, falloff);
                assert!(c.is_finite(), "rd.y {y} t {t}: {c}");
            }
        }
        // Continuous across rd.y = 0 and across the series/exp_m1 switch at |x| = 1e-3
        // (x = t · rd.y · falloff = 25 rd.y here).
        let t = 50.0;
        let depth_at =
            |y: f32| height_fog_depth(ro, Vec3::new(1.0, y, 0.0).normalize(), t, density, falloff);
        let b = depth_at(0.0);
        let mut last = f32::INFINITY;
        for i in -40..=40 {
            let y = i as f32 * 1e-5; // x from -0.01 to 0.01
            let d = depth_at(y);
            assert!(d < last || i == -40, "not decreasing at rd.y {y}");
            // Relative slope -x/2: |d - b| / b <= |x| / 2 (+ rounding).
            let x = (t * y * falloff).abs();
            assert!(
                (d - b).abs() <= b * (0.5 * x * 1.01 + 1e-6),
                "rd.y {y}: {d} vs {b}"
            );
            last = d;
        }
        // Looking up far: the fog thins out, the depth converges (not grows without bound).
        let up = Vec3::Y;
        let d1 = height_fog_depth(ro, up, 1e3, density, falloff);
        let d2 = height_fog_depth(ro, up, 1e9, density, falloff);
        assert!(
            (d1 - d2).abs() < 1e-6
                && (d1 - density / falloff * (-ro.y * falloff).exp()).abs() < 1e-6
        );
        // Looking down into dense fog from high up, and extreme cases: full fog, finite.
        let deep = height_fog(
            RED,
            GREY,
            Vec3::new(0.0, -500.0, 0.0),
            -Vec3::Y,
            1e30,
            1.0,
            1.0,
        );
        assert_eq!(deep, GREY);
        let weird = height_fog(
            RED,
            GREY,
            Vec3::new(0.0, -1e30, 0.0),
            Vec3::Y,
            1e30,
            1.0,
            1e10,
        );
        assert!(weird.is_finite());
        for (d, f) in [
            (f32::NAN, 1.0),
            (1.0, f32::NAN),
            (-1.0, 1.0),
            (1.0, -1.0),
            (0.0, 1.0),
        ] {
            assert!(
                height_fog(RED, GREY, ro, Vec3::X, 10.0, d, f).is_finite(),
                "{d} {f}"
            );
        }
        assert_eq!(height_fog(RED, GREY, ro, Vec3::X, 10.0, 0.0, 1.0), RED);
    }

    #[test]
    fn vignette_darkens_corners_only() {
        let white = Vec3::ONE;
        assert!(close(vignette(white, Vec2::splat(0.5), 0.3), white, 1e-6));
        assert_eq!(vignette(white, Vec2::ZERO, 0.3), Vec3::ZERO);
        assert_eq!(vignette(white, Vec2::new(1.0, 0.3), 0.3), Vec3::ZERO);
        // Falls off monotonically from the centre to a corner, more with more strength.
        let mut last = 1.0;
        for i in 0..=50 {
            let x = 0.5 - i as f32 * 0.01;
            let f = vignette_factor(Vec2::splat(x), 0.25);
            assert!(f <= last + 1e-6 && (0.0..=1.0).contains(&f));
            last = f;
        }
        let uv = Vec2::new(0.1, 0.2);
        assert!(vignette_factor(uv, 0.5) < vignette_factor(uv, 0.1));
        assert_eq!(vignette_factor(uv, 0.0), 1.0);
        // The talk's floor.
        let c = vignette_with_floor(white, Vec2::ZERO, 0.3, 0.2);
        assert!(close(c, Vec3::splat(0.2), 1e-6));
        // Degenerate input.
        for (uv, s) in [
            (Vec2::splat(f32::NAN), 0.3),
            (Vec2::new(-3.0, 7.0), 0.3),
            (uv, f32::NAN),
            (uv, -1.0),
            (Vec2::ZERO, 0.0),
            (Vec2::ZERO, f32::INFINITY),
        ] {
            let f = vignette_factor(uv, s);
            assert!((0.0..=1.0).contains(&f), "{uv} {s}: {f}");
        }
    }
}
