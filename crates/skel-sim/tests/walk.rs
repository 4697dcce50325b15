//! The walk, judged from its frames only: the feet that support stay put, nothing goes below
//! the ground, the figure gets where it was sent, the pelvis bobs twice a stride, every joint
//! keeps its ranges, and the dragon always stands on three feet.

// It reports what it measured on stderr (`--nocapture`); the print lints are for libraries.
#![allow(clippy::print_stderr)]

mod common;

use common::*;
use skel_diagnostics::FileId;
use skel_model::AngleRange;
use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};

fn dragon() -> Processor {
    Processor::new(figure(DRAGON_SKEL, DRAGON_COORDS)).expect("the dragon has coordinates")
}

fn run(sim: Processor, script: &str) -> (Processor, Vec<Pose>) {
    let (sim, frames, diagnostics) = run_reporting(sim, script);
    // A shortened request is an error with `strict`: the walk never asks for too much.
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    (sim, frames)
}

/// Runs a script with `strict`, returning what the run reported.
fn run_reporting(
    mut sim: Processor,
    script: &str,
) -> (Processor, Vec<Pose>, Vec<skel_diagnostics::Diagnostic>) {
    let (program, diagnostics) =
        check_moves(script, FileId(2), sim.figure(), ScriptOptions::default());
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let mut frames: Vec<Pose> = Vec::new();
    let options = RunOptions {
        strict: true,
        initial_frame: true,
    };
    let diagnostics =
        run_program(&program, &mut sim, options, &mut frames, &mut |_, _| {}).unwrap();
    assert_eq!(frames.len() as u64, program.frames);
    (sim, frames, diagnostics)
}

/// Measures taken from the frames.
#[derive(Debug)]
struct Measured {
    /// The largest horizontal drift of a joint while it stays on the ground.
    slip: f64,
    lowest: f64,
    progress: f64,
    violations: usize,
}

fn measure(sim: &Processor, frames: &[Pose], feet: &[&str], tolerance: f64) -> Measured {
    let figure = sim.figure();
    let ground = frames[0]
        .positions
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min);
    let mut slip: f64 = 0.0;
    for name in feet {
        let j = id(sim, name) as usize;
        let mut anchor = None;
        for pose in frames {
            let p = pose.positions[j];
            if p.y <= ground + tolerance {
                let a = *anchor.get_or_insert(p);
                let d = ((p.x - a.x).powi(2) + (p.z - a.z).powi(2)).sqrt();
                slip = slip.max(d);
            } else {
                anchor = None;
            }
        }
    }
    let lowest = frames
        .iter()
        .flat_map(|p| p.positions.iter().map(|q| q.y))
        .fold(f64::INFINITY, f64::min)
        - ground;
    let root = 0;
    let progress = frames.last().unwrap().positions[root].z - frames[0].positions[root].z;
    let mut violations = 0;
    for pose in frames {
        for j in 0..figure.len() {
            for (i, decl) in figure.axes[j].iter().enumerate() {
                if let AngleRange::Limited { min, max } = decl.range {
                    let a = pose.angles[j][i];
                    if a < min - 1e-9 || a > max + 1e-9 {
                        violations += 1;
                    }
                }
            }
        }
    }
    Measured {
        slip,
        lowest,
        progress,
        violations,
    }
}

/// Frames at which a joint comes down onto the ground.
fn touchdowns(frames: &[Pose], joint: usize, tolerance: f64) -> Vec<usize> {
    let mut out = Vec::new();
    for f in 1..frames.len() {
        let (before, now) = (
            frames[f - 1].positions[joint].y,
            frames[f].positions[joint].y,
        );
        if before > tolerance && now <= tolerance {
            out.push(f);
        }
    }
    out
}

/// The dominant period (in frames) of a series, by its discrete Fourier transform.
fn dominant_period(series: &[f64]) -> f64 {
    let n = series.len();
    let mean = series.iter().sum::<f64>() / n as f64;
    let mut best = (0.0, 0.0);
    for k in 1..n / 2 {
        let (mut re, mut im) = (0.0, 0.0);
        for (i, v) in series.iter().enumerate() {
            let a = 2.0 * std::f64::consts::PI * (k * i) as f64 / n as f64;
            re += (v - mean) * a.cos();
            im += (v - mean) * a.sin();
        }
        let power = re * re + im * im;
        if power > best.0 {
            best = (power, n as f64 / k as f64);
        }
    }
    best.1
}

