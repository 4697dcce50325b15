//! The suite stands alone and cannot fail by chance (issue 13 items 17 and 18):
//! - no file of the repository (code, scripts, manifests, docs) reads or names the team's
//!   shared folder beside it; the samples tests need are copied in (`tests/data/`, with
//!   their terms);
//! - every property test takes its configuration from `skel_testkit::property_config` (a
//!   fixed seed) and is listed in `scripts/soak.sh`, which runs them from random seeds;
//! - every fuzz target is run by `scripts/fuzz.sh`.

use std::path::{Path, PathBuf};

/// Folders that are not the repository's own text: build output, npm installs, git, fuzzing
/// corpora and artifacts (generated).
const SKIPPED: &[&str] = &["target", "node_modules", ".git", "corpus", "artifacts"];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let path = entry.path();
            let kind = entry.file_type().unwrap();
            let name = entry.file_name();
            if kind.is_dir() && !SKIPPED.iter().any(|s| name == *s) {
                stack.push(path);
            } else if kind.is_file() {
                found.push(path);
            }
        }
    }
    found.sort();
    found
}

fn relative(path: &Path) -> String {
    path.strip_prefix(root()).unwrap().display().to_string()
}

#[test]
fn nothing_reads_the_shared_folder_beside_the_repository() {
    // Built at run time, so that this file does not match itself.
    let needles = [["..", "shared"].join("/"), ["shared", "data"].join("/")];
    let offenders: Vec<String> = files_under(root())
        .into_iter()
        .filter_map(|path| {
            let text = std::fs::read_to_string(&path).ok()?;
            let hit = needles.iter().any(|n| text.contains(n.as_str()));
            hit.then(|| relative(&path))
        })
        .collect();
    assert!(
        offenders.is_empty(),
        "these files name the shared folder: {offenders:?}"
    );
}

#[test]
fn the_motion_capture_samples_are_in_the_repository_with_their_terms() {
    for name in ["11.asf", "11_01.amc", "sinusoidal.bvh", "README.md"] {
        assert!(
            skel_testkit::mocap_path(name).is_file(),
            "tests/data/mocap/{name}"
        );
    }
    let terms = skel_testkit::mocap_text("README.md");
    assert!(terms.contains("CMU's terms"), "{terms}");
    // The AMC keeps its CRLF line endings (the importer's tests depend on them).
    assert!(skel_testkit::mocap_text("11_01.amc").contains("\r\n"));
}

/// The Rust test files of the workspace that hold property tests, as `package test`
/// (`tests/x.rs` of the root package is `skel x`).
fn property_test_targets() -> Vec<(String, String)> {
    let mut found = Vec::new();
    let marker = ["proptest", "!"].concat();
    for path in files_under(root()) {
        let under_tests = path.parent().is_some_and(|p| p.ends_with("tests"));
        let this_file = path.ends_with(file!());
        if !under_tests || this_file || path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        if !text.contains(&marker) {
            continue;
        }
        let blocks = text.matches(&marker).count();
        let configured = text.matches("skel_testkit::property_config(").count();
        assert_eq!(
            configured,
            blocks,
            "{}: every proptest! block takes #![proptest_config(skel_testkit::property_config(N))]",
            relative(&path)
        );
        let test = path.file_stem().unwrap().to_str().unwrap().to_string();
        let crate_dir = path.parent().unwrap().parent().unwrap();
        let package = if crate_dir == root() {
            "skel".to_string()
        } else {
            crate_dir.file_name().unwrap().to_str().unwrap().to_string()
        };
        found.push((package, test));
    }
    found
}

#[test]
fn every_property_test_has_a_fixed_seed_and_is_soaked() {
    let soak = std::fs::read_to_string(root().join("scripts/soak.sh")).unwrap();
    let targets = property_test_targets();
    assert!(targets.len() >= 7, "{targets:?}");
    for (package, test) in &targets {
        assert!(
            soak.contains(&format!("\"{package} {test}\"")),
            "scripts/soak.sh does not run {package}'s property tests in tests/{test}.rs"
        );
    }
    let test_sh = std::fs::read_to_string(root().join("scripts/test.sh")).unwrap();
    assert!(
        !test_sh.contains("soak.sh") && !test_sh.contains("fuzz.sh"),
        "the soak and the fuzzing are not part of the test command"
    );
}
