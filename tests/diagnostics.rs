//! Data-driven tests of the checker's diagnostics.
//!
//! Every `.skel` file in `tests/fixtures/diagnostics/` is checked (with the `.coords` file
//! beside it, if there is one) and its diagnostics are snapshotted in the short and the human
//! rendering, in `tests/snapshots/diagnostics__<fixture>.snap`. A `.moves` file is a movement
//! script: it is checked against the `.skel` of the same name or, without one, the bundled
//! human, and run if it checks clean, so that the processor's own diagnostics are covered
//! too. A fixture named after a code's
//! slug (`joint-placed-twice.skel`) must report that code, and every code must be reported by
//! some fixture: a new code without a fixture fails here.
//!
//! An `.asf` or `.bvh` file is imported (`skel_import`, as `skelsim import` does), an `.asf`
//! with the `.amc` of the same name if there is one; an `.amc` of its own is imported with
//! `clean-small.asf`. Imports run with a limit of [`IMPORT_JOINT_FRAMES`] joint-frames, so
//! that the limit has a small fixture.
//!
//! To add a fixture, drop the files in the folder and run
//! `INSTA_UPDATE=always cargo test --test diagnostics`, then read the new snapshot.

use skel_diagnostics::{Code, Diagnostic};
use skel_model::Checked;
use skel_report::{Format, SourceMap};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/diagnostics");

/// Codes no fixture can produce: they are about reading files, not their contents.
/// W0412 is the language server's (a script with no figure to check it against): it is
/// tested in crates/skel-lsp/tests/moves.rs. W0903 is about a folder with no skeleton in it:
/// tested in tests/mismatches_cli.rs.
const UNTESTABLE: &[Code] = &[
    Code::UnreadableFile,
    Code::FileTooLarge,
    Code::NothingToCheck,
    Code::NoFigureForScript,
];

/// Fixtures with more diagnostics than this are snapshotted as a count per code plus the
/// first and last few diagnostics (the too-many-syntax-errors fixture has a thousand).
const FULL_SNAPSHOT_LIMIT: usize = 30;
const SUMMARY_KEEP: usize = 3;

/// A fixture: a skeleton's bytes and, if it has one, its coordinate file's and a script's;
/// or a motion-capture file to import.
struct Fixture {
    name: String,
    skel: Vec<u8>,
    coords: Option<Vec<u8>>,
    moves: Option<Vec<u8>>,
    import: Option<ImportFixture>,
}

/// A motion-capture fixture: `(file name, bytes)` of the skeleton and of its motion.
struct ImportFixture {
    source: (String, Vec<u8>),
    amc: Option<(String, Vec<u8>)>,
}

/// The most joint-frames an imported fixture may have (`ImportOptions::max_joint_frames`).
const IMPORT_JOINT_FRAMES: usize = 1000;

/// The skeleton an `.amc` fixture of its own is imported with.
const SMALL_ASF: &str = "clean-small.asf";

const HUMAN_SKEL: &str = include_str!("../skeletons/human.skel");
const HUMAN_COORDS: &str = include_str!("../skeletons/human.coords");

/// The fixtures whose bytes are written here rather than in the folder.
fn inline_fixtures() -> Vec<Fixture> {
    vec![Fixture {
        // A comment saved as Latin-1 ("Größe" is 0xfc and 0xdf there).
        name: "invalid-utf8".to_string(),
        skel: b"/* Gr\xf6\xdfe: 1.75 m */\nl_knee: x 0 150;\n\nbegin body\n  (l_hip l_knee l_ankle)\nend\n".to_vec(),
        coords: None,
        moves: None,
        import: None,
    }]
}

