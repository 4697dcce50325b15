//! Movement scripts (`.moves`) in the editor: a script checked against the figure it moves,
//! and its features (completion, hover, go to definition, outline), in byte offsets.
//!
//! A script's own places are [`Side::Script`]; places in the figure it moves are
//! [`Side::Skeleton`] and [`Side::Coords`], as for the figure's own features. Which figure a
//! script moves is the caller's decision (the language server's, from file names:
//! [`figure_candidates`]); this module is given the figure's [`Analysis`], or none.

use crate::complete::item;
use crate::navigate::joint_markdown;
use crate::{Analysis, Completion, CompletionKind, Fold, FoldKind, Hover, Place, Side, Symbol};
use skel_diagnostics::Diagnostic;
use skel_model::{AngleRange, Axis, Figure};
use skel_sim::motor::{self, ParamKind, Spec};
use skel_syntax::moves::{MovesTree, Stmt, StmtKind};
use skel_syntax::token::WordKind;
use std::fmt::Write;
use std::sync::Arc;

/// What a name in a script stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScriptNameKind {
    /// A joint of the figure (the turning joint, a pivot, a motor program's joint argument).
    Joint,
    /// An axis letter; `joint` is where the name of the joint it turns starts.
    Axis { joint: Option<usize> },
    /// A motor program's name.
    Program,
    /// A parameter of a motor program, with the program.
    Param { program: &'static Spec },
}

/// A name in a script and what it stands for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScriptName {
    pub start: usize,
    pub end: usize,
    pub kind: ScriptNameKind,
}

/// A script checked against a figure.
pub struct ScriptAnalysis {
    pub text: String,
    pub tree: MovesTree,
    /// Syntax and checking, sorted. The script's spans are [`Side::Script`]'s file; secondary
    /// labels may point into the figure's files.
    pub diagnostics: Vec<Diagnostic>,
    /// The figure the script moves; `None` when none was found (then only syntax is checked).
    pub figure: Option<Arc<Analysis>>,
    /// Where the figure came from, for hovers: "`human.skel`", "the bundled figure `human`".
    pub figure_label: String,
    /// Every name of the script, sorted by place.
    pub names: Vec<ScriptName>,
    /// What runs, when the script has a figure and no errors ([`crate::run_script`]).
    pub program: Option<skel_sim::Program>,
}

impl ScriptAnalysis {
    /// Parses a script and checks it against a figure (as `skelsim run --check` checks it,
    /// before running).
    pub fn new(text: &str, figure: Option<Arc<Analysis>>, figure_label: &str) -> ScriptAnalysis {
        let parsed = skel_syntax::parse_moves(text, Side::Script.file_id());
        let mut diagnostics = parsed.diagnostics;
        let mut program = None;
        if let Some(analysis) = &figure {
            let (checked_program, checked) = skel_sim::check_script(
                &parsed.tree,
                text,
                &analysis.checked.figure,
                skel_sim::ScriptOptions::default(),
            );
            diagnostics.extend(checked);
            program = Some(checked_program);
        }
        skel_diagnostics::sort_diagnostics(&mut diagnostics);
        let runnable = !diagnostics.iter().any(Diagnostic::is_error)
            && figure.as_ref().is_some_and(|a| !a.checked.has_errors());
        let names = collect_names(&parsed.tree, text);
        ScriptAnalysis {
            text: text.to_string(),
            tree: parsed.tree,
            diagnostics,
            figure,
            figure_label: figure_label.to_string(),
            names,
            program: program.filter(|_| runnable),
        }
    }

    /// The diagnostics whose primary label is in the script.
    pub fn diagnostics(&self) -> impl Iterator<Item = &Diagnostic> + '_ {
        self.diagnostics
            .iter()
            .filter(|d| Side::of(d.primary.span.file) == Side::Script)
    }

    fn figure(&self) -> Option<&Figure> {
        self.figure.as_deref().map(|a| &a.checked.figure)
    }

    /// The name under (or just before) an offset.
    pub fn name_at(&self, offset: usize) -> Option<(usize, ScriptName)> {
        let i = self.names.partition_point(|n| n.start <= offset);
        let i = i.checked_sub(1)?;
        let n = self.names[i];
        (n.start <= offset && offset <= n.end).then_some((i, n))
    }

    fn text_of(&self, n: &ScriptName) -> &str {
        self.text.get(n.start..n.end).unwrap_or("")
    }
}

