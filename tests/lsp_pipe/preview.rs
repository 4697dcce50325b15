//! The live preview's requests (issue 17, item 1; docs/lsp.md, "Preview") from the real server:
//! a script's frames are the ones `skelsim run` writes, with the statement that made each; a
//! figure is shown at rest, its joints leading to their declarations; a broken script says
//! why there is nothing new to show.

use crate::client::*;
use serde_json::{json, Value};

fn preview(lsp: &mut Lsp, uri: &str) -> Value {
    lsp.call("skel/preview", json!({ "textDocument": { "uri": uri } }))
}

fn frames_of(result: &Value) -> skel_frames::Frames {
    skel_frames::read_frames(&result["frames"].to_string()).expect("skel-frames")
}

const WAVE: &str =
    "bend r_elbow x -60 over 10\nframe 5\nrepeat 2\n  bend r_wrist x 10 over 2\nend\n";

#[test]
fn a_scripts_frames_are_the_runs_with_the_statement_that_made_each() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("human-wave.moves");
    std::fs::write(&path, WAVE).unwrap();
    let uri = file_uri(&path);
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, WAVE, 3);
    let result = preview(&mut lsp, &uri);
    assert_eq!(result["uri"], json!(uri));
    assert_eq!(result["version"], json!(3));
    assert_eq!(result["total"], json!(20));
    assert_eq!(result["cutShort"], Value::Null);
    let frames = frames_of(&result);
    assert_eq!(frames.frames.len(), 20);

    // The same frames as the command line's run of the same script.
    let out = dir.path().join("wave.json");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_skelsim"))
        .args(["run", "human"])
        .arg(&path)
        .arg("-o")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let run = skel_frames::read_frames(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(frames.joints, run.joints);
    for (a, b) in frames.frames.iter().zip(&run.frames) {
        assert_eq!(a.positions, b.positions);
        assert_eq!(a.angles, b.angles);
    }

    let made: Vec<(u64, u64, u64, u64)> = result["statements"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let r = &s["range"];
            (
                s["first"].as_u64().unwrap(),
                s["count"].as_u64().unwrap(),
                r["start"]["line"].as_u64().unwrap(),
                r["end"]["character"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        made,
        [
            (1, 10, 0, 26),
            (11, 5, 1, 7),
            (16, 2, 3, 26),
            (18, 2, 3, 26)
        ]
    );
    // The bundled human's files cannot be opened: no locations.
    let joints = result["joints"].as_array().unwrap();
    assert_eq!(joints.len(), frames.joints.len());
    assert!(joints.iter().all(Value::is_null));
    lsp.shut_down();
}

#[test]
fn a_broken_script_says_why_and_a_fixed_one_shows_again() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("human-edit.moves"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, "bend r_elbow x -60 over 4\n", 1);
    assert_eq!(frames_of(&preview(&mut lsp, &uri)).frames.len(), 5);
    lsp.change(&uri, 7, None, "bend r_elbw x -60 over 4\n");
    let broken = preview(&mut lsp, &uri);
    assert_eq!(broken["version"], json!(7));
    assert_eq!(broken["frames"], Value::Null);
    assert_eq!(
        broken["reason"],
        json!("the script or its figure has errors")
    );
    lsp.change(&uri, 9, None, "bend r_elbow x -60 over 6\n");
    let fixed = preview(&mut lsp, &uri);
    assert_eq!(fixed["version"], json!(9));
    assert_eq!(frames_of(&fixed).frames.len(), 7);
    lsp.shut_down();
}

const LEG: &str =
    "l_hip: x -120 30;\nl_knee: x 0 150;\n\nbegin body\n  (l_hip l_knee l_ankle)\nend\n";
const LEG_COORDS: &str =
    "body: 0 0.97 0;\nl_hip: 0.09 0.92 0;\nl_knee: 0.09 0.5 0.01;\nl_ankle: 0.09 0.08 -0.01;\n";

#[test]
fn a_figure_is_shown_at_rest_and_its_joints_lead_to_their_declarations() {
    let dir = tempfile::tempdir().unwrap();
    let skel = dir.path().join("leg.skel");
    std::fs::write(&skel, LEG).unwrap();
    std::fs::write(dir.path().join("leg.coords"), LEG_COORDS).unwrap();
    let skel_uri = file_uri(&skel);
    let coords_uri = file_uri(&dir.path().join("leg.coords"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&coords_uri, LEG_COORDS, 2);
    let result = preview(&mut lsp, &coords_uri);
    assert_eq!(result["version"], json!(2));
    let frames = frames_of(&result);
    assert_eq!(frames.frames.len(), 1);
    let knee = frames
        .joints
        .iter()
        .position(|j| j.name == "l_knee")
        .unwrap();
    assert_eq!(frames.frames[0].positions[knee], [0.09, 0.5, 0.01]);
    let at = &result["joints"][knee];
    assert_eq!(at["uri"], json!(skel_uri));
    assert_eq!(at["range"]["start"], json!({ "line": 1, "character": 0 }));
    assert_eq!(at["range"]["end"], json!({ "line": 1, "character": 6 }));
    assert_eq!(result["statements"], json!([]));
    lsp.shut_down();
}

#[test]
fn the_player_page_comes_from_the_server() {
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    let html = lsp.call("skel/player", Value::Null)["html"]
        .as_str()
        .unwrap()
        .to_string();
    // skelsim play's page, the one drawing code, waiting for its frames from the editor.
    assert!(html.starts_with("<!doctype html>"), "{}", &html[..40]);
    assert!(html.contains("acquireVsCodeApi"));
    assert!(html.contains(r#""joints":[],"frames":[]"#));
    lsp.shut_down();
}

#[test]
fn every_file_has_a_preview_lens() {
    let dir = tempfile::tempdir().unwrap();
    let uri = file_uri(&dir.path().join("human-lens.moves"));
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, "frame\n", 1);
    let lenses = lsp.call(
        "textDocument/codeLens",
        json!({ "textDocument": { "uri": uri } }),
    );
    assert_eq!(
        lenses,
        json!([{
            "range": { "start": { "line": 0, "character": 0 }, "end": { "line": 0, "character": 0 } },
            "command": { "title": "▶ Preview", "command": "skel.openPreview", "arguments": [uri] }
        }])
    );
    lsp.shut_down();
}
