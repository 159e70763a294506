//! Numbers in and out of text, fast: a batch reads and writes tens of
//! them a row.
//!
//! - [`parse`]: decimal text to f64, exactly as `str::parse` (Clinger's
//!   fast path for up to 15 digits and a power of ten up to 22, where one
//!   division of two exact doubles is correctly rounded; `str::parse`
//!   otherwise).
//! - [`Digits`]: f64 to text with a given number of significant digits
//!   (or the shortest text that reads back to the same double).
//!
//! Why not `crash_core::format`, the reports' formatter: a batch writes
//! millions of numbers, and [`Digits`] writes each into one reused buffer
//! (ryu for the shortest form, itoa-style digit pairs for the rest) with no
//! allocation, where `format::significant` returns a new `String` through
//! `format!`. Its output is CSV's, not a report's: an exponent where one is
//! due, and all the digits asked for.

/// "00" … "99".
const PAIRS: &[u8; 200] = b"\
0001020304050607080910111213141516171819\
2021222324252627282930313233343536373839\
4041424344454647484950515253545556575859\
6061626364656667686970717273747576777879\
8081828384858687888990919293949596979899";

/// Exact powers of ten as doubles (10^0 … 10^22 are exact).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// 10^0 … 10^16 as integers.
const POW10_INT: [u64; 17] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
    10_000_000_000,
    100_000_000_000,
    1_000_000_000_000,
    10_000_000_000_000,
    100_000_000_000_000,
    1_000_000_000_000_000,
    10_000_000_000_000_000,
];

/// Decimal text (ASCII blanks around it allowed) to a double, exactly as
/// `str::parse::<f64>` would give it; `None` when it is not a number.
#[inline]
pub(crate) fn parse(field: &[u8]) -> Option<f64> {
    // A blank at an end (rare: the batch trims its fields) is not a digit,
    // so the fast path refuses it and the standard parser gets it trimmed.
    fast(field).or_else(|| slow(field))
}

/// Anything [`fast`] does not take: the standard library's parser.
#[cold]
#[inline(never)]
fn slow(t: &[u8]) -> Option<f64> {
    std::str::from_utf8(t.trim_ascii()).ok()?.parse::<f64>().ok()
}

/// `[+-]digits[.digits]` with 1 to 15 digits: m / 10^k, exact (m below
/// 2^53 is exact as a double, 10^k for k ≤ 15 too, and one division of two
/// exact doubles is correctly rounded). `None` for anything else, which
/// [`slow`] then reads.
#[inline]
fn fast(t: &[u8]) -> Option<f64> {
    let (negative, s) = match t.split_first()? {
        (b'-', rest) => (true, rest),
        (b'+', rest) => (false, rest),
        _ => (false, t),
    };
    // At most 15 digits and a point.
    if s.len() > 16 {
        return None;
    }
    let mut mantissa: u64 = 0;
    // Where the point is (none: the length).
    let mut point = s.len();
    for (i, &b) in s.iter().enumerate() {
        let d = b.wrapping_sub(b'0');
        if d < 10 {
            mantissa = mantissa * 10 + u64::from(d);
        } else if b == b'.' && point == s.len() {
            point = i;
        } else {
            return None;
        }
    }
    let (digits, fraction) = if point < s.len() {
        (s.len() - 1, s.len() - point - 1)
    } else {
        (s.len(), 0)
    };
    if digits == 0 || digits > 15 {
        return None;
    }
    // (x / 1 would be x: no division for an integer.) Below 10^15, so
    // through i64: one instruction, where u64 to f64 takes several.
    let x = mantissa as i64 as f64;
    let x = if fraction > 0 { x / POW10[fraction] } else { x };
    Some(if negative { -x } else { x })
}

/// Writes doubles with a fixed number of significant digits, or (with
/// `None`) the shortest text that reads back to the same double.
pub(crate) struct Digits {
    digits: Option<u8>,
    ryu: ryu::Buffer,
    /// The text is written at the front; the room after it lets the
    /// copies below have a fixed length (no call to `memcpy`).
    out: [u8; OUT],
}

/// Bytes of [`Digits`]'s buffer: a sign, 16 digits, a point and 16 zeros fit.
const OUT: usize = 64;

/// The longest text of a number and the byte after it, rounded up: 25 at
/// most (a sign, "0.", 6 zeros and 16 digits of the longest positional
/// form; 22 with an exponent; ryu's at most 24 does not come here).
const TEXT: usize = 32;

