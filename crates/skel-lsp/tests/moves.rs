//! Movement scripts (`.moves`) in the language server: which figure a script moves (the
//! skeleton beside it, open or on disk, else a bundled figure), its diagnostics as it is
//! typed and when the figure changes, completion, hover, definition into the skeleton and
//! the outline. Driven in-process over JSON-RPC (see `common`), with real files in temporary
//! folders.

mod common;

use common::*;
use serde_json::{json, Value};
use tower_lsp_server::ls_types::NumberOrString;

const LEG: &str = "l_hip: x -120 30 y -45 45 z -30 45;
l_knee: x 0 150;
l_ankle: x -20 45;

begin body
  begin pelvis
    (l_hip l_knee l_ankle l_toe)
    (r_hip r_knee)
  end
end
";

/// Clean when checked and when run (the server runs it too, so no pivot: this leg has no
/// pivot that keeps every segment attached within its ranges).
const CLEAN: &str = "/* a clean script */
bend l_knee x 40 over 10
repeat 2
  bend l_hip z 10
  bend l_hip z -10
end
bend l_ankle x 10 over 2
";

const T: std::time::Duration = TIMEOUT;

async fn server() -> Server {
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s
}

fn codes(p: &tower_lsp_server::ls_types::PublishDiagnosticsParams) -> Vec<String> {
    p.diagnostics
        .iter()
        .map(|d| match &d.code {
            Some(NumberOrString::String(c)) => c.clone(),
            _ => "-".to_string(),
        })
        .collect()
}

#[tokio::test(flavor = "multi_thread")]
async fn an_unknown_joint_gets_e0402_with_did_you_mean() {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let text = "bend l_kne x 40\nbend l_knee y 10\n";
    let script = fig.add("leg-walk.moves", text);
    let mut s = server().await;
    s.open(&script, text).await;
    let got = s.wait_for_version(&script, Some(1), T).await;
    assert_eq!(codes(&got), ["E0402", "E0403"]);
    assert_eq!(
        got.diagnostics[0].message,
        "the figure has no joint `l_kne`\nhelp: did you mean `l_knee`?"
    );
    // The undeclared axis points at `l_knee`'s declaration in the skeleton on disk.
    let related = got.diagnostics[1].related_information.as_ref().unwrap();
    assert_eq!(related[0].location.uri, fig.skel);
    insta::assert_snapshot!(
        "moves_diagnostics",
        fig.redact(&serde_json::to_value(&got).unwrap())
    );
}

#[tokio::test(flavor = "multi_thread")]
async fn a_clean_script_has_no_diagnostics() {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let script = fig.add("leg.moves", CLEAN);
    let mut s = server().await;
    s.open(&script, CLEAN).await;
    let got = s.wait_for_version(&script, Some(1), T).await;
    assert!(got.diagnostics.is_empty(), "{:?}", got.diagnostics);
    // Typing a mistake, then fixing it.
    let bad = CLEAN.replace("l_knee x 40", "l_knee q 40");
    s.change(&script, 2, None, &bad).await;
    let got = s.wait_for_version(&script, Some(2), T).await;
    assert_eq!(codes(&got), ["E0405"]);
    s.change(&script, 3, None, CLEAN).await;
    let got = s.wait_for_version(&script, Some(3), T).await;
    assert!(got.diagnostics.is_empty(), "{:?}", got.diagnostics);
}

#[tokio::test(flavor = "multi_thread")]
async fn changing_the_skeleton_rechecks_the_open_script() {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let script = fig.add("leg-walk.moves", CLEAN);
    let mut s = server().await;
    s.open(&script, CLEAN).await;
    let got = s.wait_for_version(&script, Some(1), T).await;
    assert!(got.diagnostics.is_empty(), "{:?}", got.diagnostics);
    // Open the skeleton and rename `l_knee`: the script's `l_knee` is now unknown.
    s.open(&fig.skel, LEG).await;
    let renamed = LEG.replace("l_knee", "knee_l");
    s.change(&fig.skel, 2, None, &renamed).await;
    let got = s
        .wait_until(&script, T, |p| !p.diagnostics.is_empty())
        .await;
    assert_eq!(codes(&got), ["E0402"]);
    assert!(got.diagnostics[0].message.contains("`l_knee`"));
    // Back again.
    s.change(&fig.skel, 3, None, LEG).await;
    let got = s.wait_until(&script, T, |p| p.diagnostics.is_empty()).await;
    assert_eq!(got.version, Some(1));
    // Closed, the skeleton is read from disk again; a change on disk is reported by the
    // client's watcher.
    s.close(&fig.skel).await;
    std::fs::write(&fig.skel_path, LEG.replace("l_hip", "hip_l")).unwrap();
    s.notify(
        "workspace/didChangeWatchedFiles",
        json!({ "changes": [{ "uri": fig.skel.as_str(), "type": 2 }] }),
    )
    .await;
    let got = s
        .wait_until(&script, T, |p| !p.diagnostics.is_empty())
        .await;
    assert_eq!(codes(&got), ["E0402", "E0402"]);
}

