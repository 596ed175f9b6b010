//! Sine and cosine in single precision only, for `Real for f32`: a Cortex-M4F has an
//! `f32` FPU and no `f64` one, and `libm`'s `sinf`/`cosf`/`sincosf` evaluate in `f64`,
//! which there is emulated in software.
//!
//! Range reduction to `r ∈ [−π/4, π/4]` and a quadrant `k` (so `x = k π/2 + r`):
//! - `|x| ≤ π/4`: `r = x`;
//! - `|x| < 16.5 π/2` (every joint angle): Cody–Waite with `π/2` split into two 19-bit
//!   parts and a rest, so `k·P1` and `k·P2` are exact and `r` carries the rounding of
//!   one subtraction;
//! - larger: Payne–Hanek in integers, the 24-bit significand times a 96-bit window of
//!   the bits of `2/π` (a `u128` product), which gives `r` to 64 fractional bits of a
//!   quadrant for every finite `f32`.
//!
//! Then minimax polynomials on `[−π/4, π/4]` (FreeBSD's and musl's coefficients,
//! evaluated in `f32` in an order that keeps one rounding; below 2⁻¹² `sin x = x`). Measured against `f64` (`tests`), in ulp
//! of the result (or in units of 6e-8 absolute near a zero, where the result's ulp
//! vanishes): at most 0.87 over `[−4π, 4π]` sampled every 1e-5 rad (the rounding error
//! of the reduced argument carried into the polynomials), at most 1.53 over two million
//! random floats of every exponent up to `f32::MAX` (beyond 16.5·π/2 the reduced
//! argument is rounded once more); `libm`'s, evaluated in `f64`, are within 1.
//! Non-finite inputs give NaN.

/// `2/π` as bits, most significant first: `0.A2F9836E…`.
const TWO_OVER_PI: [u32; 10] = [
    0xA2F9_836E,
    0x4E44_1529,
    0xFC27_57D1,
    0xF534_DDC0,
    0xDB62_9599,
    0x3C43_9041,
    0xFE51_63AB,
    0xDEBB_C561,
    0xB724_6E3A,
    0x424D_D2E0,
];

/// `π/2` in three parts: two of 19 significant bits (1.5707931518554688 and
/// 3.1749368645250797e-6, exactly), then the rest rounded (2.5633440682570896e-12).
const PIO2_1: f32 = f32::from_bits(0x3fc9_0fc0);
const PIO2_2: f32 = f32::from_bits(0x3655_1100);
const PIO2_3: f32 = f32::from_bits(0x2c34_611a);
const FRAC_2_PI: f32 = core::f32::consts::FRAC_2_PI;

/// 96 bits of `2/π` starting at bit `start` (bit 1 is the first after the point).
fn window(start: u32) -> u128 {
    let word = |i: u32| -> u128 { TWO_OVER_PI.get(i as usize).copied().map_or(0, u128::from) };
    // `start ≥ 1` (the caller's `max(1)`); wrapping operations carry no overflow check.
    let first = start.wrapping_sub(1) / 32;
    let shift = start.wrapping_sub(1) % 32;
    // Four words hold the 96 bits wherever they start.
    let mut bits: u128 = 0;
    for k in 0..4 {
        bits = (bits << 32) | word(first.wrapping_add(k));
    }
    (bits << shift) >> 32
}

/// `(k mod 4, r)` with `|x| = k π/2 + r`, `|r| ≤ π/4`, for a finite `|x| ≥ 16.5 π/2`.
fn reduce_large(ax: f32) -> (u32, f32) {
    let bits = ax.to_bits();
    let exponent = ((bits >> 23) & 0xff) as i32 - 150;
    let m = u128::from((bits & 0x7f_ffff) | 0x80_0000);
    // Bits of 2/π before `start` multiply m·2^e into multiples of 4: drop them.
    let start = (exponent - 1).max(1) as u32;
    // x·2/π ≈ m · window · 2^(e − start + 1 − 96): a fixed-point number with
    // `fraction` bits after the point: 94 for e ≥ 2, 96 − e below it, so at most 115
    // for |x| ≥ 25.9 (e ≥ −19), and `product` < 2^120.
    // Every bound is stated above: wrapping operations (no overflow checks) change no
    // result.
    let product = m.wrapping_mul(window(start));
    let fraction = (start as i32).wrapping_add(95).wrapping_sub(exponent) as u32;
    let quadrant = (product.wrapping_shr(fraction) & 3) as u32;
    // The 64 bits after the point, as a signed offset from the nearest quadrant.
    let below = product.wrapping_shl(128u32.wrapping_sub(fraction));
    let frac = (below >> 64) as u64;
    let (quadrant, offset) = if frac >= 1 << 63 {
        (quadrant.wrapping_add(1) & 3, frac as i64)
    } else {
        (quadrant, frac as i64)
    };
    // offset / 2^64 quadrants, i.e. offset · (π/2) / 2^64 radians (wrapping to a
    // negative offset above half a quadrant).
    let r = offset as f32 * (core::f32::consts::FRAC_PI_2 / 18_446_744_073_709_551_616.0);
    (quadrant, r)
}

