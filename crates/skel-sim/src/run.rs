//! Running a checked [`Program`] on a [`Processor`], frame by frame.
//!
//! Frame 0 is the pose the figure is in when the run starts (for a script, the initial
//! pose); every statement adds frames after it: a request one per share of its angle, a
//! `together` block as many as its longest request, `frame N` N copies, `reset` one. The
//! frames go to a [`FrameSink`] as they are made, so a long run needs no memory per frame.
//!
//! What only running can tell is reported as diagnostics at the statement that caused it:
//! a request shortened by a constraint (a warning, an error with `strict`), and a request
//! the processor refused (pivots off the axis, a pivot that would detach a segment). A
//! refused request moves nothing; the run goes on, so that one run reports every problem.

use crate::motor::MotorRun;
use crate::processor::{Limit, LimitKind, Outcome, Processor, Refusal, Request};
use crate::script::{Op, Program};
use skel_diagnostics::{number, Code, Diagnostic, Diagnostics, Label, Severity, Span};
pub use skel_frames::FrameSink;
use std::collections::HashMap;

#[derive(Clone, Copy, Debug, Default)]
pub struct RunOptions {
    /// A shortened request is an error, not a warning.
    pub strict: bool,
    /// Emit the starting pose as frame 0.
    pub initial_frame: bool,
}

/// Runs a program: the frames go to `sink`, `progress` hears `(frames done, frames in
/// all)` after each frame; the diagnostics are returned. Stops early only if the sink fails.
pub fn run_program(
    program: &Program,
    sim: &mut Processor,
    options: RunOptions,
    sink: &mut dyn FrameSink,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Vec<Diagnostic>, std::io::Error> {
    match run_program_partially(program, sim, options, sink, progress) {
        (diagnostics, None) => Ok(diagnostics),
        (_, Some(error)) => Err(error),
    }
}

/// [`run_program`] for a caller that stops a run on purpose (the editor's budget: its sink
/// fails when the run is over budget or superseded): what the frames made before the sink
/// failed found, and the sink's error if it failed. A request cut off mid-way has not been
/// checked for shortening yet, so its W0501 is not among them.
pub fn run_program_partially(
    program: &Program,
    sim: &mut Processor,
    options: RunOptions,
    sink: &mut dyn FrameSink,
    progress: &mut dyn FnMut(u64, u64),
) -> (Vec<Diagnostic>, Option<std::io::Error>) {
    let mut runner = Runner {
        sim,
        sink,
        progress,
        options,
        total: program.frames,
        done: 0,
        reports: Vec::new(),
        seen: HashMap::new(),
        omitted: Diagnostics::new(),
    };
    let mut ran = || {
        if options.initial_frame {
            runner.emit()?;
        }
        runner.ops(&program.ops)
    };
    let error = ran().err();
    (runner.finish(), error)
}

struct Runner<'a> {
    sim: &'a mut Processor,
    sink: &'a mut dyn FrameSink,
    progress: &'a mut dyn FnMut(u64, u64),
    options: RunOptions,
    total: u64,
    done: u64,
    /// Diagnostics, one per statement and problem, with how often it happened.
    reports: Vec<(Diagnostic, u64)>,
    /// Where each statement and problem is in `reports`; [`NOT_KEPT`] past the cap.
    seen: HashMap<(Span, Code), usize>,
    /// Counts the statements and problems of each code, to keep the first
    /// [`skel_diagnostics::PER_CODE`] of them and summarise the rest.
    omitted: Diagnostics,
}

/// [`Runner::seen`] of a statement and problem that is counted but not kept.
const NOT_KEPT: usize = usize::MAX;

