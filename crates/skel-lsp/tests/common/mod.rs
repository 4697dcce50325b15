//! Drives the language server in-process over its JSON-RPC interface (as ast-grep's
//! `crates/lsp/tests/basic.rs` does): requests go in through `tower::Service::call` on the
//! `LspService`, and what the server sends the client (published diagnostics, capability
//! registrations) comes out of the `ClientSocket`, read by a background task that answers the
//! server's requests the way a client would.
//!
//! The vocabulary: [`Server::initialize`], [`Server::open`], [`Server::change`],
//! [`Server::request`], [`Server::notify`], [`Server::wait_for_diagnostics`] and
//! [`Server::wait_for_version`]; plus fixtures on disk ([`Figure`]), positions of needles in
//! a text ([`pos`]) and the redaction of temporary paths for snapshots ([`Figure::redact`]).

#![allow(dead_code)] // Each test binary uses its own part of the vocabulary.

use futures::{SinkExt, StreamExt};
use serde_json::{json, Value};
use skel_lsp::Backend;
use std::collections::{HashMap, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;
use tower::{Service, ServiceExt};
use tower_lsp_server::jsonrpc::{self, Request, Response};
use tower_lsp_server::ls_types::{PublishDiagnosticsParams, Uri};
use tower_lsp_server::LspService;

/// How long a test waits for a message before it fails (generous: debug builds, busy CI).
pub const TIMEOUT: Duration = Duration::from_secs(20);

/// A message the server sent the client.
#[derive(Clone, Debug)]
pub struct FromServer {
    pub method: String,
    pub params: Value,
}

/// One in-process server and the client end of its socket.
pub struct Server {
    service: LspService<Backend>,
    next_id: i64,
    diagnostics: mpsc::UnboundedReceiver<PublishDiagnosticsParams>,
    /// Diagnostics received but not yet consumed, per document.
    queued: HashMap<String, VecDeque<PublishDiagnosticsParams>>,
    /// Every request the server sent the client (each answered with `null`).
    pub client_requests: Arc<Mutex<Vec<FromServer>>>,
    /// Every notification other than diagnostics.
    pub notifications: Arc<Mutex<Vec<FromServer>>>,
}

impl Server {
    /// A fresh server. Must be called inside a tokio runtime.
    pub fn new() -> Server {
        let (service, socket) = skel_lsp::server::service();
        let (mut stream, mut sink) = socket.split();
        let (tx, rx) = mpsc::unbounded_channel();
        let client_requests = Arc::new(Mutex::new(Vec::new()));
        let notifications = Arc::new(Mutex::new(Vec::new()));
        let (requests, others) = (client_requests.clone(), notifications.clone());
        tokio::spawn(async move {
            while let Some(message) = stream.next().await {
                let (method, id, params) = message.into_parts();
                let params = params.unwrap_or(Value::Null);
                match id {
                    // A request (client/registerCapability, ...): answer it as a client would.
                    Some(id) => {
                        requests.lock().unwrap().push(FromServer {
                            method: method.to_string(),
                            params,
                        });
                        if sink.send(Response::from_ok(id, Value::Null)).await.is_err() {
                            break;
                        }
                    }
                    None if method == "textDocument/publishDiagnostics" => {
                        let p: PublishDiagnosticsParams =
                            serde_json::from_value(params).expect("publishDiagnostics params");
                        if tx.send(p).is_err() {
                            break;
                        }
                    }
                    None => others.lock().unwrap().push(FromServer {
                        method: method.to_string(),
                        params,
                    }),
                }
            }
        });
        Server {
            service,
            next_id: 0,
            diagnostics: rx,
            queued: HashMap::new(),
            client_requests,
            notifications,
        }
    }

    /// Sends one message and waits for the service to handle it.
    pub async fn call(&mut self, request: Request) -> Option<Response> {
        let fut = self
            .service
            .ready()
            .await
            .expect("the server has not exited")
            .call(request);
        tokio::time::timeout(TIMEOUT, fut)
            .await
            .expect("the server answers in time")
            .expect("the server has not exited")
    }

    /// Starts handling a message without waiting for it: several of these run concurrently, as
    /// the stdio transport runs them.
    pub async fn start(
        &mut self,
        request: Request,
    ) -> impl std::future::Future<Output = Option<Response>> {
        let fut = self
            .service
            .ready()
            .await
            .expect("the server has not exited")
            .call(request);
        async move { fut.await.expect("the server has not exited") }
    }

    fn build(&mut self, method: &str, params: Value, with_id: bool) -> Request {
        let mut b = Request::build(method.to_string()).params(params);
        if with_id {
            self.next_id += 1;
            b = b.id(self.next_id);
        }
        b.finish()
    }

    /// A request, answered with its result or its error.
    pub async fn request(&mut self, method: &str, params: Value) -> Result<Value, jsonrpc::Error> {
        let request = self.build(method, params, true);
        let response = self.call(request).await.expect("a request gets a response");
        let (_, body) = response.into_parts();
        body
    }

    /// A request whose answer must be a result.
    pub async fn ok(&mut self, method: &str, params: Value) -> Value {
        match self.request(method, params.clone()).await {
            Ok(v) => v,
            Err(e) => panic!("{method} {params} failed: {e:?}"),
        }
    }

    /// A notification (no response).
    pub async fn notify(&mut self, method: &str, params: Value) {
        let request = self.build(method, params, false);
        let response = self.call(request).await;
        assert!(response.is_none(), "a notification got {response:?}");
    }

    /// A notification built now, started later (see [`Server::start`]).
    pub fn notification(&mut self, method: &str, params: Value) -> Request {
        self.build(method, params, false)
    }

    /// `initialize` offering the given position encodings (none: the field is left out),
    /// with a workspace folder if given, then `initialized`. Returns the initialize result.
    pub async fn initialize(&mut self, encodings: &[&str], root: Option<&Path>) -> Value {
        let mut general = json!({});
        if !encodings.is_empty() {
            general = json!({ "positionEncodings": encodings });
        }
        let folders = root
            .map(|r| json!([{ "uri": Uri::from_file_path(r).unwrap().as_str(), "name": "root" }]));
        let result = self
            .ok(
                "initialize",
                json!({
                    "processId": null,
                    "rootUri": null,
                    "capabilities": {
                        "general": general,
                        "workspace": {
                            "didChangeWatchedFiles": { "dynamicRegistration": true }
                        },
                        "textDocument": {
                            "publishDiagnostics": { "relatedInformation": true, "versionSupport": true }
                        }
                    },
                    "workspaceFolders": folders,
                }),
            )
            .await;
        self.notify("initialized", json!({})).await;
        result
    }

    pub async fn open(&mut self, uri: &Uri, text: &str) {
        self.open_version(uri, text, 1).await;
    }

    pub async fn open_version(&mut self, uri: &Uri, text: &str, version: i32) {
        let language = if uri.as_str().ends_with(".coords") {
            "skel-coords"
        } else if uri.as_str().ends_with(".moves") {
            "skel-moves"
        } else {
            "skel"
        };
        self.notify(
            "textDocument/didOpen",
            json!({ "textDocument": {
                "uri": uri.as_str(), "languageId": language, "version": version, "text": text
            }}),
        )
        .await;
    }

    pub async fn close(&mut self, uri: &Uri) {
        self.notify(
            "textDocument/didClose",
            json!({ "textDocument": { "uri": uri.as_str() } }),
        )
        .await;
    }

    /// The parameters of a `didChange` replacing `range` (`None`: the whole text) by `text`.
    pub fn change_params(uri: &Uri, version: i32, range: Option<Value>, text: &str) -> Value {
        let mut change = json!({ "text": text });
        if let Some(r) = range {
            change["range"] = r;
        }
        json!({
            "textDocument": { "uri": uri.as_str(), "version": version },
            "contentChanges": [change],
        })
    }

    pub async fn change(&mut self, uri: &Uri, version: i32, range: Option<Value>, text: &str) {
        self.notify(
            "textDocument/didChange",
            Self::change_params(uri, version, range, text),
        )
        .await;
    }

    fn receive_into_queue(&mut self, p: PublishDiagnosticsParams) {
        self.queued
            .entry(p.uri.as_str().to_string())
            .or_default()
            .push_back(p);
    }

    /// The next diagnostics published for a document (queued ones first).
    pub async fn wait_for_diagnostics(
        &mut self,
        uri: &Uri,
        timeout: Duration,
    ) -> PublishDiagnosticsParams {
        self.wait_until(uri, timeout, |_| true).await
    }

    /// The first diagnostics published for a document at this version (earlier ones skipped).
    pub async fn wait_for_version(
        &mut self,
        uri: &Uri,
        version: Option<i32>,
        timeout: Duration,
    ) -> PublishDiagnosticsParams {
        self.wait_until(uri, timeout, |p| p.version == version)
            .await
    }

    /// The first diagnostics published for a document that satisfy `pred`; those before it
    /// are consumed.
    pub async fn wait_until(
        &mut self,
        uri: &Uri,
        timeout: Duration,
        pred: impl Fn(&PublishDiagnosticsParams) -> bool,
    ) -> PublishDiagnosticsParams {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(q) = self.queued.get_mut(uri.as_str()) {
                while let Some(p) = q.pop_front() {
                    if pred(&p) {
                        return p;
                    }
                }
            }
            let left = deadline.saturating_duration_since(Instant::now());
            match tokio::time::timeout(left, self.diagnostics.recv()).await {
                Ok(Some(p)) => self.receive_into_queue(p),
                Ok(None) => panic!("the server's socket closed"),
                Err(_) => panic!(
                    "no matching diagnostics for {} in {timeout:?}",
                    uri.as_str()
                ),
            }
        }
    }

    /// The next diagnostics published for the document within `wait`, if any.
    pub async fn try_wait(
        &mut self,
        uri: &Uri,
        wait: Duration,
    ) -> Option<PublishDiagnosticsParams> {
        let deadline = Instant::now() + wait;
        loop {
            if let Some(p) = self
                .queued
                .get_mut(uri.as_str())
                .and_then(VecDeque::pop_front)
            {
                return Some(p);
            }
            let left = deadline.saturating_duration_since(Instant::now());
            match tokio::time::timeout(left, self.diagnostics.recv()).await {
                Ok(Some(p)) => self.receive_into_queue(p),
                _ => return None,
            }
        }
    }

    /// The last diagnostics published for the document once the server has been quiet about
    /// it for `quiet` (waiting up to [`TIMEOUT`] for the first).
    pub async fn settled(&mut self, uri: &Uri, quiet: Duration) -> PublishDiagnosticsParams {
        let mut last = self.wait_for_diagnostics(uri, TIMEOUT).await;
        while let Some(p) = self.try_wait(uri, quiet).await {
            last = p;
        }
        last
    }

    /// Forgets every diagnostic received so far.
    pub fn drain_diagnostics(&mut self) {
        while let Ok(p) = self.diagnostics.try_recv() {
            self.receive_into_queue(p);
        }
        self.queued.clear();
    }
}

