//! Movement scripts: checked against a figure (`skel_sim::check_moves`), then, when clean,
//! run (`skel_sim::run_program`) under a cap of [`MAX_FRAMES`] frames. Input: one byte
//! choosing the figure (0-2: a bundled one, human, dragon, hand; else the figure in the
//! input), then the script; with a figure in the input, its skeleton, [`skel_fuzz::MARKER`],
//! its coordinates, the marker, the script.
//!
//! Asserts: no panic; every diagnostic's labels lie inside the skeleton, the coordinates or
//! the script; a clean program makes at most the cap's frames, and running it makes exactly
//! as many as the check said; every position is finite; every segment (joint to parent,
//! below the top node, which is a reference point) keeps its length within 1e-6 of it.

#![no_main]

use libfuzzer_sys::fuzz_target;
use skel_diagnostics::FileId;
use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};

const MAX_FRAMES: u64 = 2_000;
const SKEL: FileId = FileId(0);
const COORDS: FileId = FileId(1);
const SCRIPT: FileId = FileId(2);

fuzz_target!(|data: &[u8]| {
    let (choice, rest) = skel_fuzz::choice(data);
    let lossy = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    let (skel, coords, script) = match skel_model::bundled::FIGURES.get(usize::from(choice)) {
        Some(&(_, skel, coords)) => (skel.to_string(), coords.to_string(), lossy(rest)),
        None => {
            let parts = skel_fuzz::parts(rest, 3);
            (lossy(parts[0]), lossy(parts[1]), lossy(parts[2]))
        }
    };
    let mut checked = skel_model::check_skeleton(&skel, SKEL);
    skel_model::apply_coords_text(&mut checked, &coords, COORDS);
    if checked.has_errors() {
        return;
    }
    let options = ScriptOptions {
        max_frames: MAX_FRAMES,
    };
    let (program, diagnostics) = check_moves(&script, SCRIPT, &checked.figure, options);
    let texts = [
        (SKEL, skel.as_str()),
        (COORDS, coords.as_str()),
        (SCRIPT, script.as_str()),
    ];
    skel_fuzz::assert_spans_inside(&diagnostics, &texts);
    if diagnostics.iter().any(|d| d.is_error()) {
        return;
    }
    assert!(
        program.frames <= MAX_FRAMES,
        "{} frames over the cap",
        program.frames
    );
    let Ok(mut sim) = Processor::new(checked.figure) else {
        return;
    };
    let mut sink = Lengths {
        parent: Vec::new(),
        initial: sim.initial_pose().clone(),
        frames: 0,
    };
    sink.parent = (0..sim.figure().len() as u32)
        .map(|j| sim.figure().parent(j))
        .collect();
    let options = RunOptions {
        strict: false,
        initial_frame: true,
    };
    let report = run_program(&program, &mut sim, options, &mut sink, &mut |_, _| {});
    let report = report.expect("the sink never fails");
    skel_fuzz::assert_spans_inside(&report, &texts);
    assert_eq!(sink.frames, program.frames, "frames made");
});

/// A frame sink that holds every frame to the initial pose's segment lengths.
struct Lengths {
    parent: Vec<Option<u32>>,
    initial: Pose,
    frames: u64,
}

impl skel_sim::FrameSink for Lengths {
    fn frame(&mut self, pose: &Pose) -> std::io::Result<()> {
        self.frames += 1;
        assert!(
            pose.positions.iter().all(|p| p.is_finite()),
            "a position is not finite"
        );
        let (now, then) = (&pose.positions, &self.initial.positions);
        for (j, parent) in self.parent.iter().enumerate() {
            let Some(p) = parent.filter(|&p| p != 0).map(|p| p as usize) else {
                continue;
            };
            let (a, b) = ((now[j] - now[p]).length(), (then[j] - then[p]).length());
            if b > 0.0 {
                assert!(
                    (a - b).abs() <= 1e-6 * b,
                    "frame {}: segment {p}-{j} was {b}, is {a}",
                    self.frames - 1
                );
            }
        }
        Ok(())
    }
}
