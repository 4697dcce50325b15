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

const LEG: &str =
    "l_hip: x -120 30;\nl_knee: x 0 150;\n\nbegin body\n  (l_hip l_knee l_ankle)\nend\n";
const LEG_COORDS: &str =
    "body: 0 1 0;\nl_hip: 0.09 0.92 0;\nl_knee: 0.09 0.5 0.01;\nl_ankle: 0.09 0.08 0;\n";
const WALK: &str = "bend l_knee x 30 over 4\nbend l_hip x -10\n";
const KICK: &str = "/* unsaved */\nrepeat 2\n  bend l_knee x 40\n  bend l_knee x -40\nend\n";

/// A folder with the leg, a script of it on disk, one open with unsaved text, and a script
/// of another figure.
struct Folder {
    dir: tempfile::TempDir,
    skel: String,
    kick: String,
}

fn folder() -> Folder {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    std::fs::write(p.join("leg.skel"), LEG).unwrap();
    std::fs::write(p.join("leg.coords"), LEG_COORDS).unwrap();
    std::fs::write(p.join("leg-walk.moves"), WALK).unwrap();
    std::fs::write(p.join("leg-kick.moves"), "bend l_hip x 5\n").unwrap();
    std::fs::write(p.join("human-wave.moves"), "bend l_knee x 5\n").unwrap();
    Folder {
        skel: file_uri(&p.join("leg.skel")),
        kick: file_uri(&p.join("leg-kick.moves")),
        dir,
    }
}

fn rename(lsp: &mut Lsp, uri: &str, text: &str, needle: &str, new_name: &str) -> Value {
    lsp.call(
        "textDocument/rename",
        serde_json::json!({"textDocument": {"uri": uri}, "position": pos(text, needle, 0), "newName": new_name}),
    )
}

/// Every file's text after a rename's edits, by file name.
fn renamed(f: &Folder, edit: &Value) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = edit["changes"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(uri, edits)| {
            let name = uri.rsplit('/').next().unwrap().to_string();
            let text = match name.as_str() {
                "leg-kick.moves" => KICK.to_string(),
                _ => std::fs::read_to_string(f.dir.path().join(&name)).unwrap(),
            };
            (name, apply_edits(&text, edits))
        })
        .collect();
    out.sort();
    out
}

#[test]
fn renaming_a_joint_edits_every_script_that_moves_its_figure() {
    let f = folder();
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&f.skel, LEG, 1);
    lsp.open(&f.kick, KICK, 1);
    let from_skeleton = renamed(&f, &rename(&mut lsp, &f.skel, LEG, "l_knee", "knee_l"));
    let expected = vec![
        (
            "leg-kick.moves".to_string(),
            KICK.replace("l_knee", "knee_l"),
        ),
        (
            "leg-walk.moves".to_string(),
            WALK.replace("l_knee", "knee_l"),
        ),
        (
            "leg.coords".to_string(),
            LEG_COORDS.replace("l_knee", "knee_l"),
        ),
        ("leg.skel".to_string(), LEG.replace("l_knee", "knee_l")),
    ];
    assert_eq!(
        from_skeleton, expected,
        "the other figure's script is not touched"
    );
    // From a script, the same rename.
    let from_script = renamed(&f, &rename(&mut lsp, &f.kick, KICK, "l_knee", "knee_l"));
    assert_eq!(from_script, expected);
    // A name the script language reads as its own is refused while a script names the joint.
    let refused = lsp.request(
        "textDocument/rename",
        serde_json::json!({"textDocument": {"uri": f.skel}, "position": pos(LEG, "l_knee", 0), "newName": "over"}),
    );
    let response = lsp.response(refused);
    let message = response["error"]["message"].as_str().unwrap();
    assert!(
        message.contains("`over` is a word of the script language"),
        "{message}"
    );
    lsp.shut_down();
}

#[test]
fn references_and_highlights_include_the_scripts() {
    let f = folder();
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&f.skel, LEG, 1);
    lsp.open(&f.kick, KICK, 1);
    let refs = lsp.call(
        "textDocument/references",
        serde_json::json!({"textDocument": {"uri": f.skel}, "position": pos(LEG, "l_knee", 0), "context": {"includeDeclaration": true}}),
    );
    let mut files: Vec<String> = refs
        .as_array()
        .unwrap()
        .iter()
        .map(|l| {
            l["uri"]
                .as_str()
                .unwrap()
                .rsplit('/')
                .next()
                .unwrap()
                .to_string()
        })
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "leg-kick.moves",
            "leg-kick.moves",
            "leg-walk.moves",
            "leg.coords",
            "leg.skel",
            "leg.skel"
        ]
    );
    let lines: Vec<u64> = lsp
        .call(
            "textDocument/documentHighlight",
            serde_json::json!({"textDocument": {"uri": f.kick}, "position": pos(KICK, "l_knee", 1)}),
        )
        .as_array()
        .unwrap()
        .iter()
        .map(|h| h["range"]["start"]["line"].as_u64().unwrap())
        .collect();
    assert_eq!(lines, [2, 3]);
    lsp.shut_down();
}