impl Default for Server {
    fn default() -> Self {
        Server::new()
    }
}

/// A figure on disk: `NAME.skel` and (optionally) `NAME.coords` in a temporary folder.
pub struct Figure {
    pub dir: tempfile::TempDir,
    pub skel_path: PathBuf,
    pub coords_path: PathBuf,
    pub skel: Uri,
    pub coords: Uri,
}

impl Figure {
    pub fn new(name: &str, skel: &str, coords: Option<&str>) -> Figure {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let skel_path = dir.path().join(format!("{name}.skel"));
        let coords_path = dir.path().join(format!("{name}.coords"));
        std::fs::write(&skel_path, skel).unwrap();
        if let Some(c) = coords {
            std::fs::write(&coords_path, c).unwrap();
        }
        let skel = Uri::from_file_path(&skel_path).expect("a file URI");
        let coords = Uri::from_file_path(&coords_path).expect("a file URI");
        Figure {
            dir,
            skel_path,
            coords_path,
            skel,
            coords,
        }
    }

    /// Another file in the same folder.
    pub fn add(&self, file: &str, text: &str) -> Uri {
        let path = self.dir.path().join(file);
        std::fs::write(&path, text).unwrap();
        Uri::from_file_path(&path).unwrap()
    }

    /// Pretty JSON with the temporary folder's URI and path replaced by `file:///TMP` and
    /// `/TMP`, for snapshots.
    pub fn redact(&self, value: &Value) -> String {
        let uri = Uri::from_file_path(self.dir.path()).unwrap();
        let text = serde_json::to_string_pretty(value).unwrap();
        text.replace(uri.as_str().trim_end_matches('/'), "file:///TMP")
            .replace(&self.dir.path().display().to_string(), "/TMP")
    }
}

