//! Speed of forward kinematics per frame (`Processor::pose_from_angles`: every joint's
//! position and local axes from every joint's angles), against the `k` crate's forward
//! kinematics of the same chain in the same run.
//!
//! Figures:
//! 1. `cmu_31`: a CMU-like humanoid, the 31 bones of CMU subject 11, `root` included (see
//!    [`cmu_figure`]);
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
use skel_model::{AngleRange, Axis, Figure, NO_PARENT};
use skel_sim::{FkReport, Pose, Processor};
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Duration;

/// One bone of CMU subject 11 (`/work/shared/data/mocap/11.asf`): name, parent (`root` for
/// the top), direction, length, `axis` angles (XYZ), `dof`.
type Bone = (
    &'static str,
    &'static str,
    [f64; 3],
    f64,
    [f64; 3],
    &'static str,
);

/// The bones of 11.asf but `root`, in its hierarchy's pre-order, its numbers rounded.
#[rustfmt::skip]
const CMU_BONES: [Bone; 30] = [
    ("lhipjoint", "root",      [0.638, -0.720, 0.274],  2.561, [0.0, 0.0, 0.0],      ""),
    ("lfemur",    "lhipjoint", [0.342, -0.940, 0.0],    7.332, [0.0, 0.0, 20.0],     "x y z"),
    ("ltibia",    "lfemur",    [0.342, -0.940, 0.0],    7.808, [0.0, 0.0, 20.0],     "x"),
    ("lfoot",     "ltibia",    [0.089, -0.245, 0.965],  1.959, [-90.0, 0.0, 20.0],   "x z"),
    ("ltoes",     "lfoot",     [0.0, 0.0, 1.0],         0.984, [-90.0, 0.0, 20.0],   "x"),
    ("rhipjoint", "root",      [-0.611, -0.740, 0.281], 2.492, [0.0, 0.0, 0.0],      ""),
    ("rfemur",    "rhipjoint", [-0.342, -0.940, 0.0],   7.151, [0.0, 0.0, -20.0],    "x y z"),
    ("rtibia",    "rfemur",    [-0.342, -0.940, 0.0],   8.063, [0.0, 0.0, -20.0],    "x"),
    ("rfoot",     "rtibia",    [-0.073, -0.202, 0.977], 2.053, [-90.0, 0.0, -20.0],  "x z"),
    ("rtoes",     "rfoot",     [0.0, 0.0, 1.0],         1.034, [-90.0, 0.0, -20.0],  "x"),
    ("lowerback", "root",      [0.002, 0.981, -0.196],  2.104, [0.0, 0.0, 0.0],      "x y z"),
    ("upperback", "lowerback", [0.009, 1.0, -0.008],    2.122, [0.0, 0.0, 0.0],      "x y z"),
    ("thorax",    "upperback", [0.005, 0.997, 0.081],   2.208, [0.0, 0.0, 0.0],      "x y z"),
    ("lowerneck", "thorax",    [-0.065, 0.985, 0.160],  1.786, [0.0, 0.0, 0.0],      "x y z"),
    ("upperneck", "lowerneck", [0.054, 0.982, -0.183],  1.826, [0.0, 0.0, 0.0],      "x y z"),
    ("head",      "upperneck", [0.025, 0.997, -0.080],  1.839, [0.0, 0.0, 0.0],      "x y z"),
    ("lclavicle", "thorax",    [0.937, 0.340, -0.076],  3.524, [0.0, 0.0, 0.0],      "y z"),
    ("lhumerus",  "lclavicle", [1.0, 0.0, 0.0],         5.673, [180.0, -30.0, -90.0], "x y z"),
    ("lradius",   "lhumerus",  [1.0, 0.0, 0.0],         3.507, [180.0, -30.0, -90.0], "x"),
    ("lwrist",    "lradius",   [1.0, 0.0, 0.0],         1.753, [0.0, 90.0, 90.0],    "y"),
    ("lhand",     "lwrist",    [1.0, 0.0, 0.0],         0.663, [0.0, 90.0, 90.0],    "x z"),
    ("lfingers",  "lhand",     [1.0, 0.0, 0.0],         0.534, [0.0, 90.0, 90.0],    "x"),
    ("lthumb",    "lwrist",    [0.707, 0.0, 0.707],     0.767, [-90.0, 45.0, 0.0],   "x z"),
    ("rclavicle", "thorax",    [-0.937, 0.330, -0.118], 3.660, [0.0, 0.0, 0.0],      "y z"),
    ("rhumerus",  "rclavicle", [-1.0, 0.0, 0.0],        5.734, [180.0, 30.0, 90.0],  "x y z"),
    ("rradius",   "rhumerus",  [-1.0, 0.0, 0.0],        3.528, [180.0, 30.0, 90.0],  "x"),
    ("rwrist",    "rradius",   [-1.0, 0.0, 0.0],        1.764, [0.0, -90.0, -90.0],  "y"),
    ("rhand",     "rwrist",    [-1.0, 0.0, 0.0],        0.687, [0.0, -90.0, -90.0],  "x z"),
    ("rfingers",  "rhand",     [-1.0, 0.0, 0.0],        0.554, [0.0, -90.0, -90.0],  "x"),
    ("rthumb",    "rwrist",    [-0.707, 0.0, 0.707],    0.795, [-90.0, -45.0, 0.0],  "x z"),
];

