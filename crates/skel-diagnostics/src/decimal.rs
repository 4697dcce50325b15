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