impl Digits {
    /// `digits`: 1–15 significant digits, or `None` for all (round trip).
    pub(crate) fn new(digits: Option<u8>) -> Digits {
        Digits {
            digits: digits.map(|d| d.clamp(1, 15)),
            ryu: ryu::Buffer::new(),
            out: [0; OUT],
        }
    }

    /// The text of a finite `x`.
    pub(crate) fn format(&mut self, x: f64) -> &[u8] {
        let Some(digits) = self.digits else {
            return self.ryu.format_finite(x).as_bytes();
        };
        let n = self.text(x, digits);
        &self.out[..n]
    }

    /// The text of a finite `x` and then `end`, appended to `bytes`.
    #[inline]
    pub(crate) fn write(&mut self, x: f64, end: u8, bytes: &mut Vec<u8>) {
        let Some(digits) = self.digits else {
            bytes.extend_from_slice(self.ryu.format_finite(x).as_bytes());
            bytes.push(end);
            return;
        };
        let at = bytes.len();
        if digits == 6 {
            if let Some((low, high, n)) = six_word(x) {
                // The text as one 16-byte store from registers, cut, then
                // its end.
                let word = u128::from(low) | u128::from(high) << 64;
                bytes.extend_from_slice(&word.to_le_bytes());
                bytes.truncate(at + n);
                bytes.push(end);
                return;
            }
        }
        let n = self.text(x, digits);
        self.out[n] = end;
        // A fixed length (a few vector moves, no call to memcpy), then cut:
        // the text and its end fit in [`TEXT`] bytes.
        bytes.extend_from_slice(&self.out[..TEXT]);
        bytes.truncate(at + n + 1);
    }

    /// The text of a finite `x` at the front of `out`: its length. Six
    /// digits (the default) by [`six_word`] where it can.
    #[inline]
    fn text(&mut self, x: f64, digits: u8) -> usize {
        if digits == 6 {
            if let Some((low, high, n)) = six_word(x) {
                self.out[..8].copy_from_slice(&low.to_le_bytes());
                self.out[8..16].copy_from_slice(&high.to_le_bytes());
                return n;
            }
        }
        self.fixed_apart(x, digits)
    }

    /// [`Digits::fixed`] out of line: the other settings of the digits, and
    /// the six-digit texts [`six_word`] leaves.
    #[inline(never)]
    fn fixed_apart(&mut self, x: f64, digits: u8) -> usize {
        self.fixed(x, digits)
    }

