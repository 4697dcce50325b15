//! Long runs stay exact: after a million random valid requests every segment keeps its
//! length and every joint's axes stay orthonormal, to 1e-9 relative, and no joint has left
//! its ranges.

// It reports what it measured on stderr (`--nocapture`); the print lints are for libraries.
#![allow(clippy::print_stderr)]

mod common;

use common::*;
use skel_model::{AngleRange, Axis};
use skel_sim::Request;

/// xorshift64*: a small deterministic generator, so a failure can be replayed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn a_million_random_requests_keep_lengths_axes_and_ranges() {
    let mut sim = human();
    let figure = sim.figure().clone();
    let movable: Vec<u32> = (0..figure.len() as u32)
        .filter(|&j| !figure.is_rigid(j))
        .collect();
    let supports: Vec<u32> = ["l_heel", "r_heel", "l_toe", "r_toe", "l_balloffoot"]
        .iter()
        .map(|n| id(&sim, n))
        .collect();
    let body = id(&sim, "body");
    let mut rng = Rng(0x5eed_1982);
    let (mut valid, mut shortened) = (0u32, 0u32);
    while valid < 1_000_000 {
        let request = if rng.below(10) == 0 {
            let axis = [Axis::X, Axis::Y, Axis::Z][rng.below(3)];
            let support = supports[rng.below(supports.len())];
            Request::pivot(body, &[support], axis, rng.uniform(-10.0, 10.0))
        } else {
            let joint = movable[rng.below(movable.len())];
            let axes: Vec<Axis> = figure.axes[joint as usize].iter().map(|d| d.axis).collect();
            Request::bend(joint, axes[rng.below(axes.len())], rng.uniform(-20.0, 20.0))
        };
        if let Ok(outcome) = sim.bend(&request) {
            valid += 1;
            shortened += u32::from(outcome.shortened());
        }
    }
    // The walk must have explored the ranges, not stood still.
    assert!(
        shortened > 10_000,
        "only {shortened} requests reached a limit"
    );
    let lengths = worst_length_error(&sim);
    let axes = worst_orthonormality_error(&sim);
    eprintln!("after 1e6 requests ({shortened} shortened): lengths {lengths:e}, axes {axes:e}");
    assert!(lengths < 1e-9, "segment lengths drifted by {lengths:e}");
    assert!(axes < 1e-9, "axes drifted from orthonormal by {axes:e}");
    for j in 0..figure.len() as u32 {
        if sim.is_leaf(j) {
            continue;
        }
        for (i, decl) in figure.axes[j as usize].iter().enumerate() {
            if let AngleRange::Limited { min, max } = decl.range {
                let a = sim.angles(j)[i];
                assert!(
                    a >= min - 1e-6 && a <= max + 1e-6,
                    "{} {} = {a} outside {min}..{max}",
                    figure.name(j),
                    decl.axis
                );
            }
        }
    }
}