/// W0412's message: a script with no figure, and the skeleton files looked for (as the user
/// reads their names).
pub fn no_figure_message(looked_for: &[String]) -> String {
    let names: Vec<String> = looked_for.iter().map(|n| format!("`{n}`")).collect();
    let bundled: Vec<&str> = skel_model::bundled::FIGURES.iter().map(|f| f.0).collect();
    format!(
        "no figure for this script: looked for {} in its folder, and no bundled figure ({}) has its name; only the syntax is checked\nhelp: a script `NAME.moves` or `NAME-anything.moves` moves `NAME.skel` beside it, or the bundled figure `NAME`",
        names.join(" or "),
        bundled.join(", ")
    )
}

/// The figures a script file could move, best first: `human-wave.moves` → `human-wave`,
/// `human`; `a-b-c.moves` → `a-b-c`, `a-b`, `a`. The first whose `NAME.skel` exists in the
/// script's folder is the one (then the first that is a bundled figure's name).
pub fn figure_candidates(file_name: &str) -> Vec<String> {
    let stem = file_name.strip_suffix(".moves").unwrap_or(file_name);
    let mut out = Vec::new();
    if !stem.is_empty() {
        out.push(stem.to_string());
    }
    let mut rest = stem;
    while let Some(cut) = rest.rfind('-') {
        rest = &rest[..cut];
        if !rest.is_empty() {
            out.push(rest.to_string());
        }
    }
    out
}

/// Where a script names the joint `joint` (a turning joint, a pivot, a motor program's joint
/// argument), as byte ranges. Syntax alone decides what is a joint, so a figure's scripts are
/// searched and renamed without checking each against the figure.
pub fn joint_uses(text: &str, joint: &str) -> Vec<std::ops::Range<usize>> {
    let parsed = skel_syntax::parse_moves(text, Side::Script.file_id());
    uses_of(&collect_names(&parsed.tree, text), text, joint).collect()
}

/// The ranges of `names` that name the joint `joint`.
fn uses_of<'n>(
    names: &'n [ScriptName],
    text: &'n str,
    joint: &'n str,
) -> impl Iterator<Item = std::ops::Range<usize>> + 'n {
    names
        .iter()
        .filter(move |n| n.kind == ScriptNameKind::Joint && text.get(n.start..n.end) == Some(joint))
        .map(|n| n.start..n.end)
}

/// Where the joint named under (or just before) `offset` in a script is named, if a joint is
/// named there.
pub fn script_joint_at(analysis: &ScriptAnalysis, offset: usize) -> Option<Place> {
    let (_, n) = analysis.name_at(offset)?;
    (n.kind == ScriptNameKind::Joint).then_some(Place {
        side: Side::Script,
        start: n.start,
        end: n.end,
    })
}

/// Every place the script names the joint under `offset` (the editor's highlights).
pub fn script_highlights(analysis: &ScriptAnalysis, offset: usize) -> Vec<Place> {
    let Some(at) = script_joint_at(analysis, offset) else {
        return Vec::new();
    };
    let text = &analysis.text;
    uses_of(&analysis.names, text, &text[at.start..at.end])
        .map(|r| Place {
            side: Side::Script,
            start: r.start,
            end: r.end,
        })
        .collect()
}

fn collect_names(tree: &MovesTree, text: &str) -> Vec<ScriptName> {
    let mut out = Vec::new();
    for stmt in &tree.stmts {
        match stmt.kind {
            StmtKind::Bend | StmtKind::Pivot => request_names(tree, stmt, &mut out),
            StmtKind::Call => call_names(tree, text, stmt, &mut out),
            _ => {}
        }
    }
    out.sort_by_key(|n| n.start);
    out
}

fn name(start: u32, end: u32, kind: ScriptNameKind) -> ScriptName {
    ScriptName {
        start: start as usize,
        end: end as usize,
        kind,
    }
}