fn labels(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap().to_string())
        .collect()
}

#[tokio::test(flavor = "multi_thread")]
async fn completion_offers_keywords_joints_axes_and_parameters() {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let text = "bend \nbend l_hip \npivot body about \n\nkneebend depth 10 \n";
    let script = fig.add("leg.moves", text);
    let mut s = server().await;
    s.open(&script, text).await;
    let complete = |offset: usize| {
        let mut v = at(&script, position(text, offset, false));
        v["context"] = json!({"triggerKind": 2, "triggerCharacter": " "});
        v
    };
    let after = |needle: &str| text.find(needle).unwrap() + needle.len();
    let got = s
        .ok("textDocument/completion", complete(after("bend ")))
        .await;
    assert_eq!(
        labels(&got),
        ["body", "pelvis", "l_hip", "l_knee", "l_ankle", "l_toe", "r_hip", "r_knee"]
    );
    insta::assert_snapshot!(
        "moves_completion_joints",
        serde_json::to_string_pretty(&got).unwrap()
    );
    let got = s
        .ok("textDocument/completion", complete(after("bend l_hip ")))
        .await;
    assert_eq!(labels(&got), ["x", "y", "z", "about"]);
    let got = s
        .ok("textDocument/completion", complete(after("about ")))
        .await;
    assert!(labels(&got).contains(&"l_ankle".to_string()));
    let got = s
        .ok("textDocument/completion", complete(after("about \n")))
        .await;
    let start = labels(&got);
    for word in [
        "bend", "pivot", "repeat", "together", "frame", "reset", "end",
    ] {
        assert!(start.contains(&word.to_string()), "{start:?}");
    }
    for program in skel_sim_programs() {
        assert!(start.contains(&program), "{start:?}");
    }
    let got = s
        .ok("textDocument/completion", complete(after("depth 10 ")))
        .await;
    let params = labels(&got);
    assert!(params.contains(&"knees".to_string()), "{params:?}");
    assert!(!params.contains(&"depth".to_string()), "{params:?}");
}

/// The motor programs' names, as the completion should list them.
fn skel_sim_programs() -> Vec<String> {
    ["kneebend"].iter().map(|s| s.to_string()).collect()
}

#[tokio::test(flavor = "multi_thread")]
async fn hover_and_definition_go_to_the_skeleton() {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let script = fig.add("leg-kick.moves", CLEAN);
    let mut s = server().await;
    s.open(&script, CLEAN).await;
    let hover = s
        .ok("textDocument/hover", at(&script, pos(CLEAN, "l_hip", 0)))
        .await;
    let md = hover["contents"]["value"].as_str().unwrap();
    assert!(md.contains("**l_hip**"), "{md}");
    assert!(md.contains("`z`: -30° to 45°"), "{md}");
    assert!(md.contains("`leg.skel` beside the script"), "{md}");
    let at_hip = text_range(CLEAN, "l_hip", 0);
    assert_eq!(hover["range"], at_hip);
    insta::assert_snapshot!("moves_hover", md);
    // The definition is the declaration in the skeleton; for a rigid joint, its placement.
    let got = s
        .ok(
            "textDocument/definition",
            at(&script, pos(CLEAN, "l_knee", 0)),
        )
        .await;
    assert_eq!(
        got,
        json!([{ "uri": fig.skel.as_str(), "range": text_range(LEG, "l_knee", 0) }])
    );
    let rigid = format!("{CLEAN}bend pelvis x 5\n");
    s.change(&script, 2, None, &rigid).await;
    let got = s
        .ok(
            "textDocument/definition",
            at(&script, pos(&rigid, "pelvis", 0)),
        )
        .await;
    assert_eq!(
        got,
        json!([{ "uri": fig.skel.as_str(), "range": text_range(LEG, "pelvis", 0) }])
    );
    // Nothing to go to from a number.
    let got = s
        .ok("textDocument/definition", at(&script, pos(CLEAN, "40", 0)))
        .await;
    assert_eq!(got, Value::Null);
}

fn text_range(text: &str, needle: &str, nth: usize) -> Value {
    let at = text.match_indices(needle).nth(nth).unwrap().0;
    range(text, at, at + needle.len(), false)
}

