//! The scalar abstraction every generated function is written against.
//!
//! [`Real`] is implemented for `f32` and `f64` on top of `libm`, so generated code runs
//! without `std` and without `alloc` (the `thumbv7em-none-eabihf` build in CI proves it);
//! `f32`'s sine and cosine are the project's own, in single precision only (`trig32`).
//! **Invariant:** every method is total: none panics, whatever the input.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A floating-point scalar usable by generated code: `f32` (Cortex-M4F FPU) or `f64`.
///
/// Elementary functions follow `libm`; [`Real::sgn`] is the mathematical sign (zero at
/// zero), while [`Real::signum`] follows `f64::signum` (±1 for ±0).
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// Converts an `f64` literal (rounding to nearest for `f32`).
    fn lit(value: f64) -> Self;
    /// Converts to `f64` exactly (`f32` widens without rounding).
    fn to_f64(self) -> f64;
    /// Additive identity.
    #[inline(always)]
    fn zero() -> Self {
        Self::lit(0.0)
    }
    /// Multiplicative identity.
    #[inline(always)]
    fn one() -> Self {
        Self::lit(1.0)
    }
    /// Sine of an angle in radians.
    fn sin(self) -> Self;
    /// Cosine of an angle in radians.
    fn cos(self) -> Self;
    /// Sine and cosine of the same angle in one call, `(sin, cos)`.
    fn sin_cos(self) -> (Self, Self);
    /// Tangent of an angle in radians.
    fn tan(self) -> Self;
    /// Square root; NaN for negative input.
    fn sqrt(self) -> Self;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `1` for positive (including `+0`), `-1` for negative (including `-0`), NaN for NaN,
    /// as `f64::signum`.
    fn signum(self) -> Self;
    /// Mathematical sign: `-1`, `0` or `1`; NaN for NaN.
    #[inline(always)]
    fn sgn(self) -> Self {
        if self > Self::zero() {
            Self::one()
        } else if self < Self::zero() {
            -Self::one()
        } else {
            // Zero stays zero and NaN stays NaN.
            self
        }
    }
    /// Integer power by repeated multiplication (`x^0 = 1`).
    #[inline]
    fn powi(self, n: i32) -> Self {
        let mut base = self;
        let mut exp = n.unsigned_abs();
        let mut acc = Self::one();
        while exp > 0 {
            if exp & 1 == 1 {
                acc *= base;
            }
            base *= base;
            exp >>= 1;
        }
        if n < 0 {
            Self::one() / acc
        } else {
            acc
        }
    }
    /// Four-quadrant arctangent of `self / x` (`self` is y), in `[-π, π]`.
    fn atan2(self, x: Self) -> Self;
    /// `e^self`.
    fn exp(self) -> Self;
    /// Natural logarithm; NaN for negative input, `-∞` at zero.
    fn ln(self) -> Self;
    /// Whether the value is neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// `self` limited to `[lo, hi]` (`lo <= hi`); NaN stays NaN.
    #[inline(always)]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        if self < lo {
            lo
        } else if self > hi {
            hi
        } else {
            self
        }
    }
    /// Smaller of two values; if one is NaN, the other.
    fn min(self, other: Self) -> Self;
    /// Larger of two values; if one is NaN, the other.
    fn max(self, other: Self) -> Self;
}

