//! Every feature of the language server, driven in-process over JSON-RPC (see `common`), with
//! real `.skel` and `.coords` files in temporary folders so that the pairing of a skeleton
//! with the coordinate file beside it on disk is exercised. Responses are snapshotted with
//! insta (temporary paths redacted); diagnostics are compared with `skel_model`'s, which are
//! `skelsim check`'s.

mod common;

use common::*;
use serde_json::{json, Value};
use std::time::Duration;

/// A clean figure: a compound, two limbs, declared and rigid joints, and a non-ASCII comment
/// before a name on the line of `l_knee`'s declaration. Not in skelfmt's layout.
const LEG: &str = "/* A leg, with a non-ASCII comment: é𝄞 */
l_hip: x -120 30 y -45 45 z -30 45;
/* é𝄞 */ l_knee: x 0 150;
l_ankle: x -20 45;

begin body
  begin pelvis
    (l_hip l_knee l_ankle l_toe)
    (r_hip r_knee)
  end
end
";

const T: Duration = TIMEOUT;

async fn leg_server() -> (Server, Figure) {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.skel, LEG).await;
    (s, fig)
}

/// The range of the `nth` occurrence of `needle` (UTF-16).
fn range_of(text: &str, needle: &str, nth: usize) -> Value {
    let at = text.match_indices(needle).nth(nth).unwrap().0;
    range(text, at, at + needle.len(), false)
}

// --- initialize -----------------------------------------------------------------------------

#[tokio::test(flavor = "multi_thread")]
async fn initialize_announces_every_capability_and_registers_file_watchers() {
    let mut s = Server::new();
    let result = s.initialize(&[], None).await;
    assert_eq!(result["capabilities"]["positionEncoding"], "utf-16");
    assert_eq!(result["serverInfo"]["name"], "skel-lsp");
    let mut result = result;
    result["serverInfo"]["version"] = json!("[version]");
    insta::assert_snapshot!(
        "initialize_result",
        serde_json::to_string_pretty(&result).unwrap()
    );
    // `initialized` asks a client that offered dynamic registration (the harness does) to
    // watch the skeletons, coordinate files and scripts, in the background.
    let deadline = std::time::Instant::now() + TIMEOUT;
    while s.client_requests.lock().unwrap().is_empty() && std::time::Instant::now() < deadline {
        tokio::time::sleep(std::time::Duration::from_millis(10)).await;
    }
    let requests = s.client_requests.lock().unwrap().clone();
    assert_eq!(requests.len(), 1, "{requests:?}");
    assert_eq!(requests[0].method, "client/registerCapability");
    insta::assert_snapshot!(
        "register_capability",
        serde_json::to_string_pretty(&requests[0].params).unwrap()
    );
}

#[tokio::test(flavor = "multi_thread")]
async fn position_encoding_is_utf8_when_offered_else_utf16() {
    for (offered, chosen) in [
        (&["utf-8", "utf-16"][..], "utf-8"),
        (&["utf-16", "utf-8"][..], "utf-8"),
        (&["utf-16"][..], "utf-16"),
        (&["utf-32"][..], "utf-16"),
        (&[][..], "utf-16"),
    ] {
        let mut s = Server::new();
        let result = s.initialize(offered, None).await;
        assert_eq!(
            result["capabilities"]["positionEncoding"], chosen,
            "offered {offered:?}"
        );
    }
}

/// A name after `/* é𝄞 */` on its line: é is 2 bytes and 1 UTF-16 unit, 𝄞 4 bytes and 2
/// units, so `l_knee` starts at column 13 in UTF-8 and 10 in UTF-16 — in hover ranges, in
/// diagnostics, and in the positions the client sends.
#[tokio::test(flavor = "multi_thread")]
async fn columns_follow_the_negotiated_encoding() {
    let bad = LEG.replace("l_knee: x 0 150", "l_knee: w 0 150");
    for (offered, utf8, column, axis_column) in
        [(&["utf-8"][..], true, 13, 21), (&[][..], false, 10, 18)]
    {
        let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
        let mut s = Server::new();
        s.initialize(offered, None).await;
        s.open(&fig.skel, LEG).await;
        let p = pos_in(LEG, "l_knee", 0, utf8);
        assert_eq!(p, json!({"line": 2, "character": column}));
        let hover = s.ok("textDocument/hover", at(&fig.skel, p)).await;
        assert_eq!(
            hover["range"],
            json!({"start": {"line": 2, "character": column}, "end": {"line": 2, "character": column + 6}}),
            "offered {offered:?}"
        );
        assert!(hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("**l_knee**"));
        // A diagnostic after the comment.
        s.change(&fig.skel, 2, None, &bad).await;
        let d = s.wait_for_version(&fig.skel, Some(2), T).await;
        let unknown = d
            .diagnostics
            .iter()
            .find(|d| {
                d.code
                    == Some(tower_lsp_server::ls_types::NumberOrString::String(
                        "E0101".into(),
                    ))
            })
            .expect("unknown-axis");
        assert_eq!(unknown.range.start.line, 2);
        assert_eq!(unknown.range.start.character, axis_column);
        assert_eq!(unknown.range.end.character, axis_column + 1);
        // An incremental change in the client's units: replace `w` by `x`.
        s.change(
            &fig.skel,
            3,
            Some(
                json!({"start": {"line": 2, "character": axis_column}, "end": {"line": 2, "character": axis_column + 1}}),
            ),
            "x",
        )
        .await;
        let d = s.wait_for_version(&fig.skel, Some(3), T).await;
        assert!(d.diagnostics.is_empty(), "{:?}", d.diagnostics);
    }
}

// --- diagnostics ----------------------------------------------------------------------------

fn fixtures() -> Vec<(String, String, Option<String>)> {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/diagnostics");
    let mut out = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(&dir)
        .expect("the diagnostics fixtures")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "skel"))
        .collect();
    entries.sort();
    for path in entries {
        // Invalid UTF-8 cannot be an open document.
        let Ok(skel) = std::fs::read_to_string(&path) else {
            continue;
        };
        let coords = std::fs::read_to_string(path.with_extension("coords")).ok();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        out.push((name, skel, coords));
    }
    out
}

