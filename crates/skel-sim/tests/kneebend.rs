//! The paper's worked example, as it promises: "the feet remain stationary and the body
//! appears to drop into a squat", built from global pivots only.

mod common;

use common::*;
use skel_diagnostics::{Code, FileId, Severity};
use skel_model::AngleRange;
use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};

/// Runs a script on the human: its frames and diagnostics.
fn run(script: &str, strict: bool) -> (Processor, Vec<Pose>, Vec<skel_diagnostics::Diagnostic>) {
    let mut sim = human();
    let (program, mut diagnostics) =
        check_moves(script, FileId(2), sim.figure(), ScriptOptions::default());
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let mut frames: Vec<Pose> = Vec::new();
    let options = RunOptions {
        strict,
        initial_frame: true,
    };
    diagnostics = run_program(&program, &mut sim, options, &mut frames, &mut |_, _| {}).unwrap();
    assert_eq!(frames.len() as u64, program.frames);
    (sim, frames, diagnostics)
}

const FOOT: &[&str] = &[
    "l_ankle",
    "l_balloffoot",
    "l_toe",
    "l_heel",
    "r_ankle",
    "r_balloffoot",
    "r_toe",
    "r_heel",
];

fn assert_within_constraints(sim: &Processor, frames: &[Pose]) {
    let figure = sim.figure();
    for (f, pose) in frames.iter().enumerate() {
        for j in 0..figure.len() {
            for (i, decl) in figure.axes[j].iter().enumerate() {
                if let AngleRange::Limited { min, max } = decl.range {
                    let a = pose.angles[j][i];
                    assert!(
                        a >= min - 1e-9 && a <= max + 1e-9,
                        "frame {f}: {} {} = {a} outside {min}..{max}",
                        figure.name(j as u32),
                        decl.axis
                    );
                }
            }
        }
    }
}

#[test]
fn the_feet_stay_put_and_the_body_drops() {
    let (sim, frames, diagnostics) = run("kneebend depth 30 over 10\n", false);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    assert_eq!(frames.len(), 11);
    let first = &frames[0];
    for pose in &frames {
        for name in FOOT {
            let j = id(&sim, name) as usize;
            let moved = (pose.positions[j] - first.positions[j]).length();
            assert!(moved <= 1e-9, "{name} moved {moved:e}");
        }
    }
    let pelvis = id(&sim, "pelvis") as usize;
    let heights: Vec<f64> = frames.iter().map(|p| p.positions[pelvis].y).collect();
    assert!(
        heights.windows(2).all(|w| w[1] < w[0]),
        "the pelvis drops every frame: {heights:?}"
    );
    let knee = id(&sim, "l_knee");
    assert!((sim.angles(knee)[0] - 30.0).abs() < 1e-9);
    // Both hips flex by half the knee bend (the trunk stays upright), both ankles dorsiflex.
    for (hip, ankle) in [("l_hip", "l_ankle"), ("r_hip", "r_ankle")] {
        assert!((sim.angles(id(&sim, hip))[0] + 15.0).abs() < 1e-9);
        assert!((sim.angles(id(&sim, ankle))[0] + 15.0).abs() < 1e-9);
    }
    // Upright: the skull is still above the pelvis.
    let (skull, pel) = (pos(&sim, "skull"), pos(&sim, "pelvis"));
    assert!((skull.z - pel.z - (-0.01 - 0.0)).abs() < 1e-9);
    assert_within_constraints(&sim, &frames);
    assert!(worst_length_error(&sim) < 1e-12);
}

#[test]
fn a_bend_deeper_than_the_constraints_allow_is_shortened_not_broken() {
    let (sim, frames, diagnostics) = run("kneebend depth 120 lean 10 over 24\n", false);
    // The ankles dorsiflex 20° at most, so the knees bend 40°.
    let knee = id(&sim, "l_knee");
    assert!(
        (sim.angles(knee)[0] - 40.0).abs() < 1e-6,
        "{:?}",
        sim.angles(knee)
    );
    assert_eq!(diagnostics.len(), 1, "{diagnostics:?}");
    let d = &diagnostics[0];
    assert_eq!(
        (d.code, d.severity),
        (Code::RequestShortened, Severity::Warning)
    );
    assert_eq!(
        d.message,
        "`kneebend depth 120` bent the knees 40° of the 120° asked"
    );
    assert!(
        d.primary.message.contains("ankle") && d.primary.message.contains("-20"),
        "{}",
        d.primary.message
    );
    for pose in &frames {
        for name in FOOT {
            let j = id(&sim, name) as usize;
            assert!((pose.positions[j] - frames[0].positions[j]).length() <= 1e-9);
        }
    }
    assert_within_constraints(&sim, &frames);
    // With --strict, the same shortfall is an error.
    let (_, _, diagnostics) = run("kneebend depth 120 over 24\n", true);
    assert_eq!(diagnostics[0].severity, Severity::Error);
}

#[test]
fn kneebend_needs_the_legs_it_names() {
    let sim = human();
    let (_, diagnostics) = check_moves(
        "kneebend\nkneebend depth 20 knees l_knee\nkneebend depth 20 ankles l_wrist r_wrist\nkneebend depht 3\n",
        FileId(2),
        sim.figure(),
        ScriptOptions::default(),
    );
    let messages: Vec<&str> = diagnostics.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        messages,
        [
            "`kneebend` needs its parameter `depth`",
            "`knees` needs 2 values after it",
            "`kneebend` needs each ankle below its knee and each knee below its hip: `l_hip`, `l_knee`, `l_wrist` are not a leg",
            "`kneebend` takes no parameter `depht`",
        ]
    );
    assert!(diagnostics.iter().all(|d| d.code == Code::InvalidParameter));
}

#[test]
fn down_and_up_again_returns_to_the_initial_pose() {
    let (sim, frames, diagnostics) = run(
        "kneebend depth 35 lean 10 over 7\nkneebend depth -35 lean -10 over 7\n",
        false,
    );
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let (first, last) = (&frames[0], &frames[frames.len() - 1]);
    for j in 0..sim.figure().len() {
        assert!(
            (first.positions[j] - last.positions[j]).length() < 1e-9,
            "{}",
            sim.figure().name(j as u32)
        );
    }
}
