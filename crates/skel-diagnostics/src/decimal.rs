//! Numbers written for people: in messages, and wherever a number is written as short text
//! (SVG coordinates, times).

/// `v` with at most `places` decimals and no trailing zeros: `decimal(1.50, 2)` is `1.5`,
/// `decimal(2.0, 6)` is `2`, and a value that rounds to zero is `0`, never `-0`.
///
/// ```
/// use skel_diagnostics::decimal;
/// assert_eq!(decimal(1.5, 2), "1.5");
/// assert_eq!(decimal(-0.001, 2), "0");
/// assert_eq!(decimal(12.345678, 6), "12.345678");
/// ```
pub fn decimal(v: f64, places: usize) -> String {
    let s = format!("{v:.places$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// A number for a message: [`decimal`] with six places.
pub fn number(v: f64) -> String {
    decimal(v, 6)
}

/// `n` and a noun that agrees with it, for messages: `count(1, "frame")` is `1 frame`,
/// `count(3, "frame")` is `3 frames`. The noun is a regular one (plural in `s`); write the
/// irregular ones out at the call.
///
/// ```
/// use skel_diagnostics::count;
/// assert_eq!(count(1, "frame"), "1 frame");
/// assert_eq!(count(0, "error"), "0 errors");
/// assert_eq!(count(2, "time"), "2 times");
/// ```
pub fn count<N: std::fmt::Display + PartialEq + From<u8>>(n: N, noun: &str) -> String {
    if n == N::from(1) {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trims_zeros_and_the_point_but_not_the_integer() {
        assert_eq!(decimal(100.0, 2), "100");
        assert_eq!(decimal(100.0, 0), "100");
        assert_eq!(decimal(0.126, 2), "0.13");
        assert_eq!(decimal(-3.0, 6), "-3");
        assert_eq!(number(-0.0000001), "0");
        assert_eq!(number(f64::INFINITY), "inf");
    }
}
