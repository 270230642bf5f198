//! Shared helpers for the sdf-core integration tests: a tiny deterministic RNG and
//! *independent* reference distances computed in f64.
//!
//! The references deliberately avoid the formulas in `src/primitives.rs`: boxes use the
//! clamp-closest-point construction, shapes of revolution measure to their 2D profile
//! segments, the octahedron and the hexagonal prism are measured face by face as convex
//! polytopes, and the ellipsoid uses Eberly's root-finding for the true closest point.
//! `tests/references.rs` checks these references against brute-force surface sampling.

#![allow(dead_code)]

use glam::{DVec2, DVec3, Vec2, Vec3};

// ---------------------------------------------------------------------------------------
// Deterministic RNG (xorshift64*, Vigna 2016). Good enough for spreading test samples.
// ---------------------------------------------------------------------------------------

/// xorshift64* generator; every test seeds its own so results never depend on test order.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        // Mix the seed (splitmix64 step) so small seeds do not start in a weak state.
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        Rng(if z == 0 { 0x2545_F491_4F6C_DD1D } else { z })
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    pub fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        self.range(f64::from(lo), f64::from(hi)) as f32
    }

    /// Uniform in the box `[-half, half]`.
    pub fn in_box(&mut self, half: Vec3) -> Vec3 {
        Vec3::new(
            self.range_f32(-half.x, half.x),
            self.range_f32(-half.y, half.y),
            self.range_f32(-half.z, half.z),
        )
    }

    pub fn in_box_2d(&mut self, half: Vec2) -> Vec2 {
        Vec2::new(
            self.range_f32(-half.x, half.x),
            self.range_f32(-half.y, half.y),
        )
    }

    /// Uniform direction on the unit sphere (rejection from the cube).
    pub fn unit_vec3(&mut self) -> Vec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l2 = v.length_squared();
            if l2 > 1e-4 && l2 <= 1.0 {
                return (v / l2.sqrt()).as_vec3();
            }
        }
    }

    /// Uniform direction on the unit circle.
    pub fn unit_vec2(&mut self) -> Vec2 {
        let a = self.range(0.0, std::f64::consts::TAU);
        DVec2::new(a.cos(), a.sin()).as_vec2()
    }
}

// ---------------------------------------------------------------------------------------
// Tolerances
// ---------------------------------------------------------------------------------------

/// Absolute error budget for an f32 distance evaluated at coordinates of magnitude `scale`:
/// 16 ulps of the largest magnitude involved. The primitives do a handful (< 10) of f32
/// operations, each with a relative error of half an ulp, on values of that magnitude, and
/// cancellation near the surface turns those into absolute errors of a few ulps of `scale`;
/// 16 ulps leaves headroom but is still ~1e-6 for unit-sized shapes, far below anything a
/// wrong formula would produce.
pub fn f32_tol(scale: f64) -> f64 {
    16.0 * f64::from(f32::EPSILON) * (1.0 + scale.abs())
}

// ---------------------------------------------------------------------------------------
// Simple closed-form references (f64)
// ---------------------------------------------------------------------------------------

pub fn d3(p: Vec3) -> DVec3 {
    p.as_dvec3()
}

pub fn ref_sphere(p: DVec3, r: f64) -> f64 {
    p.length() - r
}

/// Signed distance to the box `[-b, b]` by the closest-point construction: outside, the
/// distance to the clamped point; inside, minus the distance to the nearest face.
pub fn ref_box(p: DVec3, b: DVec3) -> f64 {
    let c = p.clamp(-b, b);
    if c != p {
        (p - c).length()
    } else {
        -(b - p.abs()).min_element()
    }
}

pub fn ref_box_2d(p: DVec2, b: DVec2) -> f64 {
    let c = p.clamp(-b, b);
    if c != p {
        (p - c).length()
    } else {
        -(b - p.abs()).min_element()
    }
}

