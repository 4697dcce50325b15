//! The server's own read/write loop around tower-lsp-server's `LspService`: framing
//! ([`crate::framing`]), decoding, dispatch in arrival order, and exit.
//!
//! tower-lsp-server's `Server` ends at the first undecodable message and never ends while a
//! request it sent the client is unanswered; it also runs notifications concurrently, so a
//! document change could be applied after a request that came behind it. This loop instead:
//! - answers what deserves an answer (a body that is not JSON: Parse error; JSON that is not
//!   JSON-RPC: Invalid request, with the message's `id` when it has one) and goes on;
//! - handles every notification (document changes included), and `initialize` and
//!   `shutdown`, to the end before it reads the next message, so a request always sees every
//!   change sent before it; other requests run concurrently;
//! - tolerates a URI with raw non-ASCII characters or spaces (percent-encodes them), which
//!   the protocol types would refuse;
//! - ends at the end of its input whatever is pending, and reports how the session ended:
//!   [`Ended::code`] is 0 after `shutdown` then `exit` (or end of input after `shutdown`), 1
//!   otherwise, as the specification asks.

use crate::framing::{Frame, FrameReader};
use crate::server::Backend;
use futures::{Sink, SinkExt, StreamExt};
use serde_json::{json, Value};
use std::sync::Arc;
use std::time::Duration;
use tokio::io::{AsyncRead, AsyncWrite, AsyncWriteExt};
use tokio::sync::{mpsc, Semaphore};
use tower::Service;
use tower_lsp_server::jsonrpc::{Error, ErrorCode, Id, Request, Response};
use tower_lsp_server::ls_types::Uri;
use tower_lsp_server::{ClientSocket, LspService};

/// How many requests run at once; the next waits for one to finish (back-pressure on a
/// client that floods the server).
const MAX_IN_FLIGHT: usize = 64;

/// How long what is already written for the client may take to leave at the end.
const FLUSH_AT_END: Duration = Duration::from_secs(1);

/// How a session ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// `exit` (after `shutdown` or not).
    Exit { shut_down: bool },
    /// The input ended (or the output closed) without `exit`.
    EndOfInput { shut_down: bool },
}

impl Ended {
    /// The process's exit status: 0 when the client asked for `shutdown` first, else 1.
    pub fn code(self) -> i32 {
        match self {
            Ended::Exit { shut_down } | Ended::EndOfInput { shut_down } => i32::from(!shut_down),
        }
    }
}

/// What goes out to the client, in order.
enum Out {
    Message(Vec<u8>),
    /// Write what came before, then stop.
    Stop,
}

/// Serves the protocol on any byte streams (the server's stdin and stdout, a socket, a test's
/// or a fuzzer's bytes) until `exit` or the end of `input`.
pub async fn serve<I, O>(input: I, output: O) -> Ended
where
    I: AsyncRead + Unpin,
    O: AsyncWrite + Unpin + Send + 'static,
{
    let (service, socket) = crate::server::service();
    serve_service(input, output, service, socket).await
}

/// [`serve`] with a service already built.
pub async fn serve_service<I, O>(
    input: I,
    output: O,
    service: LspService<Backend>,
    socket: ClientSocket,
) -> Ended
where
    I: AsyncRead + Unpin,
    O: AsyncWrite + Unpin + Send + 'static,
{
    let (out, out_rx) = mpsc::channel::<Out>(64);
    let (closed_tx, closed) = tokio::sync::oneshot::channel::<()>();
    let writer = tokio::spawn(write_all(output, out_rx, closed_tx));
    let (mut to_client, client_responses) = socket.split();
    let forward = {
        let out = out.clone();
        tokio::spawn(async move {
            while let Some(request) = to_client.next().await {
                if out.send(Out::Message(encode(&request))).await.is_err() {
                    break;
                }
            }
        })
    };
    let mut session = Session {
        service,
        client_responses,
        out: out.clone(),
        in_flight: Arc::new(Semaphore::new(MAX_IN_FLIGHT)),
        requests: tokio::task::JoinSet::new(),
        shut_down: false,
    };
    let ended = tokio::select! {
        ended = session.read(FrameReader::new(input)) => ended,
        _ = closed => Ended::EndOfInput { shut_down: session.shut_down },
    };
    forward.abort();
    session.requests.abort_all();
    // What is already queued leaves (an answer to `shutdown`, diagnostics), then the writer
    // stops; a client that does not read cannot hold the server.
    let _ = out.try_send(Out::Stop);
    let _ = tokio::time::timeout(FLUSH_AT_END, writer).await;
    ended
}

