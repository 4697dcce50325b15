//! Speed of the bend primitive, and of the same forward kinematics with the `k` crate.
//!
//! Four cases, each one request of the movement processor against the forward kinematics
//! that `k` (the Rust kinematics library for URDF robots) runs for the same motion:
//!
//! 1. `human_bend`: `body` of the bundled human turns about y (every joint visited);
//! 2. `human_pivot`: a global pivot of `body` about `l_heel` (every joint but the heel);
//! 3. `chain_10k`: the first joint of a 10 000-joint chain bends (all 10 000 visited);
//! 4. `tree_1m`: `body` of a generated 1 000 000-joint tree turns (every joint visited).
//!
//! Throughput is in joints visited, so criterion's elements/s is joints per second and
//! 1e9 / that is nanoseconds per joint. Requests alternate between +θ and −θ, inside every
//! range, so no constraint shortens one and the pose stays bounded; outside the timed loop
//! each case asserts that a request turns by exactly θ and that `k`'s world positions after
//! the same motion equal the processor's.
//!
//! The `k` side of each case: one node per joint (a revolute joint about the bent axis, its
//! origin the segment's offset from the parent), the bent joint's position set, then
//! `Chain::update_transforms` (which recomputes the world transform of every node below the
//! changed one and returns them all). `k` has no pivot; its figure for `human_pivot` is the
//! same motion of the whole figure as `human_bend`.
//!
//! `cargo bench -p skel-sim --bench bend` (about two minutes; filter with e.g. `-- chain`).

mod common;

use common::{figure, unit, HUMAN_COORDS, HUMAN_SKEL};
use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion, Throughput};
use glam::DVec3;
use skel_model::{Axis, Figure, JointId, NO_PARENT};
use skel_sim::{Processor, Request};
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Duration;

/// The angle of every request, in degrees.
const THETA: f64 = 10.0;

/// `body` and a limb of `n` joints `j1 … jn`, on a zigzag 1 cm per joint along y.
fn chain(n: usize) -> Figure {
    let mut skel = String::from("body: x -180 180 y -180 180 z -180 180;\n");
    let mut coords = String::from("body: 0 0 0;\n");
    for i in 1..=n {
        let _ = writeln!(skel, "j{i}: x -180 180;");
        let _ = writeln!(
            coords,
            "j{i}: {} {} {};",
            if i % 2 == 0 { 0.01 } else { -0.01 },
            0.01 * i as f64,
            if i % 3 == 0 { 0.005 } else { 0.0 }
        );
    }
    skel.push_str("begin body (");
    for i in 1..=n {
        let _ = write!(skel, "{}j{i}", if i == 1 { "" } else { " " });
    }
    skel.push_str(") end\n");
    figure(&skel, &coords)
}

/// A generated tree of `body` and `joints` joints (crates/skel-gen).
fn tree(joints: usize) -> Figure {
    let g = skel_gen::skeleton(joints, 1);
    figure(&g.skel, &g.coords)
}

/// The figure as a `k` tree in pre-order: every joint a revolute joint about `axis`, its
/// origin the offset from its parent (the root's: its position).
fn k_tree(figure: &Figure, axis: Axis) -> k::Chain<f64> {
    let axis = k::nalgebra::Unit::new_normalize(unit(axis));
    let mut nodes: Vec<k::Node<f64>> = Vec::with_capacity(figure.len());
    for j in 0..figure.len() {
        let p = figure.parent[j];
        let at = DVec3::from(figure.positions[j]);
        let offset = if p == NO_PARENT {
            at
        } else {
            at - DVec3::from(figure.positions[p as usize])
        };
        let node = k::NodeBuilder::new()
            .translation(k::Translation3::new(offset.x, offset.y, offset.z))
            .joint_type(k::JointType::Rotational { axis })
            .into_node();
        if p != NO_PARENT {
            node.set_parent(&nodes[p as usize]);
        }
        nodes.push(node);
    }
    k::Chain::from_nodes(nodes)
}

/// One case: the processor's requests alternating `request` and its opposite, and `k`
/// setting `joint` alternately to ±θ and updating the transforms.
struct Case {
    name: &'static str,
    sim: Processor,
    request: Request,
    /// The `k` tree and the node of the bent joint (None: no `k` run for this case).
    k: Option<(k::Chain<f64>, k::Node<f64>)>,
    visited: u64,
}