/// Closest point of the segment `a`–`b` to `p` (2D or 3D via generic helpers).
pub fn closest_on_segment_3d(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

pub fn closest_on_segment_2d(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

pub fn dist_segment_2d(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    (p - closest_on_segment_2d(p, a, b)).length()
}

/// Rounded box: the inner box `b - r` dilated by a ball of radius `r` (Minkowski sum), whose
/// signed distance is the inner box's minus `r` for every point, inside or outside.
pub fn ref_round_box(p: DVec3, b: DVec3, r: f64) -> f64 {
    ref_box(p, b - DVec3::splat(r)) - r
}

pub fn ref_round_box_2d(p: DVec2, b: DVec2, r: f64) -> f64 {
    ref_box_2d(p, b - DVec2::splat(r)) - r
}

pub fn ref_cylinder(p: DVec3, r: f64) -> f64 {
    p.x.hypot(p.z) - r
}

pub fn ref_torus(p: DVec3, major: f64, minor: f64) -> f64 {
    (p.x.hypot(p.z) - major).hypot(p.y) - minor
}

pub fn ref_capsule(p: DVec3, a: DVec3, b: DVec3, r: f64) -> f64 {
    (p - closest_on_segment_3d(p, a, b)).length() - r
}

/// Meridian coordinates `(distance from the y axis, y)` of a point.
pub fn meridian(p: DVec3) -> DVec2 {
    DVec2::new(p.x.hypot(p.z), p.y)
}

/// Capped cylinder: in the meridian half-plane the solid is the rectangle `[0, r] x [-h, h]`;
/// the surface of revolution's distance is the 2D distance to the rectangle's boundary
/// without the axis side (which is interior).
pub fn ref_capped_cylinder(p: DVec3, r: f64, h: f64) -> f64 {
    let w = meridian(p);
    let side = dist_segment_2d(w, DVec2::new(r, -h), DVec2::new(r, h));
    let top = dist_segment_2d(w, DVec2::new(0.0, h), DVec2::new(r, h));
    let bottom = dist_segment_2d(w, DVec2::new(0.0, -h), DVec2::new(r, -h));
    let d = side.min(top).min(bottom);
    let inside = w.x < r && w.y.abs() < h;
    if inside {
        -d
    } else {
        d
    }
}

/// Cone with tip at the origin, base disc radius `r` at `y = -h`: in the meridian half-plane
/// the solid is the triangle `(0,0), (r,-h), (0,-h)`; measure to the slant and base segments.
pub fn ref_cone(p: DVec3, r: f64, h: f64) -> f64 {
    let w = meridian(p);
    let tip = DVec2::ZERO;
    let rim = DVec2::new(r, -h);
    let base_centre = DVec2::new(0.0, -h);
    let d = dist_segment_2d(w, tip, rim).min(dist_segment_2d(w, rim, base_centre));
    // Inside: below the tip, above the base, and on the axis side of the slant
    // (rho <= r * (-y) / h  <=>  rho * h + r * y <= 0).
    let inside = w.y < 0.0 && w.y > -h && w.x * h + r * w.y < 0.0;
    if inside {
        -d
    } else {
        d
    }
}

// ---------------------------------------------------------------------------------------
// Convex polytopes, measured face by face
// ---------------------------------------------------------------------------------------

/// A convex polytope containing the origin, as a list of planar convex faces.
pub struct Polytope {
    faces: Vec<Face>,
}

struct Face {
    verts: Vec<DVec3>,
    /// Outward unit normal.
    n: DVec3,
}

impl Polytope {
    pub fn new(faces: Vec<Vec<DVec3>>) -> Polytope {
        let faces = faces
            .into_iter()
            .map(|verts| {
                // Newell's method for the plane normal, then orient it away from the origin.
                let mut n = DVec3::ZERO;
                for i in 0..verts.len() {
                    let a = verts[i];
                    let b = verts[(i + 1) % verts.len()];
                    n += DVec3::new(
                        (a.y - b.y) * (a.z + b.z),
                        (a.z - b.z) * (a.x + b.x),
                        (a.x - b.x) * (a.y + b.y),
                    );
                }
                let mut n = n.normalize();
                if n.dot(verts[0]) < 0.0 {
                    n = -n;
                }
                Face { verts, n }
            })
            .collect();
        Polytope { faces }
    }

    /// Regular octahedron `|x| + |y| + |z| = s`: eight triangles.
    pub fn octahedron(s: f64) -> Polytope {
        let mut faces = Vec::new();
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    faces.push(vec![
                        DVec3::new(sx * s, 0.0, 0.0),
                        DVec3::new(0.0, sy * s, 0.0),
                        DVec3::new(0.0, 0.0, sz * s),
                    ]);
                }
            }
        }
        Polytope::new(faces)
    }

    /// The six corners of a hexagon with apothem `a` and flat edges at `y = ±a` (corners on
    /// the x axis at `±2a/sqrt(3)`), in order around the centre.
    pub fn hexagon(a: f64) -> Vec<DVec2> {
        let big = 2.0 * a / 3f64.sqrt();
        (0..6)
            .map(|i| {
                let ang = f64::from(i) * std::f64::consts::FRAC_PI_3;
                DVec2::new(big * ang.cos(), big * ang.sin())
            })
            .collect()
    }

    /// Hexagonal prism along z: hexagon of apothem `a` in xy, half length `hz`.
    pub fn hex_prism(a: f64, hz: f64) -> Polytope {
        let hex = Self::hexagon(a);
        let mut faces = vec![
            hex.iter().map(|v| v.extend(hz)).collect::<Vec<_>>(),
            hex.iter().map(|v| v.extend(-hz)).collect::<Vec<_>>(),
        ];
        for i in 0..6 {
            let a = hex[i];
            let b = hex[(i + 1) % 6];
            faces.push(vec![
                a.extend(-hz),
                b.extend(-hz),
                b.extend(hz),
                a.extend(hz),
            ]);
        }
        Polytope::new(faces)
    }

    /// Signed distance: the unsigned distance is the minimum over faces of the distance to
    /// that (closed, convex) face; the sign comes from the face half-spaces.
    pub fn distance(&self, p: DVec3) -> f64 {
        let mut d = f64::INFINITY;
        let mut inside = true;
        for f in &self.faces {
            let plane = f.n.dot(p - f.verts[0]);
            if plane >= 0.0 {
                inside = false;
            }
            d = d.min(dist_to_polygon(p, &f.verts, f.n, plane));
        }
        if inside {
            -d
        } else {
            d
        }
    }

    /// Every vertex, edge midpoint and face centre (for special-point checks).
    pub fn face_centres(&self) -> Vec<(DVec3, DVec3)> {
        self.faces
            .iter()
            .map(|f| {
                let c = f.verts.iter().copied().sum::<DVec3>() / f.verts.len() as f64;
                (c, f.n)
            })
            .collect()
    }

    pub fn vertices(&self) -> Vec<DVec3> {
        let mut v: Vec<DVec3> = Vec::new();
        for f in &self.faces {
            for &p in &f.verts {
                if !v.iter().any(|q| (*q - p).length() < 1e-12) {
                    v.push(p);
                }
            }
        }
        v
    }
}

