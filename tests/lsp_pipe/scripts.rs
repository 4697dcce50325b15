//! Scripts run as you type (issue 17, item 2): what only running a script finds reaches the
//! editor, from the real server, within its budget.

use crate::client::*;
use serde_json::Value;

/// Each diagnostic as (line, code or "", severity).
fn summary(params: &Value) -> Vec<(u64, String, u64)> {
    params["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            (
                d["range"]["start"]["line"].as_u64().unwrap(),
                d["code"].as_str().unwrap_or("").to_string(),
                d["severity"].as_u64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn what_running_finds_is_published_and_cleared_as_the_script_changes() {
    // No `human.skel` beside it: the script moves the bundled human.
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("human-test.moves"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, "bend l_knee x 30 over 5\nbend l_knee x 999\n", 1);
    let shortened = lsp.diagnostics(&uri, Some(1));
    assert_eq!(summary(&shortened), [(1, "W0501".to_string(), 2)]);
    let message = shortened["diagnostics"][0]["message"].as_str().unwrap();
    assert!(
        message.contains("turned 105° of the 999° asked"),
        "{message}"
    );

    lsp.change(&uri, 2, None, "bend l_knee x 30 over 5\n");
    assert_eq!(summary(&lsp.diagnostics(&uri, Some(2))), []);

    lsp.change(
        &uri,
        3,
        None,
        "frame 2\npivot body about l_ankle r_toe x 5\n",
    );
    assert_eq!(
        summary(&lsp.diagnostics(&uri, Some(3))),
        [(1, "E0502".to_string(), 1)]
    );
    lsp.shut_down();
}

#[test]
fn a_run_over_budget_says_how_far_it_got() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("human-long.moves"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    // 90 000 frames: within `skelsim run`'s limit, beyond the editor's budget; the shortened
    // request at the end is not reached.
    lsp.open(&uri, "frame 90000\nbend l_knee x 999\n", 1);
    let published = lsp.diagnostics(&uri, Some(1));
    assert_eq!(summary(&published), [(0, String::new(), 3)]);
    let message = published["diagnostics"][0]["message"].as_str().unwrap();
    assert!(
        message.starts_with("the editor ran the first "),
        "{message}"
    );
    assert!(message.contains("of 90002 of this script"), "{message}");
    assert!(
        message.contains("`skelsim run --check` runs them all"),
        "{message}"
    );
    lsp.shut_down();
}