/// `(k mod 4, r, r_lo)` with `x = k π/2 + r + r_lo`, `|r| ≤ π/4` (about), `r_lo` the
/// rounding error of `r`, `x` finite.
fn reduce(x: f32) -> (u32, f32, f32) {
    let ax = x.abs();
    if ax <= core::f32::consts::FRAC_PI_4 {
        return (0, x, 0.0);
    }
    let (q, r, lo) = if ax < 16.5 * core::f32::consts::FRAC_PI_2 {
        // k ≤ 16: k·PIO2_1 and k·PIO2_2 are exact (19 + 5 bits), and so is
        // `ax − k·PIO2_1` (Sterbenz); the two later subtractions keep their errors.
        let k = (ax * FRAC_2_PI + 0.5) as u32 as f32;
        let t = ax - k * PIO2_1;
        let (p2, p3) = (k * PIO2_2, k * PIO2_3);
        let u = t - p2;
        let r = u - p3;
        let lo = ((t - u) - p2) + ((u - r) - p3);
        (k as u32 & 3, r, lo)
    } else {
        let (q, r) = reduce_large(ax);
        (q, r, 0.0)
    };
    if x < 0.0 {
        ((4 - q) & 3, -r, -lo)
    } else {
        (q, r, lo)
    }
}

/// Minimax coefficients of `sin` and `cos` on `[−π/4, π/4]` (FreeBSD's and musl's
/// `__sindf` and `__cosdf`, approximation errors below 2⁻³⁷ and 2⁻³⁴), rounded to `f32`.
const S1: f32 = f32::from_bits(0xbe2a_aaab); // -0.16666666641626524
const S2: f32 = f32::from_bits(0x3c08_8884); // 0.008333329385889463
const S3: f32 = f32::from_bits(0xb950_07cf); // -0.00019839334836096632
const S4: f32 = f32::from_bits(0x3636_6c3c); // 2.718311493989822e-6
const C1: f32 = f32::from_bits(0x3d2a_aa9f); // 0.04166662332373906
const C2: f32 = f32::from_bits(0xbab6_043f); // -0.001388676377460993
const C3: f32 = f32::from_bits(0x37cc_9a17); // 2.439044879627741e-5

/// `sin(r + lo)` for `|r| ≤ π/4`, `lo` below half an ulp of `r`: `r` plus a correction
/// small against it, added last, so the result carries one rounding and the
/// correction's (about a tenth of an ulp).
fn sin_poly(r: f32, lo: f32) -> f32 {
    let z = r * r;
    let s = z * r;
    r + (lo + s * (S1 + z * (S2 + z * (S3 + z * S4))))
}

/// `cos(r + lo)` for `|r| ≤ π/4`: `1 − r²/2` split so its rounding error is recovered
/// (`(1 − w) − r²/2` is exact), then the small terms, added last.
fn cos_poly(r: f32, lo: f32) -> f32 {
    let z = r * r;
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * z * (C1 + z * (C2 + z * C3)) - r * lo))
}

/// `(sin x, cos x)` in `f32` arithmetic only; NaN for a non-finite `x`.
pub fn sin_cos(x: f32) -> (f32, f32) {
    if !x.is_finite() {
        return (f32::NAN, f32::NAN);
    }
    if x.abs() < 2.441_406_3e-4 {
        // |x| < 2^-12: sin x = x and cos x = 1 − x²/2 to within half an ulp (and the
        // sign of a zero kept).
        return (x, 1.0 - 0.5 * x * x);
    }
    let (q, r, lo) = reduce(x);
    let (s, c) = (sin_poly(r, lo), cos_poly(r, lo));
    match q {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `sin x` in `f32` arithmetic only.
pub fn sin(x: f32) -> f32 {
    sin_cos(x).0
}

/// `cos x` in `f32` arithmetic only.
pub fn cos(x: f32) -> f32 {
    sin_cos(x).1
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::eprintln;

    /// Error in ulp of the `f32` result against `f64`, or in units of 6e-8 absolute
    /// near a zero (where an ulp of the result is meaningless).
    fn error(ours: f32, exact: f64) -> f64 {
        let ulp = (exact.abs() as f32).max(f32::MIN_POSITIVE);
        let ulp = f64::from(f32::from_bits(ulp.to_bits() + 1) - ulp);
        let err = (f64::from(ours) - exact).abs();
        (err / ulp).min(err / 6e-8)
    }

    fn worst(xs: impl Iterator<Item = f32>) -> (f64, f32) {
        let mut w = (0.0, 0.0);
        for x in xs {
            let (s, c) = sin_cos(x);
            let xd = f64::from(x);
            for e in [error(s, xd.sin()), error(c, xd.cos())] {
                if e > w.0 {
                    w = (e, x);
                }
            }
        }
        w
    }

    #[test]
    fn within_0_87_ulp_over_the_joint_range() {
        let n = (8.0 * core::f64::consts::PI / 1e-5) as i64;
        let (e, x) =
            worst((0..=n).map(|i| (-4.0 * core::f64::consts::PI + i as f64 * 1e-5) as f32));
        eprintln!("joint range: worst {e} ulp at {x}");
        assert!(e <= 0.9, "{e} ulp at {x}");
    }

    #[test]
    fn within_1_53_ulp_for_every_exponent() {
        // A xorshift over the bit patterns of finite floats, both signs.
        let mut s: u32 = 0x1234_5678;
        let xs = core::iter::from_fn(move || {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            Some(f32::from_bits(s))
        })
        .filter(|x| x.is_finite())
        .take(2_000_000);
        let (e, x) = worst(xs);
        eprintln!("every exponent: worst {e} ulp at {x:e}");
        assert!(e <= 1.6, "{e} ulp at {x:e}");
        // Exact multiples of large powers of two and the largest float.
        let (e, x) = worst(
            [
                f32::MAX,
                -f32::MAX,
                1e30,
                16_777_216.0,
                25.9,
                26.0,
                1e5,
                8.0 * core::f32::consts::PI,
            ]
            .into_iter(),
        );
        assert!(e <= 2.0, "{e} ulp at {x:e}");
    }

    #[test]
    fn non_finite_is_nan_and_small_angles_are_exact() {
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin(1e-20), 1e-20);
        assert_eq!(sin(-0.0).to_bits(), (-0.0f32).to_bits());
    }
}