    /// The text of a finite `x` with `digits` significant digits at the
    /// front of `out`: its length.
    ///
    /// The text is `m × 10^(e − n + 1)` for the n-digit integer m nearest
    /// `|x| · 10^(n − 1 − e)`: in positional form (trailing zeros of the
    /// fraction dropped) for 10⁻⁷ ≤ |x| < 10¹⁶, else with an exponent.
    #[inline(always)]
    fn fixed(&mut self, x: f64, digits: u8) -> usize {
        if x == 0.0 {
            self.out[0] = b'0';
            return 1;
        }
        let a = x.abs();
        // Decimal exponent e, 10^e ≤ a < 10^(e+1): from the binary
        // exponent (floor(e2 log10 2), 78913/2^18 ≈ log10 2), then one step.
        let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
        let mut e = (e2 * 78913) >> 18;
        if !(-8..=15).contains(&e) {
            return self.exponent_form(x, digits);
        }
        if a >= SCALE[(e + 1 + SCALE_ZERO) as usize] {
            e += 1;
        }
        let n = i32::from(digits);
        let top = POW10_INT[digits as usize];
        // m = a · 10^(n−1−e), rounded to an integer of n digits (positive
        // and below 10^16: the plain conversion is exact enough).
        let mut m = (a * SCALE[(n - 1 - e + SCALE_ZERO) as usize] + 0.5) as i64 as u64;
        if m >= top {
            // 9.999995 rounds up to 10.0000: one more integer digit.
            m = (m + 5) / 10;
            e += 1;
        } else if m < top / 10 {
            if e <= -8 {
                return self.exponent_form(x, digits);
            }
            e -= 1;
            m = (a * SCALE[(n - 1 - e + SCALE_ZERO) as usize] + 0.5) as i64 as u64;
        }
        if !(-7..=15).contains(&e) {
            return self.exponent_form(x, digits);
        }
        if m >= top || m < top / 10 {
            // Not n digits after the second try (10^e misjudged by one).
            return self.general(x, m, e, n);
        }
        // The n digits of m, then zeros.
        let n = digits as usize;
        let mut d = [b'0'; 32];
        let mut j = n;
        while j >= 2 {
            j -= 2;
            let k = (m % 100) as usize * 2;
            m /= 100;
            d[j] = PAIRS[k];
            d[j + 1] = PAIRS[k + 1];
        }
        if j == 1 {
            d[0] = b'0' + m as u8;
        }
        // Trailing zeros of the digits (fewer than n: the first is not 0):
        // up to 8 digits, the zero bytes at the top of a word holding them.
        let zeros = if n <= 8 {
            let word =
                u64::from_le_bytes([d[0], d[1], d[2], d[3], d[4], d[5], d[6], d[7]]) ^ u64::from_le_bytes([b'0'; 8]);
            ((word << (8 * (8 - n))).leading_zeros() / 8) as usize
        } else {
            d[..n].iter().rev().take_while(|&&b| b == b'0').count()
        };
        let out = &mut self.out;
        let mut p = 0;
        if x < 0.0 {
            out[0] = b'-';
            p = 1;
        }
        let e = e as isize;
        if e >= n as isize - 1 {
            // An integer: the digits, then e − n + 1 zeros.
            let e = e as usize;
            out[p..p + 16].copy_from_slice(&d[..16]);
            p += n;
            out[p..p + 16].fill(b'0');
            p + e + 1 - n
        } else if e >= 0 {
            // k integer digits, a point, the fraction's digits but its trailing zeros.
            let k = e as usize + 1;
            let fraction = n - k - zeros.min(n - k);
            out[p..p + 16].copy_from_slice(&d[..16]);
            p += k;
            if fraction == 0 {
                return p;
            }
            out[p] = b'.';
            out[p + 1..p + 17].copy_from_slice(&d[k..k + 16]);
            p + 1 + fraction
        } else {
            // 0.000ddd: −e − 1 zeros after the point.
            out[p..p + 2].copy_from_slice(b"0.");
            out[p + 2..p + 10].fill(b'0');
            p += 2 + (-e - 1) as usize;
            out[p..p + 16].copy_from_slice(&d[..16]);
            p + n - zeros
        }
    }

    /// m × 10^(e − n + 1) for any m (the digits written from the right,
    /// then moved to the front): the rare case where m has not n digits.
    #[cold]
    fn general(&mut self, x: f64, mut m: u64, e: i32, n: i32) -> usize {
        // `fraction` digits after the point, trailing zeros dropped.
        let mut fraction = n - 1 - e;
        while fraction > 0 && m.is_multiple_of(10) {
            m /= 10;
            fraction -= 1;
        }
        let out = &mut self.out;
        let mut p = out.len();
        let two = |out: &mut [u8; OUT], p: &mut usize, m: &mut u64| {
            let d = (*m % 100) as usize * 2;
            *m /= 100;
            *p -= 2;
            out[*p] = PAIRS[d];
            out[*p + 1] = PAIRS[d + 1];
        };
        if fraction > 0 {
            let mut left = fraction;
            while left >= 2 {
                two(out, &mut p, &mut m);
                left -= 2;
            }
            if left == 1 {
                p -= 1;
                out[p] = b'0' + (m % 10) as u8;
                m /= 10;
            }
            p -= 1;
            out[p] = b'.';
            if m == 0 {
                p -= 1;
                out[p] = b'0';
            }
        } else {
            for _ in 0..-fraction {
                p -= 1;
                out[p] = b'0';
            }
        }
        while m >= 10 {
            two(out, &mut p, &mut m);
        }
        if m > 0 {
            p -= 1;
            out[p] = b'0' + m as u8;
        }
        if x < 0.0 {
            p -= 1;
            out[p] = b'-';
        }
        let len = out.len() - p;
        out.copy_within(p.., 0);
        len
    }

    /// Very large or small values: round through `format!` with an exponent.
    #[cold]
    fn exponent_form(&mut self, x: f64, digits: u8) -> usize {
        let s = format!("{:.*e}", usize::from(digits - 1), x);
        let n = s.len().min(self.out.len() - 1);
        self.out[..n].copy_from_slice(&s.as_bytes()[..n]);
        n
    }
}