#[tokio::test(flavor = "multi_thread")]
async fn document_symbols_are_the_statements() {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let script = fig.add("leg.moves", CLEAN);
    let mut s = server().await;
    s.open(&script, CLEAN).await;
    let got = s
        .ok(
            "textDocument/documentSymbol",
            json!({ "textDocument": { "uri": script.as_str() } }),
        )
        .await;
    let names: Vec<&str> = got
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "bend l_knee x 40 over 10",
            "repeat 2",
            "bend l_ankle x 10 over 2"
        ]
    );
    assert_eq!(got[1]["children"].as_array().unwrap().len(), 2);
    let folds = s
        .ok(
            "textDocument/foldingRange",
            json!({ "textDocument": { "uri": script.as_str() } }),
        )
        .await;
    assert_eq!(
        folds,
        json!([{ "startLine": 2, "endLine": 5, "kind": "region" }])
    );
    // Skeleton-only features answer nothing for a script (and never format it as one).
    let none = s
        .ok(
            "textDocument/formatting",
            json!({ "textDocument": { "uri": script.as_str() },
                    "options": { "tabSize": 2, "insertSpaces": true } }),
        )
        .await;
    assert_eq!(none, Value::Null);
}

#[tokio::test(flavor = "multi_thread")]
async fn a_script_with_no_figure_says_what_it_looked_for() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("robot-walk.moves");
    std::fs::write(&path, "bend knee x 10\nbend (\n").unwrap();
    let script = tower_lsp_server::ls_types::Uri::from_file_path(&path).unwrap();
    let mut s = server().await;
    s.open(&script, "bend knee x 10\nbend (\n").await;
    let got = s.wait_for_version(&script, Some(1), T).await;
    let first = &got.diagnostics[0];
    assert_eq!(
        first.code,
        Some(tower_lsp_server::ls_types::NumberOrString::String(
            "W0412".to_string()
        ))
    );
    assert_eq!(
        first.range,
        tower_lsp_server::ls_types::Range::default(),
        "at the top"
    );
    assert!(
        first.message.starts_with(
            "no figure for this script: looked for `robot-walk.skel` or `robot.skel` in its folder"
        ),
        "{}",
        first.message
    );
    // The syntax is still checked; the meaning is not.
    assert!(
        codes(&got)[1..].iter().all(|c| c.starts_with("E00")),
        "{got:?}"
    );
    insta::assert_snapshot!("moves_no_figure", first.message.clone());
    // A skeleton appears beside it: the script is checked against it.
    std::fs::write(
        dir.path().join("robot.skel"),
        "knee: x 0 150;\nbegin body (hip knee) end\n",
    )
    .unwrap();
    let skel =
        tower_lsp_server::ls_types::Uri::from_file_path(dir.path().join("robot.skel")).unwrap();
    s.notify(
        "workspace/didChangeWatchedFiles",
        json!({ "changes": [{ "uri": skel.as_str(), "type": 1 }] }),
    )
    .await;
    let got = s
        .wait_until(&script, T, |p| {
            p.diagnostics.iter().all(|d| d.code.is_some())
        })
        .await;
    assert!(!got.diagnostics.is_empty());
}

#[tokio::test(flavor = "multi_thread")]
async fn a_script_named_after_a_bundled_figure_moves_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../skeletons/human-wave.moves"),
    )
    .unwrap();
    let path = dir.path().join("human-wave.moves");
    std::fs::write(&path, &text).unwrap();
    let script = tower_lsp_server::ls_types::Uri::from_file_path(&path).unwrap();
    let mut s = server().await;
    s.open(&script, &text).await;
    let got = s.wait_for_version(&script, Some(1), T).await;
    assert!(got.diagnostics.is_empty(), "{:?}", got.diagnostics);
    // Against the bundled human: a misspelt joint, and an axis its declaration lacks (the
    // related information would point into a file that is not there, so it is left out).
    let bad = format!("{text}\nbend r_elbo x 10\nbend skull q 5\nbend r_knee z 5\n");
    s.change(&script, 2, None, &bad).await;
    let got = s.wait_for_version(&script, Some(2), T).await;
    assert_eq!(codes(&got), ["E0402", "E0405", "E0403"]);
    assert!(got.diagnostics[0]
        .message
        .contains("did you mean `r_elbow`?"));
    assert!(got.diagnostics[2].related_information.is_none());
    let hover = s
        .ok("textDocument/hover", at(&script, pos(&bad, "r_elbow", 0)))
        .await;
    let md = hover["contents"]["value"].as_str().unwrap();
    assert!(md.contains("the bundled figure `human`"), "{md}");
    // No file to go to.
    let got = s
        .ok(
            "textDocument/definition",
            at(&script, pos(&bad, "r_elbow", 0)),
        )
        .await;
    assert_eq!(got, Value::Null);
}