fn dist_to_polygon(p: DVec3, verts: &[DVec3], n: DVec3, plane: f64) -> f64 {
    let q = p - n * plane;
    let mut pos = false;
    let mut neg = false;
    for i in 0..verts.len() {
        let a = verts[i];
        let b = verts[(i + 1) % verts.len()];
        let s = (b - a).cross(q - a).dot(n);
        if s > 0.0 {
            pos = true;
        }
        if s < 0.0 {
            neg = true;
        }
    }
    if !(pos && neg) {
        // The projection is inside the face.
        return plane.abs();
    }
    (0..verts.len())
        .map(|i| {
            let a = verts[i];
            let b = verts[(i + 1) % verts.len()];
            (p - closest_on_segment_3d(p, a, b)).length()
        })
        .fold(f64::INFINITY, f64::min)
}

// ---------------------------------------------------------------------------------------
// Ellipsoid: Eberly, "Distance from a Point to an Ellipse, an Ellipsoid, or a
// Hyperellipsoid" (Geometric Tools, 2013), robust bisection on the Lagrange parameter.
// ---------------------------------------------------------------------------------------

fn robust_length2(a: f64, b: f64) -> f64 {
    a.hypot(b)
}

fn robust_length3(a: f64, b: f64, c: f64) -> f64 {
    a.hypot(b).hypot(c)
}