/// The gait cycle (frames, from `foot`'s successive touchdowns) and the dominant period of
/// `joint`'s height over whole cycles.
fn bob(frames: &[Pose], foot: usize, ground: f64, joint: usize) -> (f64, f64) {
    let down = touchdowns(frames, foot, ground);
    assert!(down.len() >= 3, "touchdowns: {down:?}");
    let (first, last) = (down[0], down[down.len() - 1]);
    let cycle = (last - first) as f64 / (down.len() - 1) as f64;
    let heights: Vec<f64> = frames[first..last]
        .iter()
        .map(|p| p.positions[joint].y)
        .collect();
    (cycle, dominant_period(&heights))
}

/// The criteria of a natural straight walk (docs/walking.md): slip under 1% of the stride,
/// nothing below `-tolerance`, progress within 5% of steps × stride, the height's period
/// half the cycle, no joint out of range.
fn check_criteria(
    label: &str,
    frames: usize,
    m: &Measured,
    stride: f64,
    expected: f64,
    tolerance: f64,
    (cycle, period): (f64, f64),
) {
    eprintln!(
        "{label}: {frames} frames; slip {:.3e} ({:.4}% of the stride); lowest {:.3e}; progress {:.4} of {expected:.4} ({:.3}%); cycle {cycle:.2} frames, height's period {period:.2} (ratio {:.3}); violations {}",
        m.slip,
        100.0 * m.slip / stride,
        m.lowest,
        m.progress,
        100.0 * (m.progress - expected).abs() / expected,
        cycle / period,
        m.violations
    );
    assert!(m.slip < 0.01 * stride, "slip {}", m.slip);
    assert!(m.lowest >= -tolerance, "lowest {}", m.lowest);
    assert!(
        (m.progress - expected).abs() <= 0.05 * expected,
        "progress {} of {expected}",
        m.progress
    );
    assert!(
        (cycle / period - 2.0).abs() < 0.15,
        "cycle {cycle}, period {period}"
    );
    assert_eq!(m.violations, 0);
}

const HUMAN_FEET: &[&str] = &[
    "l_heel",
    "l_toe",
    "l_balloffoot",
    "l_ankle",
    "r_heel",
    "r_toe",
    "r_balloffoot",
    "r_ankle",
];

#[test]
fn the_human_walks_eight_steps() {
    let (sim, frames) = run(human(), "walk steps 8 stride 0.7\n");
    let m = measure(&sim, &frames, HUMAN_FEET, 1e-3);
    let stride = 0.7;
    let expected = 8.0 * stride;
    let pelvis = id(&sim, "pelvis") as usize;
    // The stride's period from the frames: the left heel's successive touchdowns.
    let bob = bob(&frames, id(&sim, "l_heel") as usize, 1e-3, pelvis);
    check_criteria("human", frames.len(), &m, stride, expected, 1e-3, bob);
}

/// Figures with initial orientations (`axis` clauses, as imported ones have) walk through
/// the processor as the others do (issue 15, item 2): the human and the dragon with every
/// joint's local axes turned about x, which changes no x axis but every y and z axis, are
/// walked by placing each leg from its hip and moving the whole figure rigidly, and meet
/// every criterion.
#[test]
fn figures_with_initial_orientations_walk() {
    let turned_human =
        || Processor::new(figure(HUMAN_SKEL, &turned_about_x(HUMAN_COORDS))).unwrap();
    let (sim, frames) = run(turned_human(), "walk steps 8 stride 0.7\n");
    assert!(sim.figure().has_orientations());
    let m = measure(&sim, &frames, HUMAN_FEET, 1e-3);
    let pelvis = id(&sim, "pelvis") as usize;
    let bob = bob(&frames, id(&sim, "l_heel") as usize, 1e-3, pelvis);
    check_criteria("turned human", frames.len(), &m, 0.7, 5.6, 1e-3, bob);
    fn turned_dragon() -> Processor {
        Processor::new(figure(DRAGON_SKEL, &turned_about_x(DRAGON_COORDS))).unwrap()
    }
    check_tripod_of(turned_dragon, "tripod steps 6\n");
}

