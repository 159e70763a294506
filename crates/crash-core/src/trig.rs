//! The program's own sine, cosine and arctangent: the same last bits on
//! every platform and in every SIMD lane.
//!
//! The C library's `sin`, `cos` and `atan2` differ between platforms
//! (glibc, the MinGW runtime, the WebAssembly build's Rust `libm`) in the
//! last bit, and a SIMD version of them (four samples at a time in
//! `wide::f64x4`) would differ again: the Monte Carlo kernel in lanes could
//! not give the values of [`crate::reconstruct::reconstruct`] bit for bit.
//! The functions here are written once, generic over [`Lane`], with `+`,
//! `−`, `×`, `÷`, comparisons and selects only (no fused multiply-add, no
//! library call on the usual path); IEEE 754 rounds each of those the same
//! in a scalar and in a lane, so [`sin`] of an `f64` and [`sin_lanes`] of
//! an `f64x4` are the same bits, lane by lane (tested in `tests/trig.rs`).
//!
//! # Method
//!
//! - **sin, cos**: x = n·π/2 + r, n = x·2/π rounded to the nearest integer
//!   (ties to even, by adding and subtracting 1.5·2⁵², exact), r by
//!   fdlibm's `__rem_pio2` (Sun Microsystems 1993; musl
//!   `src/math/__rem_pio2.c`), Cody–Waite with π/2 in parts of 33
//!   significant bits (`PIO2_1`, `PIO2_2`, `PIO2_3`, each with its tail):
//!   n·part is exact for |n| < 2²⁰, the first round gives r as a pair
//!   hi + lo good to about 2⁻⁸⁵, and where r has cancelled (|r| < 2⁻¹⁵|x|,
//!   < 2⁻⁴⁸|x|: x near a multiple of π/2) a second and a third round
//!   carry it to 2⁻¹¹⁸ and 2⁻¹⁵¹. The polynomials on [−π/4, π/4] are
//!   fdlibm's `__kernel_sin` and `__kernel_cos` (as in musl and the Rust
//!   `libm` crate), which take the tail lo; the quadrant n mod 4 picks
//!   ±sin r or ±cos r (the last two bits of n + 1.5·2⁵²). For |x| ≤ 0.78 (n = 0) the kernels take x
//!   itself, which is what the reduction would give them.
//! - A scalar takes the branches (a round that is not needed, the kernel
//!   that is not picked, is not computed); lanes compute what any lane
//!   needs and select. Each lane's value is the scalar's either way.
//! # Range and accuracy
//!
//! - [`sin`], [`cos`], [`sin_cos`]: the reduction is exact for
//!   |x| ≤ [`REDUCTION_LIMIT`] (10⁶ rad). Beyond it, and for ±∞ and NaN,
//!   the function calls the platform's library (`f64::sin`, `f64::cos`),
//!   in lanes lane by lane: values there are only as portable as the
//!   library's. The program's angles are within a few turns.
//! - [`atan2`], [`atan`]: every finite and infinite argument, except when
//!   |x| + |y| overflows (both near `f64::MAX`), where the library is called.
//! - Measured against glibc's libm on x86-64 (`tests/trig.rs`, random
//!   inputs over |x| ≤ 10⁴, log-uniform down to 10⁻³⁰⁰, dense sweeps
//!   around the multiples of π/4): sin and cos at most 1 ulp apart, atan2
//!   at most 2 (`docs/trig.md`).
//! - Exact values: sin(±0) = ±0, cos(±0) = 1, sin(−x) = −sin x and
//!   cos(−x) = cos x bit for bit, [`sin_cos`]`(x)` = ([`sin`]`(x)`,
//!   [`cos`]`(x)`) bit for bit, atan2 of zeros and infinities as C99 gives.

