//! Files on disk and their names: a client that never reports file changes, names that are
//! not ASCII.

use crate::client::*;
use serde_json::json;

const LEG: &str = "l_knee: x 0 150;\n\nbegin body\n  (l_hip l_knee)\nend\n";
const COORDS: &str = "body: 0 1 0;\nl_hip: 0.09 0.92 0;\nl_knee: 0.09 0.5 0.01;\n";

/// The hover of `l_knee` in the open skeleton.
fn hover(lsp: &mut Lsp, uri: &str) -> String {
    let result = lsp.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": pos(LEG, "l_knee", 1)}),
    );
    result["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string()
}

/// Neovim 0.7 sends no `didChangeWatchedFiles`: a coordinate file deleted on disk must stop
/// counting at the next request (it used to be used for ever), and count again when it is
/// back. The hover shows a joint's initial coordinates only when the file gives them.
#[test]
fn a_deleted_coordinate_file_stops_counting_without_a_notification() {
    let dir = tempfile::tempdir().unwrap();
    let skel = dir.path().join("leg.skel");
    let coords = dir.path().join("leg.coords");
    std::fs::write(&skel, LEG).unwrap();
    std::fs::write(&coords, COORDS).unwrap();
    let uri = file_uri(&skel);
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, LEG, 1);
    let with = hover(&mut lsp, &uri);
    assert!(with.contains("0.01"), "{with}");
    std::fs::remove_file(&coords).unwrap();
    let without = hover(&mut lsp, &uri);
    assert!(
        without.contains("l_knee") && !without.contains("0.01"),
        "{without}"
    );
    std::fs::write(&coords, COORDS.replace("0.01", "0.02")).unwrap();
    let back = hover(&mut lsp, &uri);
    assert!(back.contains("0.02"), "{back}");
    lsp.shut_down();
}

/// A script's message names the files it looked for as a person writes them.
#[test]
fn file_names_in_messages_are_not_percent_encoded() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("élan-wave.moves"));
    assert!(uri.contains("%C3%A9"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, "reset\n", 1);
    let got = lsp.diagnostics(&uri, Some(1));
    let message = got["diagnostics"][0]["message"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(message.contains("`élan.skel`"), "{message}");
    assert!(!message.contains('%'), "{message}");
    lsp.shut_down();
}
