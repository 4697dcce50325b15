//! The primitive's semantics on the bundled human: bends, pivots, global moves, integrity
//! and constraints.

mod common;

use common::*;
use glam::DVec3;
use skel_model::Axis;
use skel_sim::{LimitKind, Refusal, Request};

const EPS: f64 = 1e-12;

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-9
}

#[test]
fn a_bend_turns_the_subtree_about_the_joint_and_nothing_else() {
    let mut sim = human();
    let before = sim.pose().clone();
    let elbow = id(&sim, "l_elbow");
    let outcome = sim.bend(&Request::bend(elbow, Axis::X, -90.0)).unwrap();
    assert_eq!(outcome.applied, -90.0);
    assert!(outcome.limit.is_none());
    let figure = sim.figure().clone();
    let sub = figure.subtree(elbow);
    for j in 0..figure.len() as u32 {
        let (now, then) = (sim.position(j), before.positions[j as usize]);
        if sub.contains(&j) && j != elbow {
            assert!(!close(now, then), "{} should move", figure.name(j));
        } else {
            assert!(close(now, then), "{} should not move", figure.name(j));
        }
    }
    // Elbow flexion (x -) brings the wrist forward (+z) and up.
    let (elbow_p, wrist) = (pos(&sim, "l_elbow"), pos(&sim, "l_wrist"));
    let old_wrist = before.positions[id(&sim, "l_wrist") as usize];
    assert!(wrist.z > old_wrist.z + 0.2 && wrist.y > old_wrist.y);
    assert!(((wrist - elbow_p).length() - (old_wrist - elbow_p).length()).abs() < EPS);
    assert_eq!(sim.angles(elbow), &[-90.0, 0.0]);
    assert!(worst_length_error(&sim) < 1e-12);
}

#[test]
fn the_axis_is_the_joints_current_one() {
    let mut sim = human();
    let body = id(&sim, "body");
    // A quarter turn of the whole figure to its left about the vertical: its x axis (and the
    // knee's) now points along global -z.
    sim.bend(&Request::bend(body, Axis::Y, 90.0)).unwrap();
    let [kx, _, _] = sim.axes(id(&sim, "l_knee"));
    assert!(close(kx, DVec3::new(0.0, 0.0, -1.0)), "{kx}");
    let ankle_before = pos(&sim, "l_ankle");
    sim.bend(&Request::bend(id(&sim, "l_knee"), Axis::X, 90.0))
        .unwrap();
    let moved = pos(&sim, "l_ankle") - ankle_before;
    // The shank swings back, which is now along global -x, not -z.
    assert!(moved.x < -0.3 && moved.z.abs() < 1e-9, "{moved}");
}

#[test]
fn a_gimbal_axis_turns_one_angle_only() {
    let mut sim = human();
    let ankle = id(&sim, "l_ankle");
    sim.bend(&Request::bend(ankle, Axis::Z, 10.0)).unwrap();
    sim.bend(&Request::bend(ankle, Axis::X, 30.0)).unwrap();
    let angles = sim.angles(ankle);
    assert!(
        (angles[0] - 30.0).abs() < EPS && (angles[1] - 10.0).abs() < EPS,
        "{angles:?}"
    );
}

#[test]
fn a_global_pivot_keeps_the_pivot_still() {
    let mut sim = human();
    let (body, heel) = (id(&sim, "body"), id(&sim, "l_heel"));
    let heel_before = pos(&sim, "l_heel");
    let head_before = pos(&sim, "skull");
    sim.bend(&Request::pivot(body, &[heel], Axis::X, -15.0))
        .unwrap();
    assert!(close(pos(&sim, "l_heel"), heel_before));
    // Backward about the heel: the head goes back (-z) and down.
    let head = pos(&sim, "skull");
    assert!(head.z < head_before.z - 0.2 && head.y < head_before.y);
    assert!(worst_length_error(&sim) < 1e-12);
    // The body's own angle records the turn.
    assert_eq!(sim.angles(body)[0], -15.0);
}

#[test]
fn several_pivots_must_lie_on_the_axis() {
    let mut sim = human();
    let body = id(&sim, "body");
    let (la, ra, toe) = (id(&sim, "l_ankle"), id(&sim, "r_ankle"), id(&sim, "r_toe"));
    let feet = [
        pos(&sim, "l_ankle"),
        pos(&sim, "r_ankle"),
        pos(&sim, "r_toe"),
    ];
    sim.bend(&Request::pivot(body, &[la, ra], Axis::X, 10.0))
        .unwrap();
    assert!(close(pos(&sim, "l_ankle"), feet[0]) && close(pos(&sim, "r_ankle"), feet[1]));
    assert!(close(pos(&sim, "r_toe"), feet[2]));
    let before = sim.pose().clone();
    let refusal = sim
        .bend(&Request::pivot(body, &[la, toe], Axis::X, 10.0))
        .unwrap_err();
    assert!(
        matches!(refusal, Refusal::OffAxis { pivot, first, .. } if pivot == toe && first == la)
    );
    assert_eq!(sim.pose(), &before, "a refused request moves nothing");
    // A pivot inside another pivot's subtree stays still anyway: it adds nothing.
    let l_toe = id(&sim, "l_toe");
    assert!(sim
        .bend(&Request::pivot(body, &[la, l_toe, ra], Axis::X, -5.0))
        .is_ok());
}

