//! The language server's input stream: bytes into `skel_lsp::serve`, in process, over
//! in-memory pipes. Input: one byte of choices (bit 0: the session starts with a well-formed
//! `initialize`, `initialized` and `didOpen` of the bundled human, so that the bytes reach a
//! working server), then the bytes the client sends. The harness appends one well-formed
//! request of its own ([`FINAL_ID`], `textDocument/documentSymbol`).
//!
//! Asserts: no panic; the server answers that final request, unless the bytes asked it to
//! `exit` first or left the final request inside a message body that the input ends in (the
//! server's own framing reader, run over the same bytes, says which); in every case it ends
//! cleanly at the end of its input; all of it within [`DEADLINE`] (a hang is a crash).

#![no_main]

use libfuzzer_sys::{fuzz_target, Corpus};
use serde_json::{json, Value};
use skel_lsp::framing::{Frame, FrameReader};
use skel_lsp::transport::{decode, Incoming};
use std::sync::OnceLock;
use std::time::Duration;
use tokio::io::AsyncWriteExt;

/// The id of the harness's final request.
const FINAL_ID: &str = "skel-fuzz-final-request";

/// How long one input may take, from the first byte sent to the server's end.
const DEADLINE: Duration = Duration::from_secs(20);

const URI: &str = "file:///skel-fuzz/human.skel";

fuzz_target!(|data: &[u8]| -> Corpus {
    // An input that names the final id could answer for it.
    if skel_fuzz::find(data, FINAL_ID.as_bytes()).is_some() {
        return Corpus::Reject;
    }
    let (choice, rest) = skel_fuzz::choice(data);
    let mut input = Vec::new();
    if choice & 1 == 1 {
        for message in handshake() {
            input.extend(framed(&message));
        }
    }
    input.extend_from_slice(rest);
    let final_request = json!({
        "jsonrpc": "2.0",
        "id": FINAL_ID,
        "method": "textDocument/documentSymbol",
        "params": { "textDocument": { "uri": URI } },
    });
    input.extend(framed(&final_request));
    let runtime = RUNTIME.get_or_init(|| {
        tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("a runtime")
    });
    runtime.block_on(async {
        let expected = answer_expected(&input).await;
        match tokio::time::timeout(DEADLINE, session(input, expected)).await {
            Ok(()) => {}
            Err(_) => panic!("the session did not end within {DEADLINE:?} (a hang?)"),
        }
    });
    Corpus::Keep
});

static RUNTIME: OnceLock<tokio::runtime::Runtime> = OnceLock::new();

/// Sends `input`, reads what the server writes until it answers the final request (when
/// `expected`) or ends, then ends the input and waits for the server to end.
async fn session(input: Vec<u8>, expected: bool) {
    let (mut client_in, server_in) = tokio::io::duplex(64 << 10);
    let (server_out, client_out) = tokio::io::duplex(64 << 10);
    let server = tokio::spawn(skel_lsp::serve(server_in, server_out));
    let (done_tx, done_rx) = tokio::sync::oneshot::channel::<()>();
    let writer = tokio::spawn(async move {
        // A server that has ended stops reading: the write fails, which is fine.
        let _ = client_in.write_all(&input).await;
        let _ = done_rx.await;
        drop(client_in); // the end of the input
    });
    let mut frames = FrameReader::new(client_out);
    let mut answered = false;
    if expected {
        while let Some(frame) = frames.next().await {
            if let Frame::Body(body) = frame {
                let message: Value = serde_json::from_slice(&body).expect("the server writes JSON");
                if message.get("id").and_then(Value::as_str) == Some(FINAL_ID) {
                    answered = true;
                    break;
                }
            }
        }
    }
    let _ = done_tx.send(());
    // Drain what the server still writes, so that it never waits on a full pipe.
    let drain = tokio::spawn(async move { while frames.next().await.is_some() {} });
    let ended = server.await.expect("the server does not panic");
    let _ = writer.await;
    let _ = drain.await;
    assert!(
        answered || !expected,
        "the server ended ({ended:?}) without answering the final request"
    );
}

/// Whether the server must answer the final request: the server's framing reader, over the
/// same bytes, ends on the final request's body, and no message before it is `exit`.
async fn answer_expected(input: &[u8]) -> bool {
    let mut frames = FrameReader::new(input);
    let mut last = None;
    while let Some(frame) = frames.next().await {
        if let Frame::Body(body) = frame {
            if let Incoming::Request(request) = decode(&body) {
                if request.method() == "exit" {
                    return false;
                }
            }
            last = Some(body);
        }
    }
    let Some(last) = last else { return false };
    serde_json::from_slice::<Value>(&last)
        .ok()
        .is_some_and(|v| v.get("id").and_then(Value::as_str) == Some(FINAL_ID))
}

fn framed(message: &Value) -> Vec<u8> {
    let body = message.to_string();
    let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    out.extend(body.into_bytes());
    out
}

/// A client's first messages: `initialize` (UTF-16 positions, as VS Code), `initialized`, and
/// the bundled human opened.
fn handshake() -> Vec<Value> {
    let (skel, _) = skel_model::bundled::find("human").expect("the bundled human");
    vec![
        json!({
            "jsonrpc": "2.0", "id": 1, "method": "initialize",
            "params": { "processId": null, "rootUri": null, "capabilities": {} },
        }),
        json!({ "jsonrpc": "2.0", "method": "initialized", "params": {} }),
        json!({
            "jsonrpc": "2.0", "method": "textDocument/didOpen",
            "params": { "textDocument": {
                "uri": URI, "languageId": "skel", "version": 1, "text": skel,
            } },
        }),
    ]
}
