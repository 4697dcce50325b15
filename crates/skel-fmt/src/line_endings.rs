//! Line endings: the formatter writes a file in its own style, throughout.
//!
//! A file's style is that of its first line break: CRLF if the first `\n` follows a `\r`,
//! LF otherwise (and for a file with no line break), as rustfmt's and prettier's `auto`
//! decide. Every line break of the output is in that style: those the layout makes and those
//! inside the text it copies (comments, `skelfmt: off` regions). So a CRLF file stays CRLF
//! everywhere, and a file with mixed endings gets its first line's ending everywhere.
//!
//! A line break in copied text is a `\n` together with the carriage returns right before it
//! (`\r\n`, `\r\r\n`): they become one line break of the style. A carriage return anywhere
//! else is not a line break in skel (the lexer reads it as white space, and inside a comment
//! it is the comment's text), so it is kept.

/// How a file ends its lines.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LineEnding {
    /// `\n`.
    #[default]
    Lf,
    /// `\r\n`.
    CrLf,
}

impl LineEnding {
    /// The style of `text`: that of its first line break (LF if it has none).
    ///
    /// ```
    /// use skel_fmt::LineEnding;
    /// assert_eq!(LineEnding::of("a: x 0 1;\r\nb: x 0 1;\n"), LineEnding::CrLf);
    /// assert_eq!(LineEnding::of("a: x 0 1;\nb: x 0 1;\r\n"), LineEnding::Lf);
    /// assert_eq!(LineEnding::of("begin body a end"), LineEnding::Lf);
    /// ```
    pub fn of(text: &str) -> LineEnding {
        match text.find('\n') {
            Some(i) if i > 0 && text.as_bytes()[i - 1] == b'\r' => LineEnding::CrLf,
            _ => LineEnding::Lf,
        }
    }

    /// The line break itself.
    pub fn as_str(self) -> &'static str {
        match self {
            LineEnding::Lf => "\n",
            LineEnding::CrLf => "\r\n",
        }
    }

    /// Appends `text` to `out` with each of its line breaks (a `\n` and the carriage returns
    /// right before it) written in this style.
    pub(crate) fn push(self, out: &mut Vec<u8>, text: &str) {
        let mut rest = text;
        while let Some(i) = rest.find('\n') {
            out.extend_from_slice(rest[..i].trim_end_matches('\r').as_bytes());
            out.extend_from_slice(self.as_str().as_bytes());
            rest = &rest[i + 1..];
        }
        out.extend_from_slice(rest.as_bytes());
    }
}

/// Whether two texts are the same but for the style of their line breaks (what
/// [`LineEnding::push`] changes): the verification's notion of "the same comment".
pub(crate) fn same_but_line_endings(a: &str, b: &str) -> bool {
    // Each line without its break, and whether a break ended it.
    fn lines(t: &str) -> impl Iterator<Item = (&str, bool)> {
        t.split_inclusive('\n').map(|l| match l.strip_suffix('\n') {
            Some(l) => (l.trim_end_matches('\r'), true),
            None => (l, false),
        })
    }
    a == b || lines(a).eq(lines(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pushed(style: LineEnding, text: &str) -> String {
        let mut out = Vec::new();
        style.push(&mut out, text);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn every_line_break_takes_the_style() {
        let mixed = "/* a\r\nb\nc\r\r\nd\re */";
        assert_eq!(pushed(LineEnding::Lf, mixed), "/* a\nb\nc\nd\re */");
        assert_eq!(pushed(LineEnding::CrLf, mixed), "/* a\r\nb\r\nc\r\nd\re */");
        assert_eq!(pushed(LineEnding::CrLf, "no break"), "no break");
        assert!(same_but_line_endings(mixed, &pushed(LineEnding::Lf, mixed)));
        assert!(same_but_line_endings(
            mixed,
            &pushed(LineEnding::CrLf, mixed)
        ));
        // A carriage return that is not part of a line break is text.
        assert!(!same_but_line_endings("/* d\re */", "/* de */"));
        assert!(!same_but_line_endings("/* a\nb */", "/* ab */"));
    }

    #[test]
    fn the_first_line_break_decides() {
        assert_eq!(LineEnding::of("\r\n"), LineEnding::CrLf);
        assert_eq!(LineEnding::of("\n\r\n"), LineEnding::Lf);
        assert_eq!(LineEnding::of("a\rb\nc"), LineEnding::Lf);
        assert_eq!(LineEnding::of(""), LineEnding::Lf);
    }
}