/// `walk speed V` (issue 15, item 4), measured from the frames: over the steady strides
/// (the left heel's second to fourth touchdowns) the pelvis goes forward at V within 3%,
/// and the cycle lasts Boulic et al.'s Dc = 1.346 √RV / RV seconds (RV = V / the leg
/// length) within 3% (the touchdowns are whole frames).
#[test]
fn the_human_walks_at_the_speed_asked() {
    let human = human();
    let ground = human
        .initial_pose()
        .positions
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min);
    let leg = pos(&human, "l_hip").y - ground;
    for speed in [0.8, 1.0, 1.1] {
        let (sim, frames) = run(human.clone(), &format!("walk steps 10 speed {speed}\n"));
        let touchdowns = touchdowns(&frames, id(&sim, "l_heel") as usize, 1e-3);
        let (a, b) = (touchdowns[1], touchdowns[3]);
        let pelvis = id(&sim, "pelvis") as usize;
        let seconds = (b - a) as f64 / 30.0;
        let measured = (frames[b].positions[pelvis].z - frames[a].positions[pelvis].z) / seconds;
        let rv = speed / leg;
        let cycle = 1.346 * rv.sqrt() / rv;
        eprintln!(
            "speed {speed}: measured {measured:.4}; cycle {:.3} s of Boulic's {cycle:.3}",
            seconds / 2.0
        );
        assert!(
            (measured / speed - 1.0).abs() < 0.03,
            "{measured} for {speed}"
        );
        assert!(
            (seconds / 2.0 / cycle - 1.0).abs() < 0.03,
            "{seconds} for {cycle}"
        );
    }
    // Outside the model's range (RV ≤ 3: 2.76 m/s for the human), and past the legs.
    let message = refused(&human, "walk speed 3\n");
    assert!(
        message.contains("from 0 to 3: speeds above 0 and up to 2.76"),
        "{message}"
    );
    let message = refused(&human, "walk speed 2.5\n");
    assert!(message.contains("more than the legs allow"), "{message}");
    assert!(
        message.contains("the fastest that fits is about"),
        "{message}"
    );
    let message = refused(&human, "walk speed 1 stride 0.7\n");
    assert!(message.contains("not both"), "{message}");
}

#[test]
fn the_human_walks_at_default_parameters() {
    let (sim, frames) = run(human(), "walk\n");
    let m = measure(&sim, &frames, HUMAN_FEET, 1e-3);
    assert!(m.slip < 0.01 * 0.7, "{m:?}");
    assert!(m.lowest >= -1e-3, "{m:?}");
    assert_eq!(m.violations, 0);
}

/// The walk's plan for a script's first call: the stride it chose (an input, like the
/// steps), not anything measured.
fn planned_stride(sim: &Processor, script: &str) -> f64 {
    let (program, _) = check_moves(script, FileId(2), sim.figure(), ScriptOptions::default());
    let Some(skel_sim::Op::Call { call, .. }) = program.ops.first() else {
        panic!("a motor program call")
    };
    skel_sim::motor::walk::Plan::new(sim.figure(), skel_sim::motor::walk::gait_of(call))
        .unwrap()
        .stride
}

/// Each foot's contact joints: those of the ankle's subtree on the ground at rest.
fn contacts(sim: &Processor, ankles: &[&str], tolerance: f64) -> Vec<Vec<usize>> {
    let pose = sim.initial_pose();
    let ground = pose
        .positions
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min);
    ankles
        .iter()
        .map(|a| {
            sim.figure()
                .subtree(id(sim, a))
                .map(|j| j as usize)
                .filter(|&j| pose.positions[j].y <= ground + tolerance)
                .collect()
        })
        .collect()
}

const DRAGON_ANKLES: &[&str] = &[
    "l_fwrist", "r_fwrist", "l_mwrist", "r_mwrist", "l_hankle", "r_hankle",
];

/// The criteria of the dragon's tripod gait (docs/walking.md), from the frames of `script`.
fn check_tripod(script: &str) {
    check_tripod_of(dragon, script);
}

