//! Position channels on a dependent of the BVH root: the top node's links are not bones, so
//! the importer keeps them (the exporter writes a walk's pelvis list this way), while a
//! position channel deeper down is still dropped with W0617. Positions are checked against
//! the BVH's own arithmetic written out here: a child of the root is at the root's position
//! plus the root's rotation times its position channels (which stand for its `OFFSET`).

use glam::{DMat3, DVec3};
use skel_diagnostics::{Code, FileId};
use skel_import::{import_bvh, ImportOptions, Input};

const BVH: &str = "HIERARCHY
ROOT hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
\tJOINT pelvis
\t{
\t\tOFFSET 0 -0.1 0
\t\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
\t\tJOINT knee
\t\t{
\t\t\tOFFSET 0.1 -0.5 0
\t\t\tCHANNELS 1 Xrotation
\t\t\tEnd Site
\t\t\t{
\t\t\t\tOFFSET 0 -0.45 0
\t\t\t}
\t\t}
\t}
}
MOTION
Frames: 3
Frame Time: 0.04
0 1 0 0 0 0 0 -0.1 0 0 0 0 0
0.5 1 0 90 0 0 0.02 -0.1 0.03 0 0 0 30
0.5 1.1 0 45 10 0 -0.05 -0.12 0 10 5 0 -20
";

fn rot(axis: char, degrees: f64) -> DMat3 {
    let r = degrees.to_radians();
    match axis {
        'x' => DMat3::from_rotation_x(r),
        'y' => DMat3::from_rotation_y(r),
        _ => DMat3::from_rotation_z(r),
    }
}

#[test]
fn a_pelvis_that_moves_relative_to_the_root_comes_back() {
    let imported = import_bvh(
        Input::new(BVH, FileId(0)),
        "links",
        &ImportOptions::default(),
    );
    assert!(
        imported.diagnostics.is_empty(),
        "{:#?}",
        imported.diagnostics
    );
    let figure = &imported.figure;
    let frames = imported.frames.as_ref().expect("motion");
    let (pelvis, knee, tip) = (
        figure.joint("pelvis").unwrap() as usize,
        figure.joint("knee").unwrap() as usize,
        figure.joint("knee_end").unwrap() as usize,
    );
    let rows: Vec<Vec<f64>> = BVH
        .lines()
        .skip_while(|l| !l.starts_with("Frame Time"))
        .skip(1)
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    let mut moved = false;
    for (frame, v) in frames.frames.iter().zip(&rows) {
        let root = DVec3::new(v[0], v[1], v[2]);
        let root_rotation = rot('y', v[3]) * rot('x', v[4]) * rot('z', v[5]);
        let link = DVec3::new(v[6], v[7], v[8]);
        let pelvis_at = root + root_rotation * link;
        let pelvis_rotation = root_rotation * rot('z', v[9]) * rot('x', v[10]) * rot('y', v[11]);
        let knee_at = pelvis_at + pelvis_rotation * DVec3::new(0.1, -0.5, 0.0);
        let tip_at = knee_at + pelvis_rotation * rot('x', v[12]) * DVec3::new(0.0, -0.45, 0.0);
        for (joint, expected) in [(pelvis, pelvis_at), (knee, knee_at), (tip, tip_at)] {
            let got = DVec3::from(frame.positions[joint]);
            assert!(
                got.distance(expected) < 1e-9,
                "joint {joint}: {got} against {expected}"
            );
        }
        moved |= link.distance(DVec3::new(0.0, -0.1, 0.0)) > 1e-3;
    }
    assert!(moved, "the motion moves the pelvis's link");
}

#[test]
fn a_position_channel_deeper_down_is_still_dropped() {
    let deeper = BVH.replace("CHANNELS 1 Xrotation", "CHANNELS 2 Xposition Xrotation");
    let mut rows = deeper.lines().map(str::to_string).collect::<Vec<_>>();
    let at = rows
        .iter()
        .position(|l| l.starts_with("Frame Time"))
        .unwrap();
    for row in &mut rows[at + 1..] {
        let mut values: Vec<&str> = row.split_whitespace().collect();
        values.insert(12, "0.2");
        *row = values.join(" ");
    }
    let text = rows.join("\n") + "\n";
    let imported = import_bvh(
        Input::new(&text, FileId(0)),
        "deeper",
        &ImportOptions::default(),
    );
    let codes: Vec<Code> = imported.diagnostics.iter().map(|d| d.code).collect();
    assert_eq!(codes, [Code::IgnoredChannel], "{:#?}", imported.diagnostics);
}
