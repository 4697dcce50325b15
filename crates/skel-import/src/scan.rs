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
    fn numbers_infinities_and_words() {
        assert_eq!(number("7.62852e-016"), Number::Finite(7.62852e-16));
        assert_eq!(number("-inf"), Number::Infinite(f64::NEG_INFINITY));
        assert_eq!(number("1e999"), Number::Infinite(f64::INFINITY));
        assert_eq!(number("nan"), Number::Not);
        assert_eq!(number("abc"), Number::Not);
        assert_eq!(number("1.2.3"), Number::Not);
    }
}