// The coefficients are written as their sources publish them (more digits
// than a double holds; each rounds to the double of the source's hex).
#![allow(clippy::excessive_precision)]

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number, or several in SIMD lanes, that the functions of this module
/// take: the IEEE 754 operations, comparisons giving a mask, and a select.
///
/// Implemented for `f64` (the mask is a `bool`) and for `wide::f64x4` (the
/// mask is an `f64x4` of all-ones or all-zeros lanes). Every operation must
/// round exactly as the scalar IEEE 754 operation does, lane by lane: that
/// is what makes the lanes' results the scalar's bit for bit.
pub trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// The result of a comparison: one truth value a lane.
    type Mask: Copy;
    /// The number of lanes (1 for `f64`).
    const LANES: usize;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// Every lane of the mask `b`.
    fn mask(b: bool) -> Self::Mask;
    /// |x| (the sign bit cleared).
    fn abs(self) -> Self;
    /// √x, correctly rounded.
    fn sqrt(self) -> Self;
    /// `self < other`, lane by lane (false with a NaN).
    fn lt(self, other: Self) -> Self::Mask;
    /// `self <= other`, lane by lane (false with a NaN).
    fn le(self, other: Self) -> Self::Mask;
    /// `self == other`, lane by lane (false with a NaN; −0 == 0).
    fn eq(self, other: Self) -> Self::Mask;
    /// The sign bit is set (−0 and −∞ included).
    fn sign_negative(self) -> Self::Mask;
    /// Not a number.
    fn is_nan(self) -> Self::Mask;
    /// Both masks true.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Either mask true.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Not the mask.
    fn not(a: Self::Mask) -> Self::Mask;
    /// [`and`](Lane::and), `b` evaluated only where it can matter (a
    /// scalar: `a && b()`; lanes: both).
    fn and_then(a: Self::Mask, b: impl FnOnce() -> Self::Mask) -> Self::Mask;
    /// [`or`](Lane::or), `b` evaluated only where it can matter (a
    /// scalar: `a || b()`; lanes: both).
    fn or_else(a: Self::Mask, b: impl FnOnce() -> Self::Mask) -> Self::Mask;
    /// Any lane of the mask true.
    fn any(mask: Self::Mask) -> bool;
    /// Every lane of the mask true.
    fn all(mask: Self::Mask) -> bool;
    /// `if_true` in the lanes where `mask` holds, `if_false` elsewhere.
    fn select(mask: Self::Mask, if_true: Self, if_false: Self) -> Self;
    /// `if_true()` in the lanes where `mask` holds, `if_false()` elsewhere.
    /// A scalar evaluates only the one it takes; lanes evaluate both and
    /// select (the same bits either way: each lane's value is the one the
    /// scalar would compute).
    fn pick(mask: Self::Mask, if_true: impl FnOnce() -> Self, if_false: impl FnOnce() -> Self) -> Self;
    /// [`pick`](Lane::pick) for several values at once.
    fn pick_n<const N: usize>(
        mask: Self::Mask,
        if_true: impl FnOnce() -> [Self; N],
        if_false: impl FnOnce() -> [Self; N],
    ) -> [Self; N];
    /// `f()` in the lanes where `mask` holds, `base` elsewhere; `f` is not
    /// evaluated where no lane needs it.
    fn when<const N: usize>(mask: Self::Mask, base: [Self; N], f: impl FnOnce() -> [Self; N]) -> [Self; N];
    /// In the lanes where `mask` holds, `f` of those lanes of `args`;
    /// elsewhere `self`. The way out to the library for the arguments
    /// outside the documented ranges.
    fn patch(self, mask: Self::Mask, args: Self, f: impl Fn(f64) -> f64) -> Self;
    /// [`patch`](Lane::patch) for a function of two arguments.
    fn patch2(self, mask: Self::Mask, a: Self, b: Self, f: impl Fn(f64, f64) -> f64) -> Self;
    /// The quadrant q = n mod 4 of `shifted` = n + 1.5·2⁵² (n a whole
    /// number, |n| < 2⁵¹; its last two bits are q) as three masks: q odd,
    /// q ∈ {2, 3} (sin negative), q ∈ {1, 2} (cos negative).
    fn quadrant(shifted: Self) -> [Self::Mask; 3];
}

impl Lane for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn mask(b: bool) -> bool {
        b
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn lt(self, other: f64) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: f64) -> bool {
        self <= other
    }
    #[inline(always)]
    #[allow(clippy::float_cmp)] // an exact comparison is what is asked
    fn eq(self, other: f64) -> bool {
        self == other
    }
    #[inline(always)]
    fn sign_negative(self) -> bool {
        self.is_sign_negative()
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline(always)]
    fn or(a: bool, b: bool) -> bool {
        a | b
    }
    #[inline(always)]
    fn not(a: bool) -> bool {
        !a
    }
    #[inline(always)]
    fn and_then(a: bool, b: impl FnOnce() -> bool) -> bool {
        a && b()
    }
    #[inline(always)]
    fn or_else(a: bool, b: impl FnOnce() -> bool) -> bool {
        a || b()
    }
    #[inline(always)]
    fn any(mask: bool) -> bool {
        mask
    }
    #[inline(always)]
    fn all(mask: bool) -> bool {
        mask
    }
    #[inline(always)]
    fn select(mask: bool, if_true: f64, if_false: f64) -> f64 {
        if mask {
            if_true
        } else {
            if_false
        }
    }
    #[inline(always)]
    fn pick(mask: bool, if_true: impl FnOnce() -> f64, if_false: impl FnOnce() -> f64) -> f64 {
        if mask {
            if_true()
        } else {
            if_false()
        }
    }
    #[inline(always)]
    fn pick_n<const N: usize>(
        mask: bool,
        if_true: impl FnOnce() -> [f64; N],
        if_false: impl FnOnce() -> [f64; N],
    ) -> [f64; N] {
        if mask {
            if_true()
        } else {
            if_false()
        }
    }
    #[inline(always)]
    fn when<const N: usize>(mask: bool, base: [f64; N], f: impl FnOnce() -> [f64; N]) -> [f64; N] {
        if mask {
            f()
        } else {
            base
        }
    }
    #[inline(always)]
    fn patch(self, mask: bool, args: f64, f: impl Fn(f64) -> f64) -> f64 {
        if mask {
            f(args)
        } else {
            self
        }
    }
    #[inline(always)]
    fn patch2(self, mask: bool, a: f64, b: f64, f: impl Fn(f64, f64) -> f64) -> f64 {
        if mask {
            f(a, b)
        } else {
            self
        }
    }
    #[inline(always)]
    fn quadrant(shifted: f64) -> [bool; 3] {
        let q = shifted.to_bits();
        [q & 1 != 0, q & 2 != 0, q.wrapping_add(1) & 2 != 0]
    }
}

