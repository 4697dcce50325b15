//! Formatting over the pipe agrees with `skelfmt`, whatever the editor guesses.

use crate::client::*;
use serde_json::{json, Value};

fn format_request(lsp: &mut Lsp, uri: &str, tab_size: u32, insert_spaces: bool) -> Value {
    lsp.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": tab_size, "insertSpaces": insert_spaces}}),
    )
}

/// VS Code guessed "Spaces: 3" from the bundled human's block comments and sent `tabSize: 3`:
/// saving the untouched, canonical file re-indented it. The editor's guess is not used.
#[test]
fn a_canonical_file_stays_as_it_is_whatever_the_tab_size() {
    let human =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/skeletons/human.skel"))
            .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("human.skel");
    std::fs::write(&path, &human).unwrap();
    let uri = file_uri(&path);
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, &human, 1);
    for (tab_size, spaces) in [(3, true), (4, true), (8, false), (2, false)] {
        assert_eq!(
            format_request(&mut lsp, &uri, tab_size, spaces),
            Value::Null,
            "tabSize {tab_size}"
        );
    }
    lsp.shut_down();
}

/// `skelfmt.toml` decides, as it does for `skelfmt`; a broken one is an error naming it.
#[test]
fn skelfmt_toml_decides_the_layout() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("figures");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(dir.path().join("skelfmt.toml"), "indent = 4\n").unwrap();
    let path = sub.join("leg.skel");
    let text = "begin body\n  (l_hip l_knee)\nend\n";
    let uri = file_uri(&path);
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, text, 1);
    let edits = format_request(&mut lsp, &uri, 2, true);
    assert_eq!(
        apply_edits(text, &edits),
        "begin body\n    (l_hip l_knee)\nend\n"
    );
    std::fs::write(dir.path().join("skelfmt.toml"), "indent = 99\n").unwrap();
    let id = lsp.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let response = lsp.response(id);
    let message = response["error"]["message"].as_str().unwrap_or_default();
    assert!(
        message.contains("skelfmt.toml") && message.contains("indent"),
        "{response}"
    );
    lsp.shut_down();
}

/// A CRLF file formats to CRLF throughout, whole or by range (the formatter keeps the file's
/// own line endings; the server must not mix them in).
#[test]
fn crlf_stays_crlf() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dos.skel");
    let text = "l_knee: x 0 150;\r\n/* a comment\r\n   on two lines */\r\nbegin body (l_hip   l_knee) end\r\n";
    let uri = file_uri(&path);
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, text, 1);
    let formatted = apply_edits(text, &format_request(&mut lsp, &uri, 2, true));
    assert_ne!(formatted, text);
    assert!(
        !formatted.replace("\r\n", "").contains(['\r', '\n']),
        "{formatted:?}"
    );
    let range = lsp.call(
        "textDocument/rangeFormatting",
        json!({"textDocument": {"uri": uri}, "range": {"start": {"line": 3, "character": 0}, "end": {"line": 3, "character": 5}},
               "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let ranged = apply_edits(text, &range);
    assert!(
        !ranged.replace("\r\n", "").contains(['\r', '\n']),
        "{ranged:?}"
    );
    lsp.shut_down();
}