/// Every fixture of the diagnostics reference: the server publishes, for the open skeleton
/// and for its coordinate file on disk, exactly the codes, messages (with help and notes) and
/// ranges that `skel_model` (that is, `skelsim check`) gives.
#[tokio::test(flavor = "multi_thread")]
async fn diagnostics_on_open_are_skelsim_checks() {
    let fixtures = fixtures();
    assert!(fixtures.len() > 20);
    let mut s = Server::new();
    s.initialize(&[], None).await;
    let mut codes = std::collections::BTreeSet::new();
    for (name, skel, coords) in &fixtures {
        let fig = Figure::new(name, skel, coords.as_deref());
        s.open(&fig.skel, skel).await;
        let got = s.wait_for_version(&fig.skel, Some(1), T).await;
        let want = expected_diagnostics(Some(skel), coords.as_deref(), false);
        assert_eq!(published(&got), want, "{name}.skel");
        for d in &got.diagnostics {
            assert_eq!(d.source.as_deref(), Some("skel"));
        }
        codes.extend(want.iter().map(|w| w.0.clone()));
        if coords.is_some() {
            let got = s.wait_for_version(&fig.coords, None, T).await;
            let want = expected_diagnostics(Some(skel), coords.as_deref(), true);
            assert_eq!(published(&got), want, "{name}.coords");
            codes.extend(want.iter().map(|w| w.0.clone()));
        }
        s.close(&fig.skel).await;
        s.drain_diagnostics();
    }
    // The fixtures cover the codes of every phase.
    for code in [
        "E0101", "E0108", "E0201", "W0205", "E0301", "E0302", "E0303",
    ] {
        assert!(codes.contains(code), "no fixture gives {code}: {codes:?}");
    }
}

/// A missing coordinate line: reported in the coordinate file, with the placement in the
/// skeleton as related information, and the severities and codes as LSP wants them.
#[tokio::test(flavor = "multi_thread")]
async fn diagnostics_carry_related_information() {
    let skel = LEG.replace("(r_hip r_knee)", "(r_hip r_knee r_ankle)");
    let fig = Figure::new("leg", &skel, Some(LEG_COORDS));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.skel, &skel).await;
    let on_skel = s.wait_for_version(&fig.skel, Some(1), T).await;
    assert!(on_skel.diagnostics.is_empty());
    let on_coords = s.wait_for_version(&fig.coords, None, T).await;
    assert_eq!(
        published(&on_coords),
        expected_diagnostics(Some(&skel), Some(LEG_COORDS), true)
    );
    let related = on_coords.diagnostics[0]
        .related_information
        .as_ref()
        .expect("related information");
    assert_eq!(related[0].location.uri, fig.skel);
    assert_eq!(
        serde_json::to_value(related[0].location.range).unwrap(),
        range_of(&skel, "r_ankle", 0)
    );
    insta::assert_snapshot!(
        "diagnostics_missing_coordinates",
        fig.redact(&serde_json::to_value(&on_coords).unwrap())
    );
}

/// Introduce a mistake by an incremental change, then fix it: the list empties again, for the
/// skeleton and for the coordinate file beside it.
#[tokio::test(flavor = "multi_thread")]
async fn diagnostics_follow_incremental_changes() {
    let (mut s, fig) = leg_server().await;
    let first = s.wait_for_version(&fig.skel, Some(1), T).await;
    assert!(first.diagnostics.is_empty(), "{:?}", first.diagnostics);
    let coords = s.wait_for_version(&fig.coords, None, T).await;
    assert!(coords.diagnostics.is_empty(), "{:?}", coords.diagnostics);

    // Misspell the placement of l_knee: `(l_hip l_kne l_ankle l_toe)`.
    let at = LEG.find("l_knee l_ankle").unwrap();
    let r = range(LEG, at + 5, at + 6, false);
    s.change(&fig.skel, 2, Some(r), "").await;
    let mut text = LEG.to_string();
    text.replace_range(at + 5..at + 6, "");
    let got = s.wait_for_version(&fig.skel, Some(2), T).await;
    let want = expected_diagnostics(Some(&text), Some(LEG_COORDS), false);
    assert!(want.iter().any(|w| w.0 == "W0205"), "{want:?}");
    assert_eq!(published(&got), want);
    let got_coords = s.wait_for_version(&fig.coords, None, T).await;
    let want_coords = expected_diagnostics(Some(&text), Some(LEG_COORDS), true);
    assert!(
        want_coords.iter().any(|w| w.0 == "E0301"),
        "{want_coords:?}"
    );
    assert_eq!(published(&got_coords), want_coords);
    insta::assert_snapshot!(
        "diagnostics_after_change",
        fig.redact(&serde_json::to_value(&got).unwrap())
    );

    // Fix it: insert the `e` back.
    let p = position(&text, at + 5, false);
    s.change(&fig.skel, 3, Some(json!({"start": p, "end": p})), "e")
        .await;
    let got = s.wait_for_version(&fig.skel, Some(3), T).await;
    assert!(got.diagnostics.is_empty(), "{:?}", got.diagnostics);
    let got_coords = s.wait_for_version(&fig.coords, None, T).await;
    assert!(got_coords.diagnostics.is_empty());
}

/// Only the coordinate file is open: it is checked against the skeleton beside it on disk.
/// Then the skeleton is opened and changed: the open coordinate file is re-checked.
#[tokio::test(flavor = "multi_thread")]
async fn coords_are_checked_against_the_skeleton_beside_them() {
    let coords = LEG_COORDS.replace("l_toe:", "l_tow:");
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.coords, &coords).await;
    let got = s.wait_for_version(&fig.coords, Some(1), T).await;
    let want = expected_diagnostics(Some(LEG), Some(&coords), true);
    let codes: Vec<&str> = want.iter().map(|w| w.0.as_str()).collect();
    assert_eq!(codes, ["E0301", "E0302"]);
    assert!(want[0].1.contains("did you mean `l_toe`"), "{want:?}");
    assert_eq!(published(&got), want);
    // The skeleton on disk is published too (it has no problem of its own).
    let on_disk = s.wait_for_version(&fig.skel, None, T).await;
    assert!(on_disk.diagnostics.is_empty());

    // Open the skeleton and rename the placement `l_toe` to `l_tow`.
    s.open(&fig.skel, LEG).await;
    let at = LEG.find("l_toe").unwrap();
    s.change(&fig.skel, 2, Some(range(LEG, at, at + 5, false)), "l_tow")
        .await;
    let skel = LEG.replace("l_toe", "l_tow");
    let got = s
        .wait_until(&fig.coords, T, |p| {
            p.version == Some(1) && p.diagnostics.is_empty()
        })
        .await;
    assert!(got.diagnostics.is_empty());
    assert!(expected_diagnostics(Some(&skel), Some(&coords), true).is_empty());
}

