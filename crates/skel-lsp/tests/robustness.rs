//! The server under abuse: random edit sequences, files deleted under it, a 10 MB document,
//! malformed and out-of-place requests. It must never crash or hang, its view of a document
//! must be the text the client has, and it must keep answering.

// It reports what it measured on stderr (`--nocapture`); the print lints are for libraries.
#![allow(clippy::print_stderr)]

mod common;

use common::*;
use serde_json::{json, Value};
use std::time::{Duration, Instant};
use tower_lsp_server::jsonrpc::ErrorCode;

const LEG: &str = "/* A leg: é𝄞 */
l_hip: x -120 30 y -45 45 z -30 45;
l_knee: x 0 150;
l_ankle: x -20 45;

begin body
  begin pelvis
    (l_hip l_knee l_ankle l_toe)
    (r_hip r_knee)
  end
end
";

const LEG_COORDS: &str = "body: 0 1 0;
pelvis: 0 0.97 0;
l_hip: 0.09 0.92 0;
l_knee: 0.09 0.5 0.01;
l_ankle: 0.09 0.08 0;
l_toe: 0.105 0 0.2;
r_hip: -0.09 0.92 0;
r_knee: -0.09 0.5 0.01;
";

const T: Duration = TIMEOUT;

/// Pieces random edits insert: names, structure, comments, numbers, non-ASCII text.
const SNIPPETS: &[&str] = &[
    "l_knee",
    "r_toe",
    "body",
    "pelvis ",
    " ",
    "\n",
    "(",
    ")",
    "begin ",
    " end",
    ";",
    ":",
    "x -90 90",
    "y 0 45;",
    "/*",
    "*/",
    "é",
    "𝄞",
    "1.5",
    "\t",
    "knee: z -5 5;\n",
    "ß∂",
];

