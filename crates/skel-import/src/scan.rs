//! Lines and words of the text formats: what ASF, AMC and BVH share. Offsets are bytes into
//! the whole text, so every word has a span; a line never includes its `\n` or `\r\n`.

/// One line: its start offset and its text without the line ending.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Line<'t> {
    pub start: usize,
    pub text: &'t str,
}

/// The lines of a text, CRLF or LF (a lone `\r` stays in the line, as white space).
pub(crate) fn lines(text: &str) -> impl Iterator<Item = Line<'_>> {
    let mut start = 0;
    std::iter::from_fn(move || {
        if start >= text.len() {
            return None;
        }
        let rest = &text[start..];
        let (len, next) = match memchr_newline(rest.as_bytes()) {
            Some(i) => (i, start + i + 1),
            None => (rest.len(), text.len()),
        };
        let mut line = &rest[..len];
        if let Some(stripped) = line.strip_suffix('\r') {
            line = stripped;
        }
        let out = Line { start, text: line };
        start = next;
        Some(out)
    })
}

fn memchr_newline(bytes: &[u8]) -> Option<usize> {
    bytes.iter().position(|&b| b == b'\n')
}

/// A word and where it starts in the whole text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Word<'t> {
    pub start: usize,
    pub text: &'t str,
}

impl Word<'_> {
    pub fn end(&self) -> usize {
        self.start + self.text.len()
    }
}

/// The words of a line: runs of anything but ASCII white space, with `(`, `)`, `{` and `}`
/// words of their own. Non-ASCII bytes are never white space, so words stay on character
/// boundaries.
pub(crate) fn words(line: Line<'_>) -> Words<'_> {
    Words {
        text: line.text,
        base: line.start,
        at: 0,
    }
}

pub(crate) struct Words<'t> {
    text: &'t str,
    base: usize,
    at: usize,
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\x0b' | b'\x0c')
}

fn is_punct(b: u8) -> bool {
    matches!(b, b'(' | b')' | b'{' | b'}')
}

impl<'t> Iterator for Words<'t> {
    type Item = Word<'t>;

    fn next(&mut self) -> Option<Word<'t>> {
        let bytes = self.text.as_bytes();
        while self.at < bytes.len() && is_space(bytes[self.at]) {
            self.at += 1;
        }
        if self.at >= bytes.len() {
            return None;
        }
        let start = self.at;
        if is_punct(bytes[start]) {
            self.at += 1;
        } else {
            while self.at < bytes.len() && !is_space(bytes[self.at]) && !is_punct(bytes[self.at]) {
                self.at += 1;
            }
        }
        Some(Word {
            start: self.base + start,
            text: &self.text[start..self.at],
        })
    }
}

/// A line with a `#` comment removed (ASF and AMC comments run to the end of the line).
pub(crate) fn strip_hash_comment(line: Line<'_>) -> Line<'_> {
    match line.text.find('#') {
        Some(i) => Line {
            start: line.start,
            text: &line.text[..i],
        },
        None => line,
    }
}

/// What a number word holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Number {
    Finite(f64),
    /// `inf`, `-inf`, `infinity` (any case), or a number too large for a double.
    Infinite(f64),
    /// NaN or not a number at all.
    Not,
}

/// Reads a number the way the formats write them: decimal, with an optional exponent
/// (`7.62852e-016`). Words like `inf`, `nan` are recognised so that each gets the right
/// diagnostic.
pub(crate) fn number(word: &str) -> Number {
    if let Some(v) = simple_decimal(word.as_bytes()) {
        return Number::Finite(v);
    }
    let first = word.as_bytes().first().copied();
    // `f64::from_str` also takes `infinity` and `nan`; keep those apart from real numbers.
    if !matches!(
        first,
        Some(b'0'..=b'9' | b'-' | b'+' | b'.' | b'i' | b'I' | b'n' | b'N')
    ) {
        return Number::Not;
    }
    match word.parse::<f64>() {
        Ok(v) if v.is_finite() => Number::Finite(v),
        Ok(v) if v.is_infinite() => Number::Infinite(v),
        _ => Number::Not,
    }
}

/// Exact powers of ten as doubles (10^22 is the largest that is exact).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The motion files' usual number, `-12.3456`, read fast: at most 15 digits make an exact
/// integer mantissa, and one division by an exact power of ten is correctly rounded
/// (Clinger's fast path), so the result is the same double `str::parse` gives. Anything
/// else (exponents, more digits, `inf`) is `None`, for the general parser.
fn simple_decimal(bytes: &[u8]) -> Option<f64> {
    let (negative, digits) = match bytes.first()? {
        b'-' => (true, &bytes[1..]),
        b'+' => (false, &bytes[1..]),
        _ => (false, bytes),
    };
    let mut mantissa: u64 = 0;
    let mut count = 0;
    let mut fraction: Option<usize> = None;
    for &b in digits {
        match b {
            b'0'..=b'9' => {
                mantissa = mantissa * 10 + u64::from(b - b'0');
                count += 1;
                if count > 15 {
                    return None;
                }
                if let Some(f) = fraction.as_mut() {
                    *f += 1;
                }
            }
            b'.' if fraction.is_none() => fraction = Some(0),
            _ => return None,
        }
    }
    if count == 0 {
        return None;
    }
    let v = mantissa as f64 / POW10[fraction.unwrap_or(0)];
    Some(if negative { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crlf_lines_and_words_have_offsets_in_the_whole_text() {
        let text = "a b\r\n  (-1.5 2)\r\nlast";
        let ls: Vec<Line> = lines(text).collect();
        assert_eq!(ls.len(), 3);
        assert_eq!(ls[0].text, "a b");
        let ws: Vec<Word> = words(ls[1]).collect();
        let texts: Vec<&str> = ws.iter().map(|w| w.text).collect();
        assert_eq!(texts, ["(", "-1.5", "2", ")"]);
        assert_eq!(&text[ws[1].start..ws[1].end()], "-1.5");
        assert_eq!(ls[2].text, "last");
    }

    #[test]
    fn the_fast_path_reads_the_same_doubles_as_the_standard_parser() {
        let mut words: Vec<String> = [
            "0",
            "-0",
            "+5",
            "5.",
            ".5",
            "-.5",
            "12.2047",
            "-40.3148",
            "7.12502",
            "123456789012345",
            "0.000000000000001",
            "-8.04084e-014",
            "1234567890123456",
            "1.",
            "-",
            ".",
            "",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        // Every split of a run of digits, with a sign or not.
        let digits = "918273645501928";
        for len in 1..=digits.len() {
            for point in 0..=len {
                let (a, b) = digits[..len].split_at(point);
                words.push(format!("{a}.{b}"));
                words.push(format!("-{a}.{b}"));
            }
        }
        for w in &words {
            let standard = w.parse::<f64>().ok().filter(|v| v.is_finite());
            match simple_decimal(w.as_bytes()) {
                Some(v) => assert_eq!(Some(v.to_bits()), standard.map(f64::to_bits), "{w}"),
                None => assert_eq!(
                    number(w),
                    standard.map_or(Number::Not, Number::Finite),
                    "{w}"
                ),
            }
        }
    }

    #[test]
    fn numbers_infinities_and_words() {
        assert_eq!(number("7.62852e-016"), Number::Finite(7.62852e-16));
        assert_eq!(number("-inf"), Number::Infinite(f64::NEG_INFINITY));
        assert_eq!(number("1e999"), Number::Infinite(f64::INFINITY));
        assert_eq!(number("nan"), Number::Not);
        assert_eq!(number("abc"), Number::Not);
        assert_eq!(number("1.2.3"), Number::Not);
    }
}