/// The `wide` SIMD types as lanes: `f64x4` (four lanes; two SSE2
/// registers on the baseline x86-64 target, one AVX register where the
/// build enables AVX) and `f64x2` (two lanes, one SSE2 register).
macro_rules! wide_lane {
    ($f:ty, $u:ty, $n:expr) => {
        impl Lane for $f {
            type Mask = $f;
            const LANES: usize = $n;
            #[inline(always)]
            fn splat(x: f64) -> Self {
                <$f>::splat(x)
            }
            #[inline(always)]
            fn mask(b: bool) -> Self {
                <$f>::splat(f64::from_bits(if b { u64::MAX } else { 0 }))
            }
            #[inline(always)]
            fn abs(self) -> Self {
                <$f>::abs(self)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$f>::sqrt(self)
            }
            #[inline(always)]
            fn lt(self, other: Self) -> Self {
                self.simd_lt(other)
            }
            #[inline(always)]
            fn le(self, other: Self) -> Self {
                self.simd_le(other)
            }
            #[inline(always)]
            fn eq(self, other: Self) -> Self {
                self.simd_eq(other)
            }
            #[inline(always)]
            fn sign_negative(self) -> Self {
                self.is_sign_negative()
            }
            #[inline(always)]
            fn is_nan(self) -> Self {
                <$f>::is_nan(self)
            }
            #[inline(always)]
            fn and(a: Self, b: Self) -> Self {
                a & b
            }
            #[inline(always)]
            fn or(a: Self, b: Self) -> Self {
                a | b
            }
            #[inline(always)]
            fn not(a: Self) -> Self {
                !a
            }
            #[inline(always)]
            fn and_then(a: Self, b: impl FnOnce() -> Self) -> Self {
                a & b()
            }
            #[inline(always)]
            fn or_else(a: Self, b: impl FnOnce() -> Self) -> Self {
                a | b()
            }
            #[inline(always)]
            fn any(mask: Self) -> bool {
                mask.any()
            }
            #[inline(always)]
            fn all(mask: Self) -> bool {
                mask.all()
            }
            #[inline(always)]
            fn select(mask: Self, if_true: Self, if_false: Self) -> Self {
                mask.select(if_true, if_false)
            }
            #[inline(always)]
            fn pick(mask: Self, if_true: impl FnOnce() -> Self, if_false: impl FnOnce() -> Self) -> Self {
                let [v] = Self::pick_n(mask, || [if_true()], || [if_false()]);
                v
            }
            #[inline(always)]
            fn pick_n<const N: usize>(
                mask: Self,
                if_true: impl FnOnce() -> [Self; N],
                if_false: impl FnOnce() -> [Self; N],
            ) -> [Self; N] {
                if mask.all() {
                    return if_true();
                }
                if !mask.any() {
                    return if_false();
                }
                let (t, f) = (if_true(), if_false());
                std::array::from_fn(|i| mask.select(t[i], f[i]))
            }
            #[inline(always)]
            fn when<const N: usize>(mask: Self, base: [Self; N], f: impl FnOnce() -> [Self; N]) -> [Self; N] {
                if !mask.any() {
                    return base;
                }
                let new = f();
                std::array::from_fn(|i| mask.select(new[i], base[i]))
            }
            #[inline]
            fn patch(self, mask: Self, args: Self, f: impl Fn(f64) -> f64) -> Self {
                if !mask.any() {
                    return self;
                }
                let (m, a, mut out) = (mask.to_bits().to_array(), args.to_array(), self.to_array());
                for l in 0..$n {
                    if m[l] != 0 {
                        out[l] = f(a[l]);
                    }
                }
                <$f>::from_array(out)
            }
            #[inline]
            fn patch2(self, mask: Self, a: Self, b: Self, f: impl Fn(f64, f64) -> f64) -> Self {
                if !mask.any() {
                    return self;
                }
                let (m, a, b, mut out) = (
                    mask.to_bits().to_array(),
                    a.to_array(),
                    b.to_array(),
                    self.to_array(),
                );
                for l in 0..$n {
                    if m[l] != 0 {
                        out[l] = f(a[l], b[l]);
                    }
                }
                <$f>::from_array(out)
            }
            #[inline(always)]
            fn quadrant(shifted: Self) -> [Self; 3] {
                let q = shifted.to_bits();
                let (one, two) = (<$u>::splat(1), <$u>::splat(2));
                [
                    (q & one).simd_eq(one),
                    (q & two).simd_eq(two),
                    ((q + one) & two).simd_eq(two),
                ]
                .map(<$f>::from_bits)
            }
        }
    };
}

