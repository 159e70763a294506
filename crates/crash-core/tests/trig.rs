//! crash_core::trig against glibc's libm (within 2 ulp; the maximum
//! printed with `--nocapture`) and its f64x4 lanes against its scalar (bit
//! for bit).
//!
//! The accuracy reference is glibc's libm alone: the Windows C runtime's
//! sin and cos (under Wine, where CI runs the Windows tests) are off by up
//! to 4·10^11 ulp near multiples of π (sin(−8168.1409), cos(171.2163)),
//! which is one reason the program has its own trigonometry. Elsewhere the
//! comparisons with libm are left out; the lanes against the scalar and the
//! exact values hold everywhere.

use crash_core::trig::{self, atan, atan2, cos, sin, sin_cos};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use wide::f64x4;

/// libm is the accuracy reference only where it is glibc's (see above).
const GLIBC: bool = cfg!(all(target_os = "linux", target_env = "gnu"));

/// A double's bits, every NaN as the one quiet NaN: a NaN's sign and
/// payload differ between libm's (taken beyond the exact reduction and for
/// ±∞) and the lanes' arithmetic on some platforms, and mean nothing here.
fn bits(x: f64) -> u64 {
    if x.is_nan() {
        f64::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

/// The distance in units in the last place between two finite doubles
/// (−0 and +0 are 0 apart).
fn ulps(a: f64, b: f64) -> u64 {
    fn ordered(x: f64) -> i128 {
        let bits = x.to_bits() as i64;
        i128::from(if bits < 0 { i64::MIN - bits } else { bits })
    }
    (ordered(a) - ordered(b)).unsigned_abs() as u64
}

/// Max ulp distances seen, per function.
#[derive(Default, Debug)]
struct Worst {
    sin: (u64, f64),
    cos: (u64, f64),
    atan2: (u64, f64, f64),
    /// Angles compared, and how many sines and cosines differed at all.
    angles: u64,
    sin_differ: u64,
    cos_differ: u64,
    /// Pairs compared, and how many arctangents differed at all.
    ratios: u64,
    atan2_differ: u64,
}

impl Worst {
    fn angle(&mut self, x: f64) {
        let (s, c) = sin_cos(x);
        let (ds, dc) = (ulps(s, x.sin()), ulps(c, x.cos()));
        self.angles += 1;
        self.sin_differ += u64::from(ds > 0);
        self.cos_differ += u64::from(dc > 0);
        if ds > self.sin.0 {
            self.sin = (ds, x);
        }
        if dc > self.cos.0 {
            self.cos = (dc, x);
        }
    }
    fn ratio(&mut self, y: f64, x: f64) {
        let d = ulps(atan2(y, x), y.atan2(x));
        self.ratios += 1;
        self.atan2_differ += u64::from(d > 0);
        if d > self.atan2.0 {
            self.atan2 = (d, y, x);
        }
    }
}

/// A fixed-seed generator for the sweeps (splitmix64).
struct Mix(u64);
impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [−1, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

#[test]
#[cfg_attr(
    not(all(target_os = "linux", target_env = "gnu")),
    ignore = "the accuracy reference is glibc's libm (see the file's doc)"
)]
fn within_two_ulp_of_libm_on_sweeps() {
    let mut worst = Worst::default();
    let mut rng = Mix(17);
    // Uniform over |x| ≤ 1e4, over |x| ≤ 10 (the program's angles), and
    // log-uniform from 1e-300 to 1e6.
    for _ in 0..300_000 {
        worst.angle(1e4 * rng.unit());
        worst.angle(10.0 * rng.unit());
        let e = 300.0 * rng.unit().abs();
        worst.angle(rng.unit().signum() * 10f64.powf(6.0 - e * 1.02));
    }
    // Dense around the multiples of π/4 up to 1e4 rad: the nearest doubles
    // and a few thousand ulps either side.
    for k in -12_800i32..=12_800 {
        let centre = f64::from(k) * FRAC_PI_4;
        let mut x = centre;
        for _ in 0..12 {
            x = x.next_up();
            worst.angle(x);
        }
        x = centre;
        for _ in 0..12 {
            x = x.next_down();
            worst.angle(x);
        }
        for _ in 0..8 {
            worst.angle(centre + centre.abs().max(1.0) * 1e-12 * rng.unit());
            worst.angle(centre + 1e-6 * rng.unit());
        }
    }
    // atan2 over the plane, at every scale, and near the sector edges.
    for _ in 0..300_000 {
        worst.ratio(rng.unit() * 1e-310, rng.unit() * 1e-310);
        worst.ratio(rng.unit(), rng.unit());
        let (ey, ex) = (rng.unit() * 300.0, rng.unit() * 300.0);
        worst.ratio(rng.unit() * 10f64.powf(ey), rng.unit() * 10f64.powf(ex));
        let x = 1e3 * rng.unit();
        for ratio in [0.66, 1.0, 2.414_213_562_373_095, 1e16, 1e-16] {
            let r = ratio * (1.0 + 1e-9 * rng.unit());
            worst.ratio(x * r, x);
            worst.ratio(x * r, -x);
            worst.ratio(x, x * r);
        }
    }
    println!("max ulp from libm: {worst:?}");
    assert!(worst.sin.0 <= 2 && worst.cos.0 <= 2 && worst.atan2.0 <= 2, "{worst:?}");
}

/// Four angles through the f64x4 path and one by one through the scalar:
/// the same bits.
fn lanes_match_scalar(x: [f64; 4]) -> Result<(), TestCaseError> {
    let v = f64x4::from_array(x);
    let (s, c) = trig::sin_cos_lanes(v);
    let (s1, c1) = (trig::sin_lanes(v), trig::cos_lanes(v));
    for l in 0..4 {
        let want = (bits(sin(x[l])), bits(cos(x[l])));
        prop_assert_eq!(
            (bits(s.to_array()[l]), bits(c.to_array()[l])),
            want,
            "lane {} of {:?}",
            l,
            x
        );
        prop_assert_eq!(
            (bits(s1.to_array()[l]), bits(c1.to_array()[l])),
            want,
            "lane {} of {:?}",
            l,
            x
        );
        let (s2, c2) = sin_cos(x[l]);
        prop_assert_eq!((bits(s2), bits(c2)), want);
    }
    Ok(())
}

fn atan2_lanes_match_scalar(y: [f64; 4], x: [f64; 4]) -> Result<(), TestCaseError> {
    let got = trig::atan2_lanes(f64x4::from_array(y), f64x4::from_array(x)).to_array();
    let got_atan = trig::atan_lanes(f64x4::from_array(y)).to_array();
    for l in 0..4 {
        prop_assert_eq!(bits(got[l]), bits(atan2(y[l], x[l])), "lane {} of {:?} / {:?}", l, y, x);
        prop_assert_eq!(bits(got_atan[l]), bits(atan(y[l])));
        prop_assert_eq!(bits(atan(y[l])), bits(atan2(y[l], 1.0)));
    }
    Ok(())
}

const SPECIALS: [f64; 14] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    f64::MIN_POSITIVE,
    -5e-324,
    f64::MAX,
    -f64::MAX,
    FRAC_PI_2,
    -PI,
    2e6,
];