impl Runner<'_> {
    fn emit(&mut self) -> std::io::Result<()> {
        self.sink.frame(self.sim.pose())?;
        self.done += 1;
        (self.progress)(self.done, self.total);
        Ok(())
    }

    fn ops(&mut self, ops: &[Op]) -> std::io::Result<()> {
        for op in ops {
            match op {
                Op::Move {
                    request,
                    frames,
                    span,
                } => {
                    let mut share = request.clone();
                    share.degrees = request.degrees / f64::from(*frames);
                    let mut progress = Progress::default();
                    for _ in 0..*frames {
                        if !progress.refused {
                            self.share(&share, *span, &mut progress);
                        }
                        self.emit()?;
                    }
                    self.shortened(request, *span, &progress);
                }
                Op::Together {
                    moves,
                    frames,
                    span: _,
                } => {
                    let shares: Vec<Request> = moves
                        .iter()
                        .map(|(r, n, _)| Request {
                            degrees: r.degrees / f64::from(*n),
                            ..r.clone()
                        })
                        .collect();
                    let mut progress = vec![Progress::default(); moves.len()];
                    for f in 0..*frames {
                        for (i, (_, n, span)) in moves.iter().enumerate() {
                            if f < *n && !progress[i].refused {
                                self.share(&shares[i], *span, &mut progress[i]);
                            }
                        }
                        self.emit()?;
                    }
                    for (i, (request, _, span)) in moves.iter().enumerate() {
                        self.shortened(request, *span, &progress[i]);
                    }
                }
                Op::Hold { frames, .. } => {
                    for _ in 0..*frames {
                        self.emit()?;
                    }
                }
                Op::Reset { .. } => {
                    self.sim.reset();
                    self.emit()?;
                }
                Op::Repeat { count, body } => {
                    // A body that makes no frames changes nothing (every change is a frame);
                    // going round it a million times a million times would hang the run, and
                    // no frame budget would ever see it.
                    if crate::script::frames_of(body) == 0 {
                        continue;
                    }
                    for _ in 0..*count {
                        self.ops(body)?;
                    }
                }
                Op::Call { call, span } => {
                    let mut run: Box<dyn MotorRun> = (call.spec.start)(call, self.sim);
                    let mut refused = false;
                    for f in 0..call.frames {
                        if !refused {
                            if let Err((request, refusal)) = run.step(self.sim, f) {
                                refused = true;
                                self.refused(&request, &refusal, *span);
                            }
                        }
                        self.emit()?;
                    }
                    if let Some((message, limit)) = run.shortfall() {
                        let d = self.limit_diagnostic(message, *span, limit);
                        self.report(d);
                    }
                }
            }
        }
        Ok(())
    }

    fn share(&mut self, share: &Request, span: Span, progress: &mut Progress) {
        match self.sim.bend(share) {
            Ok(Outcome { applied, limit }) => {
                progress.applied += applied;
                if progress.limit.is_none() {
                    progress.limit = limit;
                }
            }
            Err(refusal) => {
                progress.refused = true;
                self.refused(share, &refusal, span);
            }
        }
    }

    fn shortened(&mut self, request: &Request, span: Span, progress: &Progress) {
        let Some(limit) = progress.limit else { return };
        if progress.refused {
            return;
        }
        let figure = self.sim.figure();
        let message = format!(
            "`{}` turned {}° of the {}° asked",
            describe(request, figure),
            number(progress.applied),
            number(request.degrees)
        );
        let d = self.limit_diagnostic(message, span, limit);
        self.report(d);
    }

    fn limit_diagnostic(&self, message: String, span: Span, limit: Limit) -> Diagnostic {
        let figure = self.sim.figure();
        let name = figure.name(limit.joint);
        let why = match limit.kind {
            LimitKind::Range { axis, bound } => {
                format!(
                    "`{name}` reached its limit of {}° about {axis}",
                    number(bound)
                )
            }
            LimitKind::Undeclared => {
                format!("`{name}` would have turned about an axis it does not declare")
            }
        };
        let mut d = Diagnostic::new(Code::RequestShortened, message, Label::new(span, why));
        if let Some(at) = figure.declared_at[limit.joint as usize] {
            d = d.with_secondary(at, format!("`{name}`'s constraints"));
        }
        if self.options.strict {
            d.severity = Severity::Error;
        }
        d.with_help("ask for less, or widen the joint's range in the skeleton if the figure really moves so far")
    }

    fn refused(&mut self, request: &Request, refusal: &Refusal, span: Span) {
        let figure = self.sim.figure();
        let name = |j| figure.name(j);
        let d = match *refusal {
            Refusal::OffAxis {
                pivot,
                first,
                distance,
            } => Diagnostic::new(
                Code::PivotsOffAxis,
                format!(
                    "`{}` is not on the axis through `{}`: the figure cannot turn about both",
                    name(pivot),
                    name(first)
                ),
                Label::new(
                    span,
                    format!("`{}` is {} off the axis", name(pivot), number(distance)),
                ),
            )
            .with_help(
                "pivot about joints that lie on one line along the axis, or about one of them",
            ),
            Refusal::Detaches {
                joint,
                parent,
                distance: _,
            } => Diagnostic::new(
                Code::PivotDetaches,
                format!(
                    "pivoting `{}` would pull it away from `{}`, which stays still",
                    name(joint),
                    name(parent)
                ),
                Label::new(span, "this would stretch the segment"),
            )
            .with_help(format!(
                "turn the whole figure about the same joints instead: `pivot {} about {} {} ...`",
                name(0),
                request
                    .about
                    .iter()
                    .map(|&p| name(p))
                    .collect::<Vec<_>>()
                    .join(" "),
                request.axis
            )),
            // The checker rules these out before a script runs; a motor program may still
            // ask for them.
            Refusal::UndeclaredAxis { joint, axis } => Diagnostic::new(
                Code::UndeclaredAxis,
                format!("`{}` does not declare axis {axis}", name(joint)),
                Label::new(span, "asked here"),
            ),
            Refusal::NotDistal { joint, pivot } => Diagnostic::new(
                Code::PivotNotDistal,
                format!("`{}` is not below `{}`", name(pivot), name(joint)),
                Label::new(span, "asked here"),
            ),
            Refusal::NotFinite | Refusal::NoCoordinates => Diagnostic::new(
                Code::InvalidNumber,
                "the request's angle is not a finite number",
                Label::new(span, "asked here"),
            ),
        };
        self.report(d);
    }

    fn report(&mut self, d: Diagnostic) {
        let key = (d.primary.span, d.code);
        match self.seen.get(&key) {
            Some(&NOT_KEPT) => {}
            Some(&i) => self.reports[i].1 += 1,
            None if self.omitted.admit(d.code, d.primary.span) => {
                self.seen.insert(key, self.reports.len());
                self.reports.push((d, 1));
            }
            None => {
                self.seen.insert(key, NOT_KEPT);
            }
        }
    }

    fn finish(self) -> Vec<Diagnostic> {
        let mut out: Vec<Diagnostic> = self
            .reports
            .into_iter()
            .map(|(d, n)| {
                if n > 1 {
                    d.with_note(format!("this happened {n} times (the first is shown)"))
                } else {
                    d
                }
            })
            .chain(self.omitted.finish())
            .collect();
        skel_diagnostics::sort_diagnostics(&mut out);
        out
    }
}

/// A request's effect so far, over its shares.
#[derive(Clone, Copy, Debug, Default)]
struct Progress {
    applied: f64,
    limit: Option<Limit>,
    refused: bool,
}

/// A request as a script would write it.
pub fn describe(request: &Request, figure: &skel_model::Figure) -> String {
    let name = figure.name(request.joint);
    if request.about.is_empty() {
        format!("bend {name} {} {}", request.axis, number(request.degrees))
    } else {
        let about: Vec<&str> = request.about.iter().map(|&p| figure.name(p)).collect();
        format!(
            "pivot {name} about {} {} {}",
            about.join(" "),
            request.axis,
            number(request.degrees)
        )
    }
}