wide_lane!(wide::f64x4, wide::u64x4, 4);
wide_lane!(wide::f64x2, wide::u64x2, 2);

/// The largest |x| that [`sin`], [`cos`] and [`sin_cos`] reduce exactly
/// themselves (rad); beyond it they call the platform's library.
///
/// n = x·2/π stays below 2²⁰, so that n times each 33-bit part of π/2 is
/// exact.
pub const REDUCTION_LIMIT: f64 = 1.0e6;

/// 1.5·2⁵²: added and subtracted, it rounds |v| < 2⁵¹ to the nearest
/// integer, ties to even (the same in every lane).
const TO_INT: f64 = 6_755_399_441_055_744.0;
/// 2/π (fdlibm's `invpio2`, 0x3FE45F30_6DC9C883).
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// π/2 in parts (fdlibm's `e_rem_pio2.c`): the first 33 bits, the next 33
/// bits, the next 33 bits, and the rest rounded.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00; // 0x3FF921FB_54400000
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11; // 0x3DD0B461_1A626331
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11; // 0x3DD0B461_1A600000
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21; // 0x3BA3198A_2E037073
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21; // 0x3BA3198A_2E000000
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32; // 0x397B839A_252049C1
/// 2⁻¹⁵ and 2⁻⁴⁸: a remainder below |x| times these has lost bits to
/// cancellation, and takes the next round (fdlibm's exponent tests
/// `ex − ey > 16`, `> 49`, with a margin).
const ROUND_2: f64 = 3.051_757_812_5e-5;
const ROUND_3: f64 = 3.552_713_678_800_501e-15;

// fdlibm's __kernel_sin (k_sin.c, Sun Microsystems 1993; musl src/math/__sin.c):
// sin x ≈ x + S1 x³ + … + S6 x¹³ on [−π/4, π/4], |error| < 2^−58.
const S1: f64 = -1.666_666_666_666_663_243_48e-01; // 0xBFC55555_55555549
const S2: f64 = 8.333_333_333_322_489_461_24e-03; // 0x3F811111_1110F8A6
const S3: f64 = -1.984_126_982_985_794_931_34e-04; // 0xBF2A01A0_19C161D5
const S4: f64 = 2.755_731_370_707_006_767_89e-06; // 0x3EC71DE3_57B1FE7D
const S5: f64 = -2.505_076_025_340_686_341_95e-08; // 0xBE5AE5E6_8A2B9CEB
const S6: f64 = 1.589_690_995_211_550_102_21e-10; // 0x3DE5D93A_5ACFD57C

// fdlibm's __kernel_cos (k_cos.c; musl src/math/__cos.c):
// cos x ≈ 1 − x²/2 + C1 x⁴ + … + C6 x¹⁴ on [−π/4, π/4], |error| < 2^−58.
const C1: f64 = 4.166_666_666_666_660_190_37e-02; // 0x3FA55555_5555554C
const C2: f64 = -1.388_888_888_887_410_957_49e-03; // 0xBF56C16C_16C15177
const C3: f64 = 2.480_158_728_947_672_941_78e-05; // 0x3EFA01A0_19CB1590
const C4: f64 = -2.755_731_435_139_066_330_35e-07; // 0xBE927E4F_809C52AD
const C5: f64 = 2.087_572_321_298_174_827_90e-09; // 0x3E21EE9E_BDB4B1C4
const C6: f64 = -1.135_964_755_778_819_482_65e-11; // 0xBDA8FAE9_BE8838D4