/// A char boundary of `text`, at random.
fn boundary(rng: &mut Rng, text: &str) -> usize {
    let mut at = rng.below(text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

/// One random content change: `(byte range or None for the whole text, new text)`.
fn random_change(rng: &mut Rng, text: &str) -> (Option<(usize, usize)>, String) {
    let snippet = |rng: &mut Rng| SNIPPETS[rng.below(SNIPPETS.len())].to_string();
    match rng.below(100) {
        0 => (None, format!("{}{}", LEG, snippet(rng))),
        1..=45 => {
            let at = boundary(rng, text);
            (Some((at, at)), snippet(rng))
        }
        46..=75 => {
            let s = boundary(rng, text);
            let mut e = (s + 1 + rng.below(20)).min(text.len());
            while !text.is_char_boundary(e) {
                e += 1;
            }
            (Some((s, e)), String::new())
        }
        _ => {
            let s = boundary(rng, text);
            let mut e = (s + rng.below(8)).min(text.len());
            while !text.is_char_boundary(e) {
                e += 1;
            }
            (Some((s, e)), snippet(rng))
        }
    }
}

/// The last diagnostics published for a document once the server has been quiet for a
/// moment.
async fn settled(
    s: &mut Server,
    uri: &tower_lsp_server::ls_types::Uri,
) -> Vec<(String, String, Value)> {
    published(&s.settled(uri, Duration::from_millis(60)).await)
}

/// Random edit sequences (several content changes per notification, non-ASCII text, both
/// encodings) through didChange: after each batch, the diagnostics the server publishes for
/// the skeleton and for its coordinate file on disk are `skel_model`'s for the text obtained
/// by applying the same edits locally.
#[tokio::test(flavor = "multi_thread")]
async fn random_edits_give_the_locally_edited_text() {
    for (seed, utf8) in [(1u64, false), (2, false), (3, true)] {
        let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
        let mut s = Server::new();
        s.initialize(if utf8 { &["utf-8"] } else { &[] }, None)
            .await;
        s.open(&fig.skel, LEG).await;
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ seed);
        let mut text = LEG.to_string();
        let mut version = 1;
        for _batch in 0..10 {
            s.drain_diagnostics();
            for _ in 0..10 {
                version += 1;
                let mut changes = Vec::new();
                for _ in 0..1 + rng.below(3) {
                    let (r, new_text) = random_change(&mut rng, &text);
                    let mut change = json!({ "text": new_text });
                    if let Some((a, b)) = r {
                        change["range"] = range(&text, a, b, utf8);
                    }
                    apply_locally(&mut text, r, &new_text);
                    changes.push(change);
                }
                s.notify(
                    "textDocument/didChange",
                    json!({
                        "textDocument": { "uri": fig.skel.as_str(), "version": version },
                        "contentChanges": changes,
                    }),
                )
                .await;
            }
            let got = s.wait_for_version(&fig.skel, Some(version), T).await;
            assert_eq!(
                published(&got),
                expected_diagnostics_in(Some(&text), Some(LEG_COORDS), false, utf8),
                "seed {seed}, version {version}, text:\n{text}"
            );
            // The positions are in the negotiated encoding.
            for d in &got.diagnostics {
                let line = text
                    .split('\n')
                    .nth(d.range.start.line as usize)
                    .unwrap_or("");
                let width = if utf8 {
                    line.len()
                } else {
                    line.encode_utf16().count()
                };
                assert!(d.range.start.character as usize <= width);
            }
            assert_eq!(
                settled(&mut s, &fig.coords).await,
                expected_diagnostics_in(Some(&text), Some(LEG_COORDS), true, utf8),
                "seed {seed}, version {version} (coords), text:\n{text}"
            );
        }
        // The server still answers, on the text it has.
        let symbols = s
            .ok(
                "textDocument/documentSymbol",
                json!({"textDocument": {"uri": fig.skel.as_str()}}),
            )
            .await;
        assert!(symbols.is_array() || symbols.is_null());
    }
}

/// The coordinate file beside an open skeleton is deleted, then created again, then changed
/// on disk; each time the client reports it (didChangeWatchedFiles). Then the skeleton beside
/// an open coordinate file is deleted.
#[tokio::test(flavor = "multi_thread")]
async fn paired_files_deleted_and_recreated_on_disk() {
    let bad_coords = LEG_COORDS.replace("l_toe:", "l_tow:");
    let fig = Figure::new("leg", LEG, Some(&bad_coords));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    s.open(&fig.skel, LEG).await;
    s.wait_for_version(&fig.skel, Some(1), T).await;
    let got = s.wait_for_version(&fig.coords, None, T).await;
    assert_eq!(
        published(&got),
        expected_diagnostics(Some(LEG), Some(&bad_coords), true)
    );
    assert_eq!(got.diagnostics.len(), 2);

    let watched = |uri: &tower_lsp_server::ls_types::Uri, typ: u32| json!({"changes": [{"uri": uri.as_str(), "type": typ}]});
    // Deleted (3): no coordinates any more; the skeleton is re-checked without them and the
    // deleted file's problems are withdrawn.
    std::fs::remove_file(&fig.coords_path).unwrap();
    s.notify("workspace/didChangeWatchedFiles", watched(&fig.coords, 3))
        .await;
    let got = s.wait_for_diagnostics(&fig.coords, T).await;
    assert!(got.diagnostics.is_empty(), "{:?}", got.diagnostics);
    let got = s.wait_for_diagnostics(&fig.skel, T).await;
    assert_eq!(
        published(&got),
        expected_diagnostics(Some(LEG), None, false)
    );
    // The features still work without the pair.
    let h = s
        .ok("textDocument/hover", at(&fig.skel, pos(LEG, "l_knee", 1)))
        .await;
    let md = h["contents"]["value"].as_str().unwrap();
    assert!(!md.contains("initial position"), "{md}");

    // Created (1), clean.
    std::fs::write(&fig.coords_path, LEG_COORDS).unwrap();
    s.notify("workspace/didChangeWatchedFiles", watched(&fig.coords, 1))
        .await;
    let got = s.wait_for_version(&fig.coords, None, T).await;
    assert!(got.diagnostics.is_empty());
    let h = s
        .ok("textDocument/hover", at(&fig.skel, pos(LEG, "l_knee", 1)))
        .await;
    assert!(h["contents"]["value"]
        .as_str()
        .unwrap()
        .contains("initial position: (0.09, 0.5, 0.01)"));

    // Changed (2): a line removed.
    let fewer = LEG_COORDS.replace("r_knee: -0.09 0.5 0.01;\n", "");
    std::fs::write(&fig.coords_path, &fewer).unwrap();
    s.notify("workspace/didChangeWatchedFiles", watched(&fig.coords, 2))
        .await;
    let got = s.wait_for_version(&fig.coords, None, T).await;
    assert_eq!(
        published(&got),
        expected_diagnostics(Some(LEG), Some(&fewer), true)
    );
    assert_eq!(got.diagnostics.len(), 1);

    // Now the other way round: only the coordinate file open, its skeleton deleted.
    s.close(&fig.skel).await;
    s.open(&fig.coords, &fewer).await;
    s.wait_for_version(&fig.coords, Some(1), T).await;
    std::fs::remove_file(&fig.skel_path).unwrap();
    s.notify("workspace/didChangeWatchedFiles", watched(&fig.skel, 3))
        .await;
    let got = s.wait_for_diagnostics(&fig.skel, T).await;
    assert!(got.diagnostics.is_empty());
    let got = s.wait_for_version(&fig.coords, Some(1), T).await;
    assert_eq!(
        published(&got),
        expected_diagnostics(None, Some(&fewer), true)
    );
    let h = s
        .ok(
            "textDocument/hover",
            at(&fig.coords, pos(&fewer, "l_knee", 0)),
        )
        .await;
    assert!(h["contents"]["value"]
        .as_str()
        .unwrap()
        .contains("not a joint of this figure"));
    // A change notice for a file that never existed, and an empty one.
    let ghost = fig.dir.path().join("ghost.skel");
    let ghost = tower_lsp_server::ls_types::Uri::from_file_path(ghost).unwrap();
    s.notify("workspace/didChangeWatchedFiles", watched(&ghost, 3))
        .await;
    s.notify("workspace/didChangeWatchedFiles", json!({"changes": []}))
        .await;
    let h = s
        .ok(
            "textDocument/hover",
            at(&fig.coords, pos(&fewer, "l_knee", 0)),
        )
        .await;
    assert!(h.is_object());
}

/// Closing a document withdraws its problems; if its pair is still open, the pair is
/// re-checked against the file on disk, which is then listed as the pair of an open file;
/// once nothing of the figure is open, nothing of it is listed.
#[tokio::test(flavor = "multi_thread")]
async fn closing_withdraws_problems() {
    // On disk, the skeleton declares a joint it never places (W0205).
    let on_disk = LEG.replace(
        "l_ankle: x -20 45;",
        "l_ankle: x -20 45;\nr_ankle: x -20 45;",
    );
    let fig = Figure::new("leg", &on_disk, Some(LEG_COORDS));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    // In the editor it places r_ankle, which has no coordinates: E0302 in the coords.
    let edited = on_disk.replace("(r_hip r_knee)", "(r_hip r_knee r_ankle)");
    s.open(&fig.coords, LEG_COORDS).await;
    s.open(&fig.skel, &edited).await;
    let got = s
        .wait_until(&fig.coords, T, |p| !p.diagnostics.is_empty())
        .await;
    assert_eq!(published(&got)[0].0, "E0302");
    // Closed without saving: the coordinate file is checked against the skeleton on disk
    // again, and is clean; the skeleton on disk, the pair of an open file, has its warning.
    s.close(&fig.skel).await;
    let got = s.wait_for_diagnostics(&fig.skel, T).await;
    assert!(got.diagnostics.is_empty(), "closing withdraws first");
    assert_eq!(
        settled(&mut s, &fig.skel).await,
        expected_diagnostics(Some(&on_disk), Some(LEG_COORDS), false)
    );
    let got = s.wait_until(&fig.coords, T, |p| p.version == Some(1)).await;
    assert!(got.diagnostics.is_empty(), "{:?}", got.diagnostics);
    // Closing the last document of the figure withdraws everything, for good.
    s.close(&fig.coords).await;
    assert!(settled(&mut s, &fig.coords).await.is_empty());
    assert!(settled(&mut s, &fig.skel).await.is_empty());
}

/// A 10 MB skeleton (generated, 250 000 joints) with its coordinate file on disk opens and
/// gets its diagnostics in bounded time; hover and an edit stay quick.
#[tokio::test(flavor = "multi_thread")]
async fn a_ten_megabyte_document() {
    let g = skel_gen::skeleton(250_000, 5);
    assert!(g.skel.len() >= 10_000_000, "{} bytes", g.skel.len());
    let fig = Figure::new("big", &g.skel, Some(&g.coords));
    let mut s = Server::new();
    s.initialize(&[], None).await;
    let start = Instant::now();
    s.open(&fig.skel, &g.skel).await;
    let got = s.wait_for_version(&fig.skel, Some(1), T).await;
    let open = start.elapsed();
    assert!(got.diagnostics.is_empty(), "{:?}", &got.diagnostics[..1]);
    let coords = s.wait_for_version(&fig.coords, None, T).await;
    assert!(coords.diagnostics.is_empty());
    eprintln!("10 MB document: diagnostics {open:?} after didOpen");
    assert!(open < Duration::from_secs(15), "{open:?}");

    // Hover on the last joint of the description.
    let last = g.joints.last().unwrap().name.clone();
    let at_last = g.skel.rfind(&last).unwrap();
    let params = at(&fig.skel, position(&g.skel, at_last, false));
    let start = Instant::now();
    let h = s.ok("textDocument/hover", params).await;
    eprintln!("10 MB document: hover {:?}", start.elapsed());
    assert!(h["contents"]["value"]
        .as_str()
        .unwrap()
        .contains(&format!("**{last}**")));

    // Break the last placement by an edit at the end, get the warning.
    let r = range(&g.skel, at_last, at_last + last.len(), false);
    let start = Instant::now();
    s.change(&fig.skel, 2, Some(r), "zz_new").await;
    let got = s.wait_for_version(&fig.skel, Some(2), T).await;
    eprintln!(
        "10 MB document: diagnostics {:?} after didChange",
        start.elapsed()
    );
    let mut text = g.skel.clone();
    text.replace_range(at_last..at_last + last.len(), "zz_new");
    assert_eq!(
        published(&got),
        expected_diagnostics(Some(&text), Some(&g.coords), false)
    );
}

/// Wrong parameters, unknown methods, positions past the end, documents never opened,
/// requests before `initialize` and after `shutdown`: errors or nulls, never a crash, and
/// the server answers correctly afterwards.
#[tokio::test(flavor = "multi_thread")]
async fn malformed_requests_get_errors_and_the_server_keeps_answering() {
    // Before initialize.
    let mut s = Server::new();
    let err = s
        .request(
            "textDocument/hover",
            at(
                &"file:///a.skel".parse().unwrap(),
                json!({"line": 0, "character": 0}),
            ),
        )
        .await
        .unwrap_err();
    assert_eq!(err.code, ErrorCode::ServerError(-32002));

    let fig = Figure::new("leg", LEG, Some(LEG_COORDS));
    s.initialize(&[], None).await;
    // A second initialize is refused.
    let err = s
        .request("initialize", json!({"capabilities": {}}))
        .await
        .unwrap_err();
    assert_eq!(err.code, ErrorCode::InvalidRequest);
    s.open(&fig.skel, LEG).await;

    let mut log = String::new();
    let mut record = |what: &str, r: &Result<Value, tower_lsp_server::jsonrpc::Error>| {
        let shown = match r {
            Ok(v) => format!("ok {}", fig.redact(v).lines().next().unwrap_or("")),
            Err(e) => format!("error {} ({})", e.code.code(), e.message),
        };
        log.push_str(&format!("{what}: {shown}\n"));
    };

    // Wrong parameters.
    for (what, method, params) in [
        (
            "hover without a position",
            "textDocument/hover",
            json!({"textDocument": {"uri": fig.skel.as_str()}}),
        ),
        ("hover with a string", "textDocument/hover", json!("hello")),
        ("hover with no params", "textDocument/hover", Value::Null),
        (
            "a negative line",
            "textDocument/hover",
            at(&fig.skel, json!({"line": -1, "character": 0})),
        ),
        (
            "a URI that is not one",
            "textDocument/hover",
            json!({"textDocument": {"uri": "not a uri"}, "position": {"line": 0, "character": 0}}),
        ),
        (
            "rename without a new name",
            "textDocument/rename",
            at(&fig.skel, pos(LEG, "l_knee", 1)),
        ),
        (
            "formatting without options",
            "textDocument/formatting",
            json!({"textDocument": {"uri": fig.skel.as_str()}}),
        ),
    ] {
        let r = s.request(method, params).await;
        let e = r.as_ref().expect_err(what);
        assert_eq!(e.code, ErrorCode::InvalidParams, "{what}");
        record(what, &r);
    }
    // Unknown methods.
    let r = s.request("textDocument/frobnicate", json!({})).await;
    assert_eq!(r.as_ref().unwrap_err().code, ErrorCode::MethodNotFound);
    record("an unknown method", &r);
    s.notify("custom/somethingElse", json!({"a": 1})).await;
    s.notify("textDocument/didChange", json!({"nonsense": true}))
        .await;
    s.notify("$/setTrace", json!({"value": "verbose"})).await;

    // Positions past the end, on an open document and its pair on disk.
    let far = json!({"line": 10_000, "character": 10_000});
    let past_line = json!({"line": 2, "character": 10_000});
    for uri in [&fig.skel, &fig.coords] {
        for p in [&far, &past_line] {
            for method in [
                "textDocument/hover",
                "textDocument/definition",
                "textDocument/documentHighlight",
                "textDocument/completion",
            ] {
                let r = s.request(method, at(uri, p.clone())).await;
                assert!(r.is_ok(), "{method} at {p}: {r:?}");
            }
            let mut refs = at(uri, p.clone());
            refs["context"] = json!({"includeDeclaration": true});
            assert!(s.request("textDocument/references", refs).await.is_ok());
            let r = s
                .request(
                    "textDocument/selectionRange",
                    json!({"textDocument": {"uri": uri.as_str()}, "positions": [p]}),
                )
                .await;
            assert!(r.is_ok(), "{r:?}");
            let r = s
                .request(
                    "textDocument/codeAction",
                    json!({"textDocument": {"uri": uri.as_str()}, "range": {"start": p, "end": far}, "context": {"diagnostics": []}}),
                )
                .await;
            assert!(r.is_ok(), "{r:?}");
            // Reversed and past-the-end ranges for range formatting.
            for (a, b) in [
                (p, &json!({"line": 0, "character": 0})),
                (&json!({"line": 0, "character": 0}), p),
            ] {
                let r = s
                    .request(
                        "textDocument/rangeFormatting",
                        json!({"textDocument": {"uri": uri.as_str()}, "range": {"start": a, "end": b}, "options": {"tabSize": 2, "insertSpaces": true}}),
                    )
                    .await;
                assert!(r.is_ok(), "{r:?}");
            }
        }
    }
    let r = s
        .request("textDocument/prepareRename", at(&fig.skel, far.clone()))
        .await;
    record("prepareRename past the end", &r);
    let mut rename = at(&fig.skel, far.clone());
    rename["newName"] = json!("x_new");
    let r = s.request("textDocument/rename", rename).await;
    record("rename past the end", &r);

    // A document never opened and not on disk: nulls and empty lists, or a refusal.
    let ghost: tower_lsp_server::ls_types::Uri =
        Uri::from_file_path(fig.dir.path().join("ghost.skel")).unwrap();
    let zero = json!({"line": 0, "character": 0});
    for method in [
        "textDocument/hover",
        "textDocument/definition",
        "textDocument/documentHighlight",
        "textDocument/completion",
        "textDocument/prepareRename",
    ] {
        let r = s.request(method, at(&ghost, zero.clone())).await;
        record(&format!("{method} on a ghost"), &r);
    }
    for method in [
        "textDocument/documentSymbol",
        "textDocument/foldingRange",
        "textDocument/semanticTokens/full",
    ] {
        let r = s
            .request(method, json!({"textDocument": {"uri": ghost.as_str()}}))
            .await;
        assert!(r.is_ok(), "{method}: {r:?}");
        record(&format!("{method} on a ghost"), &r);
    }
    let r = s
        .request(
            "textDocument/formatting",
            json!({"textDocument": {"uri": ghost.as_str()}, "options": {"tabSize": 2, "insertSpaces": true}}),
        )
        .await;
    assert_eq!(r, Ok(Value::Null));
    // Notifications about it.
    s.change(&ghost, 2, None, "begin body end").await;
    s.close(&ghost).await;
    s.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": ghost.as_str()}}),
    )
    .await;

    // Changes with ranges past the end and reversed: clamped, as applied locally here.
    let mut text = LEG.to_string();
    s.change(
        &fig.skel,
        2,
        Some(json!({"start": far, "end": far})),
        "\n/* tail */",
    )
    .await;
    text.push_str("\n/* tail */");
    let second = LEG.find("l_knee").unwrap();
    let p = position(&text, second, false);
    s.change(
        &fig.skel,
        3,
        Some(json!({"start": p, "end": {"line": 0, "character": 0}})),
        "r_",
    )
    .await;
    text.insert_str(second, "r_");
    let got = s.wait_for_version(&fig.skel, Some(3), T).await;
    assert_eq!(
        published(&got),
        expected_diagnostics(Some(&text), Some(LEG_COORDS), false)
    );
    // The server keeps answering, correctly.
    let h = s
        .ok(
            "textDocument/hover",
            at(&fig.skel, pos(&text, "r_l_knee", 0)),
        )
        .await;
    assert!(h["contents"]["value"]
        .as_str()
        .unwrap()
        .contains("**r_l_knee**"));
    insta::assert_snapshot!("malformed_requests", log);

    // After shutdown: requests are refused, and exit ends the service.
    assert_eq!(s.request("shutdown", Value::Null).await, Ok(Value::Null));
    let err = s
        .request("textDocument/hover", at(&fig.skel, zero.clone()))
        .await
        .unwrap_err();
    assert_eq!(err.code, ErrorCode::InvalidRequest);
    s.notify("exit", Value::Null).await;
}

use tower_lsp_server::ls_types::Uri;
