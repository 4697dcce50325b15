//! The paper's worked example, as it promises: "the feet remain stationary and the body
//! appears to drop into a squat", by global pivots; and the kneebend of any figure: every
//! leg it has, bent the way its geometry lowers the body.

// It reports what it measured on stderr (`--nocapture`); the print lints are for libraries.
#![allow(clippy::print_stderr)]

mod common;

use common::*;
use skel_diagnostics::{Code, FileId, Severity};
use skel_model::AngleRange;
use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};

/// Runs a script on the human: its frames and diagnostics.
fn run(script: &str, strict: bool) -> (Processor, Vec<Pose>, Vec<skel_diagnostics::Diagnostic>) {
    run_on(human(), script, strict)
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

const DOG_SKEL: &str = include_str!("../../../tests/fixtures/figures/dog.skel");
const DOG_COORDS: &str = include_str!("../../../tests/fixtures/figures/dog.coords");

/// Runs `script` on `sim`: the frames (one per frame the program makes) and what the run
/// reported.
fn run_on(
    mut sim: Processor,
    script: &str,
    strict: bool,
) -> (Processor, Vec<Pose>, Vec<skel_diagnostics::Diagnostic>) {
    let (program, diagnostics) =
        check_moves(script, FileId(2), sim.figure(), ScriptOptions::default());
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let mut frames: Vec<Pose> = Vec::new();
    let options = RunOptions {
        strict,
        initial_frame: true,
    };
    let diagnostics =
        run_program(&program, &mut sim, options, &mut frames, &mut |_, _| {}).unwrap();
    assert_eq!(frames.len() as u64, program.frames);
    (sim, frames, diagnostics)
}

/// The mean height of `joints` in `pose`.
fn mean_height(sim: &Processor, pose: &Pose, joints: &[&str]) -> f64 {
    joints
        .iter()
        .map(|n| pose.positions[id(sim, n) as usize].y)
        .sum::<f64>()
        / joints.len() as f64
}

/// The defect, reproduced: a dog written from docs/language.md alone, whose hind
/// stifles stand flexed, so that their ranges (measured from that pose) reach further toward
/// extension (`x -100 40`). `kneebend` took its direction from the first knee's range and
/// extended them: the body rose 3.1 cm and the front paws left the ground, without a
/// warning. The direction now comes from the geometry: the one that lowers the body.
#[test]
fn the_way_the_knees_bend_is_the_way_that_lowers_the_body_not_the_range() {
    let dog = Processor::new(figure(DOG_SKEL, DOG_COORDS)).unwrap();
    let script =
        "kneebend depth 20 ankles l_hock r_hock knees l_stifle r_stifle hips l_hip r_hip over 10\n";
    let (sim, frames, diagnostics) = run_on(dog, script, true);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let hips = ["l_hip", "r_hip"];
    let heights: Vec<f64> = frames.iter().map(|p| mean_height(&sim, p, &hips)).collect();
    assert!(
        heights.windows(2).all(|w| w[1] < w[0]),
        "the hind hips drop every frame: {heights:?}"
    );
    // The stifles flexed further, the way they stand bent (+: the shank back of the thigh).
    assert!(
        sim.angles(id(&sim, "l_stifle"))[0] > 19.0,
        "{:?}",
        sim.angles(id(&sim, "l_stifle"))
    );
}

/// `kneebend` without legs named bends every leg the figure has, the way each one's geometry
/// bends: the body drops every frame, no foot joint on the ground moves, nothing goes below
/// the ground, no range is exceeded (strict), for the human (the paper's pivots), the
/// dragon's six legs whose knees bend one way each, the dog's four zig-zag legs, and the
/// human with every joint's local axes turned about x (placed, as an imported figure is).
#[test]
fn kneebend_lowers_every_figure_and_keeps_every_foot_on_the_ground() {
    let figures = [
        ("human", human(), "pelvis", 20.0),
        (
            "dragon",
            Processor::new(figure(DRAGON_SKEL, DRAGON_COORDS)).unwrap(),
            "body",
            20.0,
        ),
        (
            "dog",
            Processor::new(figure(DOG_SKEL, DOG_COORDS)).unwrap(),
            "spine",
            20.0,
        ),
        (
            "turned human",
            Processor::new(figure(HUMAN_SKEL, &turned_about_x(HUMAN_COORDS))).unwrap(),
            "pelvis",
            20.0,
        ),
    ];
    let mut drops = Vec::new();
    for (label, sim, trunk, depth) in figures {
        let initial = sim.initial_pose().clone();
        let ground = initial.positions[1..]
            .iter()
            .map(|p| p.y)
            .fold(f64::INFINITY, f64::min);
        let size = initial.positions[0].y - ground;
        let tolerance = 1e-9 * size.max(1.0);
        let feet: Vec<usize> = (1..initial.positions.len())
            .filter(|&j| initial.positions[j].y <= ground + 0.02 * size)
            .collect();
        let (sim, frames, diagnostics) =
            run_on(sim, &format!("kneebend depth {depth} over 10\n"), true);
        assert!(diagnostics.is_empty(), "{label}: {diagnostics:?}");
        let t = id(&sim, trunk) as usize;
        let heights: Vec<f64> = frames.iter().map(|p| p.positions[t].y).collect();
        assert!(
            heights.windows(2).all(|w| w[1] < w[0] - 1e-6 * size),
            "{label}: the trunk drops every frame: {heights:?}"
        );
        for (f, pose) in frames.iter().enumerate() {
            for &j in &feet {
                let moved = (pose.positions[j] - initial.positions[j]).length();
                assert!(
                    moved < 1e-6 * size,
                    "{label}: frame {f}: `{}` moved {moved:e}",
                    sim.figure().name(j as u32)
                );
            }
            let lowest = pose.positions[1..]
                .iter()
                .map(|p| p.y)
                .fold(f64::INFINITY, f64::min);
            assert!(
                lowest >= ground - tolerance - 1e-6 * size,
                "{label}: frame {f}: {lowest}"
            );
        }
        assert_within_constraints(&sim, &frames);
        assert!(worst_length_error(&sim) < 1e-9 * size.max(1.0), "{label}");
        let drop = heights[0] - heights[heights.len() - 1];
        eprintln!("{label}: the trunk dropped {drop:.4} of {size:.3}");
        drops.push(drop);
    }
    // Two implementations, one answer: the human bent by the paper's pivots and the turned
    // human placed leg by leg drop alike, to 10 µm (the pivots keep the shank's tilt half
    // the knee's bend, which moves the hips a little forward; placed, they drop straight).
    assert!((drops[0] - drops[3]).abs() < 1e-5, "{drops:?}");
}

/// A bend a leg cannot follow with its foot where it stood (the dog leaning forward folds
/// its front legs past their elbows' ranges) stops there, says so (W0501, an error with
/// `strict`) and leaves every foot on the ground: it never pushes a paw into it.
#[test]
fn a_bend_a_foot_cannot_follow_stops_and_says_so() {
    let dog = Processor::new(figure(DOG_SKEL, DOG_COORDS)).unwrap();
    let (sim, frames, diagnostics) = run_on(dog, "kneebend depth 30 lean 10 over 10\n", true);
    assert_eq!(diagnostics.len(), 1, "{diagnostics:?}");
    let d = &diagnostics[0];
    assert_eq!(
        (d.code, d.severity),
        (Code::RequestShortened, Severity::Error)
    );
    assert!(
        d.message.starts_with("`kneebend depth 30` bent the knees"),
        "{}",
        d.message
    );
    assert!(
        d.primary.message.contains("`l_elbow`"),
        "{}",
        d.primary.message
    );
    for name in ["l_fpaw", "r_fpaw", "l_hpaw", "r_hpaw"] {
        let j = id(&sim, name) as usize;
        for pose in &frames {
            assert!(
                (pose.positions[j] - frames[0].positions[j]).length() < 1e-9,
                "{name}"
            );
        }
    }
}
