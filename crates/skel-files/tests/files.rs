//! The walker's and the writer's rules on small trees (the programs' behaviour is tested
//! end to end in the root package's `tests/files_cli.rs` and `tests/folders_cli.rs`).

use skel_files::{check_outputs, real_path, write_atomically, Problem, Role, Search};
use std::os::unix::fs::symlink;
use std::path::PathBuf;

#[test]
fn a_loop_of_links_is_an_error_not_a_hang() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    symlink(&b, &a).unwrap();
    symlink(&a, &b).unwrap();
    assert!(real_path(&a).is_err());
    let e = write_atomically(&a, b"x").unwrap_err();
    assert!(e.to_string().contains("symbolic links"), "{e}");
}

#[test]
fn a_search_stops_at_its_limit_and_reports_missing_paths() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["a.skel", "b.skel", "c.skel", "d.txt"] {
        std::fs::write(dir.path().join(name), "").unwrap();
    }
    let missing = dir.path().join("nope");
    let found = Search {
        extensions: &["skel"],
        max_files: 2,
    }
    .run(&[dir.path().to_path_buf(), missing.clone()]);
    let names: Vec<_> = found.files.iter().map(|p| p.file_name().unwrap()).collect();
    assert_eq!(names, ["a.skel", "b.skel"]);
    let found = Search {
        extensions: &["skel"],
        ..Search::default()
    }
    .run(&[missing.clone(), PathBuf::from("-")]);
    assert_eq!(found.files, [PathBuf::from("-")]);
    assert_eq!(found.problems, [Problem::Missing(missing)]);
}

#[test]
fn outputs_are_compared_by_file_not_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.moves");
    std::fs::write(&input, "frame\n").unwrap();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let dotted = sub.join("../in.moves");
    let inputs = [Role::new("the script", &input)];
    assert!(check_outputs(&inputs, &[Role::new("-o", &dotted)]).is_err());
    // Two outputs not yet made, by two spellings.
    let (one, two) = (dir.path().join("new.json"), sub.join("../new.json"));
    let outputs = [Role::new("-o", &one), Role::new("--player", &two)];
    assert!(check_outputs(&inputs, &outputs).is_err());
    // Standard output, devices and bundled names are never refused.
    let dash = PathBuf::from("-");
    let null = PathBuf::from("/dev/null");
    let bundled = PathBuf::from("human");
    let inputs = [
        Role::new("the figure", &bundled),
        Role::new("the script", &dash),
    ];
    let outputs = [
        Role::new("-o", &dash),
        Role::new("-o", &null),
        Role::new("--player", &null),
    ];
    assert!(check_outputs(&inputs, &outputs).is_ok());
}