/// The LSP position of the start of the `nth` (0-based) occurrence of `needle`, in UTF-16
/// code units (`utf8 == false`) or bytes.
pub fn pos_in(text: &str, needle: &str, nth: usize, utf8: bool) -> Value {
    let at = text
        .match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("`{needle}` #{nth} is in the text"))
        .0;
    position(text, at, utf8)
}

/// [`pos_in`] in UTF-16, the default encoding.
pub fn pos(text: &str, needle: &str, nth: usize) -> Value {
    pos_in(text, needle, nth, false)
}

/// The LSP position of a byte offset, computed independently of the server.
pub fn position(text: &str, offset: usize, utf8: bool) -> Value {
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = if utf8 {
        offset - line_start
    } else {
        text[line_start..offset].encode_utf16().count()
    };
    json!({ "line": line, "character": column })
}

/// A range from two byte offsets.
pub fn range(text: &str, start: usize, end: usize, utf8: bool) -> Value {
    json!({ "start": position(text, start, utf8), "end": position(text, end, utf8) })
}

/// `{textDocument, position}` parameters.
pub fn at(uri: &Uri, position: Value) -> Value {
    json!({ "textDocument": { "uri": uri.as_str() }, "position": position })
}

/// Applies LSP content changes to a text locally (UTF-16 positions), as the server should.
pub fn apply_locally(text: &mut String, range: Option<(usize, usize)>, new_text: &str) {
    match range {
        Some((s, e)) => text.replace_range(s..e, new_text),
        None => *text = new_text.to_string(),
    }
}

