//! Forward kinematics (`Processor::pose_from_angles`, `set_angles`) against the bend
//! primitive: the same angles give the same pose whichever way they were reached, on the
//! bundled human and dragon and on the human with every joint's local axes turned by an
//! `axis` clause.

mod common;

use common::*;
use glam::{DQuat, DVec3};
use proptest::prelude::*;
use skel_model::{AngleRange, Axis};
use skel_sim::rotation;
use skel_sim::{AngleIssueKind, Pose, Processor, Request};

fn dragon() -> Processor {
    Processor::new(figure(DRAGON_SKEL, DRAGON_COORDS)).expect("coordinates")
}

fn figures() -> [(&'static str, Processor); 3] {
    [
        ("human", human()),
        ("dragon", dragon()),
        ("oriented human", oriented_human()),
    ]
}

/// The figure's extent: positions are compared relative to it.
fn size(sim: &Processor) -> f64 {
    let p = &sim.initial_pose().positions;
    let lo = p.iter().fold(DVec3::splat(f64::INFINITY), |a, &b| a.min(b));
    let hi = p
        .iter()
        .fold(DVec3::splat(f64::NEG_INFINITY), |a, &b| a.max(b));
    (hi - lo).length()
}

/// The largest difference between two poses' positions (relative to the figure's size) and
/// between their local axes.
fn difference(sim: &Processor, a: &Pose, b: &Pose) -> (f64, f64) {
    let size = size(sim);
    let mut position: f64 = 0.0;
    let mut axes: f64 = 0.0;
    for j in 0..a.positions.len() {
        position = position.max((a.positions[j] - b.positions[j]).length() / size);
        for unit in [DVec3::X, DVec3::Y, DVec3::Z] {
            axes = axes.max((a.frames[j] * unit - b.frames[j] * unit).length());
        }
    }
    (position, axes)
}

/// The joints that declare an axis, with their axes.
fn movable(sim: &Processor) -> Vec<(u32, Vec<Axis>)> {
    let figure = sim.figure();
    (0..figure.len() as u32)
        .filter(|&j| !figure.is_rigid(j))
        .map(|j| (j, figure.axes[j as usize].iter().map(|d| d.axis).collect()))
        .collect()
}

#[test]
fn zero_angles_give_the_initial_pose_exactly() {
    for (name, mut sim) in figures() {
        let n = sim.figure().len();
        let body = sim.initial_pose().positions[0];
        let mut out = Pose::default();
        let report = sim.pose_from_angles(body, &vec![[0.0; 3]; n], &mut out);
        assert!(report.is_clean(), "{name}: {report:?}");
        assert_eq!(&out, sim.initial_pose(), "{name}");
        // And from a moved pose, back.
        let axis = sim.figure().axes[0].iter().next().unwrap().axis;
        sim.bend(&Request::bend(0, axis, 30.0)).unwrap();
        sim.set_angles(body, &vec![[0.0; 3]; n]);
        assert_eq!(sim.pose(), sim.initial_pose(), "{name}");
    }
}

#[test]
fn the_initial_frames_are_the_figures_orientations() {
    let sim = oriented_human();
    let figure = sim.figure();
    for j in 0..figure.len() as u32 {
        let q = DQuat::from_array(figure.orientation(j));
        assert!(q.dot(sim.initial_pose().frames[j as usize]).abs() > 1.0 - 1e-15);
    }
    // Without clauses, the identity.
    let plain = human();
    assert!(plain
        .initial_pose()
        .frames
        .iter()
        .all(|&q| q == DQuat::IDENTITY));
}

#[test]
fn body_position_translates_and_body_angles_turn_the_whole_figure() {
    for (name, mut sim) in figures() {
        let n = sim.figure().len();
        let body = sim.initial_pose().positions[0];
        let shift = DVec3::new(0.5, -0.25, 2.0);
        let axes: Vec<Axis> = sim.figure().axes[0].iter().map(|d| d.axis).collect();
        let mut angles = vec![[0.0; 3]; n];
        angles[0][0] = 25.0;
        let mut by_bend = sim.clone();
        by_bend.bend(&Request::bend(0, axes[0], 25.0)).unwrap();
        sim.set_angles(body + shift, &angles);
        for j in 0..n {
            let expected = by_bend.pose().positions[j] + shift;
            assert!(
                (sim.pose().positions[j] - expected).length() < 1e-12,
                "{name}: joint {j}"
            );
        }
    }
}

/// Angles inside every range and away from the decomposition's singularity (the middle of
/// three axes within ±80°).
fn random_angles(sim: &Processor, seed: u64) -> Vec<[f64; 3]> {
    let mut state = seed | 1;
    let mut unit = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let figure = sim.figure();
    (0..figure.len())
        .map(|j| {
            let mut a = [0.0; 3];
            let set = &figure.axes[j];
            for (slot, decl) in set.iter().enumerate() {
                let (lo, hi) = match decl.range {
                    AngleRange::Limited { min, max } => (min, max),
                    AngleRange::Free => (-179.0, 179.0),
                };
                let (lo, hi) = if set.len() == 3 && slot == 1 {
                    (lo.max(-80.0), hi.min(80.0))
                } else {
                    (lo.max(-179.0), hi.min(179.0))
                };
                a[slot] = lo + (hi - lo) * unit();
            }
            a
        })
        .collect()
}

#[test]
fn angles_round_trip_through_the_frames() {
    for (name, mut sim) in figures() {
        for seed in 1..20u64 {
            let angles = random_angles(&sim, seed * 7919);
            let body = sim.initial_pose().positions[0];
            let report = sim.set_angles(body, &angles);
            assert!(report.is_clean(), "{name}: {report:?}");
            assert_eq!(sim.pose().angles, angles);
            // The frames say the same: each joint's rotation relative to its initial frame
            // decomposes into the angles given.
            for j in 0..angles.len() as u32 {
                let relative = sim.relative_rotation(sim.pose(), j);
                let axes = &sim.figure().axes[j as usize];
                let d = rotation::decompose(relative, axes, angles[j as usize]);
                for slot in 0..3 {
                    assert!(
                        (d.angles[slot] - angles[j as usize][slot]).abs() < 1e-9,
                        "{name} seed {seed} joint {}: {:?} vs {:?}",
                        sim.figure().name(j),
                        d.angles,
                        angles[j as usize]
                    );
                }
                assert!(d.undeclared < 1e-9, "{name}: {}", sim.figure().name(j));
            }
        }
    }
}

#[test]
fn out_of_range_angles_are_applied_and_reported() {
    let mut sim = human();
    let n = sim.figure().len();
    let knee = id(&sim, "l_knee");
    let elbow = id(&sim, "l_elbow");
    let hip = id(&sim, "l_hip");
    let mut angles = vec![[0.0; 3]; n];
    angles[knee as usize][0] = 170.0; // l_knee: x 0 135
    angles[elbow as usize][2] = 5.0; // the elbow declares two axes
    angles[hip as usize][1] = f64::NAN;
    let body = sim.initial_pose().positions[0];
    let report = sim.set_angles(body, &angles);
    assert_eq!(report.issues.len(), 3, "{report:?}");
    let knee_issue = report.issues.iter().find(|i| i.joint == knee).unwrap();
    assert_eq!(
        knee_issue.kind,
        AngleIssueKind::OutOfRange {
            axis: Axis::X,
            bound: 135.0
        }
    );
    assert!((knee_issue.excess() - 35.0).abs() < 1e-12);
    let elbow_issue = report.issues.iter().find(|i| i.joint == elbow).unwrap();
    assert_eq!(
        (elbow_issue.slot, elbow_issue.kind),
        (2, AngleIssueKind::Undeclared)
    );
    let hip_issue = report.issues.iter().find(|i| i.joint == hip).unwrap();
    assert_eq!(
        (hip_issue.slot, hip_issue.kind),
        (1, AngleIssueKind::NotFinite)
    );
    // Applied, not clamped: the knee is at 170°; what was ignored is 0.
    assert_eq!(sim.angles(knee), &[170.0]);
    assert_eq!(sim.pose().angles[elbow as usize], [0.0; 3]);
    assert_eq!(sim.pose().angles[hip as usize], [0.0; 3]);
    let ankle = id(&sim, "l_ankle");
    let shank =
        sim.initial_pose().positions[ankle as usize] - sim.initial_pose().positions[knee as usize];
    let turned = rotation::about(Axis::X, 170.0) * shank;
    assert!((sim.position(ankle) - sim.position(knee) - turned).length() < 1e-12);

    // A slice of the wrong length: the missing joints at zero, the extra ignored.
    let report = sim.set_angles(body, &angles[..n - 2]);
    assert_eq!(report.missing_joints, 2);
    let mut longer = vec![[0.0; 3]; n + 3];
    longer[n] = [1.0, 2.0, 3.0];
    let report = sim.set_angles(body, &longer);
    assert_eq!((report.extra_joints, report.is_clean()), (3, false));
    assert_eq!(sim.pose(), sim.initial_pose());
}

/// A bend request in a sequence: which movable joint, which of its axes, how far.
#[derive(Clone, Debug)]
struct Bend {
    joint: usize,
    slot: usize,
    degrees: f64,
}

fn bends() -> impl Strategy<Value = Vec<Bend>> {
    prop::collection::vec(
        (any::<usize>(), 0usize..3, -150.0f64..150.0).prop_map(|(joint, slot, degrees)| Bend {
            joint,
            slot,
            degrees,
        }),
        1..40,
    )
}

/// Runs the bends (each shortened by the constraints as the primitive does), then sets the
/// angles they reached directly, and compares the poses.
fn bends_and_fk_agree(mut sim: Processor, start: Option<u64>, sequence: &[Bend]) {
    let movable = movable(&sim);
    let body = sim.initial_pose().positions[0];
    if let Some(seed) = start {
        let angles = random_angles(&sim, seed);
        sim.set_angles(body, &angles);
    }
    for bend in sequence {
        let (joint, axes) = &movable[bend.joint % movable.len()];
        let axis = axes[bend.slot % axes.len()];
        sim.bend(&Request::bend(*joint, axis, bend.degrees))
            .expect("a bend about a declared axis");
    }
    let mut direct = Pose::default();
    sim.pose_from_angles(body, &sim.pose().angles, &mut direct);
    let (position, axes) = difference(&sim, sim.pose(), &direct);
    assert!(
        position < 1e-9 && axes < 1e-9,
        "positions differ by {position:e} (relative), axes by {axes:e}"
    );
}

proptest! {
    #![proptest_config(skel_testkit::property_config(64))]

    #[test]
    fn bends_and_fk_agree_on_the_human(sequence in bends(), start in any::<Option<u64>>()) {
        bends_and_fk_agree(human(), start, &sequence);
    }

    #[test]
    fn bends_and_fk_agree_on_the_dragon(sequence in bends(), start in any::<Option<u64>>()) {
        bends_and_fk_agree(dragon(), start, &sequence);
    }

    #[test]
    fn bends_and_fk_agree_on_oriented_joints(sequence in bends(), start in any::<Option<u64>>()) {
        bends_and_fk_agree(oriented_human(), start, &sequence);
    }
}

#[test]
fn pose_from_angles_reuses_the_pose_it_is_given() {
    let sim = oriented_human();
    let n = sim.figure().len();
    let body = sim.initial_pose().positions[0];
    let mut out = Pose::default();
    sim.pose_from_angles(body, &random_angles(&sim, 3), &mut out);
    let (p, f) = (out.positions.as_ptr(), out.frames.as_ptr());
    let first = out.clone();
    sim.pose_from_angles(body, &random_angles(&sim, 4), &mut out);
    sim.pose_from_angles(body, &random_angles(&sim, 3), &mut out);
    assert_eq!((out.positions.as_ptr(), out.frames.as_ptr()), (p, f));
    assert_eq!(out, first);
    assert_eq!(out.positions.len(), n);
}

#[test]
fn a_hand_built_figure_with_no_rotation_for_an_orientation_is_refused() {
    let mut figure = figure(HUMAN_SKEL, HUMAN_COORDS);
    figure.orientations = vec![[0.0, 0.0, 0.0, 1.0]; figure.len()];
    figure.orientations[3] = [0.0; 4];
    assert_eq!(
        Processor::new(figure.clone()).err(),
        Some(skel_sim::Refusal::NoCoordinates)
    );
    figure.orientations[3] = [f64::NAN, 0.0, 0.0, 1.0];
    assert!(Processor::new(figure.clone()).is_err());
    // Not unit, but a rotation: normalised.
    figure.orientations[3] = [0.0, 0.0, 0.0, 2.0];
    let sim = Processor::new(figure).unwrap();
    assert_eq!(sim.initial_pose().frames[3], DQuat::IDENTITY);
}

/// The links of the top node's dependents in a pose: each one's offset from the top node in
/// the top node's turned axes as they were globally in the initial pose.
fn links_of(sim: &Processor, pose: &Pose) -> Vec<(u32, DVec3)> {
    let figure = sim.figure();
    let turned = pose.frames[0] * sim.initial_pose().frames[0].inverse();
    figure
        .children(0)
        .map(|j| {
            let offset = turned.inverse() * (pose.positions[j as usize] - pose.positions[0]);
            (j, offset)
        })
        .collect()
}

#[test]
fn a_pelvis_pivoted_about_a_hip_comes_back_with_its_link() {
    for (name, mut sim) in [("human", human()), ("oriented human", oriented_human())] {
        let pelvis = id(&sim, "pelvis");
        let hip = id(&sim, "l_hip");
        let body = sim.figure().joint("body").unwrap();
        sim.bend(&Request::bend(body, Axis::Y, 25.0)).unwrap();
        // The pelvis turns about the left hip: it moves relative to `body`.
        sim.bend(&Request::pivot(pelvis, &[hip], Axis::Z, 8.0))
            .expect("a pivot of the pelvis about a hip");
        sim.bend(&Request::bend(id(&sim, "l_knee"), Axis::X, 40.0))
            .unwrap();
        let at = sim.pose().positions[0];
        let mut report = Default::default();
        let mut without = Pose::default();
        sim.pose_from_angles_into(at, &sim.pose().angles, &mut without, &mut report);
        let (moved, _) = difference(&sim, sim.pose(), &without);
        assert!(
            moved > 1e-4,
            "{name}: the pivot did not move the pelvis's link"
        );
        let links = links_of(&sim, sim.pose());
        let mut with = Pose::default();
        sim.pose_from_angles_and_links_into(at, &links, &sim.pose().angles, &mut with, &mut report);
        assert!(report.is_clean(), "{name}: {report:?}");
        let (position, axes) = difference(&sim, sim.pose(), &with);
        assert!(
            position < 1e-9 && axes < 1e-9,
            "{name}: positions differ by {position:e}, axes by {axes:e}"
        );
    }
}

#[test]
fn links_that_are_not_the_top_nodes_are_ignored_and_counted() {
    let sim = human();
    let n = sim.figure().len();
    let at = sim.initial_pose().positions[0];
    let knee = id(&sim, "l_knee");
    let pelvis = id(&sim, "pelvis");
    let links = [
        (pelvis, DVec3::new(0.0, f64::NAN, 0.0)),
        (knee, DVec3::ONE),
        (pelvis, DVec3::ONE),
        (n as u32 + 4, DVec3::ONE),
    ];
    let mut out = Pose::default();
    let mut report = Default::default();
    sim.pose_from_angles_and_links_into(at, &links, &vec![[0.0; 3]; n], &mut out, &mut report);
    // Not finite; not a dependent of `body`; out of joint order; past the last joint.
    assert_eq!(report.ignored_links, 4);
    assert_eq!(&out, sim.initial_pose());
}
