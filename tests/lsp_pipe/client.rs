//! A small LSP client of its own (not the server's framing or types): it starts the real
//! `skel-lsp` binary, writes bytes to its standard input and reads framed messages from its
//! standard output on a thread, as an editor does.
//!
//! The vocabulary: [`Lsp::start`], [`Lsp::initialize`], [`Lsp::send_raw`], [`Lsp::request`]
//! (and [`Lsp::response`] to wait for its answer), [`Lsp::notify`], [`Lsp::open`],
//! [`Lsp::change`], [`Lsp::diagnostics`] and [`Lsp::exit_status`].

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

/// How long a test waits for a message (generous: debug builds on a busy machine). A wait that
/// runs out is a failure (the server hung or died), never a measurement.
pub const TIMEOUT: Duration = Duration::from_secs(30);

pub struct Lsp {
    child: Child,
    stdin: Option<ChildStdin>,
    messages: Receiver<Value>,
    /// Messages read but not yet asked for.
    seen: Vec<Value>,
    next_id: i64,
    /// The server's standard error, read to the end on a thread.
    stderr: Option<std::thread::JoinHandle<String>>,
}

impl Lsp {
    /// Starts the server: this package's `skel-lsp`, or `$SKEL_LSP` when set (to run these
    /// tests against another build, an older one for instance).
    pub fn start() -> Lsp {
        let server =
            std::env::var_os("SKEL_LSP").unwrap_or_else(|| env!("CARGO_BIN_EXE_skel-lsp").into());
        let mut child = Command::new(server)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("skel-lsp starts");
        let stdout = child.stdout.take().expect("stdout");
        let stderr = child.stderr.take().expect("stderr");
        let (tx, messages) = mpsc::channel();
        std::thread::spawn(move || read_messages(stdout, tx));
        let stderr = std::thread::spawn(move || {
            let mut text = String::new();
            let _ = BufReader::new(stderr).read_to_string(&mut text);
            text
        });
        Lsp {
            stdin: child.stdin.take(),
            child,
            messages,
            seen: Vec::new(),
            next_id: 0,
            stderr: Some(stderr),
        }
    }

    /// Writes bytes as they are, framed or not.
    pub fn send_raw(&mut self, bytes: &[u8]) {
        let stdin = self.stdin.as_mut().expect("stdin is open");
        stdin.write_all(bytes).expect("the server reads its input");
        stdin.flush().unwrap();
    }

    /// Writes one JSON message, framed the standard way.
    pub fn send(&mut self, message: &Value) {
        let body = message.to_string();
        let framed = format!("Content-Length: {}\r\n\r\n{body}", body.len());
        self.send_raw(framed.as_bytes());
    }

    /// Sends a request; returns its id.
    pub fn request(&mut self, method: &str, params: Value) -> i64 {
        self.next_id += 1;
        let id = self.next_id;
        self.send(&json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        id
    }

    pub fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// The first message (already seen or still to come) that satisfies `pred`; it is taken.
    pub fn wait_for(&mut self, what: &str, pred: impl Fn(&Value) -> bool) -> Value {
        if let Some(i) = self.seen.iter().position(&pred) {
            return self.seen.remove(i);
        }
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.messages.recv_timeout(left) {
                Ok(m) if pred(&m) => return m,
                Ok(m) => self.seen.push(m),
                Err(RecvTimeoutError::Timeout) => {
                    panic!(
                        "no {what} from the server in {TIMEOUT:?}; seen: {:#?}",
                        self.seen
                    )
                }
                Err(RecvTimeoutError::Disconnected) => {
                    panic!(
                        "the server closed its output before {what}; seen: {:#?}",
                        self.seen
                    )
                }
            }
        }
    }

    /// The response to request `id` (result or error object).
    pub fn response(&mut self, id: i64) -> Value {
        self.wait_for(&format!("response {id}"), |m| {
            m["id"] == json!(id) && m.get("method").is_none()
        })
    }

