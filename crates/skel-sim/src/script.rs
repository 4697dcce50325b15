//! Checking a movement script against a figure, before anything runs, into a [`Program`].
//!
//! Every statement is checked and every problem reported: unknown joints (with "did you
//! mean"), undeclared axes, pivots that are not distal, malformed requests, bad numbers,
//! unknown motor programs and parameters, blocks nested too deeply, and a script that would
//! make more frames than the limit. A program is built from the statements that check clean;
//! callers run it only when there are no errors.

use crate::motor::{self, Arg, Call, Param, ParamKind, Spec};
use crate::processor::Request;
use skel_diagnostics::{Code, Diagnostic, Diagnostics, Label, Span};
use skel_model::suggest::Suggester;
use skel_model::{Axis, Figure, JointId};
use skel_syntax::moves::{MovesTree, Stmt, StmtKind};
use skel_syntax::token::WordKind;
use skel_syntax::tree::Word;

/// Blocks nest at most this deep.
pub const MAX_DEPTH: usize = 64;
/// The largest count after `over`, `frame` and `repeat`.
pub const MAX_COUNT: f64 = 1_000_000.0;
/// The largest angle of one request, in degrees (ten full turns).
pub const MAX_ANGLE: f64 = 3600.0;

/// Options for checking a script.
#[derive(Clone, Copy, Debug)]
pub struct ScriptOptions {
    /// The most frames a script may make (the initial pose included).
    pub max_frames: u64,
}

impl Default for ScriptOptions {
    fn default() -> Self {
        ScriptOptions {
            max_frames: 100_000,
        }
    }
}

/// One step of a checked program.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// A request spread over `frames` frames, a frame after each share.
    Move {
        request: Request,
        frames: u32,
        span: Span,
    },
    /// Requests run at once, each spread over its own frames; the block lasts as long as the
    /// longest.
    Together {
        moves: Vec<(Request, u32, Span)>,
        frames: u32,
        span: Span,
    },
    /// The current pose, `frames` more times.
    Hold {
        frames: u32,
        span: Span,
    },
    /// Back to the initial pose (one frame).
    Reset {
        span: Span,
    },
    Repeat {
        count: u32,
        body: Vec<Op>,
    },
    /// A motor program.
    Call {
        call: Call,
        span: Span,
    },
}

/// A checked script.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Program {
    pub ops: Vec<Op>,
    /// How many frames it makes, the initial pose included.
    pub frames: u64,
}

/// Frames made by a list of ops (saturating).
pub fn frames_of(ops: &[Op]) -> u64 {
    ops.iter().fold(0u64, |sum, op| {
        sum.saturating_add(match op {
            Op::Move { frames, .. } | Op::Together { frames, .. } | Op::Hold { frames, .. } => {
                u64::from(*frames)
            }
            Op::Reset { .. } => 1,
            Op::Repeat { count, body } => u64::from(*count).saturating_mul(frames_of(body)),
            Op::Call { call, .. } => u64::from(call.frames),
        })
    })
}

/// Checks a parsed script against a figure.
pub fn check_script(
    tree: &MovesTree,
    text: &str,
    figure: &Figure,
    options: ScriptOptions,
) -> (Program, Vec<Diagnostic>) {
    let mut checker = Checker {
        tree,
        text,
        figure,
        diagnostics: Diagnostics::new(),
        suggester: None,
        max_frames: options.max_frames,
    };
    let ops = checker.block(&tree.top, 0);
    let frames = frames_of(&ops).saturating_add(1);
    if frames > options.max_frames {
        let first = tree.top.first().map(|&id| tree.stmt(id).span);
        let last = tree.top.last().map(|&id| tree.stmt(id).span);
        if let (Some(first), Some(last)) = (first, last) {
            checker.diagnostics.push(
                Diagnostic::new(
                    Code::TooManyFrames,
                    format!(
                        "this script makes {} frames, more than the limit of {}",
                        if frames == u64::MAX {
                            "too many".to_string()
                        } else {
                            frames.to_string()
                        },
                        options.max_frames
                    ),
                    Label::new(first.cover(last), "the whole script"),
                )
                .with_help("shorten the repeats or the `over` counts, or raise --max-frames"),
            );
        }
    }
    let mut diagnostics = checker.diagnostics.finish();
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    (Program { ops, frames }, diagnostics)
}