fn fixtures() -> Vec<Fixture> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(FIXTURES)
        .expect("the fixtures folder")
        .map(|e| e.expect("a folder entry").path())
        .collect();
    paths.sort();
    for path in &paths {
        let ext = path.extension().and_then(|e| e.to_str());
        assert!(
            matches!(
                ext,
                Some("skel" | "coords" | "moves" | "asf" | "amc" | "bvh")
            ),
            "unexpected file in the fixtures: {}",
            path.display()
        );
        if ext == Some("coords") {
            assert!(
                path.with_extension("skel").is_file(),
                "{} has no skeleton beside it",
                path.display()
            );
        }
    }
    let mut out: Vec<Fixture> = paths
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "skel"))
        .map(|path| {
            let coords_path = path.with_extension("coords");
            let moves_path = path.with_extension("moves");
            Fixture {
                name: stem(path),
                skel: std::fs::read(path).expect("a fixture"),
                coords: coords_path
                    .is_file()
                    .then(|| std::fs::read(&coords_path).expect("a fixture's coordinates")),
                moves: moves_path
                    .is_file()
                    .then(|| std::fs::read(&moves_path).expect("a fixture's script")),
                import: None,
            }
        })
        .collect();
    let file = |path: &Path| {
        (
            path.file_name().unwrap().to_string_lossy().into_owned(),
            std::fs::read(path).expect("a fixture"),
        )
    };
    for path in &paths {
        let ext = path.extension().and_then(|e| e.to_str());
        let import = match ext {
            Some("asf" | "bvh") => ImportFixture {
                source: file(path),
                amc: Some(path.with_extension("amc"))
                    .filter(|amc| ext == Some("asf") && amc.is_file())
                    .map(|amc| file(&amc)),
            },
            Some("amc") if !path.with_extension("asf").is_file() => ImportFixture {
                source: file(&Path::new(FIXTURES).join(SMALL_ASF)),
                amc: Some(file(path)),
            },
            _ => continue,
        };
        out.push(Fixture {
            name: stem(path),
            skel: Vec::new(),
            coords: None,
            moves: None,
            import: Some(import),
        });
    }
    // Scripts of their own run on the bundled human.
    out.extend(
        paths
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == "moves"))
            .filter(|p| !p.with_extension("skel").is_file())
            .map(|path| Fixture {
                name: stem(path),
                skel: HUMAN_SKEL.as_bytes().to_vec(),
                coords: Some(HUMAN_COORDS.as_bytes().to_vec()),
                moves: Some(std::fs::read(path).expect("a fixture's script")),
                import: None,
            }),
    );
    out.extend(inline_fixtures());
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .expect("a UTF-8 file name")
        .to_string()
}

/// Imports a motion-capture fixture as `skelsim import` does: the sources decoded with the
/// shared decoder, the written texts registered for diagnostics about them.
fn import(fixture: &ImportFixture) -> (Checked, SourceMap) {
    let mut map = SourceMap::new();
    let mut diagnostics = Vec::new();
    let mut add = |map: &mut SourceMap, (name, bytes): &(String, Vec<u8>)| {
        let id = map.next_id();
        let (text, found) = skel_syntax::decode(bytes, id);
        diagnostics.extend(found);
        map.add(name.clone(), text.into_owned())
    };
    let source = add(&mut map, &fixture.source);
    let amc = fixture.amc.as_ref().map(|a| add(&mut map, a));
    let options = skel_import::ImportOptions {
        max_joint_frames: IMPORT_JOINT_FRAMES,
        skel_file: skel_diagnostics::FileId(map.next_id().0),
        coords_file: skel_diagnostics::FileId(map.next_id().0 + 1),
        ..skel_import::ImportOptions::default()
    };
    let name = fixture
        .source
        .0
        .rsplit_once('.')
        .map_or("", |(stem, _)| stem)
        .to_string();
    let input = skel_import::Input::new(map.text(source), source);
    let imported = if fixture.source.0.ends_with(".bvh") {
        skel_import::import_bvh(input, &name, &options)
    } else {
        skel_import::import_asf(
            input,
            amc.map(|a| skel_import::Input::new(map.text(a), a)),
            &name,
            &options,
        )
    };
    map.add(format!("{name}.skel"), imported.skel_text.clone());
    map.add(format!("{name}.coords"), imported.coords_text.clone());
    diagnostics.extend(imported.diagnostics);
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    (
        Checked {
            figure: imported.figure,
            diagnostics,
        },
        map,
    )
}

