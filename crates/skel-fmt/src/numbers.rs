//! How numbers are written: canonical, and always the same value.
//!
//! - a leading `+` is dropped: `+5` → `5`;
//! - leading zeros of the integer part are dropped, keeping one: `05` → `5`, `.5` → `0.5`;
//! - a bare trailing point is dropped: `5.` → `5`;
//! - negative zero is zero: `-0` → `0`, `-0.00` → `0.00`;
//! - fraction digits are kept as written (`5.0`, `0.970`): in coordinates they say how
//!   precise a value is, and the formatter does not decide that for you.
//!
//! Everything is done on the digits as text, so no value is ever rounded.

/// [`canonical`], borrowing the text when it is canonical already (as most numbers are).
pub(crate) fn canonical_cow(text: &str) -> std::borrow::Cow<'_, str> {
    if is_canonical(text) {
        std::borrow::Cow::Borrowed(text)
    } else {
        std::borrow::Cow::Owned(canonical(text))
    }
}

/// Whether [`canonical`] leaves a number token as it is: no `+`, no leading zero, no bare
/// point, no negative zero. On the bytes, as one match: the formatter asks it of every number.
pub(crate) fn is_canonical(text: &str) -> bool {
    let bytes = text.as_bytes();
    let (negative, digits) = match bytes.first() {
        Some(b'-') => (true, &bytes[1..]),
        Some(b'+') => return false,
        _ => (false, bytes),
    };
    match digits {
        // No integer part (`.5`).
        [] | [b'.', ..] => false,
        // The integer part is `0` exactly, and a negative zero is not canonical.
        [b'0'] => !negative,
        // `0.`: a bare point; `-0.00`: a negative zero.
        [b'0', b'.'] => false,
        [b'0', b'.', fraction @ ..] => !(negative && fraction.iter().all(|&b| b == b'0')),
        // A leading zero (`05`).
        [b'0', ..] => false,
        // A bare point (`5.`): the lexer lets a number hold one point at most.
        _ => digits.last() != Some(&b'.'),
    }
}

/// The canonical spelling of a number token (which the lexer has validated).
pub fn canonical(text: &str) -> String {
    let (negative, digits) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let (int, frac) = match digits.find('.') {
        Some(i) => (&digits[..i], &digits[i + 1..]),
        None => (digits, ""),
    };
    let int = int.trim_start_matches('0');
    let int = if int.is_empty() { "0" } else { int };
    let zero = int == "0" && frac.bytes().all(|b| b == b'0');
    let mut out = String::with_capacity(text.len() + 1);
    if negative && !zero {
        out.push('-');
    }
    out.push_str(int);
    if !frac.is_empty() {
        out.push('.');
        out.push_str(frac);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::canonical;

    /// The borrowing fast path agrees with `canonical` on every short number.
    #[test]
    fn canonical_cow_agrees() {
        let alphabet = ["", "0", "1", "00", "05", "10", "007"];
        for sign in ["", "-", "+"] {
            for int in alphabet {
                for frac in [None, Some(""), Some("0"), Some("00"), Some("5"), Some("50")] {
                    let text = match frac {
                        Some(f) => format!("{sign}{int}.{f}"),
                        None => format!("{sign}{int}"),
                    };
                    if !skel_syntax::lexer::is_number(text.as_bytes()) {
                        continue;
                    }
                    assert_eq!(super::canonical_cow(&text), canonical(&text), "{text}");
                }
            }
        }
    }

    #[test]
    fn spellings() {
        for (input, output) in [
            ("5", "5"),
            ("+5", "5"),
            ("05", "5"),
            ("-05", "-5"),
            ("-0", "0"),
            ("-0.000", "0.000"),
            ("5.0", "5.0"),
            ("5.", "5"),
            (".5", "0.5"),
            ("-.5", "-0.5"),
            ("0.970", "0.970"),
            ("-150", "-150"),
            ("000", "0"),
        ] {
            assert_eq!(canonical(input), output, "{input}");
            assert_eq!(super::canonical_cow(input), output, "{input}");
            let a: f64 = input.parse().unwrap();
            let b: f64 = output.parse().unwrap();
            assert_eq!(a, b, "{input} keeps its value");
        }
    }
}
