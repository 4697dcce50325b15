//! Inlay hints over the real pipe (issue 17, item 5): segment lengths in a coordinate file.

use crate::client::*;
use serde_json::json;

#[test]
fn a_coordinate_file_shows_each_segments_length_after_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let skel = "l_knee: x 0 150;\nbegin body (l_hip l_knee l_ankle) end\n";
    let coords = "body: 0 1 0;\nl_hip: 0.09 0.92 0;\nl_knee: 0.09 0.5 0; /* é */\nl_ankle: 0.09 0.08 0.03;\n";
    std::fs::write(dir.path().join("leg.skel"), skel).unwrap();
    let uri = file_uri(&dir.path().join("leg.coords"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, coords, 1);
    let hints = lsp.call(
        "textDocument/inlayHint",
        json!({"textDocument": {"uri": uri}, "range": {"start": {"line": 0, "character": 0}, "end": {"line": 9, "character": 0}}}),
    );
    let got: Vec<(u64, u64, String)> = hints
        .as_array()
        .unwrap()
        .iter()
        .map(|h| {
            (
                h["position"]["line"].as_u64().unwrap(),
                h["position"]["character"].as_u64().unwrap(),
                h["label"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            (2, 19, "0.42 to l_hip".to_string()),
            (3, 24, "0.421 to l_knee".to_string()),
        ]
    );
    // Only the lines asked for.
    let one = lsp.call(
        "textDocument/inlayHint",
        json!({"textDocument": {"uri": uri}, "range": {"start": {"line": 3, "character": 0}, "end": {"line": 3, "character": 30}}}),
    );
    assert_eq!(one.as_array().unwrap().len(), 1);
    lsp.shut_down();
}