fn check(fixture: &Fixture) -> (Checked, SourceMap) {
    if let Some(imported) = &fixture.import {
        return import(imported);
    }
    let mut map = SourceMap::new();
    let (skel_name, coords_name) =
        if fixture.moves.is_some() && fixture.skel == HUMAN_SKEL.as_bytes() {
            ("human.skel".to_string(), "human.coords".to_string())
        } else {
            (
                format!("{}.skel", fixture.name),
                format!("{}.coords", fixture.name),
            )
        };
    let mut checked = skel::check::check_texts(
        &mut map,
        &skel_name,
        &fixture.skel,
        fixture.coords.as_deref().map(|c| (coords_name.as_str(), c)),
    );
    if let Some(moves) = &fixture.moves {
        if checked.has_errors() {
            return (checked, map);
        }
        let (program, found) = skel::sim::check_script_bytes(
            &mut map,
            &format!("{}.moves", fixture.name),
            moves,
            &checked.figure,
            skel_sim::ScriptOptions::default(),
        );
        let errors = found.iter().any(Diagnostic::is_error);
        checked.diagnostics.extend(found);
        if !errors {
            let mut sim = skel_sim::Processor::new(checked.figure.clone()).expect("coordinates");
            let mut frames: Vec<skel_sim::Pose> = Vec::new();
            let options = skel_sim::RunOptions {
                strict: false,
                initial_frame: true,
            };
            let ran =
                skel_sim::run_program(&program, &mut sim, options, &mut frames, &mut |_, _| {})
                    .expect("frames in memory");
            assert_eq!(frames.len() as u64, program.frames, "{}", fixture.name);
            checked.diagnostics.extend(ran);
        }
    }
    (checked, map)
}

/// The text snapshotted for a fixture: both renderings, or a summary of a very long report.
fn snapshot_text(diagnostics: &[Diagnostic], map: &SourceMap) -> String {
    let mut text = String::new();
    let shown: Vec<Diagnostic> = if diagnostics.len() > FULL_SNAPSHOT_LIMIT {
        let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
        for d in diagnostics {
            *counts.entry(d.code.as_str()).or_default() += 1;
        }
        text.push_str(&format!("{} diagnostics:", diagnostics.len()));
        for (code, n) in counts {
            text.push_str(&format!(" {code} x{n}"));
        }
        text.push_str(&format!(
            "\nshown: the first {SUMMARY_KEEP} and the last {SUMMARY_KEEP}\n\n"
        ));
        let (head, tail) = (
            &diagnostics[..SUMMARY_KEEP],
            &diagnostics[diagnostics.len() - SUMMARY_KEEP..],
        );
        head.iter().chain(tail).cloned().collect()
    } else {
        diagnostics.to_vec()
    };
    if shown.is_empty() {
        text.push_str("(no diagnostics)\n");
        return text;
    }
    text.push_str("--- short ---\n");
    text.push_str(&skel_report::render(&shown, map, Format::Short));
    text.push_str("\n--- human ---\n");
    text.push_str(&skel_report::render(
        &shown,
        map,
        Format::Human { color: false },
    ));
    text
}

#[test]
fn fixtures_match_their_snapshots() {
    for fixture in fixtures() {
        let (checked, map) = check(&fixture);
        let mut settings = insta::Settings::clone_current();
        settings.set_omit_expression(true);
        settings.set_description(match (&fixture.import, &fixture.moves) {
            (Some(import), _) => format!(
                "tests/fixtures/diagnostics/{}{}, imported",
                import.source.0,
                import
                    .amc
                    .as_ref()
                    .map(|a| format!(" with {}", a.0))
                    .unwrap_or_default()
            ),
            (None, Some(_)) => format!(
                "tests/fixtures/diagnostics/{}.moves, checked and run",
                fixture.name
            ),
            (None, None) => format!(
                "tests/fixtures/diagnostics/{}.skel{}",
                fixture.name,
                if fixture.coords.is_some() {
                    " (with its .coords)"
                } else {
                    ""
                }
            ),
        });
        settings.bind(|| {
            insta::assert_snapshot!(
                fixture.name.clone(),
                snapshot_text(&checked.diagnostics, &map)
            );
        });
    }
}