/// The text of a finite `x` at 6 significant digits, as [`Digits::fixed`]
/// writes it, as two 8-byte words (the text's first byte the lowest of
/// the first; the bytes after the text are any) and the text's length,
/// when it is at most 15
/// bytes in positional form: `None` for anything else (an exponent, an
/// integer of 14 digits or more, the rare m of other than 6 digits after
/// the second try), which [`Digits::fixed`] then writes.
///
/// The same steps as [`Digits::fixed`] up to the digits, which are then
/// put together in registers and stored once, as a word. Why: written a
/// byte or two at a time into a buffer and copied out of it by wider
/// loads, the text cost the core a failed store-to-load forwarding (a
/// wide load of bytes still in narrower stores waits for them to reach
/// the cache) twice a number: about 40 % of the result columns' time.
#[inline(always)]
fn six_word(x: f64) -> Option<(u64, u64, usize)> {
    if x == 0.0 {
        return Some((u64::from(b'0'), 0, 1));
    }
    let a = x.abs();
    let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let mut e = (e2 * 78913) >> 18;
    if !(-8..=15).contains(&e) {
        return None;
    }
    if a >= SCALE[(e + 1 + SCALE_ZERO) as usize] {
        e += 1;
    }
    let mut m = (a * SCALE[(5 - e + SCALE_ZERO) as usize] + 0.5) as i64 as u64;
    if m >= 1_000_000 {
        m = (m + 5) / 10;
        e += 1;
    } else if m < 100_000 {
        if e <= -8 {
            return None;
        }
        e -= 1;
        m = (a * SCALE[(5 - e + SCALE_ZERO) as usize] + 0.5) as i64 as u64;
    }
    if !(-7..=15).contains(&e) || !(100_000..1_000_000).contains(&m) {
        return None;
    }
    // The six digits, the first in the lowest byte: three pairs, the two
    // divisions of m independent of each other.
    let pair = |k: u64| u64::from(u16::from_le_bytes([PAIRS[2 * k as usize], PAIRS[2 * k as usize + 1]]));
    let (high, low) = (m / 10_000, m % 10_000);
    let d = pair(high) | pair(low / 100) << 16 | pair(low % 100) << 32;
    // Trailing zeros of the digits (at most 5: the first is not 0).
    let zeros = (((d ^ 0x3030_3030_3030) << 16).leading_zeros() / 8) as usize;
    // '0' in every byte: OR-ed over a digit it leaves the digit.
    const ZEROS: u64 = u64::from_le_bytes([b'0'; 8]);
    // The text's first 8 bytes and the next 8.
    let (low, high, len) = if e >= 5 {
        // An integer: the digits, then e − 5 zeros.
        (d | ZEROS << 48, ZEROS, e as usize + 1)
    } else if e >= 0 {
        // k integer digits, a point, the fraction's digits but its
        // trailing zeros: 7 bytes at most.
        let k = e as usize + 1;
        let fraction = 6 - k - zeros.min(6 - k);
        let int = (1u64 << (8 * k)) - 1;
        let body = (d & int) | u64::from(b'.') << (8 * k) | (d & !int) << 8;
        (body, 0, if fraction == 0 { k } else { k + 1 + fraction })
    } else {
        // 0.000ddd: −e − 1 zeros after the point (0 to 6), then the digits
        // from byte 2 + z on.
        let z = (-e - 1) as usize;
        let digits = u128::from(d) << (16 + 8 * z);
        let low = u64::from(u16::from_le_bytes(*b"0.")) | ZEROS << 16 | digits as u64;
        (low, ZEROS | (digits >> 64) as u64, 2 + z + 6 - zeros)
    };
    if x < 0.0 {
        // The sign first: the text one byte on.
        if len >= 15 {
            return None;
        }
        Some((low << 8 | u64::from(b'-'), high << 8 | low >> 56, len + 1))
    } else if len > 15 {
        None
    } else {
        Some((low, high, len))
    }
}

