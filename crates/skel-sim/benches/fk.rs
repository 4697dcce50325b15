//! Speed of forward kinematics per frame (`Processor::pose_from_angles`: every joint's
//! position and local axes from every joint's angles), against the `k` crate's forward
//! kinematics of the same chain in the same run.
//!
//! Figures:
//! 1. `cmu_11`: CMU subject 11 imported from the repository's `tests/data/mocap/11.asf` (30 bones, `body` for the
//!    root, a leaf at each chain's end: 38 joints, 59 declared angles; see [`cmu_figure`]);
//! 2. `human_53`: the bundled human, 53 joints.
//!
//! Each frame sets every declared angle (eight frames of angles inside every range, taken in
//! turn) and computes the whole pose into the same [`Pose`], as an importer playing motion
//! does. The `k` side: one node per declared axis (a revolute joint; the first node of a
//! skel joint carries its offset from the parent and its initial rotation relative to the
//! parent's, the others nothing), a rigid joint one fixed node;
//! `Chain::set_joint_positions_unchecked` then `Chain::update_transforms`, which computes
//! every node's world transform. Outside the timed loop each case asserts that `k`'s world
//! positions and rotations for a frame equal skel's.
//!
//! `cargo bench -p skel-sim --bench fk` (about half a minute).

mod common;

use common::{figure, unit, HUMAN_COORDS, HUMAN_SKEL};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::{DQuat, DVec3};
use skel_diagnostics::FileId;
use skel_model::{AngleRange, Axis, Figure, NO_PARENT};
use skel_sim::{FkReport, Pose, Processor};
use std::hint::black_box;
use std::time::Duration;

/// CMU subject 11 (`tests/data/mocap/11.asf`) as `skelsim import`
/// writes it: `body` for the root, a joint per bone at the bone's start, a leaf at the end
/// of each chain, initial orientations from the `axis` lines.
fn cmu_figure() -> Figure {
    let asf = skel_testkit::mocap_text("11.asf");
    let imported = skel_import::import_asf(
        skel_import::Input::new(&asf, FileId(0)),
        None,
        "cmu11",
        &skel_import::ImportOptions::default(),
    );
    figure(&imported.skel_text, &imported.coords_text)
}

/// Eight frames of angles inside every range (a deterministic sweep).
fn frames(figure: &Figure) -> Vec<Vec<[f64; 3]>> {
    (0..8)
        .map(|f| {
            (0..figure.len())
                .map(|j| {
                    let mut a = [0.0; 3];
                    for (slot, decl) in figure.axes[j].iter().enumerate() {
                        let (lo, hi) = match decl.range {
                            AngleRange::Limited { min, max } => (min, max),
                            AngleRange::Free => (-170.0, 170.0),
                        };
                        let t = (0.5 + 0.4 * ((f * 7 + j * 3 + slot) as f64).sin()).clamp(0.0, 1.0);
                        a[slot] = lo + (hi - lo) * t;
                    }
                    a
                })
                .collect()
        })
        .collect()
}

fn k_quat(q: DQuat) -> k::UnitQuaternion<f64> {
    k::UnitQuaternion::from_quaternion(k::nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}

/// The figure as a `k` chain, and for each joint the index of its first node.
fn k_chain(sim: &Processor) -> (k::Chain<f64>, Vec<usize>) {
    let figure = sim.figure();
    let initial = sim.initial_pose();
    let mut nodes: Vec<k::Node<f64>> = Vec::new();
    let mut first = Vec::with_capacity(figure.len());
    let mut last = Vec::with_capacity(figure.len());
    for j in 0..figure.len() {
        let p = figure.parent[j];
        let (offset, rest) = if p == NO_PARENT {
            (initial.positions[j], initial.frames[j])
        } else {
            let parent = initial.frames[p as usize].inverse();
            (
                parent * (initial.positions[j] - initial.positions[p as usize]),
                parent * initial.frames[j],
            )
        };
        let axes: Vec<Axis> = figure.axes[j].iter().map(|d| d.axis).collect();
        first.push(nodes.len());
        let count = axes.len().max(1);
        for i in 0..count {
            let mut builder = k::NodeBuilder::new();
            if i == 0 {
                builder = builder
                    .translation(k::Translation3::new(offset.x, offset.y, offset.z))
                    .rotation(k_quat(rest));
            }
            let joint_type = match axes.get(i) {
                Some(&axis) => k::JointType::Rotational {
                    axis: k::nalgebra::Unit::new_normalize(unit(axis)),
                },
                None => k::JointType::Fixed,
            };
            let node = builder.joint_type(joint_type).into_node();
            let parent_node = if i == 0 {
                (p != NO_PARENT).then(|| last[p as usize])
            } else {
                Some(nodes.len() - 1)
            };
            if let Some(parent_node) = parent_node {
                node.set_parent(&nodes[parent_node]);
            }
            nodes.push(node);
        }
        last.push(nodes.len() - 1);
    }
    let _ = last;
    (k::Chain::from_nodes(nodes), first)
}

/// A frame's angles as `k`'s joint positions (radians, one per declared axis, in order).
fn k_positions(figure: &Figure, angles: &[[f64; 3]]) -> Vec<f64> {
    let mut out = Vec::new();
    for (j, a) in angles.iter().enumerate() {
        out.extend(a[..figure.axes[j].len()].iter().map(|d| d.to_radians()));
    }
    out
}

fn case(c: &mut Criterion, name: &str, figure: Figure) {
    let sim = Processor::new(figure).expect("coordinates for every joint");
    let frames = frames(sim.figure());
    let body = sim.initial_pose().positions[0];
    let mut pose = Pose::default();
    let mut report = FkReport::default();

    // k computes the same pose.
    let (chain, first) = k_chain(&sim);
    let k_frames: Vec<Vec<f64>> = frames
        .iter()
        .map(|f| k_positions(sim.figure(), f))
        .collect();
    for (angles, k_angles) in frames.iter().zip(&k_frames) {
        sim.pose_from_angles_into(body, angles, &mut pose, &mut report);
        assert!(report.is_clean(), "{name}: {report:?}");
        chain.set_joint_positions_unchecked(k_angles);
        let world = chain.update_transforms();
        let mut worst: f64 = 0.0;
        for j in 0..sim.figure().len() {
            let t = &world[first[j] + sim.figure().axes[j].len().max(1) - 1];
            let v = t.translation.vector;
            worst = worst.max((DVec3::new(v.x, v.y, v.z) - pose.positions[j]).length());
            let q = t.rotation;
            let kq = DQuat::from_xyzw(q.i, q.j, q.k, q.w);
            worst = worst.max(1.0 - kq.dot(pose.frames[j]).abs());
        }
        assert!(worst < 1e-9, "{name}: k and skel differ by {worst}");
    }

    let mut group = c.benchmark_group(format!("fk/{name}"));
    group
        .sample_size(50)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .throughput(Throughput::Elements(1));
    let mut i = 0;
    group.bench_function("skel", |b| {
        b.iter(|| {
            i = (i + 1) % frames.len();
            sim.pose_from_angles_into(
                black_box(body),
                black_box(&frames[i]),
                &mut pose,
                &mut report,
            );
            black_box(&pose);
        })
    });
    let mut i = 0;
    group.bench_function("k", |b| {
        b.iter(|| {
            i = (i + 1) % k_frames.len();
            chain.set_joint_positions_unchecked(black_box(&k_frames[i]));
            chain.update_transforms()
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    case(c, "cmu_11", cmu_figure());
    case(c, "human_53", figure(HUMAN_SKEL, HUMAN_COORDS));
}

criterion_group!(fk, benches);
criterion_main!(fk);