/// `bend J AXIS ANGLE`, `pivot J about P... AXIS ANGLE`: as the checker reads them, and
/// leniently while a statement is half written (`bend l_kn`).
fn request_names(tree: &MovesTree, stmt: &Stmt, out: &mut Vec<ScriptName>) {
    let words = tree.words(stmt);
    let base = stmt.words.0;
    let end = stmt
        .over
        .map_or(words.len(), |(_, i)| (i - base) as usize)
        .min(words.len());
    let about = stmt.about.map(|(_, i)| ((i - base) as usize).min(end));
    let region = &words[..end];
    let value = region
        .last()
        .filter(|w| w.kind == WordKind::Number)
        .map(|_| end - 1);
    // The axis: just before the angle; while the angle is not written yet, the second word
    // of a bend.
    let axis = match (value, about) {
        (Some(v), _) => v.checked_sub(1).filter(|&a| about.is_none_or(|b| a >= b)),
        (None, None) => (region.len() > 1).then_some(1),
        (None, Some(_)) => None,
    };
    let first = out.len();
    for (i, w) in region.iter().enumerate() {
        if w.kind != WordKind::Name || Some(i) == value {
            continue;
        }
        if Some(i) == axis {
            let joint = (i > 0 && region[0].kind == WordKind::Name).then_some(0);
            out.push(name(
                w.span.start,
                w.span.end,
                ScriptNameKind::Axis { joint },
            ));
        } else {
            out.push(name(w.span.start, w.span.end, ScriptNameKind::Joint));
        }
    }
    // The axis's joint, by where its name starts.
    for n in &mut out[first..] {
        if let ScriptNameKind::Axis { joint: Some(_) } = n.kind {
            n.kind = ScriptNameKind::Axis {
                joint: Some(region[0].span.start as usize),
            };
        }
    }
}

fn call_names(tree: &MovesTree, text: &str, stmt: &Stmt, out: &mut Vec<ScriptName>) {
    let name_text = &text[stmt.head.range()];
    let Some(spec) = motor::find(name_text) else {
        return;
    };
    out.push(name(
        stmt.head.start,
        stmt.head.end,
        ScriptNameKind::Program,
    ));
    let words = tree.words(stmt);
    let end = stmt
        .over
        .map_or(words.len(), |(_, i)| (i - stmt.words.0) as usize)
        .min(words.len());
    let words = &words[..end];
    let mut i = 0;
    while i < words.len() {
        let w = words[i];
        i += 1;
        let Some(param) = spec.params.iter().find(|p| p.name == &text[w.span.range()]) else {
            continue;
        };
        out.push(name(
            w.span.start,
            w.span.end,
            ScriptNameKind::Param { program: spec },
        ));
        let values = match param.kind {
            ParamKind::Joints(n) => n,
            ParamKind::Number { .. } => 1,
        };
        for v in words.iter().skip(i).take(values) {
            if matches!(param.kind, ParamKind::Joints(_)) && v.kind == WordKind::Name {
                out.push(name(v.span.start, v.span.end, ScriptNameKind::Joint));
            }
        }
        i += values;
    }
}

/// The name of the joint an axis turns.
fn axis_joint(analysis: &ScriptAnalysis, kind: ScriptNameKind) -> Option<&str> {
    let ScriptNameKind::Axis {
        joint: Some(offset),
    } = kind
    else {
        return None;
    };
    analysis
        .name_at(offset)
        .map(|(_, n)| analysis.text_of(&n))
        .filter(|t| !t.is_empty())
}

fn script_place(n: &ScriptName) -> Place {
    Place {
        side: Side::Script,
        start: n.start,
        end: n.end,
    }
}