/// One session's dispatch state (`R`: where the client's responses to the server's requests
/// go, tower-lsp-server's response sink).
struct Session<R> {
    service: LspService<Backend>,
    client_responses: R,
    out: mpsc::Sender<Out>,
    in_flight: Arc<Semaphore>,
    requests: tokio::task::JoinSet<()>,
    shut_down: bool,
}

impl<R: Sink<Response> + Unpin> Session<R> {
    /// Reads and dispatches messages until `exit` or the end of the input.
    async fn read<I: AsyncRead + Unpin>(&mut self, mut frames: FrameReader<I>) -> Ended {
        while let Some(frame) = frames.next().await {
            let body = match frame {
                Frame::Body(body) => body,
                Frame::Skipped(why) => {
                    self.log(&why).await;
                    continue;
                }
            };
            match decode(&body) {
                Incoming::Request(request) => {
                    if let Some(ended) = self.request(request).await {
                        return ended;
                    }
                }
                Incoming::Response(response) => {
                    let _ = self.client_responses.send(response).await;
                }
                Incoming::Invalid { id, error } => {
                    self.log(&format!("{}: {}", error.message, preview(&body)))
                        .await;
                    if let Some(id) = id {
                        self.send(Response::from_error(id, error)).await;
                    }
                }
            }
            // Let the reply just queued (and diagnostics) go out before the next read.
            tokio::task::yield_now().await;
        }
        Ended::EndOfInput {
            shut_down: self.shut_down,
        }
    }

    /// Dispatches one request or notification; `Some` when it ends the session (`exit`).
    async fn request(&mut self, request: Request) -> Option<Ended> {
        let method = request.method().to_string();
        let id = request.id().cloned();
        if std::future::poll_fn(|cx| self.service.poll_ready(cx))
            .await
            .is_err()
        {
            return Some(Ended::Exit {
                shut_down: self.shut_down,
            });
        }
        let call = self.service.call(request);
        if method == "exit" {
            let _ = call.await;
            return Some(Ended::Exit {
                shut_down: self.shut_down,
            });
        }
        let Some(id) = id else {
            let _ = call.await; // a notification: handled before the next message is read
            return None;
        };
        if method == "initialize" || method == "shutdown" {
            let response = answer(id, call.await);
            if method == "shutdown" && response.is_ok() {
                self.shut_down = true;
            }
            self.send(response).await;
            return None;
        }
        let permit = self.in_flight.clone().acquire_owned().await.ok();
        let out = self.out.clone();
        self.requests.spawn(async move {
            let response = answer(id, call.await);
            let _ = out.send(Out::Message(encode(&response))).await;
            drop(permit);
        });
        // Reap finished requests so the set stays small.
        while self.requests.try_join_next().is_some() {}
        None
    }

    async fn send(&self, response: Response) {
        let _ = self.out.send(Out::Message(encode(&response))).await;
    }

    /// A message for the server's log: standard error, and the client's log
    /// (`window/logMessage`, as a warning).
    async fn log(&self, message: &str) {
        crate::log_line(message);
        let note = json!({
            "jsonrpc": "2.0",
            "method": "window/logMessage",
            "params": { "type": 2, "message": format!("skel-lsp: {message}") },
        });
        let _ = self
            .out
            .send(Out::Message(note.to_string().into_bytes()))
            .await;
    }
}

