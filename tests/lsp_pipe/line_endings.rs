//! Line endings as LSP defines them: `\n`, `\r\n` and a lone `\r` each end a line.

use crate::client::*;
use serde_json::json;

/// A file with lone CR line endings: an edit on its fifth line lands there (it used to land
/// on the first, the only line the server saw), and the diagnostics point where they should.
#[test]
fn a_lone_cr_ends_a_line() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("mac.skel"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    let mut text =
        "l_knee: x 0 150;\rl_hip: x 0 10;\r\rbegin body\r  (l_hip l_knee)\rend\r".to_string();
    lsp.open(&uri, &text, 1);
    let at = text.find("l_hip l_knee").unwrap();
    let range = json!({"start": position(&text, at), "end": position(&text, at + 5)});
    assert_eq!(range["start"]["line"], 4);
    lsp.change(&uri, 2, Some(range), "l_hop");
    text.replace_range(at..at + 5, "l_hop");
    let got = lsp.diagnostics(&uri, Some(2));
    let want = expected_skeleton_diagnostics(&text, None);
    assert!(!want.is_empty());
    assert_eq!(published(&got), want);
    lsp.shut_down();
}

/// An insertion past the end of a CRLF line goes before its CR, not between CR and LF (which
/// would make a lone CR, a line break of its own, and shift every later line).
#[test]
fn past_the_end_of_a_crlf_line_is_before_its_cr() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("dos.skel"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    let mut text =
        "l_knee: x 0 150;\r\nl_ankle: x 0 10;\r\n\r\nbegin body\r\n  (l_hip l_knee)\r\nend\r\n"
            .to_string();
    lsp.open(&uri, &text, 1);
    let p = json!({"line": 0, "character": 999});
    lsp.change(&uri, 2, Some(json!({"start": p, "end": p})), " /* c */");
    let cr = text.find('\r').unwrap();
    text.insert_str(cr, " /* c */");
    let got = lsp.diagnostics(&uri, Some(2));
    let want = expected_skeleton_diagnostics(&text, None);
    // l_ankle is declared and never placed: a warning on line 1, which moves if line 0 breaks.
    assert!(
        want.iter().any(|(_, r)| r["start"]["line"] == 1),
        "{want:?}"
    );
    assert_eq!(published(&got), want);
    lsp.shut_down();
}

/// A comment's tokens on CRLF lines stop before the CR.
#[test]
fn semantic_tokens_leave_out_the_cr() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("dos.skel"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    let text = "/* one\r\n   two */\r\nbegin body end\r\n";
    lsp.open(&uri, text, 1);
    let tokens = lsp.call(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": uri}}),
    );
    let data: Vec<u64> = tokens["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    // (deltaLine, deltaStart, length, type, modifiers) quintuples: the comment's two lines.
    assert_eq!(&data[0..3], &[0, 0, 6], "{data:?}");
    assert_eq!(&data[5..8], &[1, 0, 9], "{data:?}");
    lsp.shut_down();
}