#[test]
fn every_code_is_exercised_by_some_fixture() {
    let mut seen: BTreeMap<Code, Vec<String>> = BTreeMap::new();
    let mut by_name: BTreeMap<String, Vec<Code>> = BTreeMap::new();
    for fixture in fixtures() {
        let (checked, _) = check(&fixture);
        let codes: Vec<Code> = checked.diagnostics.iter().map(|d| d.code).collect();
        for &code in &codes {
            seen.entry(code).or_default().push(fixture.name.clone());
        }
        by_name.insert(fixture.name, codes);
    }
    let mut missing = Vec::new();
    for &code in Code::ALL {
        if UNTESTABLE.contains(&code) {
            continue;
        }
        if !seen.contains_key(&code) {
            missing.push(format!(
                "{} ({}): reported by no fixture",
                code.as_str(),
                code.slug()
            ));
        }
        match by_name.get(code.slug()) {
            None => missing.push(format!(
                "{}: no fixture `{}.skel`, `.moves`, `.asf`, `.amc` or `.bvh` in tests/fixtures/diagnostics",
                code.as_str(),
                code.slug()
            )),
            Some(codes) if !codes.contains(&code) => missing.push(format!(
                "{}: fixture `{}` does not report it (it reports {:?})",
                code.as_str(),
                code.slug(),
                codes.iter().map(|c| c.as_str()).collect::<Vec<_>>()
            )),
            Some(_) => {}
        }
    }
    assert!(
        missing.is_empty(),
        "codes without a test:\n{}",
        missing.join("\n")
    );
}

/// Fixtures that are correct skeletons: the checker must say nothing about them.
#[test]
fn correct_fixtures_are_clean() {
    let clean = [
        "clean-leg",
        "clean-script",
        "high-to-low-range",
        "unconstrained-range",
        "zero-length-from-body-not-warned",
        "clean-small",
        "clean-bvh-leg",
        "comments-before-version",
    ];
    for fixture in fixtures()
        .into_iter()
        .filter(|f| clean.contains(&f.name.as_str()))
    {
        let (checked, map) = check(&fixture);
        assert!(
            checked.diagnostics.is_empty(),
            "{}:\n{}",
            fixture.name,
            skel_report::render(&checked.diagnostics, &map, Format::Short)
        );
    }
}

#[test]
fn high_to_low_and_full_turn_ranges_mean_what_they_say() {
    let (checked, _) = check(
        &fixtures()
            .into_iter()
            .find(|f| f.name == "high-to-low-range")
            .unwrap(),
    );
    let fig = &checked.figure;
    let shoulder = fig.joint("r_shoulder").unwrap();
    let z = fig.axes[shoulder as usize]
        .get(skel_model::Axis::Z)
        .unwrap();
    assert_eq!(z.written, (45.0, -180.0));
    assert_eq!(
        z.range,
        skel_model::AngleRange::Limited {
            min: -180.0,
            max: 45.0
        }
    );

    let (checked, _) = check(
        &fixtures()
            .into_iter()
            .find(|f| f.name == "unconstrained-range")
            .unwrap(),
    );
    let fig = &checked.figure;
    let body = fig.root().unwrap();
    assert_eq!(fig.axes[body as usize].len(), 3);
    assert!(fig.axes[body as usize]
        .iter()
        .all(|a| a.range == skel_model::AngleRange::Free));
}

/// Several different mistakes in one file are all reported in one run.
#[test]
fn several_mistakes_are_all_reported() {
    let (checked, _) = check(
        &fixtures()
            .into_iter()
            .find(|f| f.name == "several-mistakes")
            .unwrap(),
    );
    let mut codes: Vec<&str> = checked
        .diagnostics
        .iter()
        .map(|d| d.code.as_str())
        .collect();
    codes.sort();
    codes.dedup();
    for code in ["E0101", "E0103", "E0204", "E0206", "E0014", "W0205"] {
        assert!(codes.contains(&code), "{code} missing from {codes:?}");
    }
}

/// A declaration missing its `;` ends where the next declaration begins: that one and the
/// rest of the file are checked normally.
#[test]
fn a_missing_semicolon_costs_one_diagnostic() {
    let (checked, _) = check(
        &fixtures()
            .into_iter()
            .find(|f| f.name == "missing-semicolon-before-declaration")
            .unwrap(),
    );
    let codes: Vec<&str> = checked
        .diagnostics
        .iter()
        .map(|d| d.code.as_str())
        .collect();
    assert_eq!(codes, ["E0015"]);
    let fig = &checked.figure;
    assert_eq!(fig.axes[fig.joint("l_hip").unwrap() as usize].len(), 2);
    assert_eq!(fig.axes[fig.joint("l_knee").unwrap() as usize].len(), 1);
    assert_eq!(fig.axes[fig.joint("l_ankle").unwrap() as usize].len(), 1);
}
