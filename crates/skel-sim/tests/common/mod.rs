//! Shared by the movement processor's tests: the bundled human, loaded and checked.

#![allow(dead_code)]

use glam::DVec3;
use skel_diagnostics::FileId;
use skel_sim::Processor;

pub const HUMAN_SKEL: &str = include_str!("../../../../skeletons/human.skel");
pub const HUMAN_COORDS: &str = include_str!("../../../../skeletons/human.coords");
pub const DRAGON_SKEL: &str = include_str!("../../../../skeletons/dragon.skel");
pub const DRAGON_COORDS: &str = include_str!("../../../../skeletons/dragon.coords");

pub fn figure(skel: &str, coords: &str) -> skel_model::Figure {
    let mut checked = skel_model::check_skeleton(skel, FileId(0));
    skel_model::apply_coords_text(&mut checked, coords, FileId(1));
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    checked.figure
}

/// `coords` with an `axis` clause on every line: angles and orders from a fixed
/// pseudo-random sequence, so that no joint's local axes are parallel to the global ones.
pub fn oriented_coords(coords: &str) -> String {
    const ORDERS: [&str; 6] = ["XYZ", "xzy", "YXZ", "yzx", "ZXY", "zyx"];
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut out = String::new();
    for line in coords.lines() {
        match line.trim_end().strip_suffix(';') {
            Some(entry) if entry.contains(':') && !line.trim_start().starts_with("/*") => {
                let mut angle = || (next() % 3600) as f64 / 10.0 - 180.0;
                let (ax, ay, az) = (angle(), angle(), angle());
                let order = ORDERS[(next() % 6) as usize];
                out.push_str(&format!("{entry} axis {ax:.1} {ay:.1} {az:.1} {order};\n"));
            }
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

/// `coords` with an `axis A 0 0 XYZ` clause on every line, `A` from a fixed sequence in
/// −60…60°: every joint's local axes turned about the global x, so that each x axis is
/// still the global x (a figure that means the same to a walk) but no y or z axis is.
pub fn turned_about_x(coords: &str) -> String {
    let mut out = String::new();
    for (i, line) in coords.lines().enumerate() {
        match line.trim_end().strip_suffix(';') {
            Some(entry) if entry.contains(':') && !line.trim_start().starts_with("/*") => {
                let angle = ((i * 37) % 121) as f64 - 60.0;
                out.push_str(&format!("{entry} axis {angle} 0 0 XYZ;\n"));
            }
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

/// The bundled human with every joint's local axes turned (see [`oriented_coords`]).
pub fn oriented_human() -> Processor {
    let figure = figure(HUMAN_SKEL, &oriented_coords(HUMAN_COORDS));
    assert!(figure.has_orientations());
    Processor::new(figure).expect("the human has coordinates")
}

pub fn human() -> Processor {
    Processor::new(figure(HUMAN_SKEL, HUMAN_COORDS)).expect("the human has coordinates")
}

pub fn id(sim: &Processor, name: &str) -> u32 {
    sim.figure()
        .joint(name)
        .unwrap_or_else(|| panic!("no joint {name}"))
}

pub fn pos(sim: &Processor, name: &str) -> DVec3 {
    sim.position(id(sim, name))
}

/// The largest relative change of any segment's length from the initial pose.
pub fn worst_length_error(sim: &Processor) -> f64 {
    let figure = sim.figure();
    let (now, then) = (&sim.pose().positions, &sim.initial_pose().positions);
    let mut worst: f64 = 0.0;
    for j in 0..figure.len() {
        // The top node is a reference point, not a bone.
        let Some(p) = figure.parent(j as u32).filter(|&p| p != 0) else {
            continue;
        };
        let p = p as usize;
        let (a, b) = ((now[j] - now[p]).length(), (then[j] - then[p]).length());
        if b > 0.0 {
            worst = worst.max((a - b).abs() / b);
        }
    }
    worst
}

/// The largest departure of any joint's axes from orthonormality.
pub fn worst_orthonormality_error(sim: &Processor) -> f64 {
    let mut worst: f64 = 0.0;
    for j in 0..sim.figure().len() as u32 {
        let [x, y, z] = sim.axes(j);
        for (a, b) in [(x, y), (y, z), (z, x)] {
            worst = worst.max(a.dot(b).abs());
        }
        for a in [x, y, z] {
            worst = worst.max((a.length() - 1.0).abs());
        }
        worst = worst.max((x.cross(y) - z).length());
    }
    worst
}