/// The coordinate file is not open: it is re-checked (and re-published) when the open
/// skeleton changes.
#[tokio::test(flavor = "multi_thread")]
async fn coords_on_disk_are_rechecked_when_the_skeleton_changes() {
    let (mut s, fig) = leg_server().await;
    s.wait_for_version(&fig.skel, Some(1), T).await;
    let clean = s.wait_for_version(&fig.coords, None, T).await;
    assert!(clean.diagnostics.is_empty());
    // Place a new joint `r_ankle` after r_knee: it has no coordinate line.
    let at = LEG.find("r_knee)").unwrap() + "r_knee".len();
    let p = position(LEG, at, false);
    s.change(
        &fig.skel,
        2,
        Some(json!({"start": p, "end": p})),
        " r_ankle",
    )
    .await;
    let mut skel = LEG.to_string();
    skel.insert_str(at, " r_ankle");
    s.wait_for_version(&fig.skel, Some(2), T).await;
    let got = s.wait_for_version(&fig.coords, None, T).await;
    let want = expected_diagnostics(Some(&skel), Some(LEG_COORDS), true);
    assert_eq!(want.len(), 1);
    assert_eq!(want[0].0, "E0302");
    assert_eq!(published(&got), want);
}

// Changes in order, versions that skip, stale versions: tests/lsp_pipe/documents.rs, over
// the real binary's pipe (the transport decides the order).

// --- formatting -----------------------------------------------------------------------------

fn formatting_params(uri: &tower_lsp_server::ls_types::Uri) -> Value {
    json!({"textDocument": {"uri": uri.as_str()}, "options": {"tabSize": 2, "insertSpaces": true}})
}

#[tokio::test(flavor = "multi_thread")]
async fn formatting_and_range_formatting() {
    let (mut s, fig) = leg_server().await;
    let edits = s
        .ok("textDocument/formatting", formatting_params(&fig.skel))
        .await;
    let formatted =
        skel_fmt::format(LEG, skel_fmt::FileKind::Skeleton, &Default::default()).unwrap();
    assert_eq!(edits.as_array().unwrap().len(), 1);
    assert_eq!(edits[0]["newText"], formatted);
    insta::assert_snapshot!("formatting", serde_json::to_string_pretty(&edits).unwrap());

    // The coordinate file on disk (not open) is formatted from disk.
    let edits = s
        .ok("textDocument/formatting", formatting_params(&fig.coords))
        .await;
    insta::assert_snapshot!(
        "formatting_coords",
        serde_json::to_string_pretty(&edits).unwrap()
    );

    // Range formatting of the declaration of l_ankle: only its line is replaced.
    let at = LEG.find("l_ankle:").unwrap();
    let mut params = formatting_params(&fig.skel);
    params["range"] = range(LEG, at, at + 3, false);
    let edits = s.ok("textDocument/rangeFormatting", params).await;
    insta::assert_snapshot!(
        "range_formatting_declaration",
        serde_json::to_string_pretty(&edits).unwrap()
    );
    // Range formatting inside a limb that is laid out already: nothing to do.
    let at = LEG.find("(r_hip").unwrap();
    let mut params = formatting_params(&fig.skel);
    params["range"] = range(LEG, at + 1, at + 2, false);
    let edits = s.ok("textDocument/rangeFormatting", params).await;
    assert_eq!(edits, json!([]));
    // Range formatting of the compound pelvis, selected from `begin` to `end`.
    let (a, b) = (
        LEG.find("begin pelvis").unwrap(),
        LEG.find("  end\nend").unwrap() + 5,
    );
    let mut params = formatting_params(&fig.skel);
    params["range"] = range(LEG, a, b, false);
    let edits = s.ok("textDocument/rangeFormatting", params).await;
    insta::assert_snapshot!(
        "range_formatting_compound",
        serde_json::to_string_pretty(&edits).unwrap()
    );
    let applied = apply_edits(LEG, &edits);
    assert!(
        applied.contains("\n  begin pelvis (l_hip l_knee l_ankle l_toe) (r_hip r_knee) end\nend"),
        "{applied}"
    );

    // Once formatted, there is nothing to do, whatever the editor's tab size (a guess, which
    // must not change the canonical layout); skelfmt.toml's indent is what counts.
    s.change(&fig.skel, 2, None, &formatted).await;
    let edits = s
        .ok("textDocument/formatting", formatting_params(&fig.skel))
        .await;
    assert_eq!(edits, Value::Null);
    let mut params = formatting_params(&fig.skel);
    params["options"]["tabSize"] = json!(3);
    assert_eq!(
        s.ok("textDocument/formatting", params.clone()).await,
        Value::Null
    );
    std::fs::write(fig.dir.path().join("skelfmt.toml"), "indent = 4\n").unwrap();
    let edits = s.ok("textDocument/formatting", params).await;
    assert!(edits[0]["newText"]
        .as_str()
        .unwrap()
        .contains("\n    begin pelvis"));
    std::fs::remove_file(fig.dir.path().join("skelfmt.toml")).unwrap();
    // A file with syntax errors is not formatted.
    s.change(&fig.skel, 3, None, "begin body ( end").await;
    let edits = s
        .ok("textDocument/formatting", formatting_params(&fig.skel))
        .await;
    assert_eq!(edits, Value::Null);
}

// --- hover ----------------------------------------------------------------------------------