fn bisect(mut s0: f64, mut s1: f64, g: impl Fn(f64) -> f64) -> f64 {
    let mut s = 0.0;
    for _ in 0..2000 {
        s = 0.5 * (s0 + s1);
        if s == s0 || s == s1 {
            break;
        }
        let v = g(s);
        if v > 0.0 {
            s0 = s;
        } else if v < 0.0 {
            s1 = s;
        } else {
            break;
        }
    }
    s
}

/// Distance from `(y0, y1)` (both >= 0) to the ellipse with semi-axes `e0 >= e1`.
fn ellipse_distance(e0: f64, e1: f64, y0: f64, y1: f64) -> f64 {
    if y1 > 0.0 {
        if y0 > 0.0 {
            let z0 = y0 / e0;
            let z1 = y1 / e1;
            let g = z0 * z0 + z1 * z1 - 1.0;
            if g != 0.0 {
                let r0 = (e0 / e1) * (e0 / e1);
                let n0 = r0 * z0;
                let s0 = z1 - 1.0;
                let s1 = if g < 0.0 {
                    0.0
                } else {
                    robust_length2(n0, z1) - 1.0
                };
                let sbar = bisect(s0, s1, |s| {
                    let a = n0 / (s + r0);
                    let b = z1 / (s + 1.0);
                    a * a + b * b - 1.0
                });
                let x0 = r0 * y0 / (sbar + r0);
                let x1 = y1 / (sbar + 1.0);
                (x0 - y0).hypot(x1 - y1)
            } else {
                0.0
            }
        } else {
            (y1 - e1).abs()
        }
    } else {
        let numer0 = e0 * y0;
        let denom0 = e0 * e0 - e1 * e1;
        if numer0 < denom0 {
            let xde0 = numer0 / denom0;
            let x0 = e0 * xde0;
            let x1 = e1 * (1.0 - xde0 * xde0).sqrt();
            (x0 - y0).hypot(x1)
        } else {
            (y0 - e0).abs()
        }
    }
}

/// Distance from `y` (all >= 0) to the ellipsoid with semi-axes `e0 >= e1 >= e2`.
fn ellipsoid_distance_sorted(e: [f64; 3], y: [f64; 3]) -> f64 {
    let [e0, e1, e2] = e;
    let [y0, y1, y2] = y;
    if y2 > 0.0 {
        if y1 > 0.0 {
            if y0 > 0.0 {
                let z0 = y0 / e0;
                let z1 = y1 / e1;
                let z2 = y2 / e2;
                let g = z0 * z0 + z1 * z1 + z2 * z2 - 1.0;
                if g != 0.0 {
                    let r0 = (e0 / e2) * (e0 / e2);
                    let r1 = (e1 / e2) * (e1 / e2);
                    let n0 = r0 * z0;
                    let n1 = r1 * z1;
                    let s0 = z2 - 1.0;
                    let s1 = if g < 0.0 {
                        0.0
                    } else {
                        robust_length3(n0, n1, z2) - 1.0
                    };
                    let sbar = bisect(s0, s1, |s| {
                        let a = n0 / (s + r0);
                        let b = n1 / (s + r1);
                        let c = z2 / (s + 1.0);
                        a * a + b * b + c * c - 1.0
                    });
                    let x0 = r0 * y0 / (sbar + r0);
                    let x1 = r1 * y1 / (sbar + r1);
                    let x2 = y2 / (sbar + 1.0);
                    DVec3::new(x0 - y0, x1 - y1, x2 - y2).length()
                } else {
                    0.0
                }
            } else {
                ellipse_distance(e1, e2, y1, y2)
            }
        } else if y0 > 0.0 {
            ellipse_distance(e0, e2, y0, y2)
        } else {
            (y2 - e2).abs()
        }
    } else {
        let denom0 = e0 * e0 - e2 * e2;
        let denom1 = e1 * e1 - e2 * e2;
        let numer0 = e0 * y0;
        let numer1 = e1 * y1;
        if numer0 < denom0 && numer1 < denom1 {
            let xde0 = numer0 / denom0;
            let xde1 = numer1 / denom1;
            let discr = 1.0 - xde0 * xde0 - xde1 * xde1;
            if discr > 0.0 {
                let x0 = e0 * xde0;
                let x1 = e1 * xde1;
                let x2 = e2 * discr.sqrt();
                return DVec3::new(x0 - y0, x1 - y1, x2).length();
            }
        }
        ellipse_distance(e0, e1, y0, y1)
    }
}