/// What `skelsim check` reports for a figure, through `skel_model` directly, as the server
/// should publish it for one side: `(code, message with help and notes, range)`.
pub fn expected_diagnostics(
    skel: Option<&str>,
    coords: Option<&str>,
    coords_side: bool,
) -> Vec<(String, String, Value)> {
    expected_diagnostics_in(skel, coords, coords_side, false)
}

/// [`expected_diagnostics`] with positions in UTF-8 (`utf8`) or UTF-16.
pub fn expected_diagnostics_in(
    skel: Option<&str>,
    coords: Option<&str>,
    coords_side: bool,
    utf8: bool,
) -> Vec<(String, String, Value)> {
    use skel_diagnostics::FileId;
    let Some(skel_text) = skel else {
        return Vec::new();
    };
    let mut checked = skel_model::check_skeleton(skel_text, FileId(0));
    if let Some(c) = coords {
        skel_model::apply_coords_text(&mut checked, c, FileId(1));
    }
    let want = if coords_side { FileId(1) } else { FileId(0) };
    checked
        .diagnostics
        .iter()
        .filter(|d| d.primary.span.file == want)
        .map(|d| {
            let text = if coords_side {
                coords.unwrap()
            } else {
                skel_text
            };
            let mut message = d.message.clone();
            if let Some(h) = &d.help {
                message.push_str("\nhelp: ");
                message.push_str(h);
            }
            for n in &d.notes {
                message.push_str("\nnote: ");
                message.push_str(n);
            }
            (
                d.code.as_str().to_string(),
                message,
                range(
                    text,
                    d.primary.span.start as usize,
                    d.primary.span.end as usize,
                    utf8,
                ),
            )
        })
        .collect()
}

/// The published diagnostics in the same shape as [`expected_diagnostics`].
pub fn published(p: &PublishDiagnosticsParams) -> Vec<(String, String, Value)> {
    p.diagnostics
        .iter()
        .map(|d| {
            let code = match &d.code {
                Some(tower_lsp_server::ls_types::NumberOrString::String(s)) => s.clone(),
                other => format!("{other:?}"),
            };
            (
                code,
                d.message.clone(),
                serde_json::to_value(d.range).unwrap(),
            )
        })
        .collect()
}

/// A small deterministic generator (xorshift64*), for bounded random edit sequences.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

/// Coordinates for the tests' leg figures (both the plain and the non-ASCII one).
pub const LEG_COORDS: &str = "body:    0.000 1.000 0.000;
pelvis:  0.000 0.970 0.000;
l_hip:   0.090 0.920 0.000;
l_knee:  0.090 0.500 0.010;
l_ankle: 0.090 0.080 0.000;
l_toe:   0.105 0.000 0.200;
r_hip:  -0.090 0.920 0.000;
r_knee: -0.090 0.500 0.010;
";
