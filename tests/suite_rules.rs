//! The suite stands alone and cannot fail by chance (issue 13 items 17 and 18):
//! - no file of the repository (code, scripts, manifests, docs) reads or names the team's
//!   shared folder beside it; the samples tests need are copied in (`tests/data/`, with
//!   their terms);
//! - every property test takes its configuration from `skel_testkit::property_config` (a
//!   fixed seed) and is listed in `scripts/soak.sh`, which runs them from random seeds;
//! - every fuzz target is built, seeded and run by `scripts/fuzz.sh`, outside the main
//!   workspace.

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

/// The test targets of the workspace that hold property tests (a `proptest!` block or a
/// proptest `TestRunner`), as scripts/soak.sh names them: `package --test NAME` for
/// `crates/package/tests/NAME.rs` (`skel --test NAME` for the root's `tests/NAME.rs`),
/// `package --lib` for a unit test in `crates/package/src/`. Each block or runner must take
/// `skel_testkit::property_config`.
fn property_test_targets() -> Vec<String> {
    let markers = [
        ["proptest", "!"].concat(),
        ["TestRunner", "::new("].concat(),
    ];
    let config = ["skel_testkit::", "property_config("].concat();
    let mut found = Vec::new();
    for path in files_under(root()) {
        let rel = relative(&path);
        if path.extension().is_none_or(|e| e != "rs") || path.ends_with(file!()) {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let blocks: usize = markers
            .iter()
            .map(|m| text.matches(m.as_str()).count())
            .sum();
        if blocks == 0 {
            continue;
        }
        assert_eq!(
            text.matches(config.as_str()).count(),
            blocks,
            "{rel}: every property test takes its configuration from {config}N)"
        );
        let parts: Vec<&str> = rel.split('/').collect();
        let target = match parts.as_slice() {
            ["tests", name] => format!("skel --test {}", name.trim_end_matches(".rs")),
            ["crates", package, "tests", name] => {
                format!("{package} --test {}", name.trim_end_matches(".rs"))
            }
            ["crates", package, "src", ..] => format!("{package} --lib"),
            _ => panic!("{rel}: property tests outside a test target soak.sh knows how to run"),
        };
        if !found.contains(&target) {
            found.push(target);
        }
    }
    found
}

#[test]
fn every_property_test_has_a_fixed_seed_and_is_soaked() {
    let soak = std::fs::read_to_string(root().join("scripts/soak.sh")).unwrap();
    let targets = property_test_targets();
    assert!(targets.len() >= 8, "{targets:?}");
    for target in &targets {
        assert!(
            soak.contains(&format!("\"{target}\"")),
            "scripts/soak.sh does not run the property tests of `{target}`"
        );
    }
    let test_sh = std::fs::read_to_string(root().join("scripts/test.sh")).unwrap();
    let runs = |script: &str| {
        test_sh
            .lines()
            .any(|l| !l.trim_start().starts_with('#') && l.contains(script))
    };
    assert!(
        !runs("soak.sh") && !runs("fuzz.sh") && !runs("cargo fuzz") && !runs("+nightly"),
        "the soak and the fuzzing are not part of the test command"
    );
}

/// The fuzz targets in `fuzz/fuzz_targets/`, by name.
fn fuzz_targets() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("fuzz/fuzz_targets"))
        .expect("fuzz/fuzz_targets")
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            name.strip_suffix(".rs").map(str::to_string)
        })
        .collect();
    names.sort();
    names
}

#[test]
fn every_fuzz_target_is_built_and_run_by_the_fuzz_script() {
    let targets = fuzz_targets();
    assert!(targets.len() >= 5, "{targets:?}");
    let manifest = std::fs::read_to_string(root().join("fuzz/Cargo.toml")).unwrap();
    let script = std::fs::read_to_string(root().join("scripts/fuzz.sh")).unwrap();
    let default_run = script
        .lines()
        .find_map(|l| l.trim().strip_prefix("((${#targets[@]})) || targets=("))
        .expect("scripts/fuzz.sh names the targets it runs by default");
    for t in &targets {
        assert!(
            manifest.contains(&format!("name = \"{t}\"\npath = \"fuzz_targets/{t}.rs\"")),
            "fuzz/Cargo.toml has no [[bin]] for fuzz_targets/{t}.rs"
        );
        assert!(
            default_run.split([' ', ')']).any(|w| w == t) && script.contains(&format!("[{t}]=")),
            "scripts/fuzz.sh does not run the fuzz target `{t}` (with its max_len and dictionary)"
        );
        assert!(
            script.contains(&format!("seed_{t}() {{")),
            "scripts/fuzz.sh does not seed the fuzz target `{t}` from the fixtures"
        );
    }
    // Built on nightly only, in a workspace of its own: never part of the main one.
    let workspace = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    assert!(workspace.contains("exclude = [\"fuzz\"]"));
    assert!(manifest.contains("[workspace]"));
}