/// The response to a request with an id: the service's, or "method not found" when it gave
/// none (tower-lsp-server drops unknown `$/` requests, which still deserve an answer).
fn answer(id: Id, result: Result<Option<Response>, tower_lsp_server::ExitedError>) -> Response {
    match result {
        Ok(Some(response)) => response,
        Ok(None) => Response::from_error(id, Error::method_not_found()),
        Err(_) => Response::from_error(
            id,
            Error {
                code: ErrorCode::InvalidRequest,
                message: "the server has exited".into(),
                data: None,
            },
        ),
    }
}

/// Writes messages as they come, each framed and flushed. Tells `closed` when the output
/// cannot be written (the client is gone).
async fn write_all<O: AsyncWrite + Unpin>(
    mut output: O,
    mut messages: mpsc::Receiver<Out>,
    closed: tokio::sync::oneshot::Sender<()>,
) {
    while let Some(Out::Message(body)) = messages.recv().await {
        let header = format!("Content-Length: {}\r\n\r\n", body.len());
        let written = async {
            output.write_all(header.as_bytes()).await?;
            output.write_all(&body).await?;
            output.flush().await
        };
        if written.await.is_err() {
            let _ = closed.send(());
            return;
        }
    }
}

fn encode<T: serde::Serialize>(message: &T) -> Vec<u8> {
    serde_json::to_vec(message).unwrap_or_default()
}

/// One decoded message.
#[derive(Debug)]
pub enum Incoming {
    Request(Request),
    Response(Response),
    /// Not a message: the error to answer with, and the id to answer (`Id::Null` when the
    /// message has none that can be read; `None` when nothing should be answered).
    Invalid {
        id: Option<Id>,
        error: Error,
    },
}

/// Decodes one body. A request is accepted without `"jsonrpc": "2.0"` (the version is
/// implied), and with URIs that hold raw non-ASCII characters (see [`normalise_uris`]).
pub fn decode(body: &[u8]) -> Incoming {
    let value: Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => {
            // The id of a message that is JSON once its bad UTF-8 is replaced, to answer it.
            let lossy = String::from_utf8_lossy(body);
            let id = serde_json::from_str::<Value>(&lossy)
                .ok()
                .and_then(|v| id_of(&v))
                .unwrap_or(Id::Null);
            let why = if std::str::from_utf8(body).is_err() {
                "the message is not valid UTF-8".to_string()
            } else {
                format!("the message is not JSON ({e})")
            };
            return invalid(Some(id), ErrorCode::ParseError, why);
        }
    };
    let Value::Object(mut object) = value else {
        return invalid(
            Some(Id::Null),
            ErrorCode::InvalidRequest,
            "the message is not a JSON-RPC object".to_string(),
        );
    };
    let id = id_of(&Value::Object(object.clone()));
    if object.get("method").is_some_and(Value::is_string) {
        object
            .entry("jsonrpc")
            .or_insert_with(|| Value::String("2.0".into()));
        if let Some(params) = object.get_mut("params") {
            normalise_uris(params);
        }
        return match serde_json::from_value::<Request>(Value::Object(object)) {
            Ok(request) => Incoming::Request(request),
            Err(e) => invalid(
                Some(id.unwrap_or(Id::Null)),
                ErrorCode::InvalidRequest,
                format!("not a JSON-RPC request ({e})"),
            ),
        };
    }
    let is_response = object.contains_key("result") || object.contains_key("error");
    if is_response && object.contains_key("id") {
        object
            .entry("jsonrpc")
            .or_insert_with(|| Value::String("2.0".into()));
        if let Ok(response) = serde_json::from_value::<Response>(Value::Object(object)) {
            return Incoming::Response(response);
        }
        // A broken response is never answered (the client is not waiting for anything).
        return invalid(
            None,
            ErrorCode::InvalidRequest,
            "a response that is not JSON-RPC".to_string(),
        );
    }
    invalid(
        Some(id.unwrap_or(Id::Null)),
        ErrorCode::InvalidRequest,
        "a JSON-RPC message needs a `method` (or a `result` or `error`)".to_string(),
    )
}