/// The CMU-like humanoid the benchmark measures: today a stand-in written from the numbers
/// of 11.asf (a joint per bone at the bone's end, with the bone's degrees of freedom and
/// `axis` orientation, and `body` for `root`, with three axes: 31 joints, 59 angles).
/// **The one place to change** once `skel-import` exists: return the imported figure of
/// `/work/shared/data/mocap/11.asf` instead, and every case below runs on it unchanged.
fn cmu_figure() -> Figure {
    let mut skel = String::from("body: x -180 180 y -180 180 z -180 180;\n");
    let mut coords = String::from("body: 0 0 0;\n");
    let mut ends: Vec<(&str, [f64; 3])> = vec![("root", [0.0; 3])];
    for (name, parent, direction, length, axis, dof) in CMU_BONES {
        let start = ends.iter().find(|e| e.0 == parent).expect("parent first").1;
        let end = [0, 1, 2].map(|k| start[k] + direction[k] * length * 0.45);
        ends.push((name, end));
        let _ = write!(skel, "{name}:");
        for a in dof.split_whitespace() {
            let _ = write!(skel, " {a} -170 170");
        }
        skel.push_str(";\n");
        let _ = writeln!(
            coords,
            "{name}: {:.5} {:.5} {:.5} axis {} {} {} XYZ;",
            end[0], end[1], end[2], axis[0], axis[1], axis[2]
        );
    }
    // The hierarchy: a chain of single dependents is a limb, a joint with several a compound.
    fn write_limb(out: &mut String, first: &str) {
        let children =
            |p: &str| -> Vec<&str> { CMU_BONES.iter().filter(|b| b.1 == p).map(|b| b.0).collect() };
        out.push('(');
        let mut at = first;
        loop {
            let next = children(at);
            if next.len() == 1 {
                let _ = write!(out, "{at} ");
                at = next[0];
                continue;
            }
            if next.is_empty() {
                out.push_str(at);
            } else {
                let _ = write!(out, "begin {at}");
                for k in next {
                    out.push(' ');
                    write_limb(out, k);
                }
                out.push_str(" end");
            }
            break;
        }
        out.push(')');
    }
    skel.push_str("begin body");
    for bone in CMU_BONES.iter().filter(|b| b.1 == "root") {
        skel.push(' ');
        write_limb(&mut skel, bone.0);
    }
    skel.push_str(" end\n");
    let figure = figure(&skel, &coords);
    assert_eq!(figure.len(), 31, "body and a joint per bone");
    figure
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
    case(c, "cmu_31", cmu_figure());
    case(c, "human_53", figure(HUMAN_SKEL, HUMAN_COORDS));
}

criterion_group!(fk, benches);
criterion_main!(fk);
