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

/// A leg whose knee's local axes are turned a quarter turn about global y (`axis 0 90 0`):
/// its local x is global −z, its local z global x.
fn oriented_leg() -> skel_sim::Processor {
    let figure = figure(
        "hip: x -120 30 y -45 45 z -30 45;\nknee: x 0 150;\nbegin body (hip knee ankle) end",
        "body: 0 1 0;\nhip: 0 1 0 axis 0 0 20 XYZ;\nknee: 0 0.5 0 axis 0 90 0 XYZ;\nankle: 0 0 0.1;",
    );
    skel_sim::Processor::new(figure).expect("coordinates")
}

#[test]
fn an_oriented_joint_starts_with_its_axes_turned_and_its_angles_zero() {
    let sim = oriented_leg();
    let knee = id(&sim, "knee");
    let [x, y, z] = sim.axes(knee);
    assert!(close(x, DVec3::new(0.0, 0.0, -1.0)), "{x}");
    assert!(close(y, DVec3::Y) && close(z, DVec3::X), "{y} {z}");
    assert_eq!(sim.angles(knee), &[0.0]);
    let [hx, _, _] = sim.axes(id(&sim, "hip"));
    let (s, c) = 20f64.to_radians().sin_cos();
    assert!(close(hx, DVec3::new(c, s, 0.0)), "{hx}");
}

#[test]
fn a_bend_of_an_oriented_joint_turns_about_its_local_axis() {
    let mut sim = oriented_leg();
    let (knee, ankle) = (id(&sim, "knee"), id(&sim, "ankle"));
    let shank = sim.position(ankle) - sim.position(knee);
    let outcome = sim.bend(&Request::bend(knee, Axis::X, 40.0)).unwrap();
    assert_eq!(outcome.applied, 40.0);
    // About the knee's local x, global −z: not about global x.
    let expected = glam::DQuat::from_axis_angle(DVec3::NEG_Z, 40f64.to_radians()) * shank;
    assert!(close(sim.position(ankle) - sim.position(knee), expected));
    assert_eq!(sim.angles(knee), &[40.0]);
    // The range is the local angle's: 150 at most, whatever the orientation.
    let outcome = sim.bend(&Request::bend(knee, Axis::X, 200.0)).unwrap();
    assert_eq!(outcome.applied, 110.0);
    // And the hip's y (its local y, turned 20° about z) carries the knee's axes with it.
    let hip = id(&sim, "hip");
    sim.bend(&Request::bend(hip, Axis::Z, 10.0)).unwrap();
    let [hx, _, _] = sim.axes(hip);
    let (s, c) = 30f64.to_radians().sin_cos();
    assert!(close(hx, DVec3::new(c, s, 0.0)), "{hx}");
    assert_eq!(sim.angles(hip), &[0.0, 0.0, 10.0]);
}

#[test]
fn a_pivots_angles_are_measured_from_its_initial_frame() {
    // Every joint of the human turned, as an imported skeleton's are.
    let mut sim = oriented_human();
    let (body, hip) = (id(&sim, "body"), id(&sim, "l_hip"));
    let outcome = sim
        .bend(&Request::pivot(body, &[hip], Axis::Y, 10.0))
        .unwrap();
    assert!(outcome.applied != 0.0);
    // The hip stayed still while its parent turned: its angles changed, and they describe
    // its rotation relative to its initial frame.
    let angles = sim.pose().angles[hip as usize];
    assert!(angles.iter().any(|a| a.abs() > 1e-3), "{angles:?}");
    let order = skel_sim::rotation::full_order(&sim.figure().axes[hip as usize]);
    let composed = skel_sim::rotation::compose(order, angles);
    let relative = sim.relative_rotation(sim.pose(), hip);
    assert!(
        composed.dot(relative).abs() > 1.0 - 1e-12,
        "{composed} {relative}"
    );
}