/// Markdown about the name under the offset: a joint's axes and ranges (as a skeleton's hover
/// shows them), an axis's range, a motor program's usage, a parameter's meaning.
pub fn script_hover(analysis: &ScriptAnalysis, offset: usize) -> Option<Hover> {
    let (_, n) = analysis.name_at(offset)?;
    let text = analysis.text_of(&n);
    let mut md = match n.kind {
        ScriptNameKind::Joint => joint_markdown(analysis.figure()?, text),
        ScriptNameKind::Axis { .. } => {
            let figure = analysis.figure()?;
            let joint = axis_joint(analysis, n.kind)?;
            let mut md = format!("**{joint}** axis `{text}`\n\n");
            match figure
                .joint(joint)
                .zip(Axis::from_letter(text))
                .and_then(|(j, a)| figure.axes[j as usize].get(a))
            {
                Some(decl) => {
                    let range = match decl.range {
                        AngleRange::Limited { min, max } => format!("{min}° to {max}°"),
                        AngleRange::Free => "unconstrained".to_string(),
                    };
                    let _ = writeln!(
                        md,
                        "{range} (written `{} {} {}`)",
                        decl.axis, decl.written.0, decl.written.1
                    );
                }
                None => {
                    let _ = writeln!(md, "`{joint}` does not declare axis `{text}`");
                }
            }
            md
        }
        ScriptNameKind::Program => {
            let spec = motor::find(text)?;
            let mut md = format!(
                "**{}** `{} {}`\n\n{}\n",
                spec.name,
                spec.name,
                spec.usage(),
                spec.summary
            );
            for p in spec.params {
                let _ = writeln!(md, "- `{}`: {}", p.name, p.help);
            }
            md
        }
        ScriptNameKind::Param { program } => {
            let p = program.params.iter().find(|p| p.name == text)?;
            format!(
                "**{}** (a parameter of `{}`)\n\n{}\n",
                p.name, program.name, p.help
            )
        }
    };
    if matches!(n.kind, ScriptNameKind::Joint | ScriptNameKind::Axis { .. }) {
        let _ = writeln!(md, "\nfigure: {}", analysis.figure_label);
    }
    Some(Hover {
        place: script_place(&n),
        markdown: md,
    })
}

/// From a joint name in a script to the joint in the figure's skeleton: its declaration, or
/// its placement when it is not declared (a rigid joint).
pub fn script_definition(analysis: &ScriptAnalysis, offset: usize) -> Vec<Place> {
    let Some((_, n)) = analysis.name_at(offset) else {
        return Vec::new();
    };
    let name = match n.kind {
        ScriptNameKind::Joint => analysis.text_of(&n),
        ScriptNameKind::Axis { .. } => match axis_joint(analysis, n.kind) {
            Some(j) => j,
            None => return Vec::new(),
        },
        _ => return Vec::new(),
    };
    let Some(figure) = analysis.figure() else {
        return Vec::new();
    };
    let Some(j) = figure.joint(name) else {
        return Vec::new();
    };
    let span = figure.declared_at[j as usize].unwrap_or(figure.placed_at[j as usize]);
    vec![Place {
        side: Side::Skeleton,
        start: span.start as usize,
        end: span.end as usize,
    }]
}

/// The statements that start a line.
const STATEMENTS: &[(&str, &str)] = &[
    (
        "bend",
        "bend JOINT AXIS ANGLE [over FRAMES]: turn a joint about itself",
    ),
    (
        "pivot",
        "pivot JOINT about PIVOT... AXIS ANGLE [over FRAMES]: turn a joint about distal joints",
    ),
    ("repeat", "repeat COUNT ... end: the block, COUNT times"),
    (
        "together",
        "together [over FRAMES] ... end: requests at once",
    ),
    ("frame", "frame [COUNT]: hold the pose"),
    ("reset", "reset: back to the initial pose"),
    ("end", "close a repeat or together block"),
];

