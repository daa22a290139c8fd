//! Numbers of a text row, parsed bit for bit as `str::parse::<f64>` does.
//!
//! A whole row of `N` plain decimals is split and parsed in one pass
//! ([`fast_row_at`]: Clinger's exact fast path on the digits, accumulated
//! eight at a time with SWAR); any other token goes through `fast-float2`
//! ([`parse_f64`]), and what neither takes through `str::parse` itself, so what
//! is accepted and how a refusal is worded are those of the standard library.

use super::error::RowError;
use super::fields::is_sep;

/// Parse one field as a finite `f64` (`column` is 1-based, for messages).
///
/// The fast path is `fast-float2` (Eisel–Lemire with a big-decimal fallback:
/// correctly rounded, so bit-for-bit what `str::parse` gives — checked by
/// `parse_f64_equals_std_bit_for_bit`). Anything it does not turn into a
/// finite number (a typo, `nan`, `inf`, an overflow) goes to `str::parse`,
/// so what is accepted and how a refusal is worded are exactly as before.
#[inline]
pub(crate) fn parse_f64(tok: &str, column: usize) -> Result<f64, RowError> {
    if let Ok(v) = fast_float2::parse::<f64, _>(tok) {
        if v.is_finite() {
            return Ok(v);
        }
    }
    parse_f64_std(tok, column)
}

/// The reference (and the error path): `str::parse::<f64>`, finite only.
#[cold]
fn parse_f64_std(tok: &str, column: usize) -> Result<f64, RowError> {
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(RowError::NonFinite {
            column,
            text: tok.to_string(),
        }),
        Err(_) => Err(RowError::NotANumber {
            column,
            text: tok.to_string(),
        }),
    }
}

/// Exact powers of ten as `f64` (10^22 is the largest that is exact).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A plain decimal (`[+-]digits[.digits]`, no exponent) starting at `b[*i]`,
/// by Clinger's fast path: when the digits form an integer `m ≤ 2^53` and there
/// are `k ≤ 22` of them after the point, `m` and `10^k` are exact doubles and
/// one IEEE division rounds `m / 10^k` correctly — the same bits as
/// `str::parse`. Anything else (more digits, an exponent, no digit at all)
/// returns `None` with `*i` untouched. On success `*i` is past the number.
#[inline(always)]
fn plain_decimal(b: &[u8], i: &mut usize) -> Option<f64> {
    let mut j = *i;
    // Branch-free sign: signs of coordinates are as good as random, and a
    // mispredicted branch per number costs more than the rest of its parse.
    let first = b.get(j).copied().unwrap_or(0);
    let neg = first == b'-';
    j += usize::from(neg | (first == b'+'));
    // Digits accumulate with wrapping arithmetic and are counted afterwards:
    // more than 19 of them (where u64 could wrap) is refused as a whole.
    let int_start = j;
    let m = digit_run(b, &mut j, 0);
    let mut digits = j - int_start;
    let mut frac = 0usize;
    let m = if j < b.len() && b[j] == b'.' {
        j += 1;
        let frac_start = j;
        let m = digit_run(b, &mut j, m);
        frac = j - frac_start;
        digits += frac;
        m
    } else {
        m
    };
    if digits == 0 || digits > 19 || m > (1u64 << 53) || frac > 22 {
        return None;
    }
    let v = m as f64 / POW10[frac];
    *i = j;
    Some(f64::from_bits(v.to_bits() | (u64::from(neg) << 63)))
}

/// Accumulate the run of ASCII digits at `b[*j..]` onto `m` (wrapping; the
/// caller bounds the count), eight at a time while eight digits follow (SWAR),
/// then one at a time. (A shorter run is not ended in one SWAR step too — its
/// digits shifted to the top: on fixed-decimal files the short loop's exit is
/// well predicted, and the shifted step is slower.)
#[inline(always)]
fn digit_run(b: &[u8], j: &mut usize, mut m: u64) -> u64 {
    while let Some(chunk) = b.get(*j..*j + 8) {
        let x = u64::from_le_bytes(chunk.try_into().expect("8 bytes"));
        if leading_digits(x) != 8 {
            break;
        }
        m = m.wrapping_mul(100_000_000).wrapping_add(eight_digits(x));
        *j += 8;
    }
    while let Some(&c) = b.get(*j) {
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        *j += 1;
    }
    m
}

/// How many of the eight bytes of `x` (little endian: the first byte is the
/// lowest) are ASCII digits before the first byte that is not. A byte below
/// `'0'` sets its top bit in `x - 0x30…`, one above `'9'` in `x + 0x46…`; digit
/// bytes below the first non-digit carry and borrow nothing, so the lowest
/// flagged byte is exact (flags above it may be garbage and are not used).
#[inline(always)]
fn leading_digits(x: u64) -> usize {
    let flags = (x.wrapping_add(0x4646_4646_4646_4646) | x.wrapping_sub(0x3030_3030_3030_3030))
        & 0x8080_8080_8080_8080;
    (flags.trailing_zeros() / 8) as usize
}

