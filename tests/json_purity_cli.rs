//! `--message-format json` writes one JSON document and nothing else on its stream, with the
//! files that cannot be read (E0901) inside it, on standard error, as every command's
//! diagnostics. (Issue 13, items 11 and 12.)

mod common;
use common::{skelsim, ROOT};
use std::path::Path;

/// The whole of `text` as one JSON value, and the codes of its diagnostics.
fn one_document(text: &[u8]) -> Vec<String> {
    let text = std::str::from_utf8(text).unwrap();
    let value: serde_json::Value = serde_json::from_str(text)
        .unwrap_or_else(|e| panic!("not one JSON document ({e}):\n{text}"));
    value["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["code"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn check_reports_a_missing_file_inside_the_document() {
    let run = skelsim()
        .args(["check", "nope.skel", "--message-format", "json"])
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert_eq!(one_document(&run.stderr), ["E0901"]);
    assert!(
        run.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&run.stdout)
    );
}

#[test]
fn run_writes_only_the_document_for_a_missing_script_figure_or_a_bad_script() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.moves");
    std::fs::write(&bad, "wiggle\n").unwrap();
    for (args, code, expected) in [
        (vec!["human", "nope.moves"], 2, "E0901"),
        (vec!["nope.skel", "nope.moves"], 2, "E0901"),
        (vec!["human", bad.to_str().unwrap()], 1, "E0407"),
    ] {
        let run = skelsim()
            .arg("run")
            .args(&args)
            .args(["--message-format", "json", "-o"])
            .arg(dir.path().join("out.json"))
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(code), "{args:?}");
        assert_eq!(one_document(&run.stderr), [expected], "{args:?}");
        assert!(run.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn import_writes_only_the_document_for_a_missing_file_or_bad_sources() {
    let dir = tempfile::tempdir().unwrap();
    let mismatch = Path::new(ROOT).join("tests/fixtures/diagnostics/channel-count-mismatch.bvh");
    for (input, code, expected) in [
        (Path::new("nope.bvh").to_path_buf(), 2, "E0901"),
        (mismatch, 1, "E0611"),
    ] {
        let run = skelsim()
            .arg("import")
            .arg(&input)
            .arg("-o")
            .arg(dir.path())
            .args(["--message-format", "json"])
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(code), "{input:?}");
        assert!(
            one_document(&run.stderr).contains(&expected.to_string()),
            "{input:?}"
        );
    }
}

#[test]
fn an_unreadable_file_counts_in_the_human_summary() {
    // `check --coords DIR` used to print E0901 and then "0 errors".
    let dir = tempfile::tempdir().unwrap();
    let run = skelsim()
        .arg("check")
        .arg(Path::new(ROOT).join("skeletons/human.skel"))
        .arg("--coords")
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("error[E0901]: cannot read"), "{stderr}");
    assert!(stderr.contains(": 1 error, "), "{stderr}");
}
