//! Documents as real editors change them: versions that skip numbers (Neovim's
//! `b:changedtick`), requests right behind a change, formatting then rename.

use crate::client::*;
use serde_json::{json, Value};

const LEG: &str = "l_knee: x 0 150;\nl_hip: x -120 30;\n\nbegin body\n  (l_hip l_knee)\nend\n";

fn formatting(lsp: &mut Lsp, uri: &str, tab_size: u32) -> Value {
    lsp.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": tab_size, "insertSpaces": true}}),
    )
}

fn canonical(text: &str) -> String {
    skel_fmt::format(text, skel_fmt::FileKind::Skeleton, &Default::default()).unwrap()
}

/// Neovim 0.7's format-on-save: versions 0→4→5→20, each change followed at once by a
/// formatting request. The edits must be those of the text with the change (they used to be
/// computed on the text before it, and saving wrote the change reverted, with junk).
#[test]
fn a_change_whose_version_skips_is_applied_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("leg.skel"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    let mut text = LEG.to_string();
    lsp.open(&uri, &text, 0);
    // (version, the needle the insertion goes after, what is inserted)
    let steps = [
        (4, "l_hip: x -120 30;\n", "l_ankle: x -20 45;\n"),
        (5, "(l_hip l_knee", " l_ankle"),
        (20, "begin body\n", "/* feet */ "),
    ];
    for (version, after, insert) in steps {
        let at = text.find(after).unwrap() + after.len();
        let p = position(&text, at);
        lsp.change(&uri, version, Some(json!({"start": p, "end": p})), insert);
        text.insert_str(at, insert);
        let edits = formatting(&mut lsp, &uri, 2);
        let formatted = apply_edits(&text, &edits);
        assert_eq!(formatted, canonical(&text), "after version {version}");
        // The editor applies the edits: a change of its own, at a version that skips again.
        lsp.change(&uri, version + 1, None, &formatted);
        text = formatted;
    }
    // A rename after the formatting lands on the name, not mid-word.
    let rename = lsp.call(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": pos(&text, "l_knee", 1), "newName": "knee_left"}),
    );
    let renamed = apply_edits(&text, &rename["changes"][&uri]);
    assert_eq!(renamed, text.replace("l_knee", "knee_left"));
    // Diagnostics come for the last version.
    lsp.diagnostics(&uri, Some(21));
    lsp.shut_down();
}

/// A change at a version not above the document's is a duplicate or stale: dropped.
#[test]
fn a_stale_version_is_dropped() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("leg.skel"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, LEG, 7);
    lsp.change(&uri, 7, None, "garbage (");
    lsp.change(&uri, 3, None, "garbage (");
    let edits = formatting(&mut lsp, &uri, 2);
    assert_eq!(apply_edits(LEG, &edits), canonical(LEG));
    lsp.shut_down();
}

/// E0015's squiggle covers the declaration's last token, and its quick fix inserts the `;`.
#[test]
fn a_missing_semicolon_is_squiggled_on_the_last_token_and_fixed() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("semi.skel"));
    let text = "l_knee: x 0 150\n\nbegin body\n  (l_hip l_knee)\nend\n";
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, text, 1);
    let published = lsp.diagnostics(&uri, Some(1));
    let e0015 = published["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["code"] == "E0015")
        .cloned()
        .expect("E0015");
    let at = text.find("150").unwrap();
    assert_eq!(
        e0015["range"],
        json!({"start": position(text, at), "end": position(text, at + 3)})
    );
    let actions = lsp.call(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri}, "range": e0015["range"], "context": {"diagnostics": [e0015]}}),
    );
    let fix = actions
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["title"] == "Insert `;`")
        .expect("the quick fix");
    assert_eq!(fix["kind"], "quickfix");
    let fixed = apply_edits(text, &fix["edit"]["changes"][&uri]);
    assert_eq!(fixed, text.replacen("150", "150;", 1));
    lsp.shut_down();
}