/// An angle: mostly the program's range, with quadrant edges, large values
/// (beyond the exact reduction: the library, lane by lane) and specials.
fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1e4..1e4f64,
        4 => -7.0..7.0f64,
        2 => (-6400i32..6400, -64i64..64).prop_map(|(k, d)| {
            let c = f64::from(k) * FRAC_PI_4;
            f64::from_bits((c.to_bits() as i64 + d) as u64)
        }),
        1 => -1e7..1e7f64,
        1 => proptest::sample::select(&SPECIALS[..]),
        1 => any::<f64>(),
    ]
}

fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -100.0..100.0f64,
        1 => proptest::sample::select(&SPECIALS[..]),
        1 => any::<f64>(),
        1 => (-1e3..1e3f64).prop_map(|x| x * 1e-300),
        1 => (-1e3..1e3f64).prop_map(|x| x * 1e-310),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn sin_cos_within_two_ulp(x in -1e4..1e4f64) {
        if GLIBC {
            prop_assert!(ulps(sin(x), x.sin()) <= 2, "sin {}", x);
            prop_assert!(ulps(cos(x), x.cos()) <= 2, "cos {}", x);
        }
        prop_assert_eq!(sin(-x).to_bits(), (-sin(x)).to_bits());
        prop_assert_eq!(cos(-x).to_bits(), cos(x).to_bits());
    }

    #[test]
    fn atan2_within_two_ulp(y in -1e4..1e4f64, x in -1e4..1e4f64) {
        prop_assert!(ulps(atan2(y, x), y.atan2(x)) <= 2, "atan2({}, {})", y, x);
    }

    #[test]
    fn lanes_are_the_scalar_bit_for_bit(x in proptest::array::uniform4(angle())) {
        lanes_match_scalar(x)?;
    }

    #[test]
    fn atan2_lanes_are_the_scalar_bit_for_bit(
        y in proptest::array::uniform4(coordinate()),
        x in proptest::array::uniform4(coordinate()),
    ) {
        atan2_lanes_match_scalar(y, x)?;
    }
}