/// Index of 10^0 in [`SCALE`].
const SCALE_ZERO: i32 = 24;
/// 10^−24 … 10^22 (the negative powers are the nearest doubles).
const SCALE: [f64; 47] = [
    1e-24, 1e-23, 1e-22, 1e-21, 1e-20, 1e-19, 1e-18, 1e-17, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9,
    1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12,
    1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_matches_the_standard_library() {
        for t in [
            "0",
            "12",
            "12.5",
            "-3.25",
            "+7",
            "0.1",
            "0.30000000000000004",
            "123456789012345",
            "1234567890123456",
            "3.14159265358979",
            "007.50",
            ".5",
            "5.",
            "1e3",
            "-0",
            "  42 ",
            "1.7976931348623157e308",
            "2.5E-3",
        ] {
            let want: f64 = t.trim().parse().unwrap();
            let got = parse(t.as_bytes()).unwrap();
            assert_eq!(got.to_bits(), want.to_bits(), "{t}");
        }
        for t in ["", "-", ".", "1.2.3", "12a", "a", "1,5", "--1"] {
            assert_eq!(parse(t.as_bytes()), t.parse::<f64>().ok(), "{t:?}");
        }
        // NaN and infinities are numbers to the parser (refused later as not finite).
        assert!(parse(b"NaN").unwrap().is_nan());
        assert!(parse(b"inf").unwrap().is_infinite());
    }

    #[test]
    fn parse_agrees_on_many_decimals() {
        let mut rng = crate::sample::Rng::new(7);
        for _ in 0..200_000 {
            let int = rng.next_u64() % 10_000_000;
            let frac_digits = rng.pick(9);
            let frac = rng.next_u64() % 10u64.pow(frac_digits as u32);
            let t = if frac_digits == 0 {
                format!("{int}")
            } else {
                format!("{int}.{frac:0width$}", width = frac_digits)
            };
            let want: f64 = t.parse().unwrap();
            assert_eq!(parse(t.as_bytes()).unwrap().to_bits(), want.to_bits(), "{t}");
        }
    }

    #[test]
    fn parse_agrees_on_any_short_text() {
        // Digits, points, signs, exponents and blanks in any order.
        let alphabet = b"0123456789..--+e ";
        let mut rng = crate::sample::Rng::new(9);
        for _ in 0..300_000 {
            let len = rng.pick(19);
            let t: Vec<u8> = (0..len).map(|_| alphabet[rng.pick(alphabet.len())]).collect();
            let text = std::str::from_utf8(&t).unwrap();
            let want = text.trim_ascii().parse::<f64>().ok();
            assert_eq!(parse(&t).map(f64::to_bits), want.map(f64::to_bits), "{text:?}");
        }
    }

    fn six(x: f64) -> String {
        let mut d = Digits::new(Some(6));
        String::from_utf8(d.format(x).to_vec()).unwrap()
    }

    #[test]
    fn significant_digits() {
        assert_eq!(six(0.0), "0");
        assert_eq!(six(23.456789), "23.4568");
        assert_eq!(six(-23.456789), "-23.4568");
        assert_eq!(six(1.0), "1");
        assert_eq!(six(100.0), "100");
        assert_eq!(six(123456789.0), "123457000");
        assert_eq!(six(0.000123456789), "0.000123457");
        assert_eq!(six(9.9999996), "10");
        assert_eq!(six(0.1), "0.1");
        assert_eq!(six(1e-9), "1.00000e-9");
        assert_eq!(six(2.5e17), "2.50000e17");
        let mut full = Digits::new(None);
        assert_eq!(full.format(0.1 + 0.2), b"0.30000000000000004");
    }

    #[test]
    fn significant_digits_round_like_printf() {
        // Against format!'s correctly rounded {:e} at 6 digits: equal, or
        // one unit in the last digit apart where x·10^k is not exact.
        let mut rng = crate::sample::Rng::new(3);
        let mut d = Digits::new(Some(6));
        for _ in 0..100_000 {
            let x = rng.range(-1.0, 1.0) * 10f64.powf(rng.range(-6.0, 14.0));
            let got: f64 = std::str::from_utf8(d.format(x)).unwrap().parse().unwrap();
            let want: f64 = format!("{x:.5e}").parse().unwrap();
            let ulp = 10f64.powf(want.abs().log10().floor() - 5.0);
            assert!((got - want).abs() <= 1.01 * ulp, "{x}: {got} vs {want}");
            assert!((got - x).abs() <= 0.51 * ulp + 1e-300, "{x}: {got}");
        }
    }

    /// The rare path (no value of the tests reaches it: m has n digits
    /// after the second try): m × 10^(e − n + 1), by hand.
    #[test]
    fn general_writes_any_digits_and_exponent() {
        let mut d = Digits::new(Some(6));
        for (x, m, e, n, want) in [
            // 123450 × 10^−2, the trailing zero dropped.
            (1234.5, 123_450, 3, 6, "1234.5"),
            // Seven digits for six: 1000000 × 10^0.
            (999_999.6, 1_000_000, 5, 6, "1000000"),
            // 50000 × 10^−7 = 0.005, negative.
            (-0.005, 50_000, -2, 6, "-0.005"),
            // 50 × 10^14: the zeros after the digits.
            (5e15, 50, 15, 2, "5000000000000000"),
            // 7 × 10^−1: a single digit after the point.
            (0.7, 7, -1, 1, "0.7"),
        ] {
            let len = d.general(x, m, e, n);
            assert_eq!(std::str::from_utf8(&d.out[..len]).unwrap(), want, "{m} e{e} n{n}");
        }
    }

    /// [`six_word`] (the default setting's path) gives [`Digits::fixed`]'s text
    /// wherever it gives one, through `format` and `write` alike, and
    /// leaves to it only exponents and long texts.
    #[test]
    fn six_in_registers_is_fixed() {
        let mut values = awkward();
        values.extend(random());
        let mut d = Digits::new(Some(6));
        let (mut taken, mut positional) = (0, 0);
        let mut bytes = Vec::new();
        for &x in &values {
            let n = d.fixed(x, 6);
            let want = d.out[..n].to_vec();
            let short = n <= 15 && !want.contains(&b'e');
            positional += usize::from(short);
            match six_word(x) {
                Some((low, high, len)) => {
                    let text = [low.to_le_bytes(), high.to_le_bytes()].concat();
                    assert_eq!(&text[..len], &want[..], "{x:e}");
                    taken += 1;
                }
                None => assert!(!short, "{x:e}: {}", String::from_utf8_lossy(&want)),
            }
            assert_eq!(d.format(x), &want[..], "{x:e}");
            bytes.clear();
            bytes.push(b'a');
            d.write(x, b';', &mut bytes);
            assert_eq!(&bytes[1..bytes.len() - 1], &want[..], "{x:e}");
            assert_eq!((bytes[0], bytes.last()), (b'a', Some(&b';')));
        }
        assert_eq!(taken, positional);
        assert!(taken > values.len() / 2, "{taken} of {}", values.len());
    }

    /// Values where the text changes form or rounding carries: powers of
    /// ten and their neighbours, halfway cases, the edges of the
    /// positional range.
    fn awkward() -> Vec<f64> {
        let mut out = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            9.5,
            99.5,
            0.1,
            0.2,
            0.3,
            1.0 / 3.0,
            2.0 / 3.0,
        ];
        for k in -12..=18 {
            let p = 10f64.powi(k);
            for f in [
                1.0,
                1.5,
                2.5,
                9.99999,
                9.999995,
                9.9999995,
                9.99999999999,
                0.99999999999,
                1.00000001,
                1.25,
            ] {
                let x = p * f;
                for y in [x, -x, f64::from_bits(x.to_bits() + 1), f64::from_bits(x.to_bits() - 1)] {
                    out.push(y);
                }
            }
        }
        out.extend([
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            1e300,
            -1e-300,
            123456789012345678.0,
        ]);
        out
    }

    /// The values of the random draw: every scale the columns see, any
    /// bits at all, and short decimals (as the inputs are) and their
    /// quotients. Drawn with +, ×, ÷ and the standard library's parsing
    /// only, never the platform's libm (`powf` differs in its last bits
    /// between glibc and the Windows C runtime, and the digests would).
    fn random() -> Vec<f64> {
        let mut rng = crate::sample::Rng::new(11);
        // 10^−10 … 10^17, each correctly rounded by Rust's own parser.
        let scales: Vec<f64> = (-10..18).map(|k| format!("1e{k}").parse().unwrap()).collect();
        let mut values = Vec::new();
        for _ in 0..300_000 {
            values.push(rng.range(-10.0, 10.0) * scales[rng.pick(scales.len())]);
            let bits = f64::from_bits(rng.next_u64());
            if bits.is_finite() {
                values.push(bits);
            }
            let short = (rng.next_u64() % 2_000_000) as f64 / POW10[rng.pick(7)];
            values.push(short);
            values.push(short / 25.4);
        }
        values
    }

    /// The settings of the digits, in the golden file's column order.
    const SETTINGS: [Option<u8>; 9] = [
        Some(6),
        None,
        Some(1),
        Some(2),
        Some(3),
        Some(5),
        Some(7),
        Some(10),
        Some(15),
    ];

    /// A setting as a column of the golden file names it (`all`: `None`).
    fn setting_name(digits: Option<u8>) -> String {
        digits.map_or_else(|| "all".to_string(), |d| d.to_string())
    }

    /// The golden texts (`tests/golden/digits.tsv`): a line a value, its
    /// bits in hex, then its text at each of [`SETTINGS`]; the values are
    /// [`awkward`]'s and the first [`GOLDEN_RANDOM`] of [`random`]'s. The
    /// line `digest` holds [`digest`] of all of [`random`]'s values at each
    /// setting.
    const GOLDEN: &str = include_str!("../tests/golden/digits.tsv");
    const GOLDEN_RANDOM: usize = 1000;
    const GOLDEN_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/digits.tsv");

    /// FNV-1a (64 bits) of the texts of `values` at `digits`, each ended
    /// by a newline.
    fn digest(values: &[f64], digits: Option<u8>) -> u64 {
        let mut d = Digits::new(digits);
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for &x in values {
            // `write` copies TEXT bytes: the text and its end must fit.
            assert!(digits.is_none() || d.format(x).len() < TEXT, "{x:e}");
            for &b in d.format(x).iter().chain(b"\n") {
                hash = (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
        hash
    }

    /// The golden file as the formatter writes it now.
    fn golden_text() -> String {
        let random = random();
        let mut values = awkward();
        values.extend_from_slice(&random[..GOLDEN_RANDOM]);
        let names: Vec<String> = SETTINGS.iter().map(|&d| setting_name(d)).collect();
        let mut out = String::from(
            "# The texts of crash-batch's number formatter (src/num.rs, Digits::format)\n\
             # at each number of significant digits (all: the shortest round trip);\n\
             # a value by its bits in hex. Written once by the ignored test\n\
             # num::tests::write_the_golden_texts; the last line, FNV-1a digests of\n\
             # the texts of the tests' whole random draw.\n",
        );
        out.push_str(&format!("bits\t{}\n", names.join("\t")));
        let mut formatters: Vec<Digits> = SETTINGS.iter().map(|&d| Digits::new(d)).collect();
        for &x in &values {
            out.push_str(&format!("{:016x}", x.to_bits()));
            for f in &mut formatters {
                out.push('\t');
                out.push_str(std::str::from_utf8(f.format(x)).unwrap());
            }
            out.push('\n');
        }
        let digests: Vec<String> = SETTINGS
            .iter()
            .map(|&d| format!("{:016x}", digest(&random, d)))
            .collect();
        out.push_str(&format!("digest\t{}\n", digests.join("\t")));
        out
    }

    /// Rewrites the golden file: only when the text is to change on purpose.
    #[test]
    #[ignore = "writes tests/golden/digits.tsv"]
    fn write_the_golden_texts() {
        std::fs::write(GOLDEN_PATH, golden_text()).unwrap();
    }

    /// `format` and `write` give the golden file's text of every value at
    /// every setting, and the digests of the random draw are the file's.
    #[test]
    fn the_texts_are_the_golden_ones() {
        let mut lines = GOLDEN.lines().filter(|l| !l.starts_with('#'));
        let names: Vec<String> = SETTINGS.iter().map(|&d| setting_name(d)).collect();
        assert_eq!(lines.next(), Some(format!("bits\t{}", names.join("\t")).as_str()));
        let mut formatters: Vec<Digits> = SETTINGS.iter().map(|&d| Digits::new(d)).collect();
        let mut bytes = Vec::new();
        let mut rows = 0;
        let mut digests = None;
        for line in lines {
            let fields: Vec<&str> = line.split('\t').collect();
            assert_eq!(fields.len(), 1 + SETTINGS.len(), "{line}");
            if fields[0] == "digest" {
                digests = Some(fields[1..].to_vec());
                continue;
            }
            let x = f64::from_bits(u64::from_str_radix(fields[0], 16).unwrap());
            for ((f, want), name) in formatters.iter_mut().zip(&fields[1..]).zip(&names) {
                assert_eq!(
                    std::str::from_utf8(f.format(x)).unwrap(),
                    *want,
                    "{x:e} at {name} digits"
                );
                bytes.clear();
                bytes.extend_from_slice(b"ab");
                f.write(x, b',', &mut bytes);
                assert_eq!(&bytes[2..bytes.len() - 1], want.as_bytes(), "{x:e} at {name} digits");
                assert_eq!(&bytes[..2], b"ab");
                assert_eq!(bytes.last(), Some(&b','));
            }
            rows += 1;
        }
        assert_eq!(rows, awkward().len() + GOLDEN_RANDOM, "rows of the golden file");
        let digests = digests.expect("the digest line");
        let random = random();
        for ((&d, want), name) in SETTINGS.iter().zip(digests).zip(&names) {
            assert_eq!(
                format!("{:016x}", digest(&random, d)),
                want,
                "the random draw at {name} digits"
            );
        }
    }

    /// The significant digits of a text (its mantissa's, without sign,
    /// point, leading or trailing zeros).
    fn significant(text: &str) -> String {
        let mantissa = text.split(['e', 'E']).next().unwrap();
        let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
        digits.trim_start_matches('0').trim_end_matches('0').to_string()
    }

    /// The shortest text: reads back to `x`'s bits, with as many digits
    /// as the standard library's shortest `{:e}` (the last may differ
    /// where two texts of that length read back to `x`).
    fn check_shortest(x: f64, text: &str) {
        assert_eq!(text.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{x:e}: {text}");
        let std = format!("{x:e}");
        assert_eq!(
            significant(text).len(),
            significant(&std).len(),
            "{x:e}: {text} vs {std}"
        );
    }

    /// The text at `n` significant digits: `{:.(n-1)e}`'s text outside
    /// 10⁻⁷ ≤ |x| < 10¹⁶; inside, positional with no trailing zero in the
    /// fraction, at most `n` significant digits, `x` rounded to the nearest
    /// of them (up to the error of a product of doubles): the correctly
    /// rounded digits or one unit in the last place from them.
    fn check_rounded(x: f64, n: u8, text: &str) {
        let want = format!("{:.*e}", usize::from(n - 1), x);
        if let Some((_, exponent)) = text.split_once('e') {
            assert_eq!(text, want, "{x:e} at {n} digits");
            let e: i32 = exponent.parse().unwrap();
            assert!(!(-7..=15).contains(&e), "{x:e} at {n} digits: {text}");
            return;
        }
        if x == 0.0 {
            assert_eq!(text, "0");
            return;
        }
        let body = text.strip_prefix('-').unwrap_or(text);
        assert_eq!(body.len() < text.len(), x < 0.0, "{x:e} at {n} digits: {text}");
        assert!(body.bytes().all(|b| b.is_ascii_digit() || b == b'.'), "{text}");
        let (int, fraction) = body.split_once('.').unwrap_or((body, ""));
        assert!(!fraction.contains('.'), "{text}");
        if body.contains('.') {
            assert!(
                !fraction.is_empty() && !fraction.ends_with('0'),
                "{x:e} at {n} digits: {text}"
            );
        }
        // The decimal exponent of the first significant digit.
        let e = if int == "0" {
            -1 - fraction.bytes().take_while(|&b| b == b'0').count() as i32
        } else {
            assert!(!int.starts_with('0'), "{text}");
            int.len() as i32 - 1
        };
        assert!((-7..=15).contains(&e), "{x:e} at {n} digits: {text}");
        assert!(significant(text).len() <= usize::from(n), "{x:e} at {n} digits: {text}");
        // Half a unit in the last place, and the error of |x| · 10^k in
        // doubles (a few ε of the n-digit integer) and of reading back.
        let got: f64 = text.parse().unwrap();
        let ulp = 10f64.powi(e - i32::from(n) + 1);
        let slack = 4.0 * f64::EPSILON * (10f64.powi(i32::from(n)) * ulp + x.abs());
        assert!((got - x).abs() <= 0.5 * ulp + slack, "{x:e} at {n} digits: {text}");
        // Texts of n digits are a whole ulp apart: equal or next to each other.
        let correct: f64 = want.parse().unwrap();
        assert!(
            (got - correct).abs() <= 1.5 * ulp,
            "{x:e} at {n} digits: {text} vs {want}"
        );
    }

    /// The form and the value of the text of the awkward values and of a
    /// part of the random draw, at every setting, from their definitions
    /// alone.
    #[test]
    fn the_texts_round_as_defined() {
        let mut values = awkward();
        values.extend(random().into_iter().step_by(4));
        for digits in SETTINGS {
            let mut d = Digits::new(digits);
            for &x in &values {
                let text = std::str::from_utf8(d.format(x)).unwrap();
                match digits {
                    None => check_shortest(x, text),
                    Some(n) => check_rounded(x, n, text),
                }
            }
        }
    }
}