#[tokio::test(flavor = "multi_thread")]
async fn hover_tells_axes_ranges_parent_dependents_coordinates_and_length() {
    let (mut s, fig) = leg_server().await;
    let mut all = String::new();
    for (needle, nth, must) in [
        // A declaration: three axes with their ranges.
        (
            "l_hip",
            0,
            &[
                "articulated joint, 3 degrees of freedom",
                "`x`: -120° to 30°",
                "attached to `pelvis`",
            ][..],
        ),
        // A placement of a declared joint, with coordinates and segment length.
        (
            "l_knee",
            1,
            &[
                "1 degree of freedom",
                "attached to `l_hip`",
                "dependents: `l_ankle`",
                "initial position: (0.09, 0.5, 0.01)",
                "segment length from `l_hip`",
            ][..],
        ),
        // A rigid joint (placed, not declared), a leaf.
        (
            "l_toe",
            0,
            &[
                "rigid joint (placed but not declared)",
                "attached to `l_ankle`",
            ][..],
        ),
        // A compound's head: rigid, with two dependents.
        (
            "pelvis",
            0,
            &["rigid joint", "dependents: `l_hip`, `r_hip`"][..],
        ),
        // The top node.
        ("body", 0, &["the top node", "dependents: `pelvis`"][..]),
    ] {
        let h = s
            .ok("textDocument/hover", at(&fig.skel, pos(LEG, needle, nth)))
            .await;
        let md = h["contents"]["value"].as_str().unwrap();
        assert_eq!(h["contents"]["kind"], "markdown");
        assert_eq!(h["range"], range_of(LEG, needle, nth));
        for m in must {
            assert!(md.contains(m), "hover on {needle}: missing {m:?} in\n{md}");
        }
        all.push_str(&format!("--- {needle} #{nth}\n{md}"));
    }
    // From the coordinate file (not open: read from disk).
    let h = s
        .ok(
            "textDocument/hover",
            at(&fig.coords, pos(LEG_COORDS, "l_ankle", 0)),
        )
        .await;
    let md = h["contents"]["value"].as_str().unwrap();
    assert!(md.contains("initial position: (0.09, 0.08, 0)"), "{md}");
    assert!(md.contains("segment length from `l_knee`: 0.4201"), "{md}");
    all.push_str(&format!("--- l_ankle in leg.coords\n{md}"));
    insta::assert_snapshot!("hover", all);

    // Not on a name: null. At the end of a name: still the name.
    let h = s
        .ok(
            "textDocument/hover",
            at(&fig.skel, pos(LEG, "begin body", 0)),
        )
        .await;
    assert_eq!(h, Value::Null);
    let end = LEG.find("l_toe").unwrap() + 5;
    let h = s
        .ok(
            "textDocument/hover",
            at(&fig.skel, position(LEG, end, false)),
        )
        .await;
    assert!(h["contents"]["value"].as_str().unwrap().contains("l_toe"));
    // A declared joint that is never placed.
    let unplaced = LEG.replace("l_ankle: x -20 45;", "l_ankle: x -20 45;\nr_ankle: z -5 5;");
    s.change(&fig.skel, 2, None, &unplaced).await;
    let h = s
        .ok(
            "textDocument/hover",
            at(&fig.skel, pos(&unplaced, "r_ankle", 0)),
        )
        .await;
    assert!(h["contents"]["value"]
        .as_str()
        .unwrap()
        .contains("declared with 1 axis but never placed"));
}

// --- navigation -----------------------------------------------------------------------------

fn locations(fig: &Figure, v: &Value) -> Vec<(String, Value)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|l| {
            let uri = l["uri"].as_str().unwrap();
            let file = if uri == fig.skel.as_str() {
                "leg.skel"
            } else if uri == fig.coords.as_str() {
                "leg.coords"
            } else {
                panic!("a location outside the figure: {uri}")
            };
            (file.to_string(), l["range"].clone())
        })
        .collect()
}

#[tokio::test(flavor = "multi_thread")]
async fn definition_goes_both_ways() {
    let (mut s, fig) = leg_server().await;
    let def = |v: &Value| locations(&fig, v);
    // Placement → declaration.
    let got = s
        .ok(
            "textDocument/definition",
            at(&fig.skel, pos(LEG, "l_knee", 1)),
        )
        .await;
    assert_eq!(
        def(&got),
        [("leg.skel".to_string(), range_of(LEG, "l_knee", 0))]
    );
    // Declaration → placement.
    let got = s
        .ok(
            "textDocument/definition",
            at(&fig.skel, pos(LEG, "l_knee", 0)),
        )
        .await;
    assert_eq!(
        def(&got),
        [("leg.skel".to_string(), range_of(LEG, "l_knee", 1))]
    );
    // Coordinate line → declaration; for a rigid joint, → placement.
    let got = s
        .ok(
            "textDocument/definition",
            at(&fig.coords, pos(LEG_COORDS, "l_knee", 0)),
        )
        .await;
    assert_eq!(
        def(&got),
        [("leg.skel".to_string(), range_of(LEG, "l_knee", 0))]
    );
    let got = s
        .ok(
            "textDocument/definition",
            at(&fig.coords, pos(LEG_COORDS, "l_toe", 0)),
        )
        .await;
    assert_eq!(
        def(&got),
        [("leg.skel".to_string(), range_of(LEG, "l_toe", 0))]
    );
    insta::assert_snapshot!("definition_from_coords", fig.redact(&got));
    // Nothing under the cursor.
    let got = s
        .ok(
            "textDocument/definition",
            at(&fig.skel, pos(LEG, "begin", 0)),
        )
        .await;
    assert_eq!(got, Value::Null);
}

#[tokio::test(flavor = "multi_thread")]
async fn references_span_the_skeleton_and_its_coordinates() {
    let (mut s, fig) = leg_server().await;
    let params = |include: bool, uri: &tower_lsp_server::ls_types::Uri, p: Value| {
        let mut v = at(uri, p);
        v["context"] = json!({"includeDeclaration": include});
        v
    };
    let got = s
        .ok(
            "textDocument/references",
            params(true, &fig.skel, pos(LEG, "l_knee", 1)),
        )
        .await;
    assert_eq!(
        locations(&fig, &got),
        [
            ("leg.skel".to_string(), range_of(LEG, "l_knee", 0)),
            ("leg.skel".to_string(), range_of(LEG, "l_knee", 1)),
            ("leg.coords".to_string(), range_of(LEG_COORDS, "l_knee", 0)),
        ]
    );
    insta::assert_snapshot!("references", fig.redact(&got));
    // Without the declaration; asked from the coordinate file.
    let got = s
        .ok(
            "textDocument/references",
            params(false, &fig.coords, pos(LEG_COORDS, "l_knee", 0)),
        )
        .await;
    assert_eq!(
        locations(&fig, &got),
        [
            ("leg.skel".to_string(), range_of(LEG, "l_knee", 1)),
            ("leg.coords".to_string(), range_of(LEG_COORDS, "l_knee", 0)),
        ]
    );
    let got = s
        .ok(
            "textDocument/references",
            params(true, &fig.skel, pos(LEG, "begin", 0)),
        )
        .await;
    assert_eq!(got, json!([]));
}