fn invalid(id: Option<Id>, code: ErrorCode, message: String) -> Incoming {
    Incoming::Invalid {
        id,
        error: Error {
            code,
            message: message.into(),
            data: None,
        },
    }
}

/// The message's `id`, when it is a number or a string.
fn id_of(message: &Value) -> Option<Id> {
    match message.get("id")? {
        Value::Number(n) => n.as_i64().map(Id::Number),
        Value::String(s) => Some(Id::String(s.clone())),
        _ => None,
    }
}

/// The fields that hold URIs in LSP's parameters.
const URI_FIELDS: &[&str] = &[
    "uri",
    "rootUri",
    "targetUri",
    "newUri",
    "oldUri",
    "scopeUri",
    "baseUri",
];

/// Percent-encodes what a URI may not hold (non-ASCII, spaces, controls) in the parameters'
/// URI fields, where the string is not a URI as it is. Some clients send
/// `file:///home/é/fig.skel` raw; the protocol types refuse it, which failed `initialize`.
/// Iterative: parameters can be deeply nested.
pub fn normalise_uris(params: &mut Value) {
    let mut stack = vec![params];
    while let Some(value) = stack.pop() {
        match value {
            Value::Object(map) => {
                for (key, v) in map.iter_mut() {
                    match v {
                        Value::String(s)
                            if URI_FIELDS.contains(&key.as_str()) && s.parse::<Uri>().is_err() =>
                        {
                            *s = encode_uri(s);
                        }
                        Value::Object(_) | Value::Array(_) => stack.push(v),
                        _ => {}
                    }
                }
            }
            Value::Array(items) => stack.extend(items.iter_mut()),
            _ => {}
        }
    }
}

/// Percent-encodes the bytes a URI may not hold, leaving `%` escapes and reserved characters.
fn encode_uri(s: &str) -> String {
    use percent_encoding::{utf8_percent_encode, AsciiSet, CONTROLS};
    const NOT_IN_URI: &AsciiSet = &CONTROLS
        .add(b' ')
        .add(b'"')
        .add(b'<')
        .add(b'>')
        .add(b'\\')
        .add(b'^')
        .add(b'`')
        .add(b'{')
        .add(b'|')
        .add(b'}');
    utf8_percent_encode(s, NOT_IN_URI).to_string()
}

/// The start of a body, for the log.
fn preview(body: &[u8]) -> String {
    let text = String::from_utf8_lossy(&body[..body.len().min(80)]);
    if body.len() > 80 {
        format!("{text}…")
    } else {
        text.into_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn code(incoming: Incoming) -> (Option<Id>, ErrorCode) {
        match incoming {
            Incoming::Invalid { id, error } => (id, error.code),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn what_is_not_json_rpc_is_answered_with_its_id() {
        assert_eq!(
            code(decode(b"{not json")),
            (Some(Id::Null), ErrorCode::ParseError)
        );
        assert_eq!(
            code(decode(b"{\"id\":7,\"method\":\"x\",\"params\":\"\xff\"}")),
            (Some(Id::Number(7)), ErrorCode::ParseError)
        );
        assert_eq!(
            code(decode(b"[1,2]")),
            (Some(Id::Null), ErrorCode::InvalidRequest)
        );
        assert_eq!(
            code(decode(b"{\"id\":\"a\"}")),
            (Some(Id::String("a".into())), ErrorCode::InvalidRequest)
        );
        assert!(matches!(
            decode(b"{\"method\":\"initialized\",\"params\":{}}"),
            Incoming::Request(_)
        ));
    }

    #[test]
    fn raw_non_ascii_uris_are_encoded() {
        let mut params =
            json!({"rootUri": "file:///tmp/élan dir", "x": [{"uri": "file:///a%20b"}]});
        normalise_uris(&mut params);
        assert_eq!(params["rootUri"], "file:///tmp/%C3%A9lan%20dir");
        assert_eq!(params["x"][0]["uri"], "file:///a%20b");
    }
}
