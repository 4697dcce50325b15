//! BVH export, re-imported with the independent `bvh_anim` crate: the hierarchy is the
//! figure's, and the joint positions its forward kinematics computes (written here, from the
//! channels as BVH defines them) agree with the frames, frame by frame.

mod common;

use common::*;
use glam::{DQuat, DVec3};
use skel_export::{bvh, Motion};
use skel_frames::Frames;
use skel_model::{Figure, JointId};

/// A BVH file as `bvh_anim` reads it, with its motion values also read at full precision
/// (`bvh_anim` keeps 32-bit floats).
struct Imported {
    bvh: bvh_anim::Bvh,
    values: Vec<Vec<f64>>,
    /// Every joint's `OFFSET`, in order (End Sites' left out).
    offsets: Vec<DVec3>,
}

fn import(text: &str) -> Imported {
    let bvh = bvh_anim::from_str(text).expect("bvh_anim reads the export");
    let motion = text.split("Frame Time:").nth(1).expect("a motion section");
    let values: Vec<Vec<f64>> = motion
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(values.len(), bvh.num_frames());
    let mut offsets = Vec::new();
    let mut end_site = false;
    for line in text.lines().map(str::trim) {
        if line == "End Site" {
            end_site = true;
        } else if let Some(rest) = line.strip_prefix("OFFSET ") {
            let v: Vec<f64> = rest
                .split_whitespace()
                .map(|v| v.parse().unwrap())
                .collect();
            if !std::mem::take(&mut end_site) {
                offsets.push(DVec3::new(v[0], v[1], v[2]));
            }
        }
    }
    Imported {
        bvh,
        values,
        offsets,
    }
}

/// Forward kinematics of a BVH file: every frame's joint positions. A joint's position
/// channels replace its offset; its rotation channels compose in the order written.
fn forward_kinematics(imported: &Imported, full_precision: bool) -> Vec<Vec<DVec3>> {
    let joints: Vec<_> = imported.bvh.joints().collect();
    (0..imported.bvh.num_frames())
        .map(|f| {
            let mut rotations: Vec<DQuat> = Vec::with_capacity(joints.len());
            let mut positions: Vec<DVec3> = Vec::with_capacity(joints.len());
            for joint in &joints {
                let data = joint.data();
                let value = |c: &bvh_anim::Channel| {
                    if full_precision {
                        imported.values[f][c.motion_index()]
                    } else {
                        imported.bvh.get_motion(f, c) as f64
                    }
                };
                let o = data.offset();
                let mut offset = if full_precision {
                    imported.offsets[data.index()]
                } else {
                    DVec3::new(o.x as f64, o.y as f64, o.z as f64)
                };
                let mut local = DQuat::IDENTITY;
                let mut moved = [None; 3];
                for c in data.channels() {
                    use bvh_anim::ChannelType::*;
                    let v = value(c);
                    match c.channel_type() {
                        PositionX => moved[0] = Some(v),
                        PositionY => moved[1] = Some(v),
                        PositionZ => moved[2] = Some(v),
                        RotationX => local *= DQuat::from_rotation_x(v.to_radians()),
                        RotationY => local *= DQuat::from_rotation_y(v.to_radians()),
                        RotationZ => local *= DQuat::from_rotation_z(v.to_radians()),
                    }
                }
                if let [Some(x), Some(y), Some(z)] = moved {
                    offset = DVec3::new(x, y, z);
                }
                match data.parent_index() {
                    None => {
                        positions.push(offset);
                        rotations.push(local);
                    }
                    Some(p) => {
                        positions.push(positions[p] + rotations[p] * offset);
                        rotations.push(rotations[p] * local);
                    }
                }
            }
            positions
        })
        .collect()
}

/// Exports, re-imports and compares; returns the BVH text.
fn round_trip(figure: &Figure, orientations: Vec<DQuat>, frames: Option<&Frames>) -> String {
    let motion = Motion::with_orientations(figure, orientations, frames).unwrap();
    let text = bvh::write(&motion);
    let imported = import(&text);
    // The hierarchy is the figure's: same names, same parents, one End Site per leaf.
    let joints: Vec<_> = imported.bvh.joints().collect();
    assert_eq!(joints.len(), figure.len());
    for (j, joint) in joints.iter().enumerate() {
        let data = joint.data();
        assert_eq!(data.name(), figure.name(j as JointId));
        assert_eq!(
            data.parent_index().map(|p| p as u32),
            figure.parent(j as JointId)
        );
        assert_eq!(data.has_end_site(), motion.is_leaf(j as JointId));
    }
    let expected = match frames {
        Some(f) => positions(f),
        None => vec![figure.positions.iter().map(|&p| DVec3::from(p)).collect()],
    };
    let exact = worst(&forward_kinematics(&imported, true), &expected);
    assert!(exact < 1e-9, "full precision: worst {exact:e}");
    // 32-bit values: measured at most 9 × 10⁻⁸ (a position of a few metres in f32).
    let single = worst(&forward_kinematics(&imported, false), &expected);
    assert!(single < 1e-6, "bvh_anim's f32: worst {single:e}");
    assert_eq!(imported.bvh.num_frames(), motion.len());
    let frame_time = imported.bvh.frame_time().as_secs_f64();
    assert!(
        (frame_time - 1.0 / motion.fps()).abs() < 1e-6,
        "{frame_time}"
    );
    text
}

