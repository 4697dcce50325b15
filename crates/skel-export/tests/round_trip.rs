//! Round trips through the importer (`skel-import`): ASF → skel → BVH → skel with CMU subject
//! 11's skeleton and walk (`tests/data/mocap/`), and skel → BVH → skel with the bundled
//! human. Joint positions agree frame by frame, and the re-imported figure keeps the names,
//! the tree and the declared axes that BVH can carry.

mod common;

use common::*;
use glam::DVec3;
use skel_diagnostics::FileId;
use skel_export::{bvh, Motion};
use skel_frames::Frames;
use skel_import::{import_asf, import_bvh, ImportOptions, Imported, Input};
use skel_model::{Figure, JointId};

use skel_testkit::mocap_text as data;

/// Exports as BVH and imports the BVH again.
fn through_bvh(figure: &Figure, frames: &Frames) -> Imported {
    let motion = Motion::new(figure, Some(frames)).unwrap();
    let text = bvh::write(&motion);
    let imported = import_bvh(
        Input::new(&text, FileId(5)),
        "again",
        &ImportOptions::default(),
    );
    assert!(!imported.has_errors(), "{:#?}", imported.diagnostics);
    imported
}

/// The worst distance between the positions of the joints the figures share by name, over
/// every frame; every joint of `a` must be in `b`, with the same parent.
fn compare(a: &Figure, fa: &Frames, b: &Figure, fb: &Frames) -> f64 {
    assert_eq!(fa.frames.len(), fb.frames.len());
    let map: Vec<usize> = (0..a.len() as JointId)
        .map(|j| {
            let k = b
                .joint(a.name(j))
                .unwrap_or_else(|| panic!("`{}` is lost", a.name(j)));
            assert_eq!(
                a.parent(j).map(|p| a.name(p)),
                b.parent(k).map(|p| b.name(p)),
                "{}'s parent",
                a.name(j)
            );
            k as usize
        })
        .collect();
    let mut worst: f64 = 0.0;
    for (x, y) in fa.frames.iter().zip(&fb.frames) {
        for (j, &k) in map.iter().enumerate() {
            worst = worst.max(DVec3::from(x.positions[j]).distance(DVec3::from(y.positions[k])));
        }
    }
    worst
}

#[test]
fn asf_to_skel_to_bvh_to_skel() {
    let asf = data("11.asf");
    let amc = data("11_01.amc");
    let options = ImportOptions {
        scale: 0.0254 / 0.45,
        ..ImportOptions::default()
    };
    let first = import_asf(
        Input::new(&asf, FileId(0)),
        Some(Input::new(&amc, FileId(1))),
        "11",
        &options,
    );
    assert!(!first.has_errors(), "{:#?}", first.diagnostics);
    let frames = first.frames.as_ref().unwrap();
    // The CMU skeleton's joints have initial orientations (ASF `axis`).
    assert!(first.figure.has_orientations());
    let again = through_bvh(&first.figure, frames);
    let worst = compare(
        &first.figure,
        frames,
        &again.figure,
        again.frames.as_ref().unwrap(),
    );
    assert!(worst < 1e-9, "worst position difference {worst:e} m");
    assert_eq!(again.frames.as_ref().unwrap().fps, frames.fps);
}

#[test]
fn the_human_to_bvh_and_back() {
    let figure = bundled("human");
    // Everything of SCRIPTED but the pelvis's pivot about a hip: the importer keeps only the
    // root's position channels, so a pelvis that moves relative to body would not come back.
    let script: String = SCRIPTED
        .lines()
        .filter(|l| !l.contains("pivot pelvis"))
        .map(|l| format!("{l}\n"))
        .collect();
    let frames = run(&figure, &script);
    let again = through_bvh(&figure, &frames);
    let worst = compare(
        &figure,
        &frames,
        &again.figure,
        again.frames.as_ref().unwrap(),
    );
    assert!(worst < 1e-9, "worst position difference {worst:e} m");
    // Declared axes come back in their order; rigid joints stay rigid.
    for j in 0..figure.len() as JointId {
        let k = again.figure.joint(figure.name(j)).unwrap();
        let letters = |f: &Figure, j: JointId| {
            f.axes[j as usize]
                .iter()
                .map(|d| d.axis)
                .collect::<Vec<_>>()
        };
        assert_eq!(
            letters(&figure, j),
            letters(&again.figure, k),
            "{}",
            figure.name(j)
        );
    }
}

/// The walk moves the pelvis relative to `body` (the export writes position channels for
/// it: `body`'s links are not bones); the importer reads them back as the top node's links,
/// so the walk comes back everywhere, pelvis list included.
#[test]
fn the_walk_comes_back_through_the_importer_pelvis_offset_included() {
    let figure = bundled("human");
    let frames = run(&figure, WALK);
    let motion = Motion::new(&figure, Some(&frames)).unwrap();
    let text = bvh::write(&motion);
    let with_positions = text.lines().filter(|l| l.contains("Xposition")).count();
    assert_eq!(
        with_positions, 2,
        "position channels on the root and the pelvis"
    );
    let again = import_bvh(
        Input::new(&text, FileId(5)),
        "walk",
        &ImportOptions::default(),
    );
    assert!(!again.has_errors(), "{:#?}", again.diagnostics);
    // No W0617 for the pelvis, and no W0306 for a zero-length `End Site` after each leaf.
    assert!(again.diagnostics.is_empty(), "{:#?}", again.diagnostics);
    assert_eq!(
        again.figure.len(),
        figure.len(),
        "the same joints, none added"
    );
    let back = again.frames.as_ref().unwrap();
    let worst = compare(&figure, &frames, &again.figure, back);
    assert!(worst < 1e-9, "{worst:e}");
}
