//! The live preview: what an editor shows beside a file. For a script, the frames it makes —
//! the movement processor's own, from a budgeted run like the one that finds the editor's
//! run-time diagnostics ([`crate::run_script`]) — and for a skeleton or coordinate file, the
//! figure at rest. With them go the statement that made each frame and where each joint is
//! declared, so that the picture and the source lead to each other (docs/lsp.md, "Preview").

use crate::run::{run_script_keeping, Budget, Stopped};
use crate::{Analysis, Place, ScriptAnalysis, Side};
use skel_frames::{Frames, DEFAULT_FPS};
use skel_sim::{Op, Processor};

/// What the preview shows.
#[derive(Debug)]
pub struct Preview {
    /// The frames, in the `skel-frames` format the player reads.
    pub frames: Frames,
    /// The statements that made the frames, in frame order (empty for a figure at rest).
    pub statements: Vec<StatementFrames>,
    /// Where each joint of `frames` is declared (or, undeclared, placed) in the skeleton.
    pub joints: Vec<Option<Place>>,
    /// Frames the whole script makes (1 for a figure at rest).
    pub total: u64,
    /// What to tell the user when the budget cut the run short.
    pub cut_short: Option<String>,
}

/// The frames one statement made: `first .. first + count`, frame 0 being the initial pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StatementFrames {
    pub first: u64,
    pub count: u64,
    /// The statement's bytes in the script.
    pub start: usize,
    pub end: usize,
}

/// Why there is nothing to preview: the editor keeps showing the last preview it had, and
/// says this.
pub type NoPreview = &'static str;

/// The preview of a script: its run within `budget`, stopped when `cancelled` says so.
pub fn preview_script(
    analysis: &ScriptAnalysis,
    budget: Budget,
    cancelled: &dyn Fn() -> bool,
) -> Result<Preview, NoPreview> {
    let Some(figure) = &analysis.figure else {
        return Err("no figure was found for this script");
    };
    let Some(program) = &analysis.program else {
        return Err("the script or its figure has errors");
    };
    let run = run_script_keeping(analysis, budget, cancelled)
        .ok_or("the figure cannot be moved (it has no coordinates)")?;
    if run.stopped == Some(Stopped::Cancelled) {
        return Err("a newer change superseded this run");
    }
    let cut_short = run.cut_short();
    let frames = run.kept.ok_or("the run kept no frames")?;
    let mut statements = Vec::new();
    statement_frames(
        &program.ops,
        &mut 1,
        frames.frames.len() as u64,
        &mut statements,
    );
    Ok(Preview {
        joints: declarations(figure),
        frames,
        statements,
        total: run.total,
        cut_short,
    })
}

/// The preview of a skeleton or coordinate file: the figure at rest, one frame.
pub fn preview_figure(analysis: &Analysis) -> Result<Preview, NoPreview> {
    if analysis.skeleton.is_none() {
        return Err("no skeleton was found for these coordinates");
    }
    if analysis.checked.has_errors() {
        return Err("the figure has errors");
    }
    let sim = Processor::new(analysis.checked.figure.clone())
        .map_err(|_| "the figure cannot be drawn (it has no coordinates)")?;
    let mut frames = Frames::new(&analysis.checked.figure, DEFAULT_FPS);
    frames.push_pose(sim.pose());
    Ok(Preview {
        frames,
        statements: Vec::new(),
        joints: declarations(analysis),
        total: 1,
        cut_short: None,
    })
}

impl Preview {
    /// The statement that made a frame (`None` for the initial pose).
    pub fn statement_of_frame(&self, frame: u64) -> Option<&StatementFrames> {
        let i = self.statements.partition_point(|s| s.first <= frame);
        let s = self.statements.get(i.checked_sub(1)?)?;
        (frame < s.first + s.count).then_some(s)
    }

    /// The first frame made by the innermost statement around a script offset (a bend inside
    /// a `together` block leads to the block's first frame, a statement inside a `repeat` to
    /// its first time round).
    pub fn frame_of_offset(&self, offset: usize) -> Option<u64> {
        self.statements
            .iter()
            .filter(|s| s.start <= offset && offset <= s.end)
            .min_by_key(|s| (s.end - s.start, s.first))
            .map(|s| s.first)
    }
}

/// Appends the frames each op makes, from frame `next`, up to `made` (the frames the run
/// made): the run's own order, with every time round a `repeat` listed.
fn statement_frames(ops: &[Op], next: &mut u64, made: u64, out: &mut Vec<StatementFrames>) {
    for op in ops {
        if *next >= made {
            return;
        }
        let (span, frames) = match op {
            Op::Move { frames, span, .. }
            | Op::Together { frames, span, .. }
            | Op::Hold { frames, span } => (span, u64::from(*frames)),
            Op::Reset { span } => (span, 1),
            Op::Call { call, span } => (span, u64::from(call.frames)),
            Op::Repeat { count, body } => {
                // A body that makes no frames is skipped, not walked a million times.
                if skel_sim::script::frames_of(body) > 0 {
                    for _ in 0..*count {
                        statement_frames(body, next, made, out);
                        if *next >= made {
                            return;
                        }
                    }
                }
                continue;
            }
        };
        if frames > 0 {
            out.push(StatementFrames {
                first: *next,
                count: frames.min(made - *next),
                start: span.start as usize,
                end: span.end as usize,
            });
        }
        *next = next.saturating_add(frames);
    }
}