macro_rules! impl_real {
    ($t:ty, $sin:path, $cos:path, $sincos:path, $tan:ident, $sqrt:path, $tanh:ident,
     $fabs:ident, $fmin:ident, $fmax:ident, $atan2:ident, $exp:ident, $log:ident) => {
        impl Real for $t {
            #[inline(always)]
            fn lit(value: f64) -> Self {
                value as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn sin(self) -> Self {
                $sin(self)
            }
            #[inline(always)]
            fn cos(self) -> Self {
                $cos(self)
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
            }
            #[inline(always)]
            fn tan(self) -> Self {
                libm::$tan(self)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            #[inline(always)]
            fn tanh(self) -> Self {
                libm::$tanh(self)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                libm::$fabs(self)
            }
            #[inline(always)]
            fn signum(self) -> Self {
                if self.is_nan() {
                    self
                } else if self.is_sign_negative() {
                    -1.0
                } else {
                    1.0
                }
            }
            #[inline(always)]
            fn atan2(self, x: Self) -> Self {
                libm::$atan2(self, x)
            }
            #[inline(always)]
            fn exp(self) -> Self {
                libm::$exp(self)
            }
            #[inline(always)]
            fn ln(self) -> Self {
                libm::$log(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline(always)]
            fn min(self, other: Self) -> Self {
                libm::$fmin(self, other)
            }
            #[inline(always)]
            fn max(self, other: Self) -> Self {
                libm::$fmax(self, other)
            }
        }
    };
}

/// The correctly rounded `f32` square root. On a hard-float Arm target the FPU's
/// `vsqrt.f32` (14 cycles on a Cortex-M4F, 5 instructions with the register moves; 12
/// executed per call against 55 for `libm`'s `sqrtf`, which computes in integers there:
/// BENCHMARKS.md, "Firmware"). Both are correctly rounded (IEEE 754; NaN for negative
/// input).
#[inline(always)]
#[allow(unsafe_code, reason = "one FPU instruction the compiler does not emit")]
fn sqrt_f32(x: f32) -> f32 {
    #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
    {
        let mut bits = x.to_bits();
        // SAFETY: FPU register s0 is saved and restored around the instruction (Rust's
        // `sreg` operands need the `vfp2` feature, which single-precision targets lack);
        // no memory but the pushed word is touched.
        unsafe {
            core::arch::asm!(
                "vpush {{s0}}",
                "vmov s0, {x}",
                "vsqrt.f32 s0, s0",
                "vmov {x}, s0",
                "vpop {{s0}}",
                x = inout(reg) bits,
                options(nomem),
            );
        }
        f32::from_bits(bits)
    }
    #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
    {
        libm::sqrtf(x)
    }
}

impl_real!(
    f64,
    libm::sin,
    libm::cos,
    libm::sincos,
    tan,
    libm::sqrt,
    tanh,
    fabs,
    fmin,
    fmax,
    atan2,
    exp,
    log
);
// Sine and cosine in single precision only (`trig32`): `libm`'s evaluate in `f64`,
// which a Cortex-M4F emulates in software. The square root is the FPU's where there is
// one (`sqrt_f32`).
impl_real!(
    f32,
    crate::trig32::sin,
    crate::trig32::cos,
    crate::trig32::sin_cos,
    tanf,
    sqrt_f32,
    tanhf,
    fabsf,
    fminf,
    fmaxf,
    atan2f,
    expf,
    logf
);

#[cfg(test)]
mod tests {
    use super::Real;

    fn check_both(f: impl Fn(f64) -> (f64, f64), x: f64) {
        let (got, want) = f(x);
        assert!(
            (got - want).abs() <= 1e-6 * (1.0 + want.abs()),
            "{x}: {got} vs {want}"
        );
    }

    #[test]
    fn f32_and_f64_agree_with_reference_values() {
        for &x in &[-2.5, -1.0, -0.1, 0.0, 0.3, 1.2, 3.0] {
            check_both(|x| (Real::sin(x as f32) as f64, x.sin()), x);
            check_both(|x| (Real::cos(x as f32) as f64, x.cos()), x);
            check_both(|x| (Real::tanh(x as f32) as f64, x.tanh()), x);
            check_both(|x| (Real::sin(x), x.sin()), x);
            check_both(|x| (<f64 as Real>::abs(x), x.abs()), x);
            let (s, c) = Real::sin_cos(x);
            assert_eq!((s, c), (Real::sin(x), Real::cos(x)));
        }
        check_both(|x| (Real::sqrt(x as f32) as f64, x.sqrt()), 2.0);
        check_both(|x| (Real::tan(x), x.tan()), 0.7);
        for &(y, x) in &[
            (1.0, 1.0),
            (1.0, -1.0),
            (-1.0, -1.0),
            (-0.5, 2.0),
            (0.0, -1.0),
        ] {
            check_both(
                |_| (Real::atan2(y as f32, x as f32) as f64, f64::atan2(y, x)),
                0.0,
            );
            check_both(|_| (Real::atan2(y, x), f64::atan2(y, x)), 0.0);
        }
        check_both(|x| (Real::exp(x as f32) as f64, x.exp()), 1.5);
        check_both(|x| (Real::ln(x as f32) as f64, x.ln()), 2.5);
        assert!(Real::is_finite(1.0_f32) && !Real::is_finite(f64::NAN));
        assert!(!Real::is_finite(f32::INFINITY));
        assert_eq!(Real::clamp_to(3.0_f64, -1.0, 1.0), 1.0);
        assert_eq!(Real::clamp_to(-3.0_f32, -1.0, 1.0), -1.0);
        assert!(Real::clamp_to(f64::NAN, -1.0, 1.0).is_nan());
    }

    #[test]
    fn sign_functions() {
        assert_eq!(<f64 as Real>::sgn(0.0), 0.0);
        assert_eq!(<f64 as Real>::sgn(-3.0), -1.0);
        assert_eq!(<f32 as Real>::sgn(2.0), 1.0);
        assert!(<f64 as Real>::sgn(f64::NAN).is_nan());
        assert_eq!(<f64 as Real>::signum(0.0), 1.0);
        assert_eq!(<f64 as Real>::signum(-0.0), -1.0);
        assert!(<f32 as Real>::signum(f32::NAN).is_nan());
    }

    #[test]
    fn powi_min_max() {
        assert_eq!(<f64 as Real>::powi(3.0, 0), 1.0);
        assert_eq!(<f64 as Real>::powi(3.0, 3), 27.0);
        assert_eq!(<f64 as Real>::powi(2.0, -2), 0.25);
        assert_eq!(<f32 as Real>::powi(-2.0, 5), -32.0);
        assert_eq!(<f64 as Real>::min(1.0, f64::NAN), 1.0);
        assert_eq!(<f64 as Real>::max(1.0, 2.0), 2.0);
        assert_eq!(<f64 as Real>::lit(0.1).to_f64(), 0.1);
        assert_eq!(<f32 as Real>::lit(0.5).to_f64(), 0.5);
    }
}
