//! Undecodable, badly framed and oversized messages: each is answered when it deserves an
//! answer, logged, and skipped; the server keeps serving.

use crate::client::*;
use serde_json::{json, Value};

/// After each bad message, a hover request still gets its answer.
fn still_answers(lsp: &mut Lsp) {
    let id = lsp.request("workspace/symbol", json!({"query": "zzz"}));
    let response = lsp.response(id);
    assert!(response.get("result").is_some(), "{response}");
}

/// A body framed with its true length, whatever its bytes.
fn framed_bytes(body: &[u8]) -> Vec<u8> {
    [
        format!("Content-Length: {}\r\n\r\n", body.len()).as_bytes(),
        body,
    ]
    .concat()
}

#[test]
fn undecodable_messages_are_answered_and_skipped() {
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    // (bytes, the error code answered, the id answered)
    let cases: Vec<(Vec<u8>, i64, Value)> = vec![
        (framed("{not json"), -32700, Value::Null),
        (
            framed_bytes(b"{\"jsonrpc\":\"2.0\",\"id\":901,\"method\":\"\xff\"}"),
            -32700,
            json!(901),
        ),
        (framed("[1, 2, 3]"), -32600, Value::Null),
        (framed(r#"{"jsonrpc":"2.0","id":902}"#), -32600, json!(902)),
        (framed(r#"{"hello":"world"}"#), -32600, Value::Null),
    ];
    for (bytes, code, id) in cases {
        lsp.send_raw(&bytes);
        let answer = lsp.wait_for("an error answer", |m| {
            m["error"]["code"] == json!(code) && m["id"] == id
        });
        assert!(answer["error"]["message"].is_string(), "{answer}");
        still_answers(&mut lsp);
    }
    lsp.shut_down();
}

#[test]
fn tolerant_framing_lowercase_lf_only_content_type_and_noise() {
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    let body = r#"{"jsonrpc":"2.0","id":"a","method":"workspace/symbol","params":{"query":"x"}}"#;
    let n = body.len();
    let framings = [
        format!("content-length: {n}\r\n\r\n{body}"),
        format!("Content-Length: {n}\n\n{body}"),
        format!(
            "Content-Length: {n}\r\nContent-Type: application/vscode-jsonrpc; charset=UTF-8\r\n\r\n{body}"
        ),
        format!("this is not a header\r\n\r\nContent-Length: {n}\r\n\r\n{body}"),
        format!("{{\"half\": 1}}Content-Length: {n}\r\n\r\n{body}"),
        // A message without the version field is still a message.
        format!(
            "Content-Length: {}\r\n\r\n{}",
            n - 16,
            body.replace(r#""jsonrpc":"2.0","#, "")
        ),
    ];
    for framing in framings {
        lsp.send_raw(framing.as_bytes());
        let answer = lsp.wait_for("the answer to \"a\"", |m| m["id"] == "a");
        assert!(answer["result"].is_array(), "{framing:?}: {answer}");
    }
    lsp.shut_down();
}

#[test]
fn an_oversized_message_is_skipped_and_logged() {
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.send_raw(b"Content-Length: 99999999999\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":5,");
    still_answers(&mut lsp);
    let log = lsp.wait_for("a log message", |m| m["method"] == "window/logMessage");
    assert!(
        log["params"]["message"]
            .as_str()
            .unwrap()
            .contains("99999999999 bytes is over the limit of 67108864 bytes"),
        "{log}"
    );
    let stderr = lsp.shut_down();
    assert!(stderr.contains("over the limit"), "{stderr}");
}

#[test]
fn a_request_to_an_unknown_dollar_method_is_answered() {
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    let id = lsp.request("$/skel/unknown", json!({}));
    assert_eq!(lsp.response(id)["error"]["code"], -32601);
    lsp.shut_down();
}
