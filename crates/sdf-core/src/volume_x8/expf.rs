//! `f32::exp` of eight lanes at once, equal to the C library's `expf` bit for bit: glibc's
//! algorithm (since 2.28; `sysdeps/ieee754/flt-32/e_expf.c`, from Arm's optimized routines)
//! repeated in two `f64x4`: `x · N / ln 2 = k + r` (`N` = 32), `2^(k/N)` from its 32-entry
//! table, and a cubic in `r`, all in double precision, rounded to `f32` once. Its FMA build
//! computes `r` as one fused `InvLn2N · x − kd` and the cubic with fused steps, as
//! `f64x4::mul_add` does where the CPU has FMA.
//!
//! Lanes outside `|x| < 88` (over- and underflow, NaN) take `f32::exp` lane by lane. Because
//! the C library is the plain march's definition and could be another one, the lanes are
//! checked against `f32::exp` once (at first use, on 20,000 arguments including one that
//! tells the fused from the unfused form); where they differ, every lane takes `f32::exp`.

use std::sync::OnceLock;

use wide::{f64x4, u64x4, CmpLt};

use crate::packet::{F8, LANES};

/// `2^(i/32)` in double precision, less `i << 47` (glibc's `__exp2f_data.tab`).
const TABLE: [u64; 32] = [
    0x3ff0000000000000,
    0x3fefd9b0d3158574,
    0x3fefb5586cf9890f,
    0x3fef9301d0125b51,
    0x3fef72b83c7d517b,
    0x3fef54873168b9aa,
    0x3fef387a6e756238,
    0x3fef1e9df51fdee1,
    0x3fef06fe0a31b715,
    0x3feef1a7373aa9cb,
    0x3feedea64c123422,
    0x3feece086061892d,
    0x3feebfdad5362a27,
    0x3feeb42b569d4f82,
    0x3feeab07dd485429,
    0x3feea47eb03a5585,
    0x3feea09e667f3bcd,
    0x3fee9f75e8ec5f74,
    0x3feea11473eb0187,
    0x3feea589994cce13,
    0x3feeace5422aa0db,
    0x3feeb737b0cdc5e5,
    0x3feec49182a3f090,
    0x3feed503b23e255d,
    0x3feee89f995ad3ad,
    0x3feeff76f2fb5e47,
    0x3fef199bdd85529c,
    0x3fef3720dcef9069,
    0x3fef5818dcfba487,
    0x3fef7c97337b9b5f,
    0x3fefa4afa2a490da,
    0x3fefd0765b6e4540,
];
/// `32 / ln 2`, the rounding shift `1.5 · 2^52`, and the cubic's coefficients scaled by
/// powers of 1/32 (glibc's `invln2_scaled`, `shift`, `poly_scaled`).
const INV_LN2_N: u64 = 0x4047_1547_652b_82fe;
const SHIFT: u64 = 0x4338_0000_0000_0000;
const C0: u64 = 0x3ebc_6af8_4b91_2394;
const C1: u64 = 0x3f2e_bfce_50fa_c4f3;
const C2: u64 = 0x3f96_2e42_ff0c_52d6;

/// The lanes' `expf` of four arguments in `(−88, 88)`. Not inlined: the two halves of a
/// packet inlined side by side were merged into 512-bit instructions (and a gather) where
/// the CPU has AVX-512, which slowed the whole core down (12 % more CPU time per frame).
#[inline(never)]
fn exp4(x: [f32; 4]) -> [f32; 4] {
    let c = |b: u64| f64x4::splat(f64::from_bits(b));
    let (inv, shift) = (c(INV_LN2_N), c(SHIFT));
    let xd = f64x4::from(x.map(f64::from));
    let kd = xd * inv + shift;
    let ki: [u64; 4] = bytemuck::cast(kd);
    let kd = kd - shift;
    let r = inv.mul_add(xd, -kd);
    let t = ki.map(|k| TABLE[(k % 32) as usize].wrapping_add(k << 47));
    let s: f64x4 = bytemuck::cast(u64x4::from(t));
    let z = c(C0).mul_add(r, c(C1));
    let r2 = r * r;
    let y = c(C2).mul_add(r, f64x4::ONE);
    let y = z.mul_add(r2, y);
    (y * s).to_array().map(|v| v as f32)
}

/// Whether [`exp4`] is the C library's `expf` here (checked once).
fn lanes_are_libm() -> bool {
    static SAME: OnceLock<bool> = OnceLock::new();
    *SAME.get_or_init(|| {
        // −63.09946 is rounded differently when `r` is not fused.
        let mut xs = vec![-63.099_46_f32, -0.0, 0.0, -87.99, 87.99, -1e-30, 1e-30];
        xs.extend((0..20_000).map(|i| -88.0 + i as f32 * (176.0 / 20_000.0)));
        xs.chunks(4).all(|c| {
            let a: [f32; 4] = std::array::from_fn(|i| c[i.min(c.len() - 1)]);
            exp4(a)
                .iter()
                .zip(a)
                .all(|(&g, x)| g.to_bits() == x.exp().to_bits())
        })
    })
}

/// `f32::exp` of each lane, bit for bit.
#[inline]
#[must_use]
pub fn exp_x8(x: F8) -> F8 {
    let a = x.to_array();
    if !(x.abs().cmp_lt(F8::splat(88.0)).all() && lanes_are_libm()) {
        return F8::from(a.map(f32::exp));
    }
    let lo = exp4([a[0], a[1], a[2], a[3]]);
    let hi = exp4([a[4], a[5], a[6], a[7]]);
    F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
        if i < 4 {
            lo[i]
        } else {
            hi[i - 4]
        }
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(mut bits: impl Iterator<Item = u32>) -> usize {
        let mut n = 0;
        loop {
            let mut a = [f32::NAN; LANES];
            let mut k = 0;
            for (slot, b) in a.iter_mut().zip(&mut bits) {
                *slot = f32::from_bits(b);
                k += 1;
            }
            if k == 0 {
                return n;
            }
            // A short last chunk repeats its first argument.
            for i in k..LANES {
                a[i] = a[0];
            }
            let got = exp_x8(F8::from(a)).to_array();
            for (g, x) in got.iter().zip(a) {
                assert_eq!(g.to_bits(), x.exp().to_bits(), "{x}");
            }
            n += k;
        }
    }

    #[test]
    fn lanes_are_the_c_librarys_expf_bit_for_bit() {
        assert!(lanes_are_libm() || !cfg!(target_os = "linux"));
        // Every 61st float in [−88, 0] and in [0, 88], the edges, and the special values.
        let n = check((0x8000_0000..0xc2b0_0000u32).step_by(61));
        let m = check((0..0x42b0_0000u32).step_by(61));
        let edges = [
            -88.0_f32,
            -87.999,
            88.0,
            89.0,
            -104.0,
            f32::NAN,
            f32::INFINITY,
        ]
        .map(f32::to_bits);
        check(
            edges
                .into_iter()
                .chain([f32::NEG_INFINITY.to_bits(), (-63.099_46_f32).to_bits()]),
        );
        assert!(n > 15_000_000 && m > 15_000_000, "{n} {m}");
    }

    #[test]
    #[ignore]
    fn every_float_in_the_fast_range_is_the_c_librarys_expf() {
        check(0x8000_0000..0xc2b0_0000u32);
        check(0..0x42b0_0000u32);
    }
}