#[test]
fn small_and_large_lanes_together_match_the_scalar() {
    // One lane beyond 0.78 sends all four through the full reduction; the
    // small lanes must come out as the scalar's shortcut gives them.
    let mut rng = Mix(5);
    for _ in 0..50_000 {
        let small = [
            0.78 * rng.unit(),
            0.78 * rng.unit(),
            1e-3 * rng.unit(),
            0.779_999 * rng.unit().signum(),
        ];
        lanes_match_scalar(small).unwrap();
        lanes_match_scalar([small[0], small[1], small[2], 3.0 * rng.unit()]).unwrap();
        lanes_match_scalar([small[0], 100.0 * rng.unit(), small[2], small[3]]).unwrap();
    }
    lanes_match_scalar([0.78, -0.78, 0.780_000_000_000_001, -0.0]).unwrap();
}

/// The two-lane helpers (`pair_sin_cos`, `pair_sin`, `pair_cos`,
/// `pair_atan2`, `angle::pair_pol`) against the scalar, bit for bit.
fn pairs_match_scalar(x: [f64; 2], y: [f64; 2]) -> Result<(), TestCaseError> {
    let sc = trig::pair_sin_cos(x);
    let (s, c) = (trig::pair_sin(x), trig::pair_cos(x));
    let a = trig::pair_atan2(y, x);
    let p = crash_core::angle::pair_pol(x, y);
    for k in 0..2 {
        let want = (bits(sin(x[k])), bits(cos(x[k])));
        prop_assert_eq!((bits(sc[k].0), bits(sc[k].1)), want, "sin_cos lane {} of {:?}", k, x);
        prop_assert_eq!((bits(s[k]), bits(c[k])), want, "sin, cos lane {} of {:?}", k, x);
        prop_assert_eq!(
            bits(a[k]),
            bits(atan2(y[k], x[k])),
            "atan2 lane {} of {:?} / {:?}",
            k,
            y,
            x
        );
        let (r, t) = crash_core::angle::pol(x[k], y[k]);
        prop_assert_eq!((bits(p[k].0), bits(p[k].1)), (bits(r), bits(t)), "pol lane {}", k);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn pairs_are_the_scalar_bit_for_bit(
        x in proptest::array::uniform2(angle()),
        y in proptest::array::uniform2(coordinate()),
    ) {
        pairs_match_scalar(x, y)?;
    }
}

#[test]
fn small_and_large_pairs_match_the_scalar() {
    // A pair takes the short path without reduction only when both angles
    // are within ±0.78; one small and one large must still give the
    // scalar's bits in each lane (the kernel pairs such angles).
    let mut rng = Mix(11);
    for _ in 0..50_000 {
        let (small, large) = (0.78 * rng.unit(), 7.0 * rng.unit());
        let y = [100.0 * rng.unit(), 100.0 * rng.unit()];
        pairs_match_scalar([small, large], y).unwrap();
        pairs_match_scalar([large, small], y).unwrap();
        pairs_match_scalar([small, 0.78 * rng.unit()], y).unwrap();
    }
    pairs_match_scalar([0.78, 0.780_000_000_000_001], [1.0, -1.0]).unwrap();
    for (i, &a) in SPECIALS.iter().enumerate() {
        pairs_match_scalar(
            [a, SPECIALS[(i + 5) % SPECIALS.len()]],
            [SPECIALS[(i + 2) % SPECIALS.len()], a],
        )
        .unwrap();
    }
}

#[test]
fn lanes_of_the_specials_match_the_scalar() {
    for (i, &a) in SPECIALS.iter().enumerate() {
        for &b in &SPECIALS {
            let c = SPECIALS[(i + 3) % SPECIALS.len()];
            lanes_match_scalar([a, b, c, 0.5]).unwrap();
            atan2_lanes_match_scalar([a, b, c, 1.0], [b, a, 1.0, c]).unwrap();
        }
    }
}

#[test]
fn exact_values() {
    assert_eq!(bits(sin(0.0)), bits(0.0));
    assert_eq!(bits(sin(-0.0)), bits(-0.0));
    assert_eq!(bits(cos(0.0)), bits(1.0));
    assert_eq!(bits(cos(-0.0)), bits(1.0));
    assert_eq!(sin_cos(-0.0).0.to_bits(), bits(-0.0));
    assert_eq!(bits(sin(5e-324)), bits(5e-324));
    assert_eq!(bits(sin(1e-300)), bits(1e-300));
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(sin(x).is_nan() && cos(x).is_nan() && sin_cos(x).0.is_nan() && sin_cos(x).1.is_nan());
    }
    // Beyond the exact reduction: the library's values.
    // (black_box: the compiler would fold the library's value of a constant
    // with the host's libm, not the target's.)
    for x in [2e6, -3.5e7, 1e300] {
        let x = std::hint::black_box(x);
        assert_eq!(bits(sin(x)), bits(x.sin()));
        assert_eq!(bits(cos(x)), bits(x.cos()));
    }
}