#[tokio::test(flavor = "multi_thread")]
async fn document_highlight_marks_definitions_and_uses() {
    let (mut s, fig) = leg_server().await;
    let got = s
        .ok(
            "textDocument/documentHighlight",
            at(&fig.skel, pos(LEG, "l_hip", 1)),
        )
        .await;
    // Write (3) for the declaration, read (2) for the placement; only this file.
    assert_eq!(
        got,
        json!([
            {"range": range_of(LEG, "l_hip", 0), "kind": 3},
            {"range": range_of(LEG, "l_hip", 1), "kind": 2},
        ])
    );
    let got = s
        .ok(
            "textDocument/documentHighlight",
            at(&fig.coords, pos(LEG_COORDS, "l_hip", 0)),
        )
        .await;
    assert_eq!(
        got,
        json!([{"range": range_of(LEG_COORDS, "l_hip", 0), "kind": 3}])
    );
}

// --- rename ---------------------------------------------------------------------------------

fn rename_params(uri: &tower_lsp_server::ls_types::Uri, p: Value, new_name: &str) -> Value {
    let mut v = at(uri, p);
    v["newName"] = json!(new_name);
    v
}

/// Applies one file's `TextEdit`s (non-overlapping, UTF-16) to a text.
fn apply_edits(text: &str, edits: &Value) -> String {
    let offset = |p: &Value| {
        let (line, ch) = (
            p["line"].as_u64().unwrap() as usize,
            p["character"].as_u64().unwrap() as usize,
        );
        let start: usize = text.split_inclusive('\n').take(line).map(str::len).sum();
        let mut units = 0;
        for (i, c) in text[start..].char_indices() {
            if units >= ch || c == '\n' {
                return start + i;
            }
            units += c.len_utf16();
        }
        text.len()
    };
    let mut edits: Vec<(usize, usize, String)> = edits
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                offset(&e["range"]["start"]),
                offset(&e["range"]["end"]),
                e["newText"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut out = text.to_string();
    for (s, e, t) in edits {
        out.replace_range(s..e, &t);
    }
    out
}

#[tokio::test(flavor = "multi_thread")]
async fn rename_across_both_files_and_refusals() {
    let (mut s, fig) = leg_server().await;
    // Prepare: the range of the name.
    let got = s
        .ok(
            "textDocument/prepareRename",
            at(&fig.skel, pos(LEG, "l_knee", 1)),
        )
        .await;
    assert_eq!(got, range_of(LEG, "l_knee", 1));
    let err = s
        .request(
            "textDocument/prepareRename",
            at(&fig.skel, pos(LEG, "begin", 0)),
        )
        .await
        .unwrap_err();
    assert_eq!(err.message, "there is no joint name here to rename");

    // Rename from the coordinate file: edits in both files, which then check clean.
    let got = s
        .ok(
            "textDocument/rename",
            rename_params(&fig.coords, pos(LEG_COORDS, "l_knee", 0), "l_kneecap"),
        )
        .await;
    insta::assert_snapshot!("rename", fig.redact(&got));
    let changes = &got["changes"];
    let skel = apply_edits(LEG, &changes[fig.skel.as_str()]);
    let coords = apply_edits(LEG_COORDS, &changes[fig.coords.as_str()]);
    assert_eq!(skel, LEG.replace("l_knee", "l_kneecap"));
    assert_eq!(coords, LEG_COORDS.replace("l_knee", "l_kneecap"));
    assert!(expected_diagnostics(Some(&skel), Some(&coords), false).is_empty());
    assert!(expected_diagnostics(Some(&skel), Some(&coords), true).is_empty());

    // Refused: an existing name, an invalid one, a keyword.
    let mut errors = String::new();
    for new_name in ["l_hip", "pelvis", "2knee", "l-knee", "begin", ""] {
        let err = s
            .request(
                "textDocument/rename",
                rename_params(&fig.skel, pos(LEG, "l_knee", 1), new_name),
            )
            .await
            .unwrap_err();
        assert_eq!(
            err.code,
            tower_lsp_server::jsonrpc::ErrorCode::InvalidParams,
            "{new_name}"
        );
        errors.push_str(&format!("{new_name:?}: {}\n", err.message));
    }
    insta::assert_snapshot!("rename_refused", errors);
    // The same name: nothing to change.
    let got = s
        .ok(
            "textDocument/rename",
            rename_params(&fig.skel, pos(LEG, "l_knee", 1), "l_knee"),
        )
        .await;
    assert_eq!(got["changes"], json!({}));
}

// --- outline --------------------------------------------------------------------------------

/// `name (detail) [kind]` lines, indented by depth.
fn outline(symbols: &Value, depth: usize, out: &mut String) {
    for s in symbols.as_array().unwrap() {
        out.push_str(&format!(
            "{}{} ({}) [kind {}] {}:{}-{}:{}\n",
            "  ".repeat(depth),
            s["name"].as_str().unwrap(),
            s["detail"].as_str().unwrap_or(""),
            s["kind"],
            s["range"]["start"]["line"],
            s["range"]["start"]["character"],
            s["range"]["end"]["line"],
            s["range"]["end"]["character"],
        ));
        if let Some(children) = s.get("children") {
            outline(children, depth + 1, out);
        }
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn document_symbols_are_nested() {
    let (mut s, fig) = leg_server().await;
    let doc =
        |uri: &tower_lsp_server::ls_types::Uri| json!({"textDocument": {"uri": uri.as_str()}});
    let got = s.ok("textDocument/documentSymbol", doc(&fig.skel)).await;
    // body › pelvis › l_hip › l_knee › l_ankle › l_toe
    let body = &got[1];
    assert_eq!(body["name"], "body");
    let pelvis = &body["children"][0];
    assert_eq!(pelvis["name"], "pelvis");
    let l_hip = &pelvis["children"][0];
    assert_eq!(l_hip["name"], "l_hip");
    assert_eq!(l_hip["detail"], "x y z");
    assert_eq!(l_hip["children"][0]["name"], "l_knee");
    assert_eq!(
        l_hip["children"][0]["children"][0]["children"][0]["name"],
        "l_toe"
    );
    assert_eq!(pelvis["children"][1]["name"], "r_hip");
    let mut text = String::new();
    outline(&got, 0, &mut text);
    insta::assert_snapshot!("document_symbols", text);
    let got = s.ok("textDocument/documentSymbol", doc(&fig.coords)).await;
    let mut text = String::new();
    outline(&got, 0, &mut text);
    insta::assert_snapshot!("document_symbols_coords", text);
}

#[tokio::test(flavor = "multi_thread")]
async fn workspace_symbols_cover_open_figures_and_skeletons_on_disk() {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    fig.add(
        "arm.skel",
        "elbow: x 0 150;\nbegin body (shoulder elbow wrist) end\n",
    );
    std::fs::create_dir(fig.dir.path().join("more")).unwrap();
    fig.add("more/neck.skel", "begin body (neck head) end\n");
    let mut s = Server::new();
    s.initialize(&[], Some(fig.dir.path())).await;
    s.open(&fig.skel, LEG).await;
    let got = s.ok("workspace/symbol", json!({"query": "knee"})).await;
    insta::assert_snapshot!("workspace_symbols_knee", fig.redact(&got));
    let got = s.ok("workspace/symbol", json!({"query": ""})).await;
    let mut names: Vec<String> = got
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let uri = s["location"]["uri"].as_str().unwrap();
            format!(
                "{} in {}",
                s["name"].as_str().unwrap(),
                uri.rsplit('/').next().unwrap()
            )
        })
        .collect();
    names.sort();
    insta::assert_snapshot!("workspace_symbols_all", names.join("\n"));
    // Case-insensitive.
    let got = s.ok("workspace/symbol", json!({"query": "ELB"})).await;
    assert_eq!(got.as_array().unwrap().len(), 1);
    assert_eq!(got[0]["containerName"], "shoulder");
}

#[tokio::test(flavor = "multi_thread")]
async fn folding_ranges_for_comments_compounds_and_declarations() {
    let text = format!("/* a comment\n   on two lines */\n{LEG}");
    let fig = Figure::new("leg", &text, Some(LEG_COORDS));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.skel, &text).await;
    let got = s
        .ok(
            "textDocument/foldingRange",
            json!({"textDocument": {"uri": fig.skel.as_str()}}),
        )
        .await;
    insta::assert_snapshot!(
        "folding_ranges",
        serde_json::to_string_pretty(&got).unwrap()
    );
    let kinds: Vec<&str> = got
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["kind"].as_str().unwrap())
        .collect();
    assert!(kinds.contains(&"comment") && kinds.contains(&"region"));
}