/// True signed distance to the ellipsoid with semi-axes `r` (any order, all > 0).
pub fn ref_ellipsoid(p: DVec3, r: DVec3) -> f64 {
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| r[b].partial_cmp(&r[a]).unwrap());
    let e = [r[idx[0]], r[idx[1]], r[idx[2]]];
    let y = [p[idx[0]].abs(), p[idx[1]].abs(), p[idx[2]].abs()];
    let d = ellipsoid_distance_sorted(e, y);
    let k = (p / r).length_squared();
    if k < 1.0 {
        -d
    } else {
        d
    }
}

// ---------------------------------------------------------------------------------------
// Gradients
// ---------------------------------------------------------------------------------------

/// Central-difference gradient of an f64 function with step `h`.
pub fn grad_f64(f: impl Fn(DVec3) -> f64, p: DVec3, h: f64) -> DVec3 {
    DVec3::new(
        f(p + DVec3::X * h) - f(p - DVec3::X * h),
        f(p + DVec3::Y * h) - f(p - DVec3::Y * h),
        f(p + DVec3::Z * h) - f(p - DVec3::Z * h),
    ) / (2.0 * h)
}

/// Central-difference gradient of an f32 field, differences taken in f64 from the f32
/// values at the f32 stencil points (the step is representable at the coordinates used).
pub fn grad_f32(f: impl Fn(Vec3) -> f32, p: Vec3, h: f32) -> DVec3 {
    let e = |v: Vec3| f64::from(f(v));
    let hx = f64::from((p.x + h) - (p.x - h));
    let hy = f64::from((p.y + h) - (p.y - h));
    let hz = f64::from((p.z + h) - (p.z - h));
    DVec3::new(
        (e(p + Vec3::X * h) - e(p - Vec3::X * h)) / hx,
        (e(p + Vec3::Y * h) - e(p - Vec3::Y * h)) / hy,
        (e(p + Vec3::Z * h) - e(p - Vec3::Z * h)) / hz,
    )
}

// ---------------------------------------------------------------------------------------
// Brute-force surface samples (to validate the references above)
// ---------------------------------------------------------------------------------------

impl Polytope {
    /// Points on every face: each face is fanned into triangles from its first vertex and
    /// each triangle sampled on a barycentric grid of `n` steps. Returns the samples and the
    /// covering radius (every surface point is within it of some sample): the longest
    /// triangle edge divided by `n`.
    pub fn surface_samples(&self, n: usize) -> (Vec<DVec3>, f64) {
        let mut pts = Vec::new();
        let mut longest: f64 = 0.0;
        for f in &self.faces {
            let a = f.verts[0];
            for k in 1..f.verts.len() - 1 {
                let b = f.verts[k];
                let c = f.verts[k + 1];
                longest = longest
                    .max((b - a).length())
                    .max((c - a).length())
                    .max((c - b).length());
                for i in 0..=n {
                    for j in 0..=(n - i) {
                        let u = i as f64 / n as f64;
                        let v = j as f64 / n as f64;
                        pts.push(a + (b - a) * u + (c - a) * v);
                    }
                }
            }
        }
        (pts, longest / n as f64)
    }
}

/// Unsigned distance from `p` to the nearest of `samples`.
pub fn brute_distance(p: DVec3, samples: &[DVec3]) -> f64 {
    samples
        .iter()
        .map(|s| (p - *s).length_squared())
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

/// A proptest configuration with a fixed seed (reproducible in CI) and no regression files.
/// Rejections (`prop_assume!`, filters) may reach half the case count before proptest gives
/// up, so a filter that discards, say, 20% of cases cannot abort a run.
pub fn pt_config(cases: u32) -> proptest::test_runner::Config {
    proptest::test_runner::Config {
        cases,
        max_global_rejects: cases / 2,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5df7_ace5),
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}