/// Candidates at an offset of a script, from the words of its line before the offset:
/// statement keywords and motor programs at the start of a line; the figure's joints after
/// `bend`, `pivot` and `about` (and after a pivot joint); the axes the joint declares after
/// its name; a motor program's parameters not given yet, and joints for a joint parameter.
pub fn script_completions(analysis: &ScriptAnalysis, offset: usize) -> Vec<Completion> {
    let text = &analysis.text;
    let offset = offset.min(text.len());
    if !text.is_char_boundary(offset) || in_comment(analysis, offset) {
        return Vec::new();
    }
    let line_start = text[..offset].rfind(['\n', ';']).map_or(0, |i| i + 1);
    let line = &text[line_start..offset];
    let line = match line.rfind("*/") {
        Some(i) => &line[i + 2..],
        None => line,
    };
    let mut words: Vec<&str> = line.split_whitespace().collect();
    // The word being typed is replaced by the completion: only the words before it count.
    if !line.is_empty() && !line.ends_with(char::is_whitespace) {
        words.pop();
    }
    let mut out = Vec::new();
    let figure = analysis.figure();
    // The joints, the articulated ones first where the joint must turn (`rank` 0).
    let joints = |out: &mut Vec<Completion>, rank: u8| {
        if let Some(f) = figure {
            for j in 0..f.len() as u32 {
                let axes: Vec<String> = f.axes[j as usize]
                    .iter()
                    .map(|a| a.axis.to_string())
                    .collect();
                let detail = if axes.is_empty() {
                    "rigid joint".to_string()
                } else {
                    format!("joint: {}", axes.join(" "))
                };
                let rank = rank + u8::from(rank == 0 && axes.is_empty());
                out.push(item(f.name(j), CompletionKind::Joint, &detail, rank));
            }
        }
    };
    let axes_of = |out: &mut Vec<Completion>, joint: &str| {
        if let Some((f, j)) = figure.and_then(|f| Some((f, f.joint(joint)?))) {
            for a in f.axes[j as usize].iter() {
                let range = match a.range {
                    AngleRange::Limited { min, max } => format!("{min}° to {max}°"),
                    AngleRange::Free => "unconstrained".to_string(),
                };
                let letter = a.axis.to_string();
                let mut c = item(
                    &letter,
                    CompletionKind::Axis,
                    &format!("axis of `{joint}`: {range}"),
                    0,
                );
                c.insert = format!("{letter} ");
                out.push(c);
            }
        }
    };
    let keyword = |out: &mut Vec<Completion>, word: &str, detail: &str, rank: u8| {
        out.push(item(word, CompletionKind::Keyword, detail, rank));
    };
    let Some((&first, rest)) = words.split_first() else {
        for (word, detail) in STATEMENTS {
            keyword(&mut out, word, detail, 0);
        }
        for spec in motor::PROGRAMS {
            let mut c = item(
                spec.name,
                CompletionKind::Keyword,
                &format!("motor program: {} {}", spec.name, spec.usage()),
                1,
            );
            c.insert = spec.name.to_string();
            out.push(c);
        }
        return out;
    };
    match first {
        "bend" | "pivot" => {
            let about = rest.iter().position(|w| *w == "about");
            match (rest.len(), about) {
                (0, _) => joints(&mut out, 0),
                (1, None) => {
                    if first == "bend" {
                        axes_of(&mut out, rest[0]);
                    }
                    keyword(&mut out, "about", "the pivot joints follow", 1);
                }
                (_, Some(a)) if rest.len() == a + 1 => joints(&mut out, 1),
                (n, Some(a)) if rest[a + 1..].iter().all(|w| is_name(w)) && n > a + 1 => {
                    if a == 1 {
                        axes_of(&mut out, rest[0]);
                    }
                    joints(&mut out, 2);
                }
                (n, _) if n >= 3 && is_number(rest[n - 1]) && !rest.contains(&"over") => {
                    keyword(&mut out, "over", "spread the request over FRAMES frames", 0);
                }
                _ => {}
            }
        }
        "together" if rest.is_empty() => {
            keyword(&mut out, "over", "each request over FRAMES frames", 0);
        }
        program => {
            let Some(spec) = motor::find(program) else {
                return out;
            };
            // Walk the parameters given: a parameter's name, then its value(s).
            let mut given = Vec::new();
            let mut i = 0;
            let mut pending_joints = 0usize;
            let mut pending_value = false;
            while i < rest.len() {
                let w = rest[i];
                i += 1;
                if w == "over" {
                    pending_value = true;
                    continue;
                }
                if let Some(p) = spec.params.iter().find(|p| p.name == w) {
                    given.push(p.name);
                    match p.kind {
                        ParamKind::Joints(n) => {
                            let take = n.min(rest.len() - i);
                            i += take;
                            pending_joints = n - take;
                            pending_value = false;
                        }
                        ParamKind::Number { .. } => {
                            pending_value = i >= rest.len();
                            i += 1;
                            pending_joints = 0;
                        }
                    }
                } else {
                    pending_value = false;
                    pending_joints = 0;
                }
            }
            if pending_joints > 0 {
                joints(&mut out, 1);
            } else if !pending_value {
                for p in spec.params {
                    if !given.contains(&p.name) {
                        let rank = if matches!(p.default, motor::ParamDefault::Required) {
                            0
                        } else {
                            1
                        };
                        let mut c = item(p.name, CompletionKind::Keyword, p.help, rank);
                        c.insert = format!("{} ", p.name);
                        out.push(c);
                    }
                }
                if !rest.contains(&"over") {
                    keyword(&mut out, "over", "spread the program over FRAMES frames", 2);
                }
            }
        }
    }
    out
}

fn is_name(word: &str) -> bool {
    skel_syntax::lexer::is_name(word)
}

fn is_number(word: &str) -> bool {
    word.parse::<f64>().is_ok()
}

