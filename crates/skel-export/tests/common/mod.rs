//! What the export tests share: the bundled figures, frames from scripts, and an
//! independent forward kinematics for comparing joint positions.

#![allow(dead_code)]

use glam::{DQuat, DVec3};
use skel_diagnostics::FileId;
use skel_frames::rotation;
use skel_frames::Frames;
use skel_model::Figure;
use skel_model::JointId;
use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};

/// A bundled figure, checked clean.
pub fn bundled(name: &str) -> Figure {
    let (skel, coords) = skel_model::bundled::find(name).expect("a bundled figure");
    let mut checked = skel_model::check_skeleton(skel, FileId(0));
    skel_model::apply_coords_text(&mut checked, coords, FileId(1));
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    checked.figure
}

/// The frames a script makes on a figure (frame 0 the initial pose), at 30 fps.
pub fn run(figure: &Figure, script: &str) -> Frames {
    let (program, diagnostics) = check_moves(script, FileId(2), figure, ScriptOptions::default());
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let mut sim = Processor::new(figure.clone()).expect("coordinates");
    let mut poses: Vec<Pose> = Vec::new();
    let options = RunOptions {
        strict: false,
        initial_frame: true,
    };
    run_program(&program, &mut sim, options, &mut poses, &mut |_, _| {}).expect("runs");
    Frames::from_poses(figure, &poses, 30.0)
}

/// The bundled human's walk: two steps (the walk motor program).
pub const WALK: &str = "walk steps 2 fps 30\n";

/// A scripted run that exercises every kind of motion: bends of hinges and of three-axis
/// joints, a global pivot about a heel (a rigid leaf that then rolls), a pelvis pivoting about
/// a hip (so it moves relative to `body`), a turn of the whole figure past 180°, a knee bend.
pub const SCRIPTED: &str = "
together over 6
  bend r_shoulder z -120
  bend r_elbow x -70
  bend l_hip x -30
  bend l_knee x 60
end
pivot body about l_heel x -10 over 3
pivot pelvis about l_hip z 6 over 3
bend body y 100 over 2
bend body y 100 over 2
kneebend depth 30 over 4
bend skull y 40 over 2
";

/// The largest distance between two position sequences.
pub fn worst(a: &[Vec<DVec3>], b: &[Vec<DVec3>]) -> f64 {
    assert_eq!(a.len(), b.len(), "frame counts");
    let mut worst: f64 = 0.0;
    for (fa, fb) in a.iter().zip(b) {
        assert_eq!(fa.len(), fb.len(), "joint counts");
        for (pa, pb) in fa.iter().zip(fb) {
            worst = worst.max((*pa - *pb).length());
        }
    }
    worst
}

/// Every frame's joint positions.
pub fn positions(frames: &Frames) -> Vec<Vec<DVec3>> {
    frames
        .frames
        .iter()
        .map(|f| f.positions.iter().map(|&p| DVec3::from(p)).collect())
        .collect()
}

/// Deterministic pseudo-random unit quaternions (xorshift), for figures with initial
/// orientations.
pub fn orientations(n: usize, seed: u64) -> Vec<DQuat> {
    let mut state = seed | 1;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n)
        .map(|_| DQuat::from_xyzw(next(), next(), next(), next() + 1.5).normalize())
        .collect()
}

/// Frames of a figure whose joints have initial orientations, made here from angles as the
/// processor defines them: `F_j = F_parent · O_parent⁻¹ · O_j · R(angles)`, each segment rigid
/// in `G_parent = F_parent · O_parent⁻¹`.
pub fn oriented_frames(figure: &Figure, o: &[DQuat], frames: usize) -> Frames {
    let sim = skel_sim::Processor::new(figure.clone()).unwrap();
    let mut out = Frames::from_poses(figure, &vec![sim.pose().clone(); frames], 30.0);
    for (f, frame) in out.frames.iter_mut().enumerate() {
        let mut fr: Vec<DQuat> = Vec::with_capacity(figure.len());
        let mut pos: Vec<DVec3> = Vec::with_capacity(figure.len());
        for j in 0..figure.len() as JointId {
            let axes = figure.axes[j as usize];
            let mut angles = [0.0; 3];
            for (k, a) in angles.iter_mut().enumerate().take(axes.len()) {
                *a = 25.0 * ((f as f64 * 0.7 + j as f64 * 1.3 + k as f64).sin());
            }
            let r = rotation::compose(rotation::full_order(&axes), angles);
            let rest = DVec3::from(figure.positions[j as usize]);
            match figure.parent(j) {
                None => {
                    fr.push(o[0] * r);
                    pos.push(rest + DVec3::new(0.1 * f as f64, 0.0, 0.0));
                }
                Some(p) => {
                    let p = p as usize;
                    let g = fr[p] * o[p].inverse();
                    fr.push(g * o[j as usize] * r);
                    pos.push(pos[p] + g * (rest - DVec3::from(figure.positions[p])));
                }
            }
            frame.angles[j as usize] = angles[..axes.len()].to_vec();
        }
        frame.positions = pos.iter().map(|p| p.to_array()).collect();
        frame.orientations = fr.iter().map(|q| q.to_array()).collect();
    }
    out
}