/// x = n·π/2 + (hi + lo): (hi, lo, n mod 4 as [`Lane::quadrant`]'s masks), hi + lo
/// to about 2⁻⁸⁵ relative, more where the remainder cancels.
/// fdlibm's `__rem_pio2` for |x| < 2²⁰·π/2 (musl `src/math/__rem_pio2.c`),
/// with its second and third rounds where the remainder has cancelled.
#[inline(always)]
fn reduce<L: Lane>(x: L) -> (L, L, [L::Mask; 3]) {
    let to_int = L::splat(TO_INT);
    let shifted = x * L::splat(INV_PIO2) + to_int;
    let n = shifted - to_int;
    // Exact: n·PIO2_1 has at most 53 bits, and x and it are within a factor
    // of two of each other (Sterbenz) or n = 0.
    let r = x - n * L::splat(PIO2_1);
    let w = n * L::splat(PIO2_1T);
    let ax = x.abs();
    let first = [r, w, r - w];
    let round = |[t, _, _]: [L; 3], part: f64, tail: f64| {
        let w = n * L::splat(part);
        let r = t - w;
        let w = n * L::splat(tail) - ((t - r) - w);
        [r, w, r - w]
    };
    // The third round only where the second was taken (a lane that did not
    // need the second cannot need the third: 2⁻⁴⁸ < 2⁻¹⁵).
    let [r, w, hi] = L::when(first[2].abs().lt(ax * L::splat(ROUND_2)), first, || {
        let second = round(first, PIO2_2, PIO2_2T);
        L::when(second[2].abs().lt(ax * L::splat(ROUND_3)), second, || {
            round(second, PIO2_3, PIO2_3T)
        })
    });
    let lo = (r - hi) - w;
    (hi, lo, L::quadrant(shifted))
}

/// fdlibm's `__kernel_sin(x, y, 1)`: sin(x + y) for |x + y| ≤ π/4, y the tail.
#[inline(always)]
fn kernel_sin<L: Lane>(x: L, y: L) -> L {
    let z = x * x;
    let w = z * z;
    let r = L::splat(S2) + z * (L::splat(S3) + z * L::splat(S4)) + z * w * (L::splat(S5) + z * L::splat(S6));
    let v = z * x;
    x - ((z * (L::splat(0.5) * y - v * r) - y) - v * L::splat(S1))
}

/// fdlibm's `__kernel_cos(x, y)`: cos(x + y) for |x + y| ≤ π/4, y the tail.
#[inline(always)]
fn kernel_cos<L: Lane>(x: L, y: L) -> L {
    let z = x * x;
    let w = z * z;
    let r = z * (L::splat(C1) + z * (L::splat(C2) + z * L::splat(C3)))
        + w * w * (L::splat(C4) + z * (L::splat(C5) + z * L::splat(C6)));
    let hz = L::splat(0.5) * z;
    let w = L::splat(1.0) - hz;
    w + (((L::splat(1.0) - w) - hz) + (z * r - x * y))
}

/// Below this |x|, n = 0 (x·2/π < 0.4966): the reduction gives hi = x,
/// lo = 0 and the first quadrant, so the kernels may take x directly (the
/// same bits).
const NO_REDUCTION: f64 = 0.78;

/// Every lane within ±[`NO_REDUCTION`].
#[inline(always)]
fn all_small<L: Lane>(x: L) -> bool {
    L::all(x.abs().le(L::splat(NO_REDUCTION)))
}

/// The lanes outside the exact reduction (NaN and ±∞ included).
#[inline(always)]
fn outside<L: Lane>(x: L) -> L::Mask {
    L::not(x.abs().le(L::splat(REDUCTION_LIMIT)))
}

/// sin x and cos x from the reduction: (sin, cos) in the quadrant of n.
#[inline(always)]
fn sin_cos_reduced<L: Lane>(x: L) -> (L, L) {
    let (hi, lo, [odd, sin_negative, cos_negative]) = reduce(x);
    let (s, c) = (kernel_sin(hi, lo), kernel_cos(hi, lo));
    // q = 0: (s, c); 1: (c, −s); 2: (−s, −c); 3: (−c, s).
    let [sin, cos] = L::pick_n(odd, || [c, s], || [s, c]);
    (
        L::pick(sin_negative, || -sin, || sin),
        L::pick(cos_negative, || -cos, || cos),
    )
}

/// sin x in every lane: [`sin`] of each lane, bit for bit.
#[inline]
pub fn sin_lanes<L: Lane>(x: L) -> L {
    if all_small(x) {
        return kernel_sin(x, L::splat(0.0));
    }
    let (hi, lo, [odd, negative, _]) = reduce(x);
    // q = 0: s, 1: c, 2: −s, 3: −c.
    let sin = L::pick(odd, || kernel_cos(hi, lo), || kernel_sin(hi, lo));
    L::pick(negative, || -sin, || sin).patch(outside(x), x, f64::sin)
}