fn in_comment(analysis: &ScriptAnalysis, offset: usize) -> bool {
    analysis
        .tree
        .comments
        .iter()
        .any(|c| (c.span.start as usize) < offset && offset < c.span.end as usize)
}

/// The outline: every statement (a block's contents under it), named by its first line.
pub fn script_symbols(analysis: &ScriptAnalysis) -> Vec<Symbol> {
    let tree = &analysis.tree;
    let mut out = Vec::new();
    // (statement, parent symbol), in source order, without recursion.
    let mut stack: Vec<(u32, Option<usize>)> = tree.top.iter().rev().map(|&s| (s, None)).collect();
    while let Some((id, parent)) = stack.pop() {
        let stmt = tree.stmt(id);
        let mut first_line_end = stmt.head.end;
        if let Some(w) = tree.words(stmt).last() {
            first_line_end = first_line_end.max(w.span.end);
        }
        if let Some((over, _)) = stmt.over {
            first_line_end = first_line_end.max(over.end);
        }
        let is_block = matches!(stmt.kind, StmtKind::Repeat | StmtKind::Together);
        if !is_block {
            first_line_end = first_line_end.max(stmt.span.end);
        }
        let mut label: String = analysis
            .text
            .get(stmt.head.start as usize..first_line_end as usize)
            .unwrap_or("")
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        if label.chars().count() > 80 {
            label = label.chars().take(79).collect::<String>() + "…";
        }
        if label.is_empty() {
            label = "(statement)".to_string();
        }
        let detail = match stmt.kind {
            StmtKind::Bend => "bend",
            StmtKind::Pivot => "pivot",
            StmtKind::Frame => "hold",
            StmtKind::Reset => "reset",
            StmtKind::Repeat => "repeat block",
            StmtKind::Together => "together block",
            StmtKind::Call => "motor program",
        };
        let place = |s: u32, e: u32| Place {
            side: Side::Script,
            start: s as usize,
            end: e as usize,
        };
        let index = out.len();
        out.push(Symbol {
            name: label,
            detail: detail.to_string(),
            range: place(stmt.span.start, stmt.span.end.max(stmt.head.end)),
            selection: place(stmt.head.start, stmt.head.end),
            parent,
            is_joint: false,
        });
        if is_block {
            stack.extend(tree.children(stmt).iter().rev().map(|&c| (c, Some(index))));
        }
    }
    out
}

