//! The base protocol's framing, read tolerantly: `Content-Length: N` headers, a blank line, N
//! bytes of body.
//!
//! Why our own and not tower-lsp-server's codec: its read loop ends at the codec's first decode
//! error, so one bad message (a lowercase `content-length`, LF-only headers, a `Content-Type`
//! with `charset=UTF-8`, a line of garbage) ended the server. Here:
//! - header names are case-insensitive, lines may end in CRLF or LF alone, any `Content-Type`
//!   (and any other header) is accepted and ignored;
//! - anything that is not a header block is skipped up to the next `Content-Length`
//!   (case-insensitive), wherever it starts, so a body longer than its header said, or a line
//!   of noise, costs only that message;
//! - a body over [`MAX_MESSAGE`] is never buffered: the header is reported and skipped, and
//!   reading resumes at the next `Content-Length`;
//! - memory is bounded by the largest message allowed, whatever the input.

use tokio::io::{AsyncRead, AsyncReadExt};

/// The largest message body accepted: 64 MiB, room for a document of tens of megabytes
/// (JSON-escaped) in one `didOpen`. Larger bodies are skipped with a log message.
pub const MAX_MESSAGE: usize = 64 << 20;

/// The longest header line looked at; a longer "line" is noise, skipped.
const MAX_HEADER_LINE: usize = 8 << 10;

/// How much is read from the input at a time.
const CHUNK: usize = 64 << 10;

/// What one read of the input gives.
#[derive(Debug, PartialEq, Eq)]
pub enum Frame {
    /// A well-framed body (not yet checked to be JSON).
    Body(Vec<u8>),
    /// Bytes that were skipped, and why (for the log). Reading goes on after them.
    Skipped(String),
}

/// Reads frames from a byte stream.
pub struct FrameReader<R> {
    input: R,
    buf: Vec<u8>,
    /// Where the unread part of `buf` starts.
    start: usize,
    eof: bool,
}

/// What the header block of one message said.
#[derive(Default)]
struct Headers {
    length: Option<Result<usize, String>>,
    any: bool,
}

impl<R: AsyncRead + Unpin> FrameReader<R> {
    pub fn new(input: R) -> FrameReader<R> {
        FrameReader {
            input,
            buf: Vec::new(),
            start: 0,
            eof: false,
        }
    }

    /// The next frame, or `None` at the end of the input (or when it cannot be read).
    pub async fn next(&mut self) -> Option<Frame> {
        let headers = match self.headers().await? {
            Ok(h) => h,
            Err(why) => {
                self.resync(true).await;
                return Some(Frame::Skipped(why));
            }
        };
        let length = match headers.length {
            Some(Ok(n)) if n <= MAX_MESSAGE => n,
            Some(Ok(n)) => {
                self.resync(false).await;
                return Some(Frame::Skipped(format!(
                    "a message of {n} bytes is over the limit of {MAX_MESSAGE} bytes: skipped to the next `Content-Length` header"
                )));
            }
            Some(Err(why)) => {
                self.resync(false).await;
                return Some(Frame::Skipped(why));
            }
            None => {
                self.resync(false).await;
                return Some(Frame::Skipped(
                    "a header block without `Content-Length`: skipped to the next `Content-Length` header"
                        .to_string(),
                ));
            }
        };
        if !self.fill_to(length).await {
            return None; // the input ended inside the body
        }
        let body = self.buf[self.start..self.start + length].to_vec();
        self.start += length;
        Some(Frame::Body(body))
    }

    /// Reads one header block up to its blank line. Blank lines before it are skipped. `Err`
    /// when a line is not a header (it is left unread, for [`FrameReader::resync`]).
    async fn headers(&mut self) -> Option<Result<Headers, String>> {
        let mut headers = Headers::default();
        loop {
            let line = match self.line().await? {
                Ok(line) => line,
                Err(why) => return Some(Err(why)),
            };
            if line.is_empty() {
                self.consume_line();
                if headers.any {
                    return Some(Ok(headers));
                }
                continue;
            }
            let Some((name, value)) = header(&line) else {
                return Some(Err(format!(
                    "not a header line: {:?}: skipped to the next `Content-Length` header",
                    preview(&line)
                )));
            };
            self.consume_line();
            headers.any = true;
            if name.eq_ignore_ascii_case("content-length") {
                headers.length = Some(
                    value
                        .parse::<u64>()
                        .map(|n| usize::try_from(n).unwrap_or(usize::MAX))
                        .map_err(|_| {
                            format!(
                                "`Content-Length: {}` is not a length: skipped to the next `Content-Length` header",
                                preview(value.as_bytes())
                            )
                        }),
                );
            }
        }
    }

    /// The next line without its line ending (left unread until [`Self::consume_line`]): `Err`
    /// for a line longer than [`MAX_HEADER_LINE`], `None` at the end of the input.
    async fn line(&mut self) -> Option<Result<Vec<u8>, String>> {
        loop {
            let unread = &self.buf[self.start..];
            let window = &unread[..unread.len().min(MAX_HEADER_LINE)];
            if let Some(i) = window.iter().position(|&b| b == b'\n') {
                let line = &window[..i];
                let line = line.strip_suffix(b"\r").unwrap_or(line);
                return Some(Ok(line.to_vec()));
            }
            if unread.len() >= MAX_HEADER_LINE {
                return Some(Err(format!(
                    "a line of more than {MAX_HEADER_LINE} bytes where a header was expected: skipped to the next `Content-Length` header"
                )));
            }
            if !self.fill().await {
                return None;
            }
        }
    }