/// [`check_tripod`] on the dragon `make` makes.
fn check_tripod_of(make: fn() -> Processor, script: &str) {
    let (sim, frames) = run(make(), script);
    let stride = planned_stride(&make(), script);
    let steps: f64 = script
        .split_whitespace()
        .skip_while(|w| *w != "steps")
        .nth(1)
        .map_or(8.0, |v| v.parse().unwrap());
    // 1 mm at human scale: the human's hips are 0.92 m above the ground, the dragon's 1.25.
    let ground = frames[0]
        .positions
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min);
    let leg = sim.initial_pose().positions[id(&sim, "l_hip") as usize].y - ground;
    let tolerance = 1e-3 * leg / 0.92;
    let feet = contacts(&sim, DRAGON_ANKLES, tolerance);
    assert!(
        feet.iter().all(|f| f.len() == 3),
        "three claws a foot: {feet:?}"
    );
    let names: Vec<String> = feet
        .iter()
        .flatten()
        .map(|&j| sim.figure().name(j as u32).to_string())
        .collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let m = measure(&sim, &frames, &names, tolerance);
    let expected = steps * stride;
    // Feet down in every frame: a foot is down when one of its claws is on the ground.
    let fewest = frames
        .iter()
        .map(|pose| {
            feet.iter()
                .filter(|f| f.iter().any(|&j| pose.positions[j].y <= ground + tolerance))
                .count()
        })
        .min()
        .unwrap();
    // The tripod's counterpart of the pelvis's bob: the body's height has its period at
    // one step (one tripod's support), half the gait cycle, as a biped's pelvis.
    let bob = bob(&frames, feet[0][1], ground + tolerance, 0);
    let label = format!("dragon `{}`, stride {stride:.3}", script.trim());
    check_criteria(&label, frames.len(), &m, stride, expected, tolerance, bob);
    eprintln!("fewest feet down {fewest}");
    assert!(fewest >= 3, "a frame with {fewest} feet down");
}

#[test]
fn the_dragon_walks_a_tripod_gait() {
    check_tripod("tripod steps 6\n");
}

/// The tripod does not turn: with two supporting legs besides the primary, the abduction
/// that keeps a biped's trailing foot still is not enough (measured at 4° a step: slip 1.2%
/// of the stride, a frame with one foot down). Its call says so before anything runs.
#[test]
fn the_tripod_does_not_turn_and_says_so() {
    let message = refused(&dragon(), "tripod steps 6 turn 4\n");
    assert!(message.contains("turn"), "{message}");
}

/// The one diagnostic a script's check gives: it is refused before anything runs.
fn refused(sim: &Processor, script: &str) -> String {
    let (_, diagnostics) = check_moves(script, FileId(2), sim.figure(), ScriptOptions::default());
    assert_eq!(diagnostics.len(), 1, "{script}: {diagnostics:?}");
    diagnostics[0].message.clone()
}

#[test]
fn the_dragon_walks_a_tripod_gait_at_a_given_stride() {
    check_tripod("tripod steps 8 stride 0.3\n");
}

/// A stride longer than the legs' ranges allow is refused before anything runs, with the
/// longest that fits; the default stride is that longest.
#[test]
fn a_tripod_stride_the_wrists_cannot_take_is_refused() {
    let sim = dragon();
    let message = refused(&sim, "tripod stride 0.9\n");
    assert!(message.contains("more than the legs allow"), "{message}");
    assert!(message.contains("longest that fits"), "{message}");
    let stride = planned_stride(&sim, "tripod\n");
    assert!(stride > 0.2 && stride < 0.9, "{stride}");
}

/// The heading (degrees about y from +z, + to the left) of a joint's z axis, from a frame.
fn heading(pose: &Pose, joint: usize) -> f64 {
    let z = pose.frames[joint] * glam::DVec3::Z;
    z.x.atan2(z.z).to_degrees()
}