/// The blocks (`repeat`/`together` to `end`) and comments that span several lines.
pub fn script_folding_ranges(analysis: &ScriptAnalysis) -> Vec<Fold> {
    let text = &analysis.text;
    let multiline = |s: u32, e: u32| {
        text.get(s as usize..e as usize)
            .is_some_and(|t| t.contains('\n'))
    };
    let mut out = Vec::new();
    for c in &analysis.tree.comments {
        if multiline(c.span.start, c.span.end) {
            out.push(Fold {
                start: c.span.start as usize,
                end: c.span.end as usize,
                kind: FoldKind::Comment,
            });
        }
    }
    for s in &analysis.tree.stmts {
        if matches!(s.kind, StmtKind::Repeat | StmtKind::Together)
            && multiline(s.span.start, s.span.end)
        {
            out.push(Fold {
                start: s.span.start as usize,
                end: s.span.end as usize,
                kind: FoldKind::Region,
            });
        }
    }
    out.sort_by_key(|f| (f.start, std::cmp::Reverse(f.end)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const SKEL: &str =
        "l_knee: x 0 150;\nl_hip: x -120 30 z -30 45;\nbegin body (l_hip l_knee l_ankle) end\n";

    fn script(text: &str) -> ScriptAnalysis {
        let figure = Arc::new(Analysis::new(Some(SKEL), None));
        ScriptAnalysis::new(text, Some(figure), "`leg.skel`")
    }

    fn labels(c: &[Completion]) -> Vec<&str> {
        c.iter().map(|c| c.label.as_str()).collect()
    }

    #[test]
    fn joint_uses_are_what_the_syntax_makes_joints() {
        let text = "/* l_knee */\nbend l_knee x 10\npivot l_hip about l_knee x 5\n";
        let uses: Vec<usize> = joint_uses(text, "l_knee").iter().map(|r| r.start).collect();
        // Not the comment: the turning joint and the pivot.
        assert_eq!(uses, [18, 48]);
        let analysis = script(text);
        let at = script_joint_at(&analysis, 50).unwrap();
        assert_eq!(&text[at.start..at.end], "l_knee");
        assert_eq!(script_highlights(&analysis, 50).len(), 2);
        assert!(
            script_joint_at(&analysis, 25).is_none(),
            "an axis is not a joint"
        );
    }

    #[test]
    fn the_no_figure_message_names_what_was_looked_for_and_the_bundled_figures() {
        let m = no_figure_message(&["my-robot.skel".into(), "my.skel".into()]);
        assert!(
            m.starts_with("no figure for this script: looked for `my-robot.skel` or `my.skel` in its folder, and no bundled figure (human, dragon, hand)"),
            "{m}"
        );
    }

    #[test]
    fn candidates_are_the_stem_cut_at_each_dash() {
        assert_eq!(
            figure_candidates("human-wave.moves"),
            ["human-wave", "human"]
        );
        assert_eq!(figure_candidates("a-b-c.moves"), ["a-b-c", "a-b", "a"]);
        assert_eq!(figure_candidates("leg.moves"), ["leg"]);
        assert_eq!(figure_candidates("-x.moves"), ["-x"]);
    }

    #[test]
    fn diagnostics_are_the_checkers() {
        let a = script("bend l_kne x 10\n");
        let d: Vec<_> = a.diagnostics().collect();
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].code.as_str(), "E0402");
        assert_eq!(d[0].help.as_deref(), Some("did you mean `l_knee`?"));
        assert!(script("bend l_knee x 10\npivot l_hip about l_ankle x 5\n")
            .diagnostics()
            .next()
            .is_none());
    }

    #[test]
    fn names_joints_axes_programs_params() {
        let text = "bend l_knee x 10 over 2\npivot body about l_knee l_ankle x 5\nkneebend depth 10 knees l_knee l_hip\n";
        let a = script(text);
        let got: Vec<(&str, ScriptNameKind)> =
            a.names.iter().map(|n| (a.text_of(n), n.kind)).collect();
        let kinds: Vec<&str> = got.iter().map(|g| g.0).collect();
        assert_eq!(
            kinds,
            [
                "l_knee", "x", "body", "l_knee", "l_ankle", "x", "kneebend", "depth", "knees",
                "l_knee", "l_hip"
            ]
        );
        assert!(matches!(got[1].1, ScriptNameKind::Axis { joint: Some(_) }));
        assert_eq!(got[6].1, ScriptNameKind::Program);
    }

    #[test]
    fn completion_by_context() {
        let a = script("\nbend \nbend l_knee \npivot body about \nkneebend depth 3 \n");
        let at = |needle: &str| a.text.find(needle).unwrap() + needle.len();
        let start = script_completions(&a, 0);
        assert!(labels(&start).contains(&"bend"));
        assert!(labels(&start).contains(&"kneebend"));
        assert_eq!(
            labels(&script_completions(&a, at("bend "))),
            ["body", "l_hip", "l_knee", "l_ankle"]
        );
        assert_eq!(
            labels(&script_completions(&a, at("bend l_knee "))),
            ["x", "about"]
        );
        assert!(labels(&script_completions(&a, at("about "))).contains(&"l_ankle"));
        let params = script_completions(&a, at("depth 3 "));
        assert!(labels(&params).contains(&"knees"));
        assert!(!labels(&params).contains(&"depth"));
    }

    #[test]
    fn hover_definition_outline() {
        let text = "repeat 2\n  bend l_hip z 10\nend\n";
        let a = script(text);
        let h = script_hover(&a, text.find("l_hip").unwrap()).unwrap();
        assert!(h.markdown.contains("**l_hip**"), "{}", h.markdown);
        assert!(h.markdown.contains("`z`"), "{}", h.markdown);
        let axis = script_hover(&a, text.find(" z").unwrap() + 1).unwrap();
        assert!(axis.markdown.contains("-30° to 45°"), "{}", axis.markdown);
        let d = script_definition(&a, text.find("l_hip").unwrap());
        assert_eq!(d.len(), 1);
        assert_eq!(&SKEL[d[0].start..d[0].end], "l_hip");
        let s = script_symbols(&a);
        let names: Vec<&str> = s.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["repeat 2", "bend l_hip z 10"]);
        assert_eq!(s[1].parent, Some(0));
    }
}