/// E0407 for a statement `name` that is no motor program, with the nearest one's name.
fn unknown_program(name: &str, head: Span) -> Diagnostic {
    let names: Vec<&str> = motor::PROGRAMS.iter().map(|p| p.name).collect();
    let suggestion = Suggester::new(names.iter().copied()).suggest(name);
    let d = Diagnostic::new(
        Code::UnknownProgram,
        format!("`{name}` is neither a request nor a motor program"),
        Label::new(head, "unknown statement"),
    );
    match suggestion {
        Some(s) => d.with_help(format!("did you mean `{s}`?")),
        None => d.with_help(format!(
            "a statement is bend, pivot, frame, reset, repeat, together, or a motor program: {}",
            names.join(", ")
        )),
    }
}

struct Checker<'a> {
    tree: &'a MovesTree,
    text: &'a str,
    figure: &'a Figure,
    /// Capped per code (skel_diagnostics::PER_CODE): a million lines of the same mistake
    /// cost a count each.
    diagnostics: Diagnostics,
    suggester: Option<Suggester<'a>>,
    /// The most frames the script may make, checked per motor program call before it plans.
    max_frames: u64,
}

impl<'a> Checker<'a> {
    fn text(&self, word: &Word) -> &'a str {
        &self.text[word.span.range()]
    }

    fn block(&mut self, ids: &[u32], depth: usize) -> Vec<Op> {
        let mut ops = Vec::new();
        for &id in ids {
            let stmt = *self.tree.stmt(id);
            if let Some(op) = self.stmt(&stmt, depth) {
                ops.push(op);
            }
        }
        ops
    }

    fn stmt(&mut self, stmt: &Stmt, depth: usize) -> Option<Op> {
        let words = self.tree.words(stmt);
        match stmt.kind {
            StmtKind::Bend | StmtKind::Pivot => {
                let (request, frames) = self.request(stmt)?;
                Some(Op::Move {
                    request,
                    frames,
                    span: stmt.span,
                })
            }
            StmtKind::Frame => {
                let frames = match words.first() {
                    Some(w) => self.count(w, 1)?,
                    None => 1,
                };
                Some(Op::Hold {
                    frames,
                    span: stmt.span,
                })
            }
            StmtKind::Reset => Some(Op::Reset { span: stmt.span }),
            StmtKind::Repeat | StmtKind::Together => {
                if depth >= MAX_DEPTH {
                    self.diagnostics.push(
                        Diagnostic::new(
                            Code::NestedTooDeeply,
                            format!("blocks nested more than {MAX_DEPTH} deep"),
                            Label::new(stmt.head, "this block is too deep"),
                        )
                        .with_help(
                            "flatten the script: a motor program or a longer `over` says the same",
                        ),
                    );
                    return None;
                }
                let children = self.tree.children(stmt);
                if stmt.kind == StmtKind::Repeat {
                    let count = words.first().and_then(|w| self.count(w, 0));
                    let body = self.block(children, depth + 1);
                    Some(Op::Repeat {
                        count: count?,
                        body,
                    })
                } else {
                    let block_over = match stmt.over {
                        Some((_, i)) => Some(self.count(&self.tree.words[i as usize], 1)?),
                        None => None,
                    };
                    let mut moves = Vec::new();
                    for &child in children {
                        let child = *self.tree.stmt(child);
                        if !matches!(child.kind, StmtKind::Bend | StmtKind::Pivot) {
                            self.diagnostics.push(
                                Diagnostic::new(
                                    Code::NotAllowedTogether,
                                    "only bends and pivots can run together",
                                    Label::new(child.head, "not a request"),
                                )
                                .with_help("move this statement out of the `together` block"),
                            );
                            continue;
                        }
                        if let Some((request, own)) = self.request(&child) {
                            let frames = if child.over.is_some() {
                                own
                            } else {
                                block_over.unwrap_or(1)
                            };
                            moves.push((request, frames, child.span));
                        }
                    }
                    let longest = moves.iter().map(|m| m.1).max().unwrap_or(0);
                    Some(Op::Together {
                        frames: longest.max(block_over.unwrap_or(1)),
                        moves,
                        span: stmt.span,
                    })
                }
            }
            StmtKind::Call => self.call(stmt),
        }
    }

    /// A whole number in `min..=MAX_COUNT`.
    fn count(&mut self, word: &Word, min: u32) -> Option<u32> {
        let text = self.text(word);
        let value = (word.kind == WordKind::Number)
            .then(|| text.parse::<f64>().ok())
            .flatten();
        match value {
            Some(v) if v.fract() == 0.0 && v >= f64::from(min) && v <= MAX_COUNT => Some(v as u32),
            _ => {
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::InvalidNumber,
                        format!("`{text}` is not a count"),
                        Label::new(
                            word.span,
                            format!("expected a whole number from {min} to {}", MAX_COUNT as u64),
                        ),
                    )
                    .with_help(
                        "counts of frames and repetitions are whole numbers, e.g. `over 10`",
                    ),
                );
                None
            }
        }
    }

    /// A finite angle in degrees, at most [`MAX_ANGLE`] either way.
    fn angle(&mut self, word: &Word) -> Option<f64> {
        let text = self.text(word);
        let value = (word.kind == WordKind::Number)
            .then(|| text.parse::<f64>().ok())
            .flatten();
        match value {
            Some(v) if v.is_finite() && v.abs() <= MAX_ANGLE => Some(v),
            _ => {
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::InvalidNumber,
                        format!("`{text}` is not an angle"),
                        Label::new(
                            word.span,
                            format!("expected degrees, a number from -{MAX_ANGLE} to {MAX_ANGLE}"),
                        ),
                    )
                    .with_help("angles are decimal degrees, e.g. `-30` or `12.5`"),
                );
                None
            }
        }
    }

    fn joint(&mut self, word: &Word) -> Option<JointId> {
        let name = self.text(word);
        if let Some(j) = self.figure.joint(name) {
            return Some(j);
        }
        let figure = self.figure;
        if !self
            .diagnostics
            .has_room(Code::UnknownJoint, word.span.file)
        {
            // Counted for the summary; the "did you mean" search is spared.
            self.diagnostics.admit(Code::UnknownJoint, word.span);
            return None;
        }
        let suggestion = self
            .suggester
            .get_or_insert_with(|| Suggester::new(figure.names.iter()))
            .suggest(name);
        let mut d = Diagnostic::new(
            Code::UnknownJoint,
            format!("the figure has no joint `{name}`"),
            Label::new(word.span, "unknown joint"),
        );
        d = match suggestion {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d.with_help("name a joint placed in the skeleton's description"),
        };
        self.diagnostics.push(d);
        None
    }

    fn request(&mut self, stmt: &Stmt) -> Option<(Request, u32)> {
        let words = self.tree.words(stmt);
        let base = stmt.words.0;
        let over_at = stmt.over.map(|(_, i)| (i - base) as usize);
        let value_at = over_at.unwrap_or(words.len()).checked_sub(1)?;
        let about_at = stmt.about.map(|(_, i)| (i - base) as usize);
        let names = &words[..about_at.unwrap_or(value_at)];
        let pivots_and_axis = about_at.map(|a| &words[a..value_at]);
        let verb = if stmt.kind == StmtKind::Bend {
            "bend"
        } else {
            "pivot"
        };
        let shape_error = |this: &mut Self, message: String, span: Span, help: &str| {
            this.diagnostics.push(
                Diagnostic::new(Code::MalformedRequest, message, Label::new(span, "here"))
                    .with_help(help.to_string()),
            );
        };
        let (joint_word, axis_word, pivot_words): (&Word, &Word, &[Word]) = match (
            stmt.kind,
            pivots_and_axis,
        ) {
            (_, Some(rest)) => {
                let [joint] = names else {
                    shape_error(
                        self,
                        format!("`{verb} ... about` turns one joint"),
                        names
                            .first()
                            .map_or(stmt.head, |w| w.span.cover(names[names.len() - 1].span)),
                        "write `pivot JOINT about PIVOT... AXIS ANGLE`",
                    );
                    return None;
                };
                let Some((axis, pivots)) = rest.split_last().filter(|(_, p)| !p.is_empty()) else {
                    shape_error(
                            self,
                            "a pivot needs the pivot joints and then an axis".to_string(),
                            stmt.about.map_or(stmt.head, |a| a.0),
                            "write `pivot JOINT about PIVOT... AXIS ANGLE`, e.g. `pivot body about l_heel x 10`",
                        );
                    return None;
                };
                (joint, axis, pivots)
            }
            (StmtKind::Pivot, None) => {
                shape_error(
                        self,
                        "a pivot needs `about` and its pivot joints".to_string(),
                        stmt.head,
                        "write `pivot JOINT about PIVOT... AXIS ANGLE`; to turn a joint about itself, use `bend`",
                    );
                return None;
            }
            (_, None) => match names {
                [joint, axis] => (joint, axis, &[][..]),
                _ => {
                    shape_error(
                        self,
                        format!(
                            "a bend takes a joint and an axis before its angle, not {} word{}",
                            names.len(),
                            if names.len() == 1 { "" } else { "s" }
                        ),
                        names
                            .first()
                            .map_or(stmt.head, |w| w.span.cover(names[names.len() - 1].span)),
                        "write `bend JOINT AXIS ANGLE`, e.g. `bend l_elbow x -30`",
                    );
                    return None;
                }
            },
        };
        let joint = self.joint(joint_word);
        let axis_text = self.text(axis_word);
        let axis = Axis::from_letter(axis_text);
        if axis.is_none() {
            shape_error(
                self,
                format!("`{axis_text}` is not an axis"),
                axis_word.span,
                "an axis is `x`, `y` or `z`, after the joint names and before the angle",
            );
        }
        let mut pivots = Vec::new();
        for w in pivot_words {
            if let Some(p) = self.joint(w) {
                pivots.push((p, w.span));
            }
        }
        let degrees = self.angle(&words[value_at]);
        let frames = match over_at {
            Some(i) => self.count(&words[i], 1),
            None => Some(1),
        };
        let (joint, axis) = (joint?, axis?);
        let figure = self.figure;
        if figure.axes[joint as usize].get(axis).is_none() {
            let declared: Vec<String> = figure.axes[joint as usize]
                .iter()
                .map(|d| d.axis.to_string())
                .collect();
            let name = figure.name(joint);
            let mut d = Diagnostic::new(
                Code::UndeclaredAxis,
                format!("`{name}` does not declare axis {axis}"),
                Label::new(axis_word.span, format!("`{name}` cannot turn about {axis}")),
            );
            if let Some(at) = figure.declared_at[joint as usize] {
                d = d.with_secondary(at, format!("`{name}` is declared here"));
            }
            d = d.with_help(if declared.is_empty() {
                format!("`{name}` is rigid: it declares no axes, so it cannot be turned")
            } else {
                format!("`{name}` turns about {}", declared.join(", "))
            });
            self.diagnostics.push(d);
            return None;
        }
        let end = figure.subtree_end[joint as usize];
        let mut distal_ok = true;
        for &(p, span) in &pivots {
            if p <= joint || p >= end {
                distal_ok = false;
                let (jn, pn) = (figure.name(joint), figure.name(p));
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::PivotNotDistal,
                        format!("`{pn}` is not below `{jn}`: it cannot be a pivot of `{jn}`"),
                        Label::new(span, format!("not a distal joint of `{jn}`")),
                    )
                    .with_help(format!(
                        "a pivot is a joint in `{jn}`'s subtree; to turn the whole figure about `{pn}`, write `pivot {} about {pn} ...`",
                        figure.name(0)
                    )),
                );
            }
        }
        if !distal_ok || pivot_words.len() != pivots.len() {
            return None;
        }
        Some((
            Request {
                joint,
                about: pivots.iter().map(|p| p.0).collect(),
                axis,
                degrees: degrees?,
            },
            frames?,
        ))
    }

    /// Whether a call without `over` can make few enough frames: a call that would make
    /// more than the limit is refused (E0409) before its program plans anything.
    fn within_frame_limit(&mut self, call: &Call, stmt: &Stmt) -> bool {
        let Some(fewest) = call.spec.fewest_frames else {
            return true;
        };
        // The script's frames count the initial pose too.
        let frames = fewest(call, self.figure).saturating_add(1);
        if frames <= self.max_frames {
            return true;
        }
        self.diagnostics.push(
            Diagnostic::new(
                Code::TooManyFrames,
                format!(
                    "`{}` would make at least {frames} frames, more than the limit of {}",
                    call.spec.name, self.max_frames
                ),
                Label::new(stmt.span, "this call"),
            )
            .with_help("ask for fewer steps or a nearer target, or raise --max-frames"),
        );
        false
    }

    fn call(&mut self, stmt: &Stmt) -> Option<Op> {
        let name = &self.text[stmt.head.range()];
        let Some(spec) = motor::find(name) else {
            self.diagnostics
                .push_with(Code::UnknownProgram, stmt.head, || {
                    unknown_program(name, stmt.head)
                });
            return None;
        };
        let words = self.tree.words(stmt);
        let over_at = stmt.over.map(|(_, i)| (i - stmt.words.0) as usize);
        let params = &words[..over_at.unwrap_or(words.len())];
        let mut values: Vec<Option<Arg>> = vec![None; spec.params.len()];
        // Given, even if with a bad value (reported already): not missing.
        let mut given = vec![false; spec.params.len()];
        let mut ok = true;
        // An unknown parameter is most likely a misspelt one: then say nothing of the
        // parameters that seem to be missing.
        let mut unknown = false;
        let mut i = 0;
        while i < params.len() {
            let word = params[i];
            let text = self.text(&word);
            let Some(index) = spec.params.iter().position(|p| p.name == text) else {
                ok = false;
                unknown = true;
                let names: Vec<&str> = spec.params.iter().map(|p| p.name).collect();
                let suggestion = (word.kind == WordKind::Name)
                    .then(|| Suggester::new(names.iter().copied()).suggest(text))
                    .flatten();
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::InvalidParameter,
                        format!("`{}` takes no parameter `{text}`", spec.name),
                        Label::new(word.span, "unknown parameter"),
                    )
                    .with_help(match suggestion {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => format!("`{}` takes: {}", spec.name, spec.usage()),
                    }),
                );
                // Skip to the next word that names a parameter.
                i += 1;
                while i < params.len()
                    && !spec.params.iter().any(|p| p.name == self.text(&params[i]))
                {
                    i += 1;
                }
                continue;
            };
            let param = &spec.params[index];
            i += 1;
            let arity = match param.kind {
                ParamKind::Number { .. } => 1,
                ParamKind::Joints(n) => n,
            };
            let taken = &params[i..(i + arity).min(params.len())];
            i += taken.len();
            if taken.len() < arity {
                ok = false;
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::InvalidParameter,
                        format!(
                            "`{}` needs {arity} value{} after it",
                            param.name,
                            if arity == 1 { "" } else { "s" }
                        ),
                        Label::new(word.span, param.help),
                    )
                    .with_help(format!(
                        "`{}` takes: {}",
                        spec.name,
                        spec.usage()
                    )),
                );
                continue;
            }
            let value = match param.kind {
                ParamKind::Number { min, max } => {
                    let w = taken[0];
                    let v = (w.kind == WordKind::Number)
                        .then(|| self.text(&w).parse::<f64>().ok())
                        .flatten();
                    match v {
                        Some(v) if v.is_finite() && (min..=max).contains(&v) => {
                            Some(Arg::Number(v))
                        }
                        _ => {
                            self.diagnostics.push(
                                Diagnostic::new(
                                    Code::InvalidParameter,
                                    format!(
                                        "`{}` of `{}` is a number from {min} to {max}",
                                        param.name, spec.name
                                    ),
                                    Label::new(w.span, param.help),
                                )
                                .with_help(format!(
                                    "`{}` takes: {}",
                                    spec.name,
                                    spec.usage()
                                )),
                            );
                            None
                        }
                    }
                }
                ParamKind::Joints(_) => {
                    let mut joints = Vec::new();
                    for w in taken {
                        if let Some(j) = self.joint(w) {
                            joints.push(j);
                        }
                    }
                    (joints.len() == taken.len()).then_some(Arg::Joints(joints))
                }
            };
            if value.is_none() {
                ok = false;
            }
            if values[index].is_some() {
                ok = false;
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::InvalidParameter,
                        format!("`{}` is given twice", param.name),
                        Label::new(word.span, "again here"),
                    )
                    .with_help("give each parameter once"),
                );
            }
            values[index] = value;
            given[index] = true;
        }
        let frames = match over_at {
            Some(i) => self.count(&words[i], 1),
            None => Some(1),
        };
        // Defaults, and parameters that have none.
        let mut args = Vec::with_capacity(values.len());
        let mut refusals: Vec<String> = Vec::new();
        for ((param, value), given) in spec.params.iter().zip(values).zip(given) {
            let value = match value {
                Some(v) => Ok(Some(v)),
                None => param.default_value(self.figure),
            };
            match value {
                Ok(Some(v)) => args.push(v),
                Ok(None) if unknown || given => ok = false,
                Ok(None) => {
                    ok = false;
                    self.diagnostics.push(
                        Diagnostic::new(
                            Code::InvalidParameter,
                            format!("`{}` needs its parameter `{}`", spec.name, param.name),
                            Label::new(stmt.head, format!("missing `{}`", param.name)),
                        )
                        .with_help(format!(
                            "`{}` takes: {}",
                            spec.name,
                            spec.usage()
                        )),
                    );
                }
                Err(_) if unknown || given => ok = false,
                // Several parameters of one role (`left`, `right`) share one refusal.
                Err(refusal) if refusals.contains(&refusal.message) => ok = false,
                Err(refusal) => {
                    ok = false;
                    refusals.push(refusal.message.clone());
                    self.diagnostics
                        .push(refusal_at_call(*refusal, stmt.head, spec, param));
                }
            }
        }
        if !ok {
            return None;
        }
        let mut call = Call {
            spec,
            args,
            frames: frames?,
        };
        if over_at.is_none() && !self.within_frame_limit(&call, stmt) {
            return None;
        }
        if let Err(problem) = (spec.validate)(&call, self.figure) {
            self.diagnostics.push(
                Diagnostic::new(
                    Code::InvalidParameter,
                    problem,
                    Label::new(
                        stmt.head,
                        format!("`{}` cannot run on this figure", spec.name),
                    ),
                )
                .with_help(format!("`{}` takes: {}", spec.name, spec.usage())),
            );
            return None;
        }
        if over_at.is_none() {
            if let Some(frames) = spec.frames {
                call.frames = frames(&call, self.figure);
            }
        }
        Some(Op::Call {
            call,
            span: stmt.span,
        })
    }
}

/// A role finder's refusal (which points into the figure's files) as the call's diagnostic:
/// the call is the primary label, so that an editor shows it in the script, and the
/// figure's places follow as secondary labels.
fn refusal_at_call(refusal: Diagnostic, head: Span, spec: &Spec, param: &Param) -> Diagnostic {
    let mut d = Diagnostic::new(
        refusal.code,
        refusal.message,
        Label::new(
            head,
            format!("`{}` finds no `{}` in this figure", spec.name, param.name),
        ),
    )
    .with_secondary(refusal.primary.span, refusal.primary.message);
    for label in refusal.secondary {
        d = d.with_secondary(label.span, label.message);
    }
    d.help = refusal.help;
    d.notes = refusal.notes;
    d
}