/// cos x in every lane: [`cos`] of each lane, bit for bit.
#[inline]
pub fn cos_lanes<L: Lane>(x: L) -> L {
    if all_small(x) {
        return kernel_cos(x, L::splat(0.0));
    }
    let (hi, lo, [odd, _, negative]) = reduce(x);
    // q = 0: c, 1: −s, 2: −c, 3: s.
    let cos = L::pick(odd, || kernel_sin(hi, lo), || kernel_cos(hi, lo));
    L::pick(negative, || -cos, || cos).patch(outside(x), x, f64::cos)
}

/// (sin x, cos x) in every lane: [`sin_cos`] of each lane, bit for bit.
#[inline]
pub fn sin_cos_lanes<L: Lane>(x: L) -> (L, L) {
    if all_small(x) {
        let zero = L::splat(0.0);
        return (kernel_sin(x, zero), kernel_cos(x, zero));
    }
    let (s, c) = sin_cos_reduced(x);
    let out = outside(x);
    if L::any(out) {
        (s.patch(out, x, f64::sin), c.patch(out, x, f64::cos))
    } else {
        (s, c)
    }
}

/// atan x in every lane: [`atan`] of each lane, bit for bit.
#[inline]
pub fn atan_lanes<L: Lane>(x: L) -> L {
    atan2_lanes(x, L::splat(1.0))
}

// Cephes' atan.c (S. L. Moshier, Cephes Math Library 2.8, 2000):
// atan t = t + t·z·P(z)/Q(z), z = t², |t| ≤ 0.66, peak relative error 2.6e-18.
const P0: f64 = -8.750_608_600_031_904_122_785e-1;
const P1: f64 = -1.615_753_718_733_365_076_637e1;
const P2: f64 = -7.500_855_792_314_704_667_340e1;
const P3: f64 = -1.228_866_684_490_136_173_410e2;
const P4: f64 = -6.485_021_904_942_025_371_773e1;
const Q0: f64 = 2.485_846_490_142_306_297_962e1;
const Q1: f64 = 1.650_270_098_316_988_542_046e2;
const Q2: f64 = 4.328_810_604_912_902_668_951e2;
const Q3: f64 = 4.853_903_996_359_136_964_868e2;
const Q4: f64 = 1.945_506_571_482_613_964_425e2;
/// 2⁻¹⁰⁰⁰ and 2⁶⁰⁰.
const TINY: f64 = 9.332_636_185_032_189e-302;
const UNTINY: f64 = 4.149_515_568_880_993e180;
/// tan 3π/8 = 1 + √2 (Cephes' `T3P8`).
const T3P8: f64 = 2.414_213_562_373_095_048_80;
/// k·π/4 for k = 1…4, each the nearest double and the rest (π/2's rest is
/// Cephes' `MOREBITS`).
const PIO4: (f64, f64) = (std::f64::consts::FRAC_PI_4, 3.061_616_997_868_383e-17);
const PIO2: (f64, f64) = (std::f64::consts::FRAC_PI_2, 6.123_233_995_736_766e-17);
const PI3O4: (f64, f64) = (2.356_194_490_192_345, 9.184_850_993_605_148e-17);
const PI: (f64, f64) = (std::f64::consts::PI, 1.224_646_799_147_353_2e-16);

