//! Byte offsets ↔ LSP positions, in the negotiated encoding (UTF-8 when the client offers it,
//! UTF-16 otherwise).
//!
//! Lines end as LSP says they do: at `\n`, `\r\n` or a lone `\r`. A position past the end of a
//! line clamps to the end of its content, before the line ending (never between the CR and
//! the LF of a CRLF); past the last line, to the end of the text.
//!
//! Why not rust-analyzer's `line-index` crate: it breaks lines at `\n` only (rust-analyzer
//! turns CRLF into LF before it indexes, and has no lone CR at all), so a file with CR line
//! endings would be one line, and a CRLF line's content would end with its CR. Ours is one
//! sorted array of line starts and a scan of the one line a position is on; the UTF-16
//! columns it counts are what `line-index` would count.

use tower_lsp_server::ls_types::{Position, Range};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16,
}

/// Line starts of one text.
#[derive(Clone, Debug)]
pub struct LineIndex {
    starts: Vec<usize>,
    len: usize,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        for (i, &b) in bytes.iter().enumerate() {
            let ends_line = b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n'));
            if ends_line {
                starts.push(i + 1);
            }
        }
        LineIndex {
            starts,
            len: text.len(),
        }
    }

    /// The line an offset is on (an offset inside a line ending is on the line it ends).
    pub fn line_of(&self, offset: usize) -> u32 {
        (self.starts.partition_point(|&s| s <= offset.min(self.len)) - 1) as u32
    }

    /// A line's content: from its start to its line ending (excluded).
    pub fn line_content(&self, text: &str, line: u32) -> std::ops::Range<usize> {
        let line = line as usize;
        let Some(&start) = self.starts.get(line) else {
            return text.len()..text.len();
        };
        let end = self.starts.get(line + 1).map_or(text.len(), |&s| s);
        let content = text[start..end.min(text.len())]
            .strip_suffix('\n')
            .unwrap_or(&text[start..end.min(text.len())]);
        let content = content.strip_suffix('\r').unwrap_or(content);
        start..start + content.len()
    }

    /// The position of a byte offset (clamped to the text, moved back to a char boundary, and
    /// to the end of its line's content when it is inside a line ending).
    pub fn position(&self, text: &str, offset: usize, encoding: Encoding) -> Position {
        let mut offset = offset.min(self.len).min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.line_of(offset);
        let content = self.line_content(text, line);
        let offset = offset.min(content.end);
        let character = match encoding {
            Encoding::Utf8 => offset - content.start,
            Encoding::Utf16 => text[content.start..offset].encode_utf16().count(),
        };
        Position::new(line, character as u32)
    }

    pub fn range(&self, text: &str, start: usize, end: usize, encoding: Encoding) -> Range {
        Range::new(
            self.position(text, start, encoding),
            self.position(text, end, encoding),
        )
    }

    /// The byte offset of a position; positions past a line's end clamp to the end of its
    /// content, past the last line to the end of the text.
    pub fn offset(&self, text: &str, position: Position, encoding: Encoding) -> usize {
        if position.line as usize >= self.starts.len() {
            return text.len();
        }
        let content = self.line_content(text, position.line);
        let line_text = &text[content.clone()];
        let want = position.character as usize;
        match encoding {
            Encoding::Utf8 => {
                let mut at = want.min(line_text.len());
                while !line_text.is_char_boundary(at) {
                    at -= 1;
                }
                content.start + at
            }
            Encoding::Utf16 => {
                let mut units = 0;
                for (i, c) in line_text.char_indices() {
                    if units >= want {
                        return content.start + i;
                    }
                    units += c.len_utf16();
                }
                content.end
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_count_code_units_of_the_encoding() {
        let text = "/* é𝄞 */ knee\nhip";
        let index = LineIndex::new(text);
        let knee = text.find("knee").unwrap();
        assert_eq!(
            index.position(text, knee, Encoding::Utf8),
            Position::new(0, knee as u32)
        );
        // é is one UTF-16 unit, 𝄞 two.
        assert_eq!(
            index.position(text, knee, Encoding::Utf16),
            Position::new(0, 10)
        );
        assert_eq!(
            index.offset(text, Position::new(0, 10), Encoding::Utf16),
            knee
        );
        assert_eq!(
            index.offset(text, Position::new(1, 99), Encoding::Utf16),
            text.len()
        );
        assert_eq!(
            index.offset(text, Position::new(9, 0), Encoding::Utf8),
            text.len()
        );
    }

    #[test]
    fn lf_crlf_and_a_lone_cr_each_end_a_line() {
        let text = "a\nbb\r\nccc\rdddd";
        let index = LineIndex::new(text);
        let d = text.find('d').unwrap();
        assert_eq!(
            index.position(text, d, Encoding::Utf16),
            Position::new(3, 0)
        );
        assert_eq!(
            index.offset(text, Position::new(2, 1), Encoding::Utf8),
            text.find("cc").unwrap() + 1
        );
        // Past the end of a CRLF line: before the CR, not between CR and LF.
        let cr = text.find('\r').unwrap();
        for encoding in [Encoding::Utf8, Encoding::Utf16] {
            assert_eq!(index.offset(text, Position::new(1, 99), encoding), cr);
            assert_eq!(
                index.offset(text, Position::new(2, 99), encoding),
                text.rfind('\r').unwrap()
            );
        }
        // An offset between CR and LF is shown at the end of the line's content.
        assert_eq!(
            index.position(text, cr + 1, Encoding::Utf8),
            Position::new(1, 2)
        );
        assert_eq!(index.line_content(text, 1), 2..4);
    }
}
