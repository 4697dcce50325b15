//! The clone stands alone: no file of the repository (code, scripts, manifests, docs) reads
//! or names the team's shared folder beside it. The samples tests need are copied in
//! (`tests/data/`, with their terms).

use std::path::{Path, PathBuf};

/// Folders that are not the repository's own text: build output, npm installs, git.
const SKIPPED: &[&str] = &["target", "node_modules", ".git"];

fn files_under(root: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![root.to_path_buf()];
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
    found
}

#[test]
fn nothing_reads_the_shared_folder_beside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // Built at run time, so that this file does not match itself.
    let needles = [["..", "shared"].join("/"), ["shared", "data"].join("/")];
    let offenders: Vec<String> = files_under(root)
        .into_iter()
        .filter_map(|path| {
            let text = std::fs::read_to_string(&path).ok()?;
            let hit = needles.iter().any(|n| text.contains(n.as_str()));
            hit.then(|| path.strip_prefix(root).unwrap().display().to_string())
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