/// atan2(y, x) in every lane: [`atan2`] of each lane, bit for bit. The
/// angle of (|x|, |y|) in [0, π] (π − … in the left half-plane) from a
/// ratio in one of six sectors, then the sign of y.
#[inline]
pub fn atan2_lanes<L: Lane>(y: L, x: L) -> L {
    let (a, b) = (y.abs(), x.abs());
    // Both below 2⁻¹⁰⁰⁰: scaled by 2⁶⁰⁰ (exact) so that the sectors' products
    // T3P8·b and 0.66·b are not rounded as subnormals.
    let sum = a + b;
    let [a, b, sum] = L::when(sum.lt(L::splat(TINY)), [a, b, sum], || {
        let (a, b) = (a * L::splat(UNTINY), b * L::splat(UNTINY));
        [a, b, a + b]
    });
    let left = x.sign_negative();
    // The sectors of the angle θ of (b, a) in [0, π/2]: below atan 0.66,
    // above 3π/8, between.
    let inf = L::splat(f64::INFINITY);
    // (T3P8·b may overflow: a = ∞ is steep whatever b.)
    let steep = L::or((L::splat(T3P8) * b).lt(a), a.eq(inf));
    let flat = a.le(L::splat(0.66) * b);
    // Right half-plane: θ = 0 + atan(a/b), π/4 + atan((a − b)/(a + b)),
    // π/2 + atan(−b/a). Left: π − θ = π + atan(−a/b),
    // 3π/4 + atan((b − a)/(a + b)), π/2 + atan(b/a).
    // [numerator, denominator, k·π/4, its rest].
    let zero = L::splat(0.0);
    let [num, den, base_hi, base_lo] = L::pick_n(
        steep,
        || [L::pick(left, || b, || -b), a, L::splat(PIO2.0), L::splat(PIO2.1)],
        || {
            L::pick_n(
                flat,
                || L::pick_n(left, || [-a, b, L::splat(PI.0), L::splat(PI.1)], || [a, b, zero, zero]),
                || {
                    L::pick_n(
                        left,
                        || [b - a, sum, L::splat(PI3O4.0), L::splat(PI3O4.1)],
                        || [a - b, sum, L::splat(PIO4.0), L::splat(PIO4.1)],
                    )
                },
            )
        },
    );
    let t = num / den;
    let z = t * t;
    let p = (((L::splat(P0) * z + L::splat(P1)) * z + L::splat(P2)) * z + L::splat(P3)) * z + L::splat(P4);
    let q = ((((z + L::splat(Q0)) * z + L::splat(Q1)) * z + L::splat(Q2)) * z + L::splat(Q3)) * z + L::splat(Q4);
    let w = t * (z * p / q) + t;
    let theta = base_hi + (w + base_lo);
    // |x| + |y| is 0, ∞ or NaN only in the special cases (C99 F.9.1.4):
    // atan2(±0, ±0), atan2(±∞, ±∞), a NaN, and |x| + |y| overflowing.
    if !L::any(L::not(L::and(zero.lt(sum), sum.lt(inf)))) {
        return L::select(y.sign_negative(), -theta, theta);
    }
    let both_zero = sum.eq(zero);
    let both_inf = L::and(a.eq(inf), b.eq(inf));
    let theta = L::select(both_zero, L::select(left, L::splat(PI.0), zero), theta);
    let theta = L::select(both_inf, L::select(left, L::splat(PI3O4.0), L::splat(PIO4.0)), theta);
    let angle = L::select(y.sign_negative(), -theta, theta);
    let angle = L::select(L::or(x.is_nan(), y.is_nan()), x + y, angle);
    // Both near f64::MAX, neither infinite: the library.
    let overflow = L::and(sum.eq(inf), L::and(a.lt(inf), b.lt(inf)));
    angle.patch2(overflow, y, x, f64::atan2)
}

/// sin x (rad), the same bits on every platform and in every lane.
///
/// Formula: x = n·π/2 + r, ±sin r or ±cos r by n mod 4 (module doc).
/// Units: x in rad.
/// Reference: fdlibm `__kernel_sin`, `__kernel_cos`, `__rem_pio2`
/// (Sun Microsystems 1993); beyond |x| = [`REDUCTION_LIMIT`], `f64::sin`.
pub fn sin(x: f64) -> f64 {
    sin_lanes(x)
}

/// cos x (rad), the same bits on every platform and in every lane.
///
/// Formula: x = n·π/2 + r, ±cos r or ±sin r by n mod 4 (module doc).
/// Units: x in rad.
/// Reference: fdlibm `__kernel_cos`, `__kernel_sin`, `__rem_pio2`
/// (Sun Microsystems 1993); beyond |x| = [`REDUCTION_LIMIT`], `f64::cos`.
pub fn cos(x: f64) -> f64 {
    cos_lanes(x)
}

/// (sin x, cos x): one reduction for both, the bits of [`sin`] and [`cos`].
///
/// Formula: as [`sin`] and [`cos`].
/// Units: x in rad.
/// Reference: fdlibm (Sun Microsystems 1993), module doc.
pub fn sin_cos(x: f64) -> (f64, f64) {
    sin_cos_lanes(x)
}

/// atan2(y, x) in (−π, π], the same bits on every platform and in every
/// lane; IEEE 754's special cases (atan2(±0, −0) = ±π, atan2(±0, +0) = ±0,
/// atan2(±∞, −∞) = ±3π/4, …; NaN with a NaN argument).
///
/// Formula: the angle of (x, y) from one ratio of |x| and |y| in one of six
/// sectors, then the sign of y (module doc).
/// Units: any one unit for x and y; returns rad.
/// Reference: Cephes `atan.c` (Moshier), its rational approximation.
pub fn atan2(y: f64, x: f64) -> f64 {
    atan2_lanes(y, x)
}

/// atan x in [−π/2, π/2]: [`atan2`]`(x, 1)`, bit for bit.
///
/// Formula: Cephes' three sectors (module doc).
/// Units: returns rad.
/// Reference: Cephes `atan.c` (Moshier).
pub fn atan(x: f64) -> f64 {
    atan2_lanes(x, 1.0)
}