fn identity(figure: &Figure) -> Vec<DQuat> {
    vec![DQuat::IDENTITY; figure.len()]
}

#[test]
fn every_bundled_figure_in_its_initial_pose() {
    for name in ["human", "dragon", "hand"] {
        let figure = bundled(name);
        let text = round_trip(&figure, identity(&figure), None);
        // One frame: the body's position, every rotation 0.
        let last = text.lines().last().unwrap();
        let values: Vec<f64> = last
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(&values[..3], &figure.positions[0][..]);
        assert!(values[3..].iter().all(|&v| v == 0.0), "{name}: {last}");
    }
}

#[test]
fn the_human_walking() {
    let figure = bundled("human");
    let frames = run(&figure, WALK);
    assert!(frames.frames.len() > 30);
    round_trip(&figure, identity(&figure), Some(&frames));
}

#[test]
fn a_scripted_run_with_pivots_and_turns_past_180_degrees() {
    let figure = bundled("human");
    let frames = run(&figure, SCRIPTED);
    let text = round_trip(&figure, identity(&figure), Some(&frames));
    // The pelvis pivoted about a hip, so it moves relative to body: it has position channels.
    let pelvis = text.split("JOINT pelvis").nth(1).unwrap();
    let channels = pelvis.lines().find(|l| l.contains("CHANNELS")).unwrap();
    assert_eq!(
        channels.trim(),
        "CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation"
    );
    // A knee declares x alone: one channel. Rigid joints have none.
    let knee = text.split("JOINT l_knee").nth(1).unwrap();
    assert!(
        knee.lines().nth(3).unwrap().trim() == "CHANNELS 1 Xrotation",
        "{knee:.200}"
    );
    let spine = text.split("JOINT spine").nth(1).unwrap();
    assert_eq!(spine.lines().nth(3).unwrap().trim(), "CHANNELS 0");
}

/// For a figure without initial orientations, the BVH angles are the frames' angles: the same
/// decomposition, reached from the orientation quaternions.
#[test]
fn without_initial_orientations_the_channels_are_the_frames_angles() {
    let figure = bundled("human");
    let frames = run(&figure, SCRIPTED);
    let motion = Motion::new(&figure, Some(&frames)).unwrap();
    let imported = import(&bvh::write(&motion));
    let channels = bvh::channels(&motion);
    let mut worst: f64 = 0.0;
    for (f, frame) in frames.frames.iter().enumerate() {
        let mut at = 0;
        for (j, c) in channels.iter().enumerate() {
            let rotations = c
                .iter()
                .filter(|c| matches!(c, bvh::Channel::Rotation(_)))
                .count();
            at += c.len() - rotations;
            if figure.parent(j as JointId).is_some() {
                // Every joint with dependents keeps exactly its declared channels.
                assert!(
                    rotations == frame.angles[j].len() || motion.is_leaf(j as JointId),
                    "{}",
                    figure.name(j as JointId)
                );
            }
            for k in 0..rotations.min(frame.angles[j].len()) {
                worst = worst.max((imported.values[f][at + k] - frame.angles[j][k]).abs());
            }
            at += rotations;
        }
    }
    assert!(worst < 1e-9, "worst angle difference {worst:e}°");
}

#[test]
fn with_initial_orientations_the_motion_comes_from_the_quaternions() {
    let figure = bundled("human");
    let o = orientations(figure.len(), 7);
    let frames = oriented_frames(&figure, &o, 12);
    let text = round_trip(&figure, o.clone(), Some(&frames));
    // A knee's x axis is not a global axis any more: its motion needs all three channels.
    let knee = text.split("JOINT l_knee").nth(1).unwrap();
    assert_eq!(
        knee.lines().nth(3).unwrap().trim(),
        "CHANNELS 3 Xrotation Yrotation Zrotation"
    );
    // Its initial pose alone needs none but its own.
    let rest = round_trip(&figure, o, None);
    let knee = rest.split("JOINT l_knee").nth(1).unwrap();
    assert_eq!(knee.lines().nth(3).unwrap().trim(), "CHANNELS 1 Xrotation");
}

/// The same motion given with and without initial orientations (`F_j · O_j` against `F_j`)
/// exports the same BVH: one code path.
#[test]
fn orientations_that_only_relabel_the_axes_change_nothing() {
    let figure = bundled("human");
    let frames = run(&figure, WALK);
    let o = orientations(figure.len(), 11);
    let mut oriented = frames.clone();
    for frame in &mut oriented.frames {
        for (q, oj) in frame.orientations.iter_mut().zip(&o) {
            *q = (DQuat::from_array(*q) * *oj).to_array();
        }
    }
    let plain = round_trip(&figure, identity(&figure), Some(&frames));
    let relabelled = round_trip(&figure, o, Some(&oriented));
    let a = import(&plain).values;
    let b = import(&relabelled).values;
    let worst = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst:e}");
}