/// Each joint's declaration (or placement) in the skeleton.
fn declarations(analysis: &Analysis) -> Vec<Option<Place>> {
    let figure = &analysis.checked.figure;
    (0..figure.len())
        .map(|j| {
            let span = figure.declared_at[j].or(figure.placed_at.get(j).copied())?;
            Some(Place {
                side: Side::of(span.file),
                start: span.start as usize,
                end: span.end as usize,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    const LEG: &str = "hip: x -120 30;\nknee: x 0 150;\nbegin body\n  (hip knee foot)\nend\n";
    const LEG_COORDS: &str = "body: 0 1 0;\nhip: 0 1 0;\nknee: 0 0.5 0;\nfoot: 0 0 0;\n";

    fn leg() -> Arc<Analysis> {
        Arc::new(Analysis::new(Some(LEG), Some(LEG_COORDS)))
    }

    fn preview(script: &str) -> Preview {
        let analysis = ScriptAnalysis::new(script, Some(leg()), "leg.skel");
        assert_eq!(analysis.diagnostics, vec![], "{script}");
        preview_script(&analysis, Budget::PREVIEW, &|| false).unwrap()
    }

    fn joint(p: &Preview, name: &str) -> usize {
        p.frames.joints.iter().position(|j| j.name == name).unwrap()
    }

    fn text_of<'a>(script: &'a str, s: &StatementFrames) -> &'a str {
        &script[s.start..s.end]
    }

    #[test]
    fn every_frame_but_the_first_has_its_statement() {
        let script =
            "bend knee x 30 over 4\nframe 2\nrepeat 2\n  bend hip x 10 over 3\nend\nreset\n";
        let p = preview(script);
        assert_eq!(p.frames.frames.len(), 1 + 4 + 2 + 2 * 3 + 1);
        assert_eq!(p.total, 14);
        let made: Vec<_> = p
            .statements
            .iter()
            .map(|s| (s.first, s.count, text_of(script, s)))
            .collect();
        assert_eq!(
            made,
            vec![
                (1, 4, "bend knee x 30 over 4"),
                (5, 2, "frame 2"),
                (7, 3, "bend hip x 10 over 3"),
                (10, 3, "bend hip x 10 over 3"),
                (13, 1, "reset"),
            ]
        );
        assert_eq!(p.statement_of_frame(0), None);
        for f in 1..14 {
            let s = p.statement_of_frame(f).expect("a statement");
            assert!(s.first <= f && f < s.first + s.count);
        }
        assert_eq!(p.statement_of_frame(14), None);
    }

    #[test]
    fn the_frames_are_the_processors() {
        let p = preview("bend knee x 90 over 2\n");
        let knee = joint(&p, "knee");
        let foot = joint(&p, "foot");
        let last = &p.frames.frames[2];
        // The knee bent 90°: the foot is half a unit from it, level with it.
        let (k, f) = (last.positions[knee], last.positions[foot]);
        assert!((k[1] - f[1]).abs() < 1e-9, "{k:?} {f:?}");
        assert!(((k[2] - f[2]).abs() - 0.5).abs() < 1e-9, "{k:?} {f:?}");
        assert_eq!(last.angles[knee], vec![90.0]);
    }

    #[test]
    fn the_cursor_leads_to_the_innermost_statement() {
        let script = "frame\ntogether over 5\n  bend knee x 30\n  bend hip x 10\nend\n";
        let p = preview(script);
        let at = |needle: &str| p.frame_of_offset(script.find(needle).unwrap());
        assert_eq!(at("frame"), Some(1));
        assert_eq!(at("hip x"), Some(2));
        assert_eq!(p.frame_of_offset(script.len() + 10), None);
    }

    #[test]
    fn a_repeat_of_nothing_costs_nothing() {
        // A million times round an empty block, a million times: no frames, no time.
        let p = preview("repeat 1000000\n  repeat 1000000\n  end\nend\nframe\n");
        assert_eq!(p.statements.len(), 1);
        assert_eq!(p.statements[0].first, 1);
    }

    #[test]
    fn the_budget_cuts_the_frames_and_says_so() {
        let analysis = ScriptAnalysis::new("frame 100\n", Some(leg()), "leg.skel");
        let budget = Budget {
            frames: 10,
            ..Budget::PREVIEW
        };
        let p = preview_script(&analysis, budget, &|| false).unwrap();
        assert_eq!(p.frames.frames.len(), 10);
        assert_eq!(p.statements[0].count, 9);
        assert!(p.cut_short.unwrap().contains("first 10 frames of 101"));
    }

    #[test]
    fn a_figure_at_rest_and_its_declarations() {
        let analysis = leg();
        let p = preview_figure(&analysis).unwrap();
        assert_eq!(p.frames.frames.len(), 1);
        let knee = joint(&p, "knee");
        assert_eq!(p.frames.frames[0].positions[knee], [0.0, 0.5, 0.0]);
        let place = p.joints[knee].unwrap();
        assert_eq!(place.side, Side::Skeleton);
        assert_eq!(&LEG[place.start..place.end], "knee");
    }

    #[test]
    fn nothing_to_preview_says_why() {
        let broken = Analysis::new(
            Some("a: q 1 2;\nbegin body (a) end\n"),
            Some("body: 0 0 0;\n"),
        );
        assert_eq!(
            preview_figure(&broken).unwrap_err(),
            "the figure has errors"
        );
        let analysis = ScriptAnalysis::new("bend nope x 3\n", Some(leg()), "leg.skel");
        assert_eq!(
            preview_script(&analysis, Budget::PREVIEW, &|| false).unwrap_err(),
            "the script or its figure has errors"
        );
        let alone = ScriptAnalysis::new("frame\n", None, "");
        assert!(preview_script(&alone, Budget::PREVIEW, &|| false).is_err());
    }
}
