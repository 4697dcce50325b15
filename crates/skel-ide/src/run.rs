//! Scripts run as you type: what only running finds (W0501 a shortened request, E0502 pivots
//! off their axis, E0503 a pivot that would detach a joint), found in the editor as
//! `skelsim run --check` finds it, within a budget.
//!
//! A script is run by the movement processor itself ([`skel_sim::run_program_partially`]),
//! never by a second model of it. An editor runs a script after every pause in typing, so a
//! run is bounded: by frames and by time ([`Budget::EDITOR`]), and it stops as soon as the
//! caller says it is superseded (the next change). What the frames made before the stop
//! found is kept, and the run says how far it got.

use crate::ScriptAnalysis;
use skel_diagnostics::{count, Diagnostic};
use skel_frames::Frames;
use skel_sim::{FrameSink, Pose, Processor, RunOptions};
use std::time::{Duration, Instant};

/// How much of a script one run may make.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    pub frames: u64,
    pub time: Duration,
}

impl Budget {
    /// The language server's: 20 000 frames (11 minutes at 30 fps, five times the bundled
    /// walk script) or a quarter of a second, whichever comes first — long enough for the
    /// scripts people write by hand, short enough that a run never holds up the next change.
    pub const EDITOR: Budget = Budget {
        frames: 20_000,
        time: Duration::from_millis(250),
    };

    /// The live preview's: the frames are kept and sent to the editor (about 4 KB a frame for
    /// the human), so fewer of them — 3 000 frames, 100 seconds at 30 fps — in the same
    /// quarter of a second.
    pub const PREVIEW: Budget = Budget {
        frames: 3_000,
        time: Duration::from_millis(250),
    };
}

/// Why a run stopped before the script's end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stopped {
    /// It made the budget's frames.
    Frames,
    /// It ran for the budget's time.
    Time,
    /// The caller said it was superseded.
    Cancelled,
}

/// A script's run: what it found and how far it got.
#[derive(Debug)]
pub struct ScriptRun {
    /// The processor's diagnostics (W0501, E0502, E0503), in the script's file, with
    /// secondary labels into the figure's.
    pub diagnostics: Vec<Diagnostic>,
    /// Frames made, the initial pose included.
    pub frames: u64,
    /// Frames the whole script makes.
    pub total: u64,
    pub stopped: Option<Stopped>,
    /// The frames themselves, when the run was asked to keep them ([`run_script_keeping`]).
    pub kept: Option<Frames>,
    budget: Budget,
}

impl ScriptRun {
    /// What to tell the user when the budget cut the run short: the diagnostics above cover
    /// only the frames it made. `None` when it ran to the end (or was superseded, when nobody
    /// sees it).
    pub fn cut_short(&self) -> Option<String> {
        let budget = match self.stopped? {
            Stopped::Frames => count(self.budget.frames, "frame"),
            Stopped::Time => format!("{} ms", self.budget.time.as_millis()),
            Stopped::Cancelled => return None,
        };
        Some(format!(
            "the editor ran the first {} of {} of this script (its budget for a run is {budget}); `skelsim run --check` runs them all",
            count(self.frames, "frame"),
            self.total
        ))
    }
}

/// Runs a script that checked clean against its figure, as `skelsim run --check` does, within
/// `budget`; `cancelled` is asked every few frames whether the run is still wanted. `None`
/// when there is nothing to run: no figure, errors in the script or the figure, or a figure
/// the processor cannot move (no coordinates).
pub fn run_script(
    analysis: &ScriptAnalysis,
    budget: Budget,
    cancelled: &dyn Fn() -> bool,
) -> Option<ScriptRun> {
    run(analysis, budget, cancelled, false)
}

/// [`run_script`], keeping the frames it makes (at `fps`) in [`ScriptRun::kept`]: the live
/// preview's run.
pub fn run_script_keeping(
    analysis: &ScriptAnalysis,
    budget: Budget,
    cancelled: &dyn Fn() -> bool,
) -> Option<ScriptRun> {
    run(analysis, budget, cancelled, true)
}

fn run(
    analysis: &ScriptAnalysis,
    budget: Budget,
    cancelled: &dyn Fn() -> bool,
    keep: bool,
) -> Option<ScriptRun> {
    let program = analysis.program.as_ref()?;
    let figure = analysis.figure.as_ref()?.checked.figure.clone();
    let kept = keep.then(|| Frames::new(&figure, skel_frames::DEFAULT_FPS));
    let mut sim = Processor::new(figure).ok()?;
    let mut sink = Budgeted {
        made: 0,
        budget,
        started: Instant::now(),
        cancelled,
        stopped: None,
        kept,
    };
    let options = RunOptions {
        strict: false,
        initial_frame: true,
    };
    let (diagnostics, _) =
        skel_sim::run_program_partially(program, &mut sim, options, &mut sink, &mut |_, _| {});
    Some(ScriptRun {
        diagnostics,
        frames: sink.made,
        total: program.frames,
        stopped: sink.stopped,
        kept: sink.kept,
        budget,
    })
}