#[tokio::test(flavor = "multi_thread")]
async fn selection_ranges_grow_from_the_name_to_the_file() {
    let (mut s, fig) = leg_server().await;
    let got = s
        .ok(
            "textDocument/selectionRange",
            json!({
                "textDocument": {"uri": fig.skel.as_str()},
                "positions": [pos(LEG, "l_ankle", 1), pos(LEG, "-45", 0)],
            }),
        )
        .await;
    // Flatten each chain to the texts it selects.
    let mut out = String::new();
    for chain in got.as_array().unwrap() {
        let mut at = chain;
        while !at.is_null() {
            let r = &at["range"];
            let offset = |p: &Value| {
                let line = p["line"].as_u64().unwrap() as usize;
                let start: usize = LEG.split_inclusive('\n').take(line).map(str::len).sum();
                let col = p["character"].as_u64().unwrap() as usize;
                // These lines are ASCII up to the columns asked.
                start + col
            };
            let (a, b) = (offset(&r["start"]), offset(&r["end"]));
            let shown = LEG[a..b].replace('\n', "⏎");
            let shown: String = shown.chars().take(60).collect();
            out.push_str(&format!("{shown}\n"));
            at = &at["parent"];
        }
        out.push_str("---\n");
    }
    insta::assert_snapshot!("selection_ranges", out);
}

// --- completion -----------------------------------------------------------------------------

