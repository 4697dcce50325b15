//! Files on disk and their names: a client that never reports file changes, names that are
//! not ASCII.

use crate::client::*;

const LEG: &str = "l_knee: x 0 150;\n\nbegin body\n  (l_hip l_knee l_ankle)\nend\n";
/// Coordinates for some of the joints only: the others are warned about, in the skeleton.
const SOME_COORDS: &str = "body: 0 1 0;\nl_hip: 0.09 0.92 0;\n";

/// Neovim 0.7 sends no `didChangeWatchedFiles`: a coordinate file deleted on disk must stop
/// counting at the next analysis (it used to be used for ever).
#[test]
fn a_deleted_coordinate_file_stops_counting_without_a_notification() {
    let dir = tempfile::tempdir().unwrap();
    let skel = dir.path().join("leg.skel");
    let coords = dir.path().join("leg.coords");
    std::fs::write(&skel, LEG).unwrap();
    std::fs::write(&coords, SOME_COORDS).unwrap();
    let with = expected_skeleton_diagnostics(LEG, Some(SOME_COORDS));
    let without = expected_skeleton_diagnostics(LEG, None);
    assert_ne!(
        with, without,
        "the coordinates make a difference to the skeleton's diagnostics"
    );

    let uri = file_uri(&skel);
    let mut lsp = Lsp::start();
    lsp.initialize_plain();
    lsp.open(&uri, LEG, 1);
    assert_eq!(published(&lsp.diagnostics(&uri, Some(1))), with);
    std::fs::remove_file(&coords).unwrap();
    let text = format!("{LEG}/* edited */\n");
    lsp.change(&uri, 2, None, &text);
    assert_eq!(
        published(&lsp.diagnostics(&uri, Some(2))),
        expected_skeleton_diagnostics(&text, None)
    );
    // And it counts again when it comes back, changed.
    std::fs::write(&coords, SOME_COORDS).unwrap();
    lsp.change(&uri, 3, None, LEG);
    assert_eq!(published(&lsp.diagnostics(&uri, Some(3))), with);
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