/// The value of eight ASCII digits (little endian, first digit in the low byte).
#[inline(always)]
fn eight_digits(x: u64) -> u64 {
    const MASK: u64 = 0x0000_00FF_0000_00FF;
    const MUL1: u64 = 100 + (1_000_000 << 32);
    const MUL2: u64 = 1 + (10_000 << 32);
    let x = x.wrapping_sub(0x3030_3030_3030_3030);
    let x = x.wrapping_mul(10).wrapping_add(x >> 8);
    ((x & MASK)
        .wrapping_mul(MUL1)
        .wrapping_add(((x >> 16) & MASK).wrapping_mul(MUL2)))
        >> 32
}

/// One pass over a line of exactly `N` finite numbers: split and parse
/// together ([`plain_decimal`], then `fast-float2` on a token it does not
/// take). `None` for anything else (other column counts, a token that is not a
/// finite number): the caller then takes the two-pass path, which words the error.
#[cfg(test)]
pub(super) fn fast_row<const N: usize>(b: &[u8]) -> Option<[f64; N]> {
    match fast_row_at::<N>(b, 0) {
        Some((v, end)) if end == b.len() => Some(v),
        _ => None,
    }
}

/// The one-pass row scan on the line that starts at `b[start]` and ends at the next
/// `\n` (or the end of `b`): the values and the index of that `\n` (or
/// `b.len()`). The line's end is found by the scan itself, so a data line is
/// read once — no separate search for the newline.
#[inline]
pub(super) fn fast_row_at<const N: usize>(b: &[u8], start: usize) -> Option<([f64; N], usize)> {
    let mut out = [0.0f64; N];
    let len = b.len();
    let ends = |i: usize| i == len || b[i] == b'\n';
    let mut i = start;
    let mut k = 0;
    loop {
        while i < len && is_sep(b[i]) {
            i += 1;
        }
        if ends(i) {
            break;
        }
        if k == N {
            return None;
        }
        let start = i;
        match plain_decimal(b, &mut i) {
            Some(v) if ends(i) || is_sep(b[i]) => out[k] = v,
            _ => {
                let mut j = start;
                while j < len && !is_sep(b[j]) && b[j] != b'\n' {
                    j += 1;
                }
                let v = fast_float2::parse::<f64, _>(&b[start..j]).ok()?;
                if !v.is_finite() {
                    return None;
                }
                out[k] = v;
                i = j;
            }
        }
        k += 1;
    }
    (k == N).then_some((out, i))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `parse_f64` must give exactly what `str::parse` gives: the same bits
    /// for every number, the same refusal for everything else.
    fn assert_same_as_std(tok: &str) {
        let ours = parse_f64(tok, 3);
        let std = parse_f64_std(tok, 3);
        match (&ours, &std) {
            (Ok(a), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "{tok:?}: {a:e} vs {b:e}"),
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{tok:?}"),
            _ => panic!("{tok:?}: fast parse {ours:?}, str::parse {std:?}"),
        }
        // The one-pass row scanner on the token as a one-column row: the same
        // bits when it takes it, and it takes every finite number std accepts.
        if !tok.bytes().any(is_sep) {
            match (fast_row::<1>(tok.as_bytes()), &std) {
                (Some([a]), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "row {tok:?}"),
                (None, Err(_)) => {}
                (Some([a]), Err(_)) if tok.is_empty() => panic!("empty token gave {a}"),
                (None, Ok(_)) if tok.is_empty() => {}
                (fast, _) => panic!("row {tok:?}: one-pass {fast:?}, str::parse {std:?}"),
            }
        }
    }

    #[test]
    fn eight_digit_swar_equals_the_digits() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        for _ in 0..100_000 {
            let n: u64 = rng.random_range(0..100_000_000);
            let text = format!("{n:08}");
            let x = u64::from_le_bytes(text.as_bytes().try_into().unwrap());
            assert_eq!(leading_digits(x), 8, "{text}");
            assert_eq!(eight_digits(x), n, "{text}");
            // One byte that is not a digit anywhere: refused.
            let mut bytes = text.into_bytes();
            let at = rng.random_range(0..8);
            bytes[at] = loop {
                let c: u8 = rng.random();
                if !c.is_ascii_digit() {
                    break c;
                }
            };
            let x = u64::from_le_bytes(bytes.try_into().unwrap());
            assert_eq!(leading_digits(x), at);
        }
    }

    /// `digit_run` equals the digit-by-digit loop for runs of every length
    /// followed by any byte, and stops at the first non-digit.
    #[test]
    fn digit_run_equals_one_digit_at_a_time() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..200_000 {
            let run = rng.random_range(0..20);
            let mut bytes: Vec<u8> = (0..run).map(|_| b'0' + rng.random_range(0..10u8)).collect();
            let tail = rng.random_range(0..10);
            for _ in 0..tail {
                bytes.push(rng.random());
            }
            let x = bytes
                .get(..8)
                .map(|c| u64::from_le_bytes(c.try_into().unwrap()));
            let naive_len = bytes.iter().take_while(|c| c.is_ascii_digit()).count();
            if let Some(x) = x {
                assert_eq!(leading_digits(x), naive_len.min(8), "{bytes:?}");
            }
            let naive = bytes[..naive_len].iter().fold(0u64, |m, &c| {
                m.wrapping_mul(10).wrapping_add(u64::from(c - b'0'))
            });
            let mut j = 0;
            assert_eq!(digit_run(&bytes, &mut j, 0), naive, "{bytes:?}");
            assert_eq!(j, naive_len, "{bytes:?}");
        }
    }

    #[test]
    fn parse_f64_equals_std_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        let edge = [
            "0",
            "-0",
            "+0",
            "0.0",
            "-0.0",
            "1",
            "+1",
            "-1",
            "+1.5",
            "1.",
            ".5",
            "-.5",
            "+.5",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "1.e5",
            ".5e-3",
            "-1.25E+02",
            "1e308",
            "1.7976931348623157e308",
            "1.7976931348623158e308",
            "1.7976931348623159e308",
            "1e309",
            "-1e309",
            "4.9e-324",
            "2.4703282292062327e-324",
            "2.4703282292062328e-324",
            "1e-325",
            "1e-400",
            "2.2250738585072011e-308",
            "2.2250738585072014e-308",
            "9007199254740993",
            "9007199254740992.5",
            "0.1",
            "0.30000000000000004",
            "1403636579.758555392",
            "1305031102.175304",
            "00000000000000000000001.5",
            "1_0",
            "1,5",
            "1.5.",
            "1e",
            "e5",
            "1e+",
            "--1",
            "+-1",
            "++1",
            "+",
            "-",
            ".",
            "",
            " 1",
            "1 ",
            "0x10",
            "1d",
            "1f",
            "١",
            "inf",
            "-inf",
            "+inf",
            "Inf",
            "INF",
            "infinity",
            "-Infinity",
            "nan",
            "NaN",
            "-nan",
            "+nan",
            "NAN",
            "in",
            "na",
            "infx",
            "nanx",
        ];
        for tok in edge {
            assert_same_as_std(tok);
        }
        assert!(matches!(
            parse_f64("inf", 2),
            Err(RowError::NonFinite { column: 2, .. })
        ));
        assert!(matches!(
            parse_f64("nan", 2),
            Err(RowError::NonFinite { column: 2, .. })
        ));
        assert!(matches!(
            parse_f64("1e400", 2),
            Err(RowError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_f64("1,5", 2),
            Err(RowError::NotANumber { .. })
        ));
        // Huge digit counts: the big-decimal slow path (a halfway case decided
        // by the 800th digit, and 5000 digits of a repeating fraction).
        let halfway = format!("9007199254740993{}", "0".repeat(800));
        assert_same_as_std(&halfway);
        assert_same_as_std(&format!("{halfway}1"));
        assert_same_as_std(&format!("0.{}e-300", "3".repeat(5000)));
        assert_same_as_std(&format!("{}.{}", "7".repeat(400), "1".repeat(400)));
        assert_same_as_std(&format!("1.{}1e-320", "0".repeat(760)));

        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let digits = |rng: &mut rand_chacha::ChaCha8Rng, n: usize| -> String {
            (0..n)
                .map(|_| char::from(b'0' + rng.random_range(0..10u8)))
                .collect()
        };
        for _ in 0..200_000 {
            // Decimal text as files have it: sign, integer, fraction, exponent.
            let mut t = String::new();
            match rng.random_range(0..4) {
                0 => t.push('-'),
                1 => t.push('+'),
                _ => {}
            }
            let int_len = rng.random_range(0..22);
            t.push_str(&digits(&mut rng, int_len));
            if rng.random_bool(0.8) {
                t.push('.');
                let frac_len = rng.random_range(0..26);
                t.push_str(&digits(&mut rng, frac_len));
            }
            if rng.random_bool(0.3) {
                t.push(if rng.random_bool(0.5) { 'e' } else { 'E' });
                match rng.random_range(0..3) {
                    0 => t.push('-'),
                    1 => t.push('+'),
                    _ => {}
                }
                let exp_len = rng.random_range(1..4);
                t.push_str(&digits(&mut rng, exp_len));
            }
            assert_same_as_std(&t);
            // Any f64 (subnormals included), printed shortest, in full and in
            // the fixed notation of trajectory writers.
            let v = f64::from_bits(rng.random::<u64>());
            if v.is_finite() {
                assert_same_as_std(&format!("{v}"));
                assert_same_as_std(&format!("{v:e}"));
                assert_same_as_std(&format!("{v:.20e}"));
                assert_same_as_std(&format!("{:.9}", v.rem_euclid(1e10)));
            }
        }
    }
}