fn labels(v: &Value) -> Vec<(String, String)> {
    let mut items: Vec<(String, String)> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|i| {
            (
                i["sortText"].as_str().unwrap().to_string(),
                i["label"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    items.sort();
    items
}

#[tokio::test(flavor = "multi_thread")]
async fn completion_by_context() {
    let text = LEG.replace(
        "l_ankle: x -20 45;",
        "l_ankle: x -20 45;\nr_knee: x 0 150;\nr_ankle: x -20 45 ;\nr_toe: ;",
    );
    let fig = Figure::new("leg", &text, Some(LEG_COORDS));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.skel, &text).await;
    let complete = |p: Value| {
        let mut v = at(&fig.skel, p);
        v["context"] = json!({"triggerKind": 1});
        v
    };
    // In the description: the declared joints not placed yet come first, then keywords.
    let after = text.find("r_knee)").unwrap() + "r_knee".len();
    let got = s
        .ok(
            "textDocument/completion",
            complete(position(&text, after, false)),
        )
        .await;
    let items = labels(&got);
    assert_eq!(
        items,
        [
            ("0r_ankle".to_string(), "r_ankle".to_string()),
            ("0r_toe".to_string(), "r_toe".to_string()),
            ("2begin".to_string(), "begin".to_string()),
            ("2end".to_string(), "end".to_string()),
        ]
    );
    insta::assert_snapshot!(
        "completion_description",
        serde_json::to_string_pretty(&got).unwrap()
    );
    // In a declaration after a whole axis: the other axes.
    let decl = text.find("r_ankle: x -20 45 ").unwrap() + "r_ankle: x -20 45 ".len();
    let got = s
        .ok(
            "textDocument/completion",
            complete(position(&text, decl, false)),
        )
        .await;
    assert_eq!(
        labels(&got),
        [
            ("0y".to_string(), "y".to_string()),
            ("0z".to_string(), "z".to_string())
        ]
    );
    assert_eq!(got[0]["insertText"], "y ");
    // Right after a declaration's name: every axis.
    let decl = text.find("r_toe: ").unwrap() + "r_toe: ".len();
    let got = s
        .ok(
            "textDocument/completion",
            complete(position(&text, decl, false)),
        )
        .await;
    assert_eq!(labels(&got).len(), 3);
    // Between declarations: the keyword that starts the description.
    let between = text.find("\nbegin body").unwrap();
    let got = s
        .ok(
            "textDocument/completion",
            complete(position(&text, between, false)),
        )
        .await;
    assert_eq!(labels(&got), [("1begin".to_string(), "begin".to_string())]);
    // In the coordinate file: placed joints without coordinates, as line starts.
    let coords = LEG_COORDS.replace("l_toe:   0.105 0.000 0.200;\n", "");
    s.open(&fig.coords, &coords).await;
    let mut v = at(&fig.coords, position(&coords, coords.len(), false));
    v["context"] = json!({"triggerKind": 1});
    let got = s.ok("textDocument/completion", v).await;
    assert_eq!(labels(&got), [("0l_toe".to_string(), "l_toe".to_string())]);
    assert_eq!(got[0]["insertText"], "l_toe: ");
}

// --- semantic tokens ------------------------------------------------------------------------

#[tokio::test(flavor = "multi_thread")]
async fn semantic_tokens_decode_to_the_right_kinds() {
    let (mut s, fig) = leg_server().await;
    let init_legend = {
        let mut s2 = Server::new();
        s2.initialize(&[], None).await["capabilities"]["semanticTokensProvider"]["legend"].clone()
    };
    let types: Vec<String> = init_legend["tokenTypes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap().to_string())
        .collect();
    let modifiers: Vec<String> = init_legend["tokenModifiers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap().to_string())
        .collect();
    let got = s
        .ok(
            "textDocument/semanticTokens/full",
            json!({"textDocument": {"uri": fig.skel.as_str()}}),
        )
        .await;
    let data: Vec<u64> = got["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(data.len() % 5, 0);
    // Decode to absolute (line, UTF-16 column), then to the text of each token.
    let lines: Vec<&str> = LEG.split('\n').collect();
    let (mut line, mut col) = (0u64, 0u64);
    let mut decoded = Vec::new();
    for q in data.chunks(5) {
        if q[0] > 0 {
            line += q[0];
            col = q[1];
        } else {
            col += q[1];
        }
        let units: Vec<u16> = lines[line as usize].encode_utf16().collect();
        let token = String::from_utf16(&units[col as usize..(col + q[2]) as usize]).unwrap();
        let mods: Vec<&str> = (0..modifiers.len())
            .filter(|b| q[4] & (1 << b) != 0)
            .map(|b| modifiers[b].as_str())
            .collect();
        decoded.push((token, types[q[3] as usize].clone(), mods.join(",")));
    }
    let find = |t: &str| {
        decoded
            .iter()
            .find(|d| d.0 == t)
            .unwrap_or_else(|| panic!("no token {t}: {decoded:?}"))
            .clone()
    };
    assert_eq!(
        find("/* A leg, with a non-ASCII comment: é𝄞 */"),
        (
            "/* A leg, with a non-ASCII comment: é𝄞 */".into(),
            "comment".into(),
            "".into()
        )
    );
    assert_eq!(
        find("l_hip"),
        ("l_hip".into(), "variable".into(), "declaration".into())
    );
    assert_eq!(find("x"), ("x".into(), "enumMember".into(), "".into()));
    assert_eq!(find("-120"), ("-120".into(), "number".into(), "".into()));
    assert_eq!(find("begin"), ("begin".into(), "keyword".into(), "".into()));
    assert_eq!(
        find("l_toe"),
        ("l_toe".into(), "variable".into(), "readonly".into())
    );
    // After the non-ASCII comment on its line, l_knee's column is in UTF-16 units.
    assert_eq!(
        find("l_knee"),
        ("l_knee".into(), "variable".into(), "declaration".into())
    );
    let text: String = decoded
        .iter()
        .map(|(t, k, m)| format!("{t:12} {k:10} {m}\n"))
        .collect();
    insta::assert_snapshot!("semantic_tokens", text);

    // A comment over several lines is one token per line, columns in UTF-16.
    let multi = "/* one 𝄞\n   twé */ knee: x 0 1;\nbegin body (knee) end\n";
    s.change(&fig.skel, 2, None, multi).await;
    let got = s
        .ok(
            "textDocument/semanticTokens/full",
            json!({"textDocument": {"uri": fig.skel.as_str()}}),
        )
        .await;
    let data: Vec<u64> = got["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(
        &data[..15],
        [
            0, 0, 9, 1, 0, // `/* one 𝄞`: 𝄞 is two units
            1, 0, 9, 1, 0, // `   twé */`
            0, 10, 4, 4, 1, // `knee`, declared
        ]
    );
}

// --- code actions ---------------------------------------------------------------------------

async fn actions(s: &mut Server, uri: &tower_lsp_server::ls_types::Uri, r: Value) -> Value {
    s.ok(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri.as_str()}, "range": r, "context": {"diagnostics": []}}),
    )
    .await
}

fn titles(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|a| a["title"].as_str().unwrap().to_string())
        .collect()
}

#[tokio::test(flavor = "multi_thread")]
async fn code_action_did_you_mean_renames_the_placement() {
    let skel = "l_shoulder: x -180 60 y -90 90 z -30 180;\nl_elbow: x -150 0;\n\nbegin body\n  (l_shoulder l_elbwo l_wrist)\nend\n";
    let fig = Figure::new("arm", skel, None);
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.skel, skel).await;
    let d = s.wait_for_version(&fig.skel, Some(1), T).await;
    assert_eq!(published(&d)[0].0, "W0205");
    let got = actions(&mut s, &fig.skel, range_of(skel, "l_elbow", 0)).await;
    assert_eq!(
        titles(&got),
        ["Rename the placed joint `l_elbwo` to `l_elbow`"]
    );
    assert_eq!(got[0]["kind"], "quickfix");
    assert_eq!(got[0]["isPreferred"], true);
    assert_eq!(got[0]["diagnostics"][0]["code"], "W0205");
    insta::assert_snapshot!("code_action_did_you_mean", fig.redact(&got));
    let fixed = apply_edits(skel, &got[0]["edit"]["changes"][fig.skel.as_str()]);
    assert!(expected_diagnostics(Some(&fixed), None, false).is_empty());
}

