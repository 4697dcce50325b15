//! Start and end: registration only of what the client offered, the end of input ending the
//! process whatever is pending, `exit`'s status, URIs the protocol types would refuse.

use crate::client::*;
use serde_json::{json, Value};

fn watching_client() -> Value {
    json!({"workspace": {"didChangeWatchedFiles": {"dynamicRegistration": true}}})
}

/// The editor dies during start-up: the server's registration request is never answered and
/// its input ends. The process must end (it used to live on for ever).
#[test]
fn end_of_input_ends_the_process_with_a_request_unanswered() {
    let mut lsp = Lsp::start();
    lsp.initialize(watching_client(), Value::Null);
    let registration = lsp.wait_for("registerCapability", |m| {
        m["method"] == "client/registerCapability"
    });
    assert_eq!(
        registration["params"]["registrations"][0]["method"],
        "workspace/didChangeWatchedFiles"
    );
    lsp.close_input();
    let status = lsp
        .exit_status()
        .expect("the server exits at the end of its input");
    assert_eq!(status.code(), Some(1), "no shutdown was asked for");
}

/// A client that offered nothing is sent no registration.
#[test]
fn nothing_is_registered_with_a_client_that_did_not_offer_it() {
    let mut lsp = Lsp::start();
    lsp.initialize(json!({}), Value::Null);
    // Diagnostics come after the registration would have been sent (it is sent on
    // `initialized`, before this document is even read).
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("a.skel"));
    lsp.open(&uri, "begin body end\n", 1);
    lsp.wait_for("diagnostics", |m| {
        m["method"] == "textDocument/publishDiagnostics"
    });
    let id = lsp.request("shutdown", Value::Null);
    lsp.response(id);
    lsp.notify("exit", Value::Null);
    assert_eq!(lsp.exit_status().and_then(|s| s.code()), Some(0));
    // Everything the server sent has been read by now (it has exited).
    while let Some(m) = lsp.try_next() {
        assert_ne!(m["method"], "client/registerCapability", "{m}");
    }
}

#[test]
fn exit_without_shutdown_exits_1_and_with_it_0() {
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.notify("exit", Value::Null);
    assert_eq!(lsp.exit_status().and_then(|s| s.code()), Some(1));

    let lsp = Lsp::start();
    let mut lsp = lsp;
    lsp.initialize_plain();
    lsp.shut_down(); // asserts status 0
}

/// A `rootUri` with raw non-ASCII characters (some clients send them) is taken, not refused.
#[test]
fn a_raw_non_ascii_root_uri_is_tolerated() {
    let mut lsp = Lsp::start();
    let result = lsp.initialize(json!({}), json!("file:///tmp/élan dir"));
    assert_eq!(result["serverInfo"]["name"], "skel-lsp");
    lsp.shut_down();
}