/// The most any frame has its lowest foot joint above the ground: 0 when some foot always
/// stands on it.
fn worst_contact(sim: &Processor, frames: &[Pose]) -> f64 {
    let feet: Vec<usize> = HUMAN_FEET.iter().map(|n| id(sim, n) as usize).collect();
    frames
        .iter()
        .map(|p| {
            feet.iter()
                .map(|&j| p.positions[j].y)
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// A turning walk's criteria from its frames: feet still while they support, nothing below
/// the ground, some foot always on it, every joint in range (and, by `run`, nothing
/// shortened); returns the frames.
fn check_turning(script: &str, stride: f64) -> (Processor, Vec<Pose>) {
    let (sim, frames) = run(human(), script);
    let m = measure(&sim, &frames, HUMAN_FEET, 1e-3);
    let contact = worst_contact(&sim, &frames);
    eprintln!(
        "human `{}`: {} frames; slip {:.3e} ({:.3}% of the stride); lowest {:.3e}; worst contact {contact:.3e}; violations {}",
        script.trim(),
        frames.len(),
        m.slip,
        100.0 * m.slip / stride,
        m.lowest,
        m.violations
    );
    assert!(m.slip < 0.01 * stride, "slip {}", m.slip);
    assert!(m.lowest >= -1e-3, "lowest {}", m.lowest);
    assert!(contact <= 3e-3, "no foot on the ground: {contact}");
    assert_eq!(m.violations, 0);
    (sim, frames)
}

#[test]
fn the_human_walks_a_gentle_curve_to_the_left() {
    let (sim, frames) = check_turning("walk steps 8 turn 5\n", 0.7);
    let pelvis = id(&sim, "pelvis") as usize;
    let turned = heading(frames.last().unwrap(), pelvis) - heading(&frames[0], pelvis);
    eprintln!("turned {turned:.3}° of 40°");
    assert!((turned - 40.0).abs() < 1.0, "turned {turned}");
    // A left turn ends to the left (+x) of the start.
    let end = frames.last().unwrap().positions[pelvis];
    assert!(end.x > 1.0, "{end}");
    // Every foot lands turned a step's turn more than the last of its side: each heel
    // strike's heading, measured from the foot.
    let ankle = id(&sim, "l_ankle") as usize;
    let strikes = touchdowns(&frames, id(&sim, "l_heel") as usize, 1e-3);
    let headings: Vec<f64> = strikes
        .iter()
        .map(|&f| heading(&frames[f], ankle))
        .collect();
    for w in headings.windows(2) {
        assert!(
            (w[1] - w[0] - 10.0).abs() < 1.0,
            "left foot headings {headings:?}"
        );
    }
}

#[test]
fn the_human_walks_a_curve_to_the_right_at_the_papers_88_frames() {
    let (sim, frames) = check_turning("walk steps 8 turn -5 over 88\n", 0.7);
    assert_eq!(frames.len(), 89);
    let pelvis = id(&sim, "pelvis") as usize;
    let turned = heading(frames.last().unwrap(), pelvis) - heading(&frames[0], pelvis);
    assert!((turned + 40.0).abs() < 1.0, "turned {turned}");
}

#[test]
fn the_human_walks_to_a_target_point() {
    for (x, z) in [(1.0, 3.0), (-1.2, 3.5)] {
        let script = format!("walk to_x {x} to_z {z}\n");
        let stride = planned_stride(&human(), &script);
        let (sim, frames) = check_turning(&script, stride);
        let pelvis = id(&sim, "pelvis") as usize;
        let (start, end) = (
            frames[0].positions[pelvis],
            frames.last().unwrap().positions[pelvis],
        );
        let miss = ((end.x - start.x - x).powi(2) + (end.z - start.z - z).powi(2)).sqrt();
        let distance = x.hypot(z);
        eprintln!(
            "to ({x}, {z}): ended {miss:.4} from it ({:.2}% of {distance:.3})",
            100.0 * miss / distance
        );
        assert!(miss < 0.02 * distance, "ended {miss} from the target");
    }
}

#[test]
fn a_target_behind_or_a_sharp_turn_is_refused() {
    let sim = human();
    for (script, says) in [
        ("walk to_x 3 to_z -1\n", "off straight ahead"),
        ("walk to_x 3 to_z 1\n", "off straight ahead"),
        ("walk turn 12\n", "turn"),
        ("walk to_x 1.5 to_z 2\n", "would turn"),
    ] {
        let message = refused(&sim, script);
        assert!(message.contains(says), "{script}: {message}");
    }
}