#[test]
fn atan2_special_cases_are_libms() {
    let values = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        3.0,
        -2.5,
        5e-324,
        -5e-324,
        f64::MAX,
        -f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for &y in &values {
        for &x in &values {
            let (got, want) = (atan2(y, x), y.atan2(x));
            // Exact where the result is a constant (zeros, infinities, an
            // axis); within an ulp elsewhere.
            let constant = y == 0.0 || x == 0.0 || y.is_infinite() || x.is_infinite();
            if constant {
                assert_eq!(
                    got.to_bits(),
                    want.to_bits(),
                    "atan2({y:e}, {x:e}): {got} against {want}"
                );
            } else {
                assert!(ulps(got, want) <= 1, "atan2({y:e}, {x:e}): {got} against {want}");
            }
        }
    }
    for &v in &values {
        assert!(atan2(f64::NAN, v).is_nan() && atan2(v, f64::NAN).is_nan());
    }
    assert!(atan2(f64::NAN, f64::NAN).is_nan());
    // The named cases.
    assert_eq!(atan2(0.0, -0.0).to_bits(), PI.to_bits());
    assert_eq!(atan2(-0.0, -0.0).to_bits(), (-PI).to_bits());
    assert_eq!(atan2(-0.0, 0.0).to_bits(), (-0.0f64).to_bits());
    assert_eq!(atan2(1.0, -0.0).to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(
        atan2(f64::INFINITY, f64::NEG_INFINITY).to_bits(),
        (3.0 * FRAC_PI_4).to_bits()
    );
    assert_eq!(atan2(-f64::INFINITY, f64::INFINITY).to_bits(), (-FRAC_PI_4).to_bits());
    // Overflowing |x| + |y|: the library.
    assert_eq!(
        atan2(f64::MAX, -f64::MAX * 0.9).to_bits(),
        f64::MAX.atan2(-f64::MAX * 0.9).to_bits()
    );
    assert_eq!(atan(f64::INFINITY).to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(atan(-0.0).to_bits(), (-0.0f64).to_bits());
    assert_eq!(atan(1.0).to_bits(), FRAC_PI_4.to_bits());
}