#[test]
fn a_local_pivot_that_would_stretch_a_segment_is_refused() {
    let mut sim = human();
    let (knee, ankle) = (id(&sim, "l_knee"), id(&sim, "l_ankle"));
    let refusal = sim
        .bend(&Request::pivot(knee, &[ankle], Axis::X, 10.0))
        .unwrap_err();
    assert!(
        matches!(refusal, Refusal::Detaches { joint, parent, .. } if joint == knee && parent == id(&sim, "l_hip"))
    );
    // The pelvis hangs from body, a reference point, so it may pivot about a hip; about the
    // hip's z axis the pelvis itself moves, and the rest follows.
    let (pelvis, hip) = (id(&sim, "pelvis"), id(&sim, "l_hip"));
    let hip_before = pos(&sim, "l_hip");
    sim.bend(&Request::pivot(pelvis, &[hip], Axis::Z, 5.0))
        .unwrap();
    assert!(close(pos(&sim, "l_hip"), hip_before));
    assert!(worst_length_error(&sim) < 1e-12);
}

#[test]
fn a_pivot_about_a_joint_outside_the_subtree_is_refused() {
    let mut sim = human();
    let (elbow, knee) = (id(&sim, "l_elbow"), id(&sim, "l_knee"));
    assert!(matches!(
        sim.bend(&Request::pivot(elbow, &[knee], Axis::X, 10.0)),
        Err(Refusal::NotDistal { .. })
    ));
    assert!(matches!(
        sim.bend(&Request::bend(knee, Axis::Y, 10.0)),
        Err(Refusal::UndeclaredAxis { .. })
    ));
}

#[test]
fn a_bend_beyond_a_range_is_shortened_to_the_bound() {
    let mut sim = human();
    let knee = id(&sim, "l_knee");
    let outcome = sim.bend(&Request::bend(knee, Axis::X, 200.0)).unwrap();
    assert_eq!(outcome.applied, 135.0);
    assert_eq!(
        outcome.limit.map(|l| (l.joint, l.kind)),
        Some((
            knee,
            LimitKind::Range {
                axis: Axis::X,
                bound: 135.0
            }
        ))
    );
    // Already at the bound: nothing more that way, all the way back the other.
    assert_eq!(
        sim.bend(&Request::bend(knee, Axis::X, 1.0))
            .unwrap()
            .applied,
        0.0
    );
    assert_eq!(
        sim.bend(&Request::bend(knee, Axis::X, -135.0))
            .unwrap()
            .applied,
        -135.0
    );
    assert!(sim.angles(knee)[0].abs() < EPS);
}

#[test]
fn a_pivot_is_shortened_by_the_pivots_constraints() {
    let mut sim = human();
    let body = id(&sim, "body");
    let (la, ra) = (id(&sim, "l_ankle"), id(&sim, "r_ankle"));
    // Tilting the body forward over the ankles dorsiflexes them; the ankle allows 20°.
    let outcome = sim
        .bend(&Request::pivot(body, &[la, ra], Axis::X, 60.0))
        .unwrap();
    assert!((outcome.applied - 20.0).abs() < 1e-9, "{outcome:?}");
    let limit = outcome.limit.unwrap();
    assert!(limit.joint == la || limit.joint == ra);
    assert!(matches!(limit.kind, LimitKind::Range { axis: Axis::X, bound } if bound == -20.0));
    assert!((sim.angles(la)[0] + 20.0).abs() < 1e-6);
}

#[test]
fn a_pivot_may_not_turn_a_joint_about_an_axis_it_does_not_declare() {
    let mut sim = human();
    let (body, knee) = (id(&sim, "body"), id(&sim, "l_knee"));
    // Turning the figure about the vertical through one knee would twist that knee, a hinge.
    let outcome = sim
        .bend(&Request::pivot(body, &[knee], Axis::Y, 10.0))
        .unwrap();
    assert_eq!(outcome.applied, 0.0);
    assert_eq!(outcome.limit.map(|l| l.kind), Some(LimitKind::Undeclared));
    // A heel is a leaf: the figure may roll about it in any direction.
    let heel = id(&sim, "l_heel");
    let outcome = sim
        .bend(&Request::pivot(body, &[heel], Axis::Y, 30.0))
        .unwrap();
    assert_eq!(outcome.applied, 30.0);
}

#[test]
fn reset_and_restore_put_poses_back() {
    let mut sim = human();
    let saved = sim.pose().clone();
    sim.bend(&Request::bend(id(&sim, "l_hip"), Axis::X, -40.0))
        .unwrap();
    let bent = sim.pose().clone();
    sim.reset();
    assert_eq!(sim.pose(), &saved);
    sim.restore(&bent);
    assert_eq!(sim.pose(), &bent);
}