    fn consume_line(&mut self) {
        let unread = &self.buf[self.start..];
        let n = unread.iter().position(|&b| b == b'\n').map_or(0, |i| i + 1);
        self.start += n;
    }

    /// Skips up to the next `content-length` (any case), wherever it starts, or to the end of
    /// the input; after one byte when `skip_first` (the unread text starts with a line that
    /// could not be read as a header), so that reading always moves on.
    async fn resync(&mut self, skip_first: bool) {
        const NEEDLE: &[u8] = b"content-length";
        if skip_first {
            self.start = (self.start + 1).min(self.buf.len());
        }
        loop {
            let unread = &self.buf[self.start..];
            if let Some(i) = unread
                .windows(NEEDLE.len())
                .position(|w| w.eq_ignore_ascii_case(NEEDLE))
            {
                self.start += i;
                return;
            }
            // Keep a tail that could be the start of the needle.
            self.start += unread.len().saturating_sub(NEEDLE.len() - 1);
            if !self.fill().await {
                return;
            }
        }
    }

    /// Makes `n` unread bytes available; false if the input ends first.
    async fn fill_to(&mut self, n: usize) -> bool {
        while self.buf.len() - self.start < n {
            if !self.fill().await {
                return false;
            }
        }
        true
    }

    /// Reads more of the input, dropping what was consumed; false at the end of the input.
    async fn fill(&mut self) -> bool {
        if self.eof {
            return false;
        }
        if self.start > 0 {
            self.buf.drain(..self.start);
            self.start = 0;
        }
        let old = self.buf.len();
        self.buf.resize(old + CHUNK, 0);
        let read = self.input.read(&mut self.buf[old..]).await;
        let n = read.unwrap_or(0);
        self.buf.truncate(old + n);
        if n == 0 {
            self.eof = true;
        }
        n > 0
    }
}

/// A `Name: value` header line (the name an RFC 9110 token), or `None`.
fn header(line: &[u8]) -> Option<(&str, &str)> {
    let line = std::str::from_utf8(line).ok()?;
    let (name, value) = line.split_once(':')?;
    let token = |c: char| c.is_ascii_alphanumeric() || "!#$%&'*+-.^_`|~".contains(c);
    (!name.is_empty() && name.chars().all(token)).then(|| (name, value.trim()))
}

/// The start of some bytes, for a log message.
fn preview(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(60)]);
    if bytes.len() > 60 {
        format!("{text}…")
    } else {
        text.into_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    async fn frames(input: &[u8]) -> Vec<Frame> {
        let mut reader = FrameReader::new(input);
        let mut out = Vec::new();
        while let Some(f) = reader.next().await {
            out.push(f);
        }
        out
    }

    fn body(s: &str) -> Frame {
        Frame::Body(s.as_bytes().to_vec())
    }

    #[tokio::test]
    async fn headers_in_any_case_with_lf_and_any_content_type() {
        let input = b"content-length: 2\n\n{}CONTENT-LENGTH:3\r\nContent-Type: application/vscode-jsonrpc; charset=UTF-8\r\n\r\n[1]";
        assert_eq!(frames(input).await, vec![body("{}"), body("[1]")]);
    }

    #[tokio::test]
    async fn noise_costs_only_itself() {
        let input =
            b"hello world\r\nContent-Length: 2\r\n\r\n{}garbage{}Content-Length: 2\r\n\r\n[]";
        let got = frames(input).await;
        assert!(matches!(got[0], Frame::Skipped(_)), "{got:?}");
        assert_eq!(got[1], body("{}"));
        assert!(matches!(got[2], Frame::Skipped(_)), "{got:?}");
        assert_eq!(got[3], body("[]"));
        assert_eq!(got.len(), 4);
    }

    #[tokio::test]
    async fn an_oversized_length_is_skipped_not_read() {
        let input = b"Content-Length: 99999999999\r\n\r\n{\"x\":1}\r\nContent-Length: 2\r\n\r\n{}";
        let got = frames(input).await;
        assert!(
            matches!(&got[0], Frame::Skipped(why) if why.contains("99999999999")),
            "{got:?}"
        );
        assert_eq!(got[1..], [body("{}")]);
    }

    #[tokio::test]
    async fn a_missing_or_bad_length_is_skipped() {
        let input =
            b"Content-Type: x\r\n\r\n{}Content-Length: -4\r\n\r\nContent-Length: 1\r\n\r\n7";
        let got = frames(input).await;
        assert_eq!(got.len(), 3, "{got:?}");
        assert_eq!(got[2], body("7"));
    }

    #[tokio::test]
    async fn a_long_line_without_end_is_skipped_in_bounded_memory() {
        let mut input = vec![b'x'; 3 * MAX_HEADER_LINE];
        input.extend_from_slice(b"Content-Length: 1\r\n\r\n7");
        let got = frames(&input).await;
        assert_eq!(got.last(), Some(&body("7")), "{got:?}");
    }

    #[tokio::test]
    async fn input_that_ends_inside_a_body_ends_the_stream() {
        assert_eq!(frames(b"Content-Length: 10\r\n\r\n{}").await, vec![]);
    }
}