#[tokio::test(flavor = "multi_thread")]
async fn code_action_adds_a_missing_coordinate_line_and_fixes_a_misspelt_one() {
    let skel = LEG.replace("(r_hip r_knee)", "(r_hip r_knee r_ankle)");
    let coords = LEG_COORDS.replace("l_toe:", "l_tow:");
    let fig = Figure::new("leg", &skel, Some(&coords));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.coords, &coords).await;
    let d = s.wait_for_version(&fig.coords, Some(1), T).await;
    let codes: Vec<String> = published(&d).into_iter().map(|d| d.0).collect();
    assert_eq!(codes, ["E0301", "E0302", "E0302"]);
    // The end of the file, where E0302 is reported.
    let end = position(&coords, coords.len(), false);
    let got = actions(&mut s, &fig.coords, json!({"start": end, "end": end})).await;
    assert_eq!(
        titles(&got),
        [
            "Add a coordinate line for `l_toe`",
            "Add a coordinate line for `r_ankle`"
        ]
    );
    insta::assert_snapshot!("code_action_missing_coordinates", fig.redact(&got));
    let fixed = apply_edits(&coords, &got[1]["edit"]["changes"][fig.coords.as_str()]);
    assert!(fixed.ends_with("r_ankle: -0.09 0.5 0.01;\n"), "{fixed}");
    // The misspelt line: change it to the placed name.
    let got = actions(&mut s, &fig.coords, range_of(&coords, "l_tow", 0)).await;
    assert_eq!(titles(&got), ["Change to `l_toe`"]);
    let fixed = apply_edits(&coords, &got[0]["edit"]["changes"][fig.coords.as_str()]);
    let left = expected_diagnostics(Some(&skel), Some(&fixed), true);
    assert_eq!(left.len(), 1, "{left:?}"); // r_ankle still has no line
}

#[tokio::test(flavor = "multi_thread")]
async fn code_action_removes_a_duplicate_declaration() {
    let skel = "l_knee: x 0 150;\nl_ankle: x -20 45;\nl_knee: x 0 140;\n\nbegin body\n  (l_hip l_knee l_ankle)\nend\n";
    let fig = Figure::new("dup", skel, None);
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.skel, skel).await;
    let got = actions(&mut s, &fig.skel, range_of(skel, "l_knee", 1)).await;
    assert_eq!(titles(&got), ["Remove the duplicate"]);
    assert_eq!(got[0]["diagnostics"][0]["code"], "E0108");
    let fixed = apply_edits(skel, &got[0]["edit"]["changes"][fig.skel.as_str()]);
    assert_eq!(fixed, skel.replace("l_knee: x 0 140;\n", ""));
    assert!(expected_diagnostics(Some(&fixed), None, false).is_empty());
}

#[tokio::test(flavor = "multi_thread")]
async fn code_action_declares_a_rigid_joint() {
    let (mut s, fig) = leg_server().await;
    let got = actions(&mut s, &fig.skel, range_of(LEG, "l_toe", 0)).await;
    assert_eq!(
        titles(&got),
        ["Declare `l_toe` with an axis (it is rigid now)"]
    );
    assert_eq!(got[0]["kind"], "refactor");
    let fixed = apply_edits(LEG, &got[0]["edit"]["changes"][fig.skel.as_str()]);
    assert!(
        fixed.contains("l_ankle: x -20 45;\nl_toe: x -90 90;\n"),
        "{fixed}"
    );
    let checked = skel_model::check_skeleton(&fixed, skel_diagnostics::FileId(0));
    assert!(checked.diagnostics.is_empty());
    let toe = checked.figure.joint("l_toe").unwrap();
    assert!(!checked.figure.is_rigid(toe));
    // A declared joint gets no such action.
    let got = actions(&mut s, &fig.skel, range_of(LEG, "l_knee", 1)).await;
    assert_eq!(got, json!([]));
}

/// A document whose URI has neither extension (an editor's untitled buffer in skel mode) is
/// a skeleton on its own: it gets diagnostics and features.
#[tokio::test(flavor = "multi_thread")]
async fn an_untitled_document_is_a_skeleton() {
    let mut s = Server::new();
    s.initialize(&[], None).await;
    let uri: tower_lsp_server::ls_types::Uri = "untitled:Untitled-1".parse().unwrap();
    let text = "knee: w 0 150;\nbegin body (hip knee) end\n";
    s.open(&uri, text).await;
    let d = s.wait_for_version(&uri, Some(1), T).await;
    assert_eq!(published(&d), expected_diagnostics(Some(text), None, false));
    assert!(!d.diagnostics.is_empty());
    let h = s
        .ok("textDocument/hover", at(&uri, pos(text, "knee", 1)))
        .await;
    assert!(h["contents"]["value"]
        .as_str()
        .unwrap()
        .contains("attached to `hip`"));
}

/// Workspace symbols come from the command line's folder walker (docs/files.md): what
/// `.gitignore` ignores, hidden folders, `target/` and `node_modules/` are not searched,
/// and a link back up the tree is not walked again.
#[tokio::test(flavor = "multi_thread")]
async fn workspace_symbols_skip_what_the_folder_walker_skips() {
    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    let root = fig.dir.path();
    std::fs::create_dir(root.join(".git")).unwrap();
    fig.add(".gitignore", "ignored/\n");
    for dir in ["ignored", "target", "node_modules", ".hidden", "more"] {
        std::fs::create_dir(root.join(dir)).unwrap();
        fig.add(&format!("{dir}/x.skel"), "begin body (neck head) end\n");
    }
    std::os::unix::fs::symlink("..", root.join("more/loop")).unwrap();
    let mut s = Server::new();
    s.initialize(&[], Some(root)).await;
    let got = s.ok("workspace/symbol", json!({"query": "neck"})).await;
    let found: Vec<&str> = got
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["location"]["uri"].as_str().unwrap())
        .collect();
    assert_eq!(found.len(), 1, "only more/x.skel, once: {found:?}");
    assert!(found[0].ends_with("/more/x.skel"), "{found:?}");
}