impl Case {
    fn new(name: &'static str, figure: Figure, request: Request, with_k: bool) -> Case {
        let visited = visited(&figure, &request);
        let k = with_k.then(|| {
            let chain = k_tree(&figure, request.axis);
            let node = chain
                .iter()
                .nth(request.joint as usize)
                .expect("a node per joint")
                .clone();
            (chain, node)
        });
        let mut sim = Processor::new(figure).expect("coordinates for every joint");
        // A request really moves the figure by θ, and back.
        let before = sim.pose().positions.clone();
        let outcome = sim.bend(&request).expect("a valid request");
        assert_eq!(outcome.applied, request.degrees, "{name}: shortened");
        let moved = before
            .iter()
            .zip(&sim.pose().positions)
            .filter(|(a, b)| (**a - **b).length() > 1e-9)
            .count() as u64;
        assert!(moved > 0, "{name}: nothing moved");
        // `k` computes the same positions for a bend (not for a pivot, which it cannot do).
        if let (Some((chain, node)), false) = (&k, request.is_pivot()) {
            node.set_joint_position(request.degrees.to_radians())
                .expect("a revolute joint");
            let world = chain.update_transforms();
            let worst = world
                .iter()
                .zip(&sim.pose().positions)
                .map(|(t, p)| {
                    let v = t.translation.vector;
                    (DVec3::new(v.x, v.y, v.z) - *p).length()
                })
                .fold(0.0, f64::max);
            assert!(worst < 1e-9, "{name}: k and skel differ by {worst}");
            node.set_joint_position(0.0).expect("a revolute joint");
        }
        let back = sim.bend(&opposite(&request)).expect("a valid request");
        assert_eq!(back.applied, -request.degrees, "{name}: shortened");
        Case {
            name,
            sim,
            request,
            k,
            visited,
        }
    }

    fn run(&mut self, c: &mut Criterion, samples: usize, seconds: u64) {
        let mut group: BenchmarkGroup<'_, WallTime> = c.benchmark_group(self.name);
        group
            .sample_size(samples)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(seconds))
            .throughput(Throughput::Elements(self.visited));
        let requests = [self.request.clone(), opposite(&self.request)];
        let sim = &mut self.sim;
        let mut i = 0;
        group.bench_function("skel", |b| {
            b.iter(|| {
                i ^= 1;
                sim.bend(black_box(&requests[i]))
            })
        });
        // Still moving by θ after all those requests.
        let outcome = sim.bend(&requests[i ^ 1]).expect("a valid request");
        assert_eq!(outcome.applied, requests[i ^ 1].degrees);
        if let Some((chain, node)) = &self.k {
            let angles = [THETA.to_radians(), -THETA.to_radians()];
            let mut i = 0;
            group.bench_function("k", |b| {
                b.iter(|| {
                    i ^= 1;
                    node.set_joint_position_unchecked(black_box(angles[i]));
                    chain.update_transforms()
                })
            });
        }
        group.finish();
    }
}

fn opposite(request: &Request) -> Request {
    Request {
        degrees: -request.degrees,
        ..request.clone()
    }
}

/// How many joints a request moves: the joint's subtree, less the pivots' subtrees.
fn visited(figure: &Figure, request: &Request) -> u64 {
    let whole = figure.subtree(request.joint).len();
    let skipped: usize = request.about.iter().map(|&p| figure.subtree(p).len()).sum();
    (whole - skipped) as u64
}

fn id(figure: &Figure, name: &str) -> JointId {
    figure
        .joint(name)
        .unwrap_or_else(|| panic!("no joint {name}"))
}

fn benches(c: &mut Criterion) {
    let human = figure(HUMAN_SKEL, HUMAN_COORDS);
    let body = id(&human, "body");
    let heel = id(&human, "l_heel");
    Case::new(
        "human_bend",
        human.clone(),
        Request::bend(body, Axis::Y, THETA),
        true,
    )
    .run(c, 50, 3);
    Case::new(
        "human_pivot",
        human,
        Request::pivot(body, &[heel], Axis::Y, THETA),
        false,
    )
    .run(c, 50, 3);

    let chain = chain(10_000);
    let first = id(&chain, "j1");
    Case::new(
        "chain_10k",
        chain,
        Request::bend(first, Axis::X, THETA),
        true,
    )
    .run(c, 30, 4);

    let tree = tree(999_999);
    let body = id(&tree, "body");
    let axis = tree.axes[body as usize]
        .iter()
        .next()
        .expect("body declares an axis")
        .axis;
    Case::new("tree_1m", tree, Request::bend(body, axis, THETA), true).run(c, 10, 6);
}

criterion_group!(bend, benches);
criterion_main!(bend);