/// Two angles' (sin, cos) in one two-lane call ([`sin_cos_lanes`] of a
/// `wide::f64x2`): [`sin_cos`] of each, bit for bit.
///
/// For two values computed alike, e.g. the two vehicles' (the kernel of
/// `reconstruct::fast`): on the baseline x86-64 target the call costs more
/// instructions than one scalar call but fewer than two, and the two share
/// one dependency chain. Both angles must be within ±0.78 for the short
/// path without reduction (a scalar takes it for each angle alone).
///
/// Formula: as [`sin_cos`]. Units: rad.
/// Reference: fdlibm (Sun Microsystems 1993), module doc.
#[inline]
pub fn pair_sin_cos(x: [f64; 2]) -> [(f64, f64); 2] {
    let (s, c) = sin_cos_lanes(wide::f64x2::from(x));
    let (s, c) = (s.to_array(), c.to_array());
    [(s[0], c[0]), (s[1], c[1])]
}

/// Two angles' cosines in one two-lane call: [`cos`] of each, bit for bit
/// (see [`pair_sin_cos`] for when it pays).
///
/// Formula: as [`cos`]. Units: rad.
/// Reference: fdlibm (Sun Microsystems 1993), module doc.
#[inline]
pub fn pair_cos(x: [f64; 2]) -> [f64; 2] {
    cos_lanes(wide::f64x2::from(x)).to_array()
}

/// Two angles' sines in one two-lane call: [`sin`] of each, bit for bit
/// (see [`pair_sin_cos`] for when it pays).
///
/// Formula: as [`sin`]. Units: rad.
/// Reference: fdlibm (Sun Microsystems 1993), module doc.
#[inline]
pub fn pair_sin(x: [f64; 2]) -> [f64; 2] {
    sin_lanes(wide::f64x2::from(x)).to_array()
}

/// Two arctangents in one two-lane call: [`atan2`]`(y[k], x[k])` of each
/// k, bit for bit.
///
/// Formula: as [`atan2`]. Units: returns rad.
/// Reference: Cephes `atan.c` (Moshier).
#[inline]
pub fn pair_atan2(y: [f64; 2], x: [f64; 2]) -> [f64; 2] {
    atan2_lanes(wide::f64x2::from(y), wide::f64x2::from(x)).to_array()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_values() {
        assert_eq!(sin(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(sin(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(cos(0.0).to_bits(), 1.0f64.to_bits());
        assert_eq!(cos(-0.0).to_bits(), 1.0f64.to_bits());
        assert_eq!(atan2(0.0, -0.0).to_bits(), std::f64::consts::PI.to_bits());
        assert_eq!(atan2(-0.0, -0.0).to_bits(), (-std::f64::consts::PI).to_bits());
    }

    #[test]
    fn constants_are_the_sources_bits() {
        let pairs = [
            (INV_PIO2, 0x3FE4_5F30_6DC9_C883u64),
            (PIO2_1, 0x3FF9_21FB_5440_0000),
            (PIO2_1T, 0x3DD0_B461_1A62_6331),
            (PIO2_2, 0x3DD0_B461_1A60_0000),
            (PIO2_2T, 0x3BA3_198A_2E03_7073),
            (ROUND_2, 0x3F00_0000_0000_0000),
            (ROUND_3, 0x3CF0_0000_0000_0000),
            (PIO2_3, 0x3BA3_198A_2E00_0000),
            (PIO2_3T, 0x397B_839A_2520_49C1),
            (S1, 0xBFC5_5555_5555_5549),
            (S6, 0x3DE5_D93A_5ACF_D57C),
            (C1, 0x3FA5_5555_5555_554C),
            (C6, 0xBDA8_FAE9_BE88_38D4),
            (TINY, 0x0170_0000_0000_0000),
            (UNTINY, 0x6570_0000_0000_0000),
        ];
        for (x, bits) in pairs {
            assert_eq!(x.to_bits(), bits, "{x:e}");
        }
        // The rests of k·π/4: π/2's is Cephes' MOREBITS; the others scale.
        assert_eq!(PIO2.1.to_bits(), 6.123_233_995_736_765_886_130e-17f64.to_bits());
        assert_eq!(PIO4.1.to_bits(), (PIO2.1 / 2.0).to_bits());
        assert_eq!(PI.1.to_bits(), (PIO2.1 * 2.0).to_bits());
    }

    #[test]
    fn quadrants() {
        // The quadrant n mod 4 for negative n too.
        for k in -9..=9 {
            let x = f64::from(k) * std::f64::consts::FRAC_PI_2 + 0.3;
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() < 1e-15 && (c - x.cos()).abs() < 1e-15, "{x}");
        }
    }
}