    /// A request's result; panics on an error response.
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        let id = self.request(method, params.clone());
        let response = self.response(id);
        assert!(
            response.get("error").is_none(),
            "{method} {params} failed: {response}"
        );
        response["result"].clone()
    }

    /// `initialize` with these client capabilities, then `initialized`.
    pub fn initialize(&mut self, capabilities: Value, root_uri: Value) -> Value {
        let result = self.call(
            "initialize",
            json!({"processId": null, "rootUri": root_uri, "capabilities": capabilities}),
        );
        self.notify("initialized", json!({}));
        result
    }

    /// `initialize` as an ordinary client: UTF-16 positions, no dynamic registration.
    pub fn initialize_plain(&mut self) -> Value {
        self.initialize(
            json!({"textDocument": {"publishDiagnostics": {"versionSupport": true}}}),
            Value::Null,
        )
    }

    pub fn open(&mut self, uri: &str, text: &str, version: i64) {
        let language = if uri.ends_with(".coords") {
            "skel-coords"
        } else if uri.ends_with(".moves") {
            "skel-moves"
        } else {
            "skel"
        };
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": language, "version": version, "text": text}}),
        );
    }

    /// One content change replacing `range` (`None`: the whole text).
    pub fn change(&mut self, uri: &str, version: i64, range: Option<Value>, text: &str) {
        let mut change = json!({"text": text});
        if let Some(r) = range {
            change["range"] = r;
        }
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [change]}),
        );
    }

    /// The first diagnostics published for `uri` with this version (earlier ones dropped).
    pub fn diagnostics(&mut self, uri: &str, version: Option<i64>) -> Value {
        let uri = uri.to_string();
        self.wait_for(&format!("diagnostics for {uri} at {version:?}"), move |m| {
            m["method"] == "textDocument/publishDiagnostics"
                && m["params"]["uri"] == json!(uri)
                && m["params"]["version"] == json!(version)
        })["params"]
            .clone()
    }

    /// The next message not yet taken, waiting until the server's output ends; `None` then.
    pub fn try_next(&mut self) -> Option<Value> {
        if !self.seen.is_empty() {
            return Some(self.seen.remove(0));
        }
        self.messages.recv_timeout(TIMEOUT).ok()
    }

    /// Closes the server's input.
    pub fn close_input(&mut self) {
        self.stdin = None;
    }

    /// Waits for the process to end; `None` if it is still running after [`TIMEOUT`].
    pub fn exit_status(&mut self) -> Option<ExitStatus> {
        let deadline = Instant::now() + TIMEOUT;
        while Instant::now() < deadline {
            if let Some(status) = self.child.try_wait().expect("try_wait") {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    }

    /// Everything the server wrote on standard error, once it has ended.
    pub fn stderr(&mut self) -> String {
        self.stderr
            .take()
            .map(|t| t.join().unwrap())
            .unwrap_or_default()
    }

    /// `shutdown` then `exit`; the process must end with status 0. Returns what the server
    /// wrote on standard error.
    pub fn shut_down(mut self) -> String {
        self.call("shutdown", Value::Null);
        self.notify("exit", Value::Null);
        let status = self.exit_status().expect("the server exits after `exit`");
        assert_eq!(status.code(), Some(0));
        self.stderr()
    }
}

impl Drop for Lsp {
    fn drop(&mut self) {
        // A failed test must not leave a server behind.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Reads framed messages until the output ends (a reader written for these tests: headers
/// in any case, CRLF).
fn read_messages(stdout: impl Read, tx: mpsc::Sender<Value>) {
    let mut reader = BufReader::new(stdout);
    loop {
        let mut length = None;
        loop {
            let mut line = String::new();
            if reader.read_line(&mut line).unwrap_or(0) == 0 {
                return;
            }
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some((name, value)) = line.split_once(':') {
                if name.eq_ignore_ascii_case("content-length") {
                    length = value.trim().parse::<usize>().ok();
                }
            }
        }
        let Some(n) = length else { return };
        let mut body = vec![0; n];
        if reader.read_exact(&mut body).is_err() {
            return;
        }
        let Ok(message) = serde_json::from_slice(&body) else {
            return;
        };
        if tx.send(message).is_err() {
            return;
        }
    }
}

/// A framed message with the standard header.
pub fn framed(body: &str) -> Vec<u8> {
    format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
}

/// A file URI for a path (percent-encoding what a URI may not hold), written here rather than
/// taken from the server's crates.
pub fn file_uri(path: &std::path::Path) -> String {
    let mut out = String::from("file://");
    for b in path.to_str().expect("a UTF-8 path").bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// The LSP position (UTF-16) of a byte offset, where `\n`, `\r\n` and a lone `\r` end lines.
pub fn position(text: &str, offset: usize) -> Value {
    let before = &text[..offset];
    let mut line = 0;
    let mut line_start = 0;
    let bytes = before.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'\n' || (bytes[i] == b'\r' && bytes.get(i + 1) != Some(&b'\n')) {
            line += 1;
            line_start = i + 1;
        }
        i += 1;
    }
    let character = text[line_start..offset].encode_utf16().count();
    json!({"line": line, "character": character})
}

/// The position of the `nth` occurrence of `needle`.
pub fn pos(text: &str, needle: &str, nth: usize) -> Value {
    let at = text
        .match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("`{needle}` #{nth} is in the text"))
        .0;
    position(text, at)
}

/// Applies LSP text edits (UTF-16 positions, any line ending) to a text, as an editor does.
pub fn apply_edits(text: &str, edits: &Value) -> String {
    let offset = |p: &Value| -> usize {
        let (line, character) = (
            p["line"].as_u64().unwrap(),
            p["character"].as_u64().unwrap(),
        );
        let mut starts = vec![0usize];
        let b = text.as_bytes();
        for i in 0..b.len() {
            if b[i] == b'\n' || (b[i] == b'\r' && b.get(i + 1) != Some(&b'\n')) {
                starts.push(i + 1);
            }
        }
        let Some(&start) = starts.get(line as usize) else {
            return text.len();
        };
        let end = starts.get(line as usize + 1).copied().unwrap_or(text.len());
        let content = text[start..end].trim_end_matches(['\r', '\n']);
        let mut units = 0;
        for (i, c) in content.char_indices() {
            if units >= character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        start + content.len()
    };
    let mut edits: Vec<(usize, usize, String)> = edits
        .as_array()
        .map(|a| a.as_slice())
        .unwrap_or_default()
        .iter()
        .map(|e| {
            (
                offset(&e["range"]["start"]),
                offset(&e["range"]["end"]),
                e["newText"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut out = text.to_string();
    for (s, e, t) in edits {
        out.replace_range(s..e, &t);
    }
    out
}

/// What the server should publish for the skeleton side of a figure, through `skel_model`
/// directly: `(code, range)` with ranges from [`position`].
pub fn expected_skeleton_diagnostics(skel: &str, coords: Option<&str>) -> Vec<(String, Value)> {
    use skel_diagnostics::FileId;
    let mut checked = skel_model::check_skeleton(skel, FileId(0));
    if let Some(c) = coords {
        skel_model::apply_coords_text(&mut checked, c, FileId(1));
    }
    let mut out: Vec<(String, Value)> = checked
        .diagnostics
        .iter()
        .filter(|d| d.primary.span.file == FileId(0))
        .map(|d| {
            let span = d.primary.span;
            (
                d.code.as_str().to_string(),
                json!({"start": position(skel, span.start as usize), "end": position(skel, span.end as usize)}),
            )
        })
        .collect();
    out.sort_by_key(|(c, r)| format!("{c}{r}"));
    out
}

/// Published diagnostics as `(code, range)`, in the order of [`expected_skeleton_diagnostics`].
pub fn published(params: &Value) -> Vec<(String, Value)> {
    let mut out: Vec<(String, Value)> = params["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| (d["code"].as_str().unwrap().to_string(), d["range"].clone()))
        .collect();
    out.sort_by_key(|(c, r)| format!("{c}{r}"));
    out
}