/// A sink that counts frames (and keeps them, for the preview) and fails when the run must
/// stop: the processor's one way to end a run early.
struct Budgeted<'a> {
    made: u64,
    budget: Budget,
    started: Instant,
    cancelled: &'a dyn Fn() -> bool,
    stopped: Option<Stopped>,
    kept: Option<Frames>,
}

/// How often (in frames) a run asks whether it was superseded: the question takes a lock.
const ASK_EVERY: u64 = 32;

impl FrameSink for Budgeted<'_> {
    fn frame(&mut self, pose: &Pose) -> std::io::Result<()> {
        let stop = if self.made >= self.budget.frames {
            Some(Stopped::Frames)
        } else if self.started.elapsed() > self.budget.time {
            Some(Stopped::Time)
        } else if self.made.is_multiple_of(ASK_EVERY) && (self.cancelled)() {
            Some(Stopped::Cancelled)
        } else {
            None
        };
        if let Some(why) = stop {
            self.stopped = Some(why);
            return Err(std::io::Error::other("the run was stopped"));
        }
        self.made += 1;
        if let Some(frames) = &mut self.kept {
            frames.push_pose(pose);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Analysis, Side};
    use skel_diagnostics::Code;
    use std::sync::Arc;

    fn human() -> Arc<Analysis> {
        let (_, skel, coords) = skel_model::bundled::FIGURES
            .iter()
            .find(|f| f.0 == "human")
            .copied()
            .unwrap();
        Arc::new(Analysis::new(Some(skel), Some(coords)))
    }

    fn run(text: &str, budget: Budget) -> ScriptRun {
        let analysis = ScriptAnalysis::new(text, Some(human()), "human");
        run_script(&analysis, budget, &|| false).expect("a clean script runs")
    }

    fn codes(run: &ScriptRun) -> Vec<Code> {
        run.diagnostics.iter().map(|d| d.code).collect()
    }

    #[test]
    fn a_shortened_request_and_a_detaching_pivot_are_found_by_running() {
        let r = run(
            "bend l_knee x 30 over 5\nbend l_knee x 999\n",
            Budget::EDITOR,
        );
        assert_eq!(codes(&r), [Code::RequestShortened]);
        let d = &r.diagnostics[0];
        assert_eq!(Side::of(d.primary.span.file), Side::Script);
        assert_eq!(d.primary.span.start, 24);
        assert_eq!((r.frames, r.total, r.stopped), (7, 7, None));
        assert_eq!(r.cut_short(), None);
        let off_axis = run("pivot body about l_ankle r_toe x 5\n", Budget::EDITOR);
        assert_eq!(codes(&off_axis), [Code::PivotsOffAxis]);
    }

    #[test]
    fn a_run_stops_at_its_frame_budget_with_what_it_found_so_far() {
        let budget = Budget {
            frames: 10,
            time: Duration::from_secs(60),
        };
        let r = run("bend l_knee x 999\nframe 40\nbend l_elbow x -999\n", budget);
        assert_eq!(r.stopped, Some(Stopped::Frames));
        assert_eq!((r.frames, r.total), (10, 43));
        // The first request ran whole; the last was never reached.
        assert_eq!(codes(&r), [Code::RequestShortened]);
        let note = r.cut_short().unwrap();
        assert!(note.contains("the first 10 frames of 43"), "{note}");
        assert!(note.contains("its budget for a run is 10 frames"), "{note}");
    }

    #[test]
    fn a_superseded_run_stops_and_says_nothing() {
        let analysis = ScriptAnalysis::new("frame 5000\n", Some(human()), "human");
        let r = run_script(&analysis, Budget::EDITOR, &|| true).unwrap();
        assert_eq!(r.stopped, Some(Stopped::Cancelled));
        assert_eq!(r.frames, 0);
        assert_eq!(r.cut_short(), None);
    }

    #[test]
    fn nothing_runs_without_a_figure_or_with_errors() {
        let none = ScriptAnalysis::new("bend l_knee x 10\n", None, "");
        assert!(run_script(&none, Budget::EDITOR, &|| false).is_none());
        let wrong = ScriptAnalysis::new("bend l_kneee x 10\n", Some(human()), "human");
        assert!(run_script(&wrong, Budget::EDITOR, &|| false).is_none());
    }
}
