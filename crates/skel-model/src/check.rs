//! From a skeleton's syntax tree to a [`Figure`], with every problem found on the way.
//!
//! The walk over the description is iterative (an explicit stack), so depth costs heap, not
//! stack. Each check reports and goes on: a duplicate joint is still placed, a compound whose
//! name is missing still attaches its dependents, a misnamed top node is still walked.

use crate::figure::*;
use crate::names;
use crate::names::{Found, SymbolTable};
use crate::suggest::Suggester;
use skel_diagnostics::{Code, Diagnostic, Diagnostics, FileId, Label, Span};
use skel_syntax::token::{BadKind, WordKind};
use skel_syntax::tree::*;

/// [`Checker::joint_of`] of a symbol no joint has placed yet.
const NO_JOINT: u32 = u32::MAX;
/// [`Checker::joint_of`] of a declaration that repeats an earlier one (it has no symbol).
const DUPLICATE: u32 = u32::MAX - 1;

/// Checks a parsed skeleton and builds its figure. `diagnostics` receives the checker's
/// findings (the parser's are the caller's).
pub fn build_figure(text: &str, tree: &SkelTree, diagnostics: &mut Vec<Diagnostic>) -> Figure {
    build_figure_with(text, tree, diagnostics, &mut Scratch::default())
}

/// The checker's working memory, which one check may hand to the next.
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch {
    decl_axes: Vec<AxisSet>,
    in_order: Vec<JointId>,
    joint_symbol: Vec<u32>,
    deferred: Vec<JointId>,
    names: NameScratch,
}

/// The working memory of a pass over many names in the symbol table's slot order (see
/// [`SymbolTable::slot_order`]).
#[derive(Clone, Debug, Default)]
struct NameScratch {
    /// The [`names::hash`] of each name.
    hashes: Vec<u64>,
    /// The positions of the names, with their tags, in slot order.
    order: Vec<(u32, u32)>,
    /// The counting sort's buckets.
    counts: Vec<u32>,
    /// What the pass found for each name.
    found: Vec<u32>,
}

/// [`build_figure`], with working memory from `scratch` (and left there for the next check).
pub(crate) fn build_figure_with(
    text: &str,
    tree: &SkelTree,
    diagnostics: &mut Vec<Diagnostic>,
    scratch: &mut Scratch,
) -> Figure {
    // Room for every joint the description can place, so that the figure's arrays never
    // grow by copying.
    let joints = placeable(tree);
    let decls = tree.decls.len();
    let mut decl_axes = std::mem::take(&mut scratch.decl_axes);
    decl_axes.clear();
    let mut joint_symbol = std::mem::take(&mut scratch.joint_symbol);
    joint_symbol.clear();
    joint_symbol.reserve(joints);
    let mut deferred = std::mem::take(&mut scratch.deferred);
    deferred.clear();
    let mut in_order = std::mem::take(&mut scratch.in_order);
    in_order.clear();
    in_order.reserve(decls);
    let names = std::mem::take(&mut scratch.names);
    // Capped per code (skel_diagnostics::PER_CODE): garbage with a mistake on every token
    // costs a count per token, not a diagnostic.
    let mut sink = Diagnostics::new();
    let mut checker = Checker {
        text,
        tree,
        file: tree.file,
        diagnostics: &mut sink,
        symbols: SymbolTable::with_capacity(decls),
        joint_of: Vec::with_capacity(decls + joints / 4),
        decl_axes,
        in_order,
        late_decls: 0,
        joint_symbol,
        deferred,
        names,
        next_decl: 0,
    };
    checker.declare_all();
    let mut figure = Figure::with_capacity(joints, joints * 16);
    checker.top_level(&mut figure);
    checker.late_axes();
    checker.resolve(&mut figure);
    checker.attach_declarations(&mut figure);
    scratch.decl_axes = checker.decl_axes;
    scratch.in_order = checker.in_order;
    scratch.joint_symbol = checker.joint_symbol;
    scratch.deferred = checker.deferred;
    scratch.names = checker.names;
    diagnostics.extend(sink.finish());
    figure
}

/// How many joints a tree can place at most: its names and compounds, less the names at the
/// top level, outside every compound (reported, never placed). Garbage of a stray token on
/// every byte thus reserves nothing for joints it will never have.
fn placeable(tree: &SkelTree) -> usize {
    let names = tree
        .nodes
        .iter()
        .filter(|n| matches!(n.kind, NodeKind::Joint | NodeKind::Compound { .. }))
        .count();
    let outside = tree
        .top
        .iter()
        .filter(|item| matches!(item, TopItem::Node(n) if tree.node(*n).kind == NodeKind::Joint))
        .count();
    names - outside
}

struct Checker<'a, 'd> {
    text: &'a str,
    tree: &'a SkelTree,
    file: FileId,
    diagnostics: &'d mut Diagnostics,
    /// One symbol per distinct name, hashed with [`names::hash`]: a symbol below
    /// `tree.decls.len()` is the first declaration of its name (its index in `tree.decls`),
    /// the others are names placed but not declared, numbered in the order first placed. At
    /// the end this table becomes the figure's name index ([`crate::names::NameTable`]).
    symbols: SymbolTable,
    /// The joint of each symbol (where its name is first placed), [`NO_JOINT`] while
    /// unplaced; [`DUPLICATE`] for a declaration that repeats an earlier one.
    joint_of: Vec<u32>,
    /// The axes of each declaration from [`Checker::late_decls`] on, by index in `tree.decls`
    /// minus `late_decls` (see [`Checker::decl_axes`]).
    decl_axes: Vec<AxisSet>,
    /// The joint of each declaration before [`Checker::next_decl`]: the one placed in order.
    in_order: Vec<JointId>,
    /// The first declaration whose axes are in `decl_axes`: `next_decl` after the walk.
    late_decls: usize,
    /// The symbol of each placed joint, [`NO_JOINT`] until [`Checker::resolve`] finds it.
    joint_symbol: Vec<u32>,
    /// The joints whose symbol [`Checker::resolve`] finds, in order.
    deferred: Vec<JointId>,
    /// Working memory of [`Checker::declare_all`] and [`Checker::resolve`].
    names: NameScratch,
    /// The declaration after the one the last placed joint used: files mostly declare
    /// joints in the order they place them, so it is tried before the hash table.
    next_decl: usize,
}

/// The name of a symbol (see [`Checker::symbols`]).
#[inline]
fn symbol_name<'t>(
    text: &'t str,
    decls: &[Decl],
    names: &'t crate::names::NameTable,
    joint_of: &[u32],
    symbol: u32,
) -> &'t str {
    match decls.get(symbol as usize) {
        Some(decl) => &text[decl.name.range()],
        None => names.get(joint_of[symbol as usize]),
    }
}

impl<'a> Checker<'a, '_> {
    fn text(&self, span: Span) -> &'a str {
        &self.text[span.range()]
    }

    fn push(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    /// [`Checker::push`] for a mistake that may stand on every token: `make` builds the
    /// diagnostic, from the file's text, only if the sink keeps it.
    fn push_with(&mut self, code: Code, span: Span, make: impl FnOnce(&'a str) -> Diagnostic) {
        let text = self.text;
        self.diagnostics.push_with(code, span, || make(text));
    }

    // ---- Declarations ----

    /// Declares every declaration: enters the names in the symbol table in its slot order
    /// (see [`SymbolTable::slot_order`]), then checks each declaration in order.
    fn declare_all(&mut self) {
        let (text, decls) = (self.text, &self.tree.decls[..]);
        let name_of = |i: u32| &text[decls[i as usize].name.range()];
        let NameScratch {
            hashes,
            order,
            counts,
            found,
        } = &mut self.names;
        hashes.clear();
        hashes.extend(decls.iter().map(|d| names::hash(&text[d.name.range()])));
        self.symbols.slot_order(hashes, order, counts);
        // The first declaration of each declaration's name (itself, if it is the first).
        found.clear();
        found.resize(decls.len(), 0);
        for &(tag, i) in order.iter() {
            // Names are compared only when their hashes agree: in this order, reading a name
            // is a cache miss.
            found[i as usize] = match self
                .symbols
                .find_or_insert_tag(tag, i, |s| name_of(s) == name_of(i))
            {
                Found::Old(first) => first,
                Found::New => i,
            };
        }
        for (i, decl) in decls.iter().enumerate() {
            let first = self.names.found[i];
            self.declare(decl, (first != i as u32).then_some(first));
        }
    }

    /// Checks that `decl`'s name was not declared before, by `earlier`. Its axes are checked
    /// where it is placed, in order ([`Checker::place`]), or else after the walk
    /// ([`Checker::late_axes`]): a big figure's axes are not stored twice.
    fn declare(&mut self, decl: &Decl, earlier: Option<u32>) {
        let name = self.text(decl.name);
        if let Some(first) = earlier {
            let first_span = self.tree.decls[first as usize].name;
            self.push(
                Diagnostic::new(
                    Code::DuplicateDeclaration,
                    format!("joint `{name}` is declared twice"),
                    Label::new(decl.name, "declared again here"),
                )
                .with_secondary(first_span, "first declared here")
                .with_help("merge the two declarations into one, or rename one of the joints"),
            );
            self.joint_of.push(DUPLICATE);
            return;
        }
        self.joint_of.push(NO_JOINT);
    }

    /// Validates `(AXIS LOW HIGH)*` and returns the axes.
    fn axes(&mut self, joint: &str, words: &[Word]) -> AxisSet {
        match self.clean_axes(words) {
            Some(axes) => axes,
            None => self.axes_reporting(joint, words),
        }
    }

    /// The axes of a declaration with nothing to report, the common case, checked in one
    /// pass: distinct axis letters, each with two finite bounds within ±360° whose range
    /// holds 0. `None` for anything else, which [`Checker::axes_reporting`] then reports; on
    /// a clean declaration both give the same axes.
    fn clean_axes(&self, words: &[Word]) -> Option<AxisSet> {
        let mut axes = AxisSet::default();
        let triples = words.chunks_exact(3);
        if !triples.remainder().is_empty() {
            return None;
        }
        let mut seen = [false; 3];
        for triple in triples {
            let [axis, low, high] = triple else {
                return None;
            };
            if axis.kind != WordKind::Name
                || low.kind != WordKind::Number
                || high.kind != WordKind::Number
            {
                return None;
            }
            let axis = Axis::from_letter(self.text(axis.span))?;
            let bound = |w: &Word| {
                parse_number(self.text(w.span)).filter(|v| v.is_finite() && v.abs() <= 360.0)
            };
            let (a, b) = (bound(low)?, bound(high)?);
            if std::mem::replace(&mut seen[axis.index()], true)
                || !AngleRange::from_bounds(a, b).contains(0.0)
            {
                return None;
            }
            axes.push_bounds(axis, (a, b));
        }
        Some(axes)
    }

    /// [`Checker::axes`], reporting every problem.
    #[cold]
    fn axes_reporting(&mut self, joint: &str, words: &[Word]) -> AxisSet {
        let mut axes = AxisSet::default();
        let mut first_at: [Option<Span>; 3] = [None; 3];
        let mut i = 0;
        while i < words.len() {
            let word = words[i];
            // The bounds: every number-like word up to the next name.
            let bounds_end = words[i + 1..]
                .iter()
                .position(|w| w.kind == WordKind::Name)
                .map_or(words.len(), |p| i + 1 + p);
            let (axis_word, bounds) = match word.kind {
                WordKind::Name => (Some(word), &words[i + 1..bounds_end]),
                _ => (None, &words[i..bounds_end]),
            };
            i = bounds_end;
            let Some(axis_word) = axis_word else {
                let span = bounds[0].span.cover(bounds[bounds.len() - 1].span);
                self.push(
                    Diagnostic::new(
                        Code::UnknownAxis,
                        format!("bounds without an axis in the declaration of `{joint}`"),
                        Label::new(
                            span,
                            "expected an axis letter (`x`, `y` or `z`) before these",
                        ),
                    )
                    .with_help("write each degree of freedom as `AXIS LOW HIGH`, e.g. `x -90 90`"),
                );
                continue;
            };
            let letter = self.text(axis_word.span);
            let axis = Axis::from_letter(letter);
            if axis.is_none() {
                let help = if Axis::from_letter(&letter.to_lowercase()).is_some() {
                    format!("axis letters are lower case: `{}`", letter.to_lowercase())
                } else {
                    "a joint may rotate about its local `x`, `y` and `z` axes".to_string()
                };
                self.push(
                    Diagnostic::new(
                        Code::UnknownAxis,
                        format!("`{letter}` is not an axis"),
                        Label::new(axis_word.span, "expected `x`, `y` or `z`"),
                    )
                    .with_help(help),
                );
            }
            let values = self.bounds(joint, letter, axis_word.span, bounds);
            let Some(axis) = axis else { continue };
            if let Some(first) = first_at[axis.index()] {
                self.push(
                    Diagnostic::new(
                        Code::DuplicateAxis,
                        format!("axis `{letter}` is declared twice for `{joint}`"),
                        Label::new(axis_word.span, "declared again here"),
                    )
                    .with_secondary(first, "first declared here")
                    .with_help("give each axis once, with one range"),
                );
                continue;
            }
            first_at[axis.index()] = Some(axis_word.span);
            if let Some((a, b)) = values {
                let range = AngleRange::from_bounds(a, b);
                if !range.contains(0.0) {
                    let (lo, hi) = (a.min(b), a.max(b));
                    let span = axis_word.span.cover(bounds[1].span);
                    self.push(
                        Diagnostic::new(
                            Code::InitialPoseOutsideRange,
                            format!("the initial pose of `{joint}` is outside its `{letter}` range"),
                            Label::new(span, format!("angle 0 is not within {lo}..{hi}")),
                        )
                        .with_note("every joint starts at angle 0, the pose of the coordinate file")
                        .with_help("widen the range to include 0, or change the initial coordinates so that this pose is angle 0"),
                    );
                }
                axes.push(AxisDecl {
                    axis,
                    written: (a, b),
                    range,
                });
            }
        }
        axes
    }

    /// Validates the bounds of one axis; returns them if there are exactly two numbers.
    fn bounds(
        &mut self,
        joint: &str,
        letter: &str,
        axis_span: Span,
        bounds: &[Word],
    ) -> Option<(f64, f64)> {
        let mut values = [0.0f64; 2];
        let mut ok = true;
        for (k, word) in bounds.iter().enumerate() {
            let text = self.text(word.span);
            let value = match word.kind {
                WordKind::Number => parse_number(text).filter(|v| v.is_finite()),
                _ => None,
            };
            let Some(value) = value else {
                let exponent =
                    word.kind != WordKind::Number && text.parse::<f64>().is_ok_and(f64::is_finite);
                let why = match word.kind {
                    WordKind::Number => "too large to be an angle".to_string(),
                    WordKind::Bad(BadKind::Char) => "not a number".to_string(),
                    _ => match text.parse::<f64>() {
                        Ok(v) if v.is_finite() => {
                            format!("exponents are not supported: write `{v}`")
                        }
                        _ => "expected a number of degrees, e.g. `-150` or `12.5`".to_string(),
                    },
                };
                self.push(
                    Diagnostic::new(
                        Code::NotANumber,
                        format!(
                            "`{}` {}",
                            text.escape_debug(),
                            if exponent {
                                "is written with an exponent"
                            } else {
                                "is not a number"
                            }
                        ),
                        Label::new(word.span, why),
                    )
                    .with_help("bounds are signed integers or decimals, in degrees: `x -150 0`"),
                );
                ok = false;
                continue;
            };
            if value.abs() > 360.0 {
                self.push(
                    Diagnostic::new(
                        Code::BoundBeyond360,
                        format!("bound {text} of `{joint}`'s `{letter}` axis is beyond ±360°"),
                        Label::new(word.span, "more than a full turn"),
                    )
                    .with_note("a range 360° wide or wider leaves the axis unconstrained")
                    .with_help("write the bound within -360..360"),
                );
            }
            if k < 2 {
                values[k] = value;
            }
        }
        match bounds.len() {
            2 => {}
            n if n < 2 => {
                let span = bounds.last().map_or(axis_span, |w| axis_span.cover(w.span));
                let message = if n == 0 {
                    format!("axis `{letter}` of `{joint}` has no bounds")
                } else {
                    format!("axis `{letter}` of `{joint}` has one bound; it needs two")
                };
                self.push(
                    Diagnostic::new(
                        Code::MissingBound,
                        message,
                        Label::new(span, "expected a low and a high bound"),
                    )
                    .with_help(format!(
                        "give the range of angles as two numbers: `{letter} LOW HIGH`, e.g. `{letter} 0 150`"
                    )),
                );
                ok = false;
            }
            _ => {
                let extra = bounds[2].span.cover(bounds[bounds.len() - 1].span);
                self.push(
                    Diagnostic::new(
                        Code::ExtraBound,
                        format!(
                            "axis `{letter}` of `{joint}` has {} bounds; it takes two",
                            bounds.len()
                        ),
                        Label::new(extra, "extra"),
                    )
                    .with_secondary(
                        axis_span.cover(bounds[1].span),
                        "the range is complete here",
                    )
                    .with_help(
                        "remove the extra numbers, or start another axis with `x`, `y` or `z`",
                    ),
                );
            }
        }
        ok.then_some((values[0], values[1]))
    }

    // ---- Top level ----

    fn top_level(&mut self, figure: &mut Figure) {
        let mut description: Option<Span> = None;
        let mut run: Vec<NodeId> = Vec::new();
        for item in self.tree.top.iter().copied() {
            let node_id = match item {
                TopItem::Decl(d) => {
                    self.flush_top_run(&mut run);
                    if let Some(desc) = description {
                        let decl = self.tree.decls[d as usize];
                        self.push(
                            Diagnostic::new(
                                Code::MisplacedDeclaration,
                                format!(
                                    "declaration of `{}` after the description part",
                                    self.text(decl.name)
                                ),
                                Label::new(decl.span, "declarations come before the description"),
                            )
                            .with_secondary(
                                Span {
                                    end: desc.start + 5,
                                    ..desc
                                },
                                "the description starts here",
                            )
                            .with_help("move this declaration above `begin body`"),
                        );
                    }
                    continue;
                }
                TopItem::Node(n) => n,
            };
            let node = *self.tree.node(node_id);
            match node.kind {
                NodeKind::Compound { .. } => {
                    let head = self.tree.compound(node_id).and_then(|c| c.head);
                    self.flush_top_run(&mut run);
                    if let Some(first) = description {
                        self.push(
                            Diagnostic::new(
                                Code::SecondDescription,
                                "a second top-level description",
                                Label::new(
                                    self.opening(node_id),
                                    "a skeleton has one description part",
                                ),
                            )
                            .with_secondary(
                                Span {
                                    end: first.start + 5,
                                    ..first
                                },
                                "the description starts here",
                            )
                            .with_help("move these joints inside `begin body ... end`"),
                        );
                        continue;
                    }
                    description = Some(node.span);
                    if let Some(head) = head.filter(|h| self.text(*h) != "body") {
                        self.push(
                            Diagnostic::new(
                                Code::TopNodeNotBody,
                                format!("the top node is `{}`, not `body`", self.text(head)),
                                Label::new(head, "expected `body`"),
                            )
                            .with_note("`body` is the mandatory top node: the figure's reference frame, for global bends and pivots")
                            .with_help(format!("wrap the description: `begin body begin {} ... end end`", self.text(head))),
                        );
                    }
                    self.describe(figure, node_id);
                }
                NodeKind::Limb { .. } => {
                    self.flush_top_run(&mut run);
                    self.push(
                        Diagnostic::new(
                            Code::LimbOutsideCompound,
                            "a limb outside the description",
                            Label::new(node.span, "this limb is attached to nothing"),
                        )
                        .with_help("limbs belong inside `begin body ... end`, attached to a joint"),
                    );
                }
                _ => run.push(node_id),
            }
        }
        self.flush_top_run(&mut run);
        if description.is_none() {
            let eof = Span::new(self.file, self.text.len()..self.text.len());
            let mut d = Diagnostic::new(
                Code::MissingDescription,
                "the skeleton has no description part",
                Label::new(eof, "expected `begin body ... end`"),
            )
            .with_help("after the declarations, describe the tree of joints: `begin body (hip knee ankle) end`");
            if !self.tree.decls.is_empty() {
                d = d.with_note(format!(
                    "{} declaration{} but no description: a file of declarations alone is a portion of a skeleton",
                    self.tree.decls.len(),
                    if self.tree.decls.len() == 1 { "" } else { "s" }
                ));
            }
            self.push(d);
        }
    }

    /// `begin` plus the head name: where a compound is labelled.
    fn opening(&self, node: NodeId) -> Span {
        match self.tree.compound(node) {
            Some(CompoundParts { begin, head, .. }) => head.map_or(begin, |h| begin.cover(h)),
            None => self.tree.node(node).span,
        }
    }

    /// Reports a run of adjacent top-level tokens that belong nowhere.
    fn flush_top_run(&mut self, run: &mut Vec<NodeId>) {
        let mut i = 0;
        // Names before this index are followed by no number, `:` or `;`: each stands alone.
        let mut lone_until = 0;
        while i < run.len() {
            let node = *self.tree.node(run[i]);
            match node.kind {
                // A zero-width closer is the lexer's, at the end of the file, for a construct
                // the parser had already closed in error recovery: nothing more to say.
                NodeKind::Stray(StrayKind::End | StrayKind::RParen)
                    if node.span.start == node.span.end => {}
                NodeKind::Stray(StrayKind::End) => {
                    self.push_with(Code::UnmatchedEnd, node.span, |_| {
                        Diagnostic::new(
                            Code::UnmatchedEnd,
                            "`end` without a matching `begin`",
                            Label::new(node.span, "nothing to close here"),
                        )
                        .with_help("remove this `end`, or add the `begin NAME` it closes")
                    })
                }
                NodeKind::Stray(StrayKind::RParen) => self.unmatched_paren(node.span),
                NodeKind::Stray(StrayKind::Bad(kind)) => self.bad_token(kind, node.span),
                NodeKind::Joint if !self.names_then_stray(run, i, &mut lone_until) => {
                    self.push_with(Code::JointOutsideCompound, node.span, |text| {
                        let name = &text[node.span.range()];
                        Diagnostic::new(
                            Code::JointOutsideCompound,
                            format!("joint `{name}` outside the description"),
                            Label::new(node.span, "attached to nothing"),
                        )
                        .with_help(format!(
                            "place joints inside `begin body ... end`; to declare `{name}`, write `{name}: x LOW HIGH;`"
                        ))
                    })
                }
                _ => {
                    // A run of names, numbers, `:` and `;`: one diagnostic for all of it.
                    let start = i;
                    // A `;` ends it: `l_knee x 0 150; l_ankle x -20 45;` is two mistakes.
                    while i + 1 < run.len()
                        && !matches!(
                            self.tree.node(run[i]).kind,
                            NodeKind::Stray(StrayKind::Semi)
                        )
                        && (self.is_plain_stray(run[i + 1])
                            || matches!(self.tree.node(run[i + 1]).kind, NodeKind::Joint))
                    {
                        i += 1;
                    }
                    let span = node.span.cover(self.tree.node(run[i]).span);
                    let looks_like_decl =
                        matches!(self.tree.node(run[start]).kind, NodeKind::Joint)
                            && matches!(
                                self.tree.node(run[i]).kind,
                                NodeKind::Stray(StrayKind::Semi)
                            );
                    let help = if looks_like_decl {
                        "a declaration starts with the joint's name and `:`: `NAME: x LOW HIGH;`"
                    } else {
                        "outside the description only declarations `NAME: x LOW HIGH;` may stand"
                    };
                    self.push_with(Code::StrayToken, span, |text| {
                        Diagnostic::new(
                            Code::StrayToken,
                            format!("unexpected `{}`", snippet(text, span)),
                            Label::new(span, "this belongs to no declaration and no description"),
                        )
                        .with_help(help)
                    });
                }
            }
            i += 1;
        }
        run.clear();
    }

    /// Whether the names from `run[i]` on are followed by a number, `:` or `;`: the remains
    /// of a declaration whose `:` is missing (`l_knee x 0 150;`), reported as one run.
    /// `lone_until` keeps this linear in the length of a run of names.
    fn names_then_stray(&self, run: &[NodeId], i: usize, lone_until: &mut usize) -> bool {
        if i < *lone_until {
            return false;
        }
        let other = run[i..]
            .iter()
            .position(|&n| !matches!(self.tree.node(n).kind, NodeKind::Joint))
            .map_or(run.len(), |p| i + p);
        if run.get(other).is_some_and(|&n| self.is_plain_stray(n)) {
            return true;
        }
        *lone_until = other;
        false
    }

    fn is_plain_stray(&self, node: NodeId) -> bool {
        matches!(
            self.tree.node(node).kind,
            NodeKind::Stray(StrayKind::Number | StrayKind::Colon | StrayKind::Semi)
        )
    }

    fn unmatched_paren(&mut self, span: Span) {
        self.push_with(Code::UnmatchedParen, span, |_| {
            Diagnostic::new(
                Code::UnmatchedParen,
                "`)` without a matching `(`",
                Label::new(span, "no limb to close here"),
            )
            .with_help("remove this `)`, or open the limb it closes with `(`")
        });
    }

    fn bad_token(&mut self, kind: BadKind, span: Span) {
        let code = match kind {
            BadKind::Char => Code::InvalidCharacter,
            BadKind::Word => Code::MalformedWord,
        };
        self.push_with(code, span, |text| {
            bad_token(kind, span, &text[span.range()])
        });
    }

    // ---- Description ----

    /// Places every joint of the top compound, in pre-order.
    fn describe(&mut self, figure: &mut Figure, top: NodeId) {
        // A frame walks its node's run of children in `tree.children`, `next..end`.
        enum Frame {
            /// A compound's items, attached to `attach`.
            Compound {
                attach: JointId,
                next: u32,
                end: u32,
            },
            /// A limb's links, each attached to `prev`.
            Limb { prev: JointId, next: u32, end: u32 },
        }
        let run = |node: NodeId| {
            let (start, len) = self.tree.nodes[node as usize].children;
            (start, start + len)
        };
        let mut stack: Vec<Frame> = Vec::new();
        let mut strays: Vec<Span> = Vec::new();
        let head = self.place_compound(figure, top, NO_PARENT);
        let (next, end) = run(top);
        stack.push(Frame::Compound {
            attach: head,
            next,
            end,
        });

        while let Some(frame) = stack.last_mut() {
            let (next, end, attach) = match frame {
                Frame::Compound { attach, next, end }
                | Frame::Limb {
                    prev: attach,
                    next,
                    end,
                } => (next, *end, *attach),
            };
            if *next == end {
                self.flush_strays(&mut strays);
                stack.pop();
                continue;
            }
            let child = self.tree.children[*next as usize];
            *next += 1;
            // Nodes are stored children first, so the next sibling of a compound or a limb
            // is stored after its whole subtree, and this walk visits it only after the
            // subtree's: it is a cache miss unless it is already on its way.
            if *next < end {
                let sibling = self.tree.children[*next as usize];
                crate::prefetch(&self.tree.nodes[sibling as usize]);
            }
            let child_node = *self.tree.node(child);
            if !matches!(
                child_node.kind,
                NodeKind::Stray(StrayKind::Number | StrayKind::Colon | StrayKind::Semi)
            ) {
                self.flush_strays(&mut strays);
            }
            match child_node.kind {
                NodeKind::Joint => {
                    let id = self.place(figure, child_node.span, attach);
                    if let Some(Frame::Limb { prev, .. }) = stack.last_mut() {
                        *prev = id;
                    }
                }
                NodeKind::Compound { .. } => {
                    let head = self.place_compound(figure, child, attach);
                    if let Some(Frame::Limb { prev, .. }) = stack.last_mut() {
                        *prev = head;
                    }
                    let (next, end) = run(child);
                    stack.push(Frame::Compound {
                        attach: head,
                        next,
                        end,
                    });
                }
                NodeKind::Limb { closed } => {
                    // An unclosed limb already has its diagnostic.
                    if self.tree.children(child).is_empty() && closed {
                        self.push(
                            Diagnostic::new(Code::EmptyLimb, "empty limb", Label::new(child_node.span, "no joints in this limb"))
                                .with_help("list the limb's joints from the attachment outwards: `(hip knee ankle)`, or remove it"),
                        );
                    }
                    let (next, end) = run(child);
                    stack.push(Frame::Limb {
                        prev: attach,
                        next,
                        end,
                    });
                }
                NodeKind::Decl(d) => {
                    let decl = self.tree.decls[d as usize];
                    self.push(
                        Diagnostic::new(
                            Code::MisplacedDeclaration,
                            format!("declaration of `{}` inside the description", self.text(decl.name)),
                            Label::new(decl.span, "declarations come before the description"),
                        )
                        .with_help("move this declaration above `begin body`, and place the joint by its name alone"),
                    );
                }
                NodeKind::Stray(StrayKind::RParen)
                    if child_node.span.start == child_node.span.end => {}
                NodeKind::Stray(StrayKind::RParen) => self.unmatched_paren(child_node.span),
                NodeKind::Stray(StrayKind::End) => {} // only at the top level
                NodeKind::Stray(StrayKind::Bad(kind)) => self.bad_token(kind, child_node.span),
                NodeKind::Stray(_) => strays.push(child_node.span),
            }
        }
    }

    #[inline]
    fn flush_strays(&mut self, strays: &mut Vec<Span>) {
        if !strays.is_empty() {
            self.report_strays(strays);
        }
    }

    #[cold]
    fn report_strays(&mut self, strays: &mut Vec<Span>) {
        if let (Some(first), Some(last)) = (strays.first(), strays.last()) {
            let span = first.cover(*last);
            self.push_with(Code::StrayToken, span, |text| {
                Diagnostic::new(
                    Code::StrayToken,
                    format!("unexpected `{}` in the description", snippet(text, span)),
                    Label::new(span, "only joint names, limbs and compounds belong here"),
                )
                .with_help(
                    "numbers, `:` and `;` belong in declarations, which come before `begin body`",
                )
            });
        }
        strays.clear();
    }

    /// Places a compound's head (or, when the name is missing, attaches its items to the
    /// enclosing joint) and checks that it has dependents.
    fn place_compound(&mut self, figure: &mut Figure, node_id: NodeId, attach: JointId) -> JointId {
        let Some(CompoundParts { head, end, .. }) = self.tree.compound(node_id) else {
            return attach;
        };
        let Some(head) = head else { return attach };
        // An unclosed compound already has its diagnostic.
        if self.tree.children(node_id).is_empty() && end.is_some() {
            let name = self.text(head);
            self.push(
                Diagnostic::new(
                    Code::EmptyCompound,
                    format!("compound `{name}` has no dependents"),
                    Label::new(self.opening(node_id), "nothing is attached here"),
                )
                .with_help(format!(
                    "list the joints attached at `{name}` before `end`, or write `{name}` alone where it is attached"
                )),
            );
        }
        self.place(figure, head, attach)
    }

    /// Places a joint: appends it to the figure, with its declaration's axes when the next
    /// declaration in order is its name's. Any other name's symbol is found later, for all
    /// such joints together ([`Checker::resolve`]), which also reports names placed twice.
    fn place(&mut self, figure: &mut Figure, name_span: Span, parent: JointId) -> JointId {
        let name = self.text(name_span);
        let decls = &self.tree.decls;
        let id = figure.len() as JointId;
        // The next declaration in order, if it is this name's first, is what the table would
        // find; reading in order saves its cache misses (and the hash).
        let next = self.next_decl;
        let (axes, declared_at) = match decls.get(next) {
            Some(decl)
                if self.joint_of[next] != DUPLICATE && &self.text[decl.name.range()] == name =>
            {
                self.next_decl = next + 1;
                self.joint_symbol.push(next as u32);
                self.in_order.push(id);
                (self.axes(name, self.tree.decl_words(decl)), Some(decl.name))
            }
            _ => {
                self.joint_symbol.push(NO_JOINT);
                self.deferred.push(id);
                (AxisSet::default(), None)
            }
        };
        figure.push_joint(name, parent, name_span, declared_at, axes);
        id
    }

    /// Checks the axes of the declarations no joint was placed by in order (all of them
    /// after the first that is not placed in order), in order.
    fn late_axes(&mut self) {
        self.late_decls = self.next_decl;
        let decls: &'a [Decl] = &self.tree.decls[self.late_decls..];
        self.decl_axes.reserve(decls.len());
        for decl in decls {
            let axes = self.axes(self.text(decl.name), self.tree.decl_words(decl));
            self.decl_axes.push(axes);
        }
    }

    /// The axes of declaration `d`: its in-order joint's, or checked after the walk.
    fn decl_axes(&self, figure: &Figure, d: usize) -> AxisSet {
        match d.checked_sub(self.late_decls) {
            Some(late) => self.decl_axes[late],
            None => figure.axes[self.in_order[d] as usize],
        }
    }

    /// Finds the symbols of the joints [`Checker::place`] deferred, in the symbol table's slot
    /// order (see [`SymbolTable::slot_order`]); gives the declared ones their declarations,
    /// and reports every joint whose name was placed before.
    fn resolve(&mut self, figure: &mut Figure) {
        let deferred = std::mem::take(&mut self.deferred);
        self.symbols.reserve(deferred.len());
        let decls = &self.tree.decls[..];
        let (text, names) = (self.text, &figure.names);
        let NameScratch {
            hashes,
            order,
            counts,
            found,
        } = &mut self.names;
        hashes.clear();
        hashes.extend(deferred.iter().map(|&j| names::hash(names.get(j))));
        self.symbols.slot_order(hashes, order, counts);
        found.clear();
        found.resize(deferred.len(), 0);
        for &(tag, k) in order.iter() {
            let j = deferred[k as usize];
            let joint_of = &self.joint_of;
            let new = joint_of.len() as u32;
            found[k as usize] = match self.symbols.find_or_insert_tag(tag, new, |s| {
                symbol_name(text, decls, names, joint_of, s) == names.get(j)
            }) {
                Found::Old(s) => s,
                Found::New => {
                    // Only a deferred joint can have a name no declaration has, and of two
                    // such joints with one name the first comes first: this is its first
                    // placement.
                    self.joint_of.push(j);
                    new
                }
            };
        }
        for (&j, &symbol) in deferred.iter().zip(&self.names.found) {
            self.joint_symbol[j as usize] = symbol;
            if let Some(decl) = decls.get(symbol as usize) {
                figure.axes[j as usize] = self.decl_axes(figure, symbol as usize);
                figure.declared_at[j as usize] = Some(decl.name);
            }
        }
        self.deferred = deferred;
        // The first placement of each name, in order; every later one is reported.
        for j in 0..figure.len() {
            let s = self.joint_symbol[j] as usize;
            let first = self.joint_of[s];
            if first == NO_JOINT {
                self.joint_of[s] = j as u32;
            } else if first != j as u32 {
                let again = figure.placed_at[j];
                self.placed_twice(
                    figure.names.get(j as u32),
                    again,
                    figure.placed_at[first as usize],
                );
            }
        }
    }

    #[cold]
    fn placed_twice(&mut self, name: &str, again: Span, first: Span) {
        self.push_with(Code::JointPlacedTwice, again, |_| {
            Diagnostic::new(
                Code::JointPlacedTwice,
                format!("joint `{name}` is placed twice"),
                Label::new(again, "placed again here"),
            )
            .with_secondary(first, "first placed here")
            .with_note("every joint has one place in the tree: one parent, one position")
            .with_help("rename one of them (e.g. `l_` and `r_` for the two sides), or remove one")
        });
    }

    // ---- Symbol table ----

    /// Finishes the tree, makes the symbol table the figure's name index, and reports the
    /// declarations no joint used.
    fn attach_declarations(&mut self, figure: &mut Figure) {
        figure.finish_subtrees();
        let unplaced: Vec<usize> = (0..self.tree.decls.len())
            .filter(|&d| self.joint_of[d] == NO_JOINT)
            .collect();
        let mut symbols = std::mem::take(&mut self.symbols);
        // The index holds placed names only.
        for &d in &unplaced {
            let name = self.text(self.tree.decls[d].name);
            symbols.remove(names::hash(name), d as u32);
        }
        figure
            .names
            .set_index(symbols, std::mem::take(&mut self.joint_of));
        if unplaced.is_empty() {
            return;
        }
        // Without a description nothing is placed; `missing-description` says so once.
        let report = !figure.is_empty();
        let rigid = (0..figure.len() as u32)
            .filter(|&j| figure.declared_at[j as usize].is_none())
            .map(|j| figure.names.get(j));
        let mut suggester = Suggester::new(rigid);
        for d in unplaced {
            let declared_at = self.tree.decls[d].name;
            let name = self.text(declared_at);
            figure.unplaced.push(UnplacedJoint {
                name: name.to_string(),
                axes: self.decl_axes(figure, d),
                declared_at,
            });
            if !report {
                continue;
            }
            self.push_with(Code::DeclaredNotPlaced, declared_at, |_| {
                declared_not_placed(figure, &mut suggester, name, declared_at)
            });
        }
    }
}

/// W0205 for `name`, with the undeclared joint it was probably meant to be, if any.
fn declared_not_placed(
    figure: &Figure,
    suggester: &mut Suggester,
    name: &str,
    declared_at: Span,
) -> Diagnostic {
    let mut d = Diagnostic::new(
        Code::DeclaredNotPlaced,
        format!("joint `{name}` is declared but never placed"),
        Label::new(declared_at, "declared here"),
    );
    d = match suggester.suggest(name) {
        Some(near) => {
            let at = figure.placed_at[figure.joint(near).unwrap_or(0) as usize];
            d.with_secondary(at, format!("`{near}` is placed here, undeclared"))
                        .with_help(format!(
                            "did you mean `{name}` where `{near}` is placed? Rename one so that the names agree"
                        ))
        }
        None => d.with_help(format!(
            "place `{name}` in the description, or remove its declaration"
        )),
    };
    d
}

/// The diagnostic of a token the lexer found bad: a character or a malformed word.
fn bad_token(kind: BadKind, span: Span, text: &str) -> Diagnostic {
    match kind {
            BadKind::Char => Diagnostic::new(
                Code::InvalidCharacter,
                format!("invalid character `{}`", text.escape_debug()),
                Label::new(span, "not part of any token"),
            )
            .with_help("names are letters, digits and `_`; numbers are like `-150` or `12.5`; comments are `/* ... */`"),
            BadKind::Word => Diagnostic::new(
                Code::MalformedWord,
                format!("`{text}` is neither a name nor a number"),
                Label::new(span, "malformed"),
            )
            .with_help("a name starts with a letter or `_` and has only letters, digits and `_`; a number is like `-150` or `12.5`"),
    }
}

/// The text of a span with its white space runs made single spaces, shortened to 40
/// characters for a message. Reads no more of a long span than it shows.
pub(crate) fn snippet(text: &str, span: Span) -> String {
    let mut words = text[span.range()].split_whitespace();
    let mut out = String::new();
    let mut shown = 0;
    for (i, word) in words.by_ref().enumerate() {
        if i > 0 {
            out.push(' ');
            shown += 1;
        }
        for c in word.chars() {
            if shown == 40 {
                out.push('…');
                return out;
            }
            out.push(c);
            shown += 1;
        }
        if shown >= 40 {
            break;
        }
    }
    if words.next().is_some() {
        out.push('…');
    }
    out
}

/// The value of a word the lexer classified as a number (`[+-]?(digits(.digits*)?|.digits)`).
///
/// Most bounds are short decimals such as `-90` or `12.5`, which take Clinger's fast path: at
/// most 15 digits make an integer mantissa exactly representable in an `f64`, and 10^k is
/// exact for k <= 22, so one correctly rounded division gives exactly the correctly rounded
/// value `str::parse` gives (and `-0` is `-0.0` either way). Anything else goes to
/// `str::parse`, so the result is always the same as `text.parse::<f64>().ok()`.
fn parse_number(text: &str) -> Option<f64> {
    const POW10: [f64; 16] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
    ];
    let bytes = text.as_bytes();
    let (negative, digits) = match bytes.first() {
        Some(b'-') => (true, &bytes[1..]),
        Some(b'+') => (false, &bytes[1..]),
        _ => (false, bytes),
    };
    let mut mantissa = 0u64;
    let mut count = 0usize;
    let mut fraction: Option<usize> = None;
    for &b in digits {
        match b {
            b'0'..=b'9' if count < 15 => {
                mantissa = mantissa * 10 + u64::from(b - b'0');
                count += 1;
                if let Some(f) = fraction.as_mut() {
                    *f += 1;
                }
            }
            b'.' if fraction.is_none() => fraction = Some(0),
            _ => return text.parse().ok(),
        }
    }
    if count == 0 {
        return text.parse().ok();
    }
    // An integer is exact as it is; only a fraction needs the (slow) division.
    let value = match fraction {
        None | Some(0) => mantissa as f64,
        Some(digits) => mantissa as f64 / POW10[digits],
    };
    Some(if negative { -value } else { value })
}

#[cfg(test)]
mod number_tests {
    use super::parse_number;

    #[test]
    fn the_fast_path_agrees_with_str_parse() {
        let mut cases: Vec<String> = [
            "0",
            "-0",
            "+0",
            "5.",
            ".5",
            "-.5",
            "+5",
            "-150",
            "12.5",
            "0.1",
            "-0.3",
            "359.99",
            "007",
            "1.",
            "-180",
            "123456789012345",
            "1234567890123456",
            "0.000000000000001",
            "9007199254740993",
            "1.7976931348623157",
            ".",
            "-",
            "+",
            "1.2.3",
            "",
            "99999999999999999999999",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for i in -2000i32..2000 {
            cases.push(format!("{}", i));
            cases.push(format!("{}.{}", i / 10, (i % 10).abs()));
            cases.push(format!("{:.3}", f64::from(i) / 7.0));
        }
        for case in &cases {
            let want = case.parse::<f64>().ok();
            let got = parse_number(case);
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{case}");
        }
    }
}

#[cfg(test)]
mod name_tests {
    use skel_diagnostics::{Code, FileId, PER_CODE};
    use std::collections::HashMap;

    /// Names declared and placed in shuffled orders, some declared twice or thrice, some
    /// placed twice, some never declared or never placed: the symbol table, filled and read
    /// in its slot order, must report exactly what a naive first-come table says, and the
    /// figure must find every name at its first placement.
    #[test]
    fn names_in_slot_order_agree_with_a_naive_table() {
        // A table small enough to be used in order, and one big enough to be sorted.
        names_agree_with_a_naive_table(2500);
        names_agree_with_a_naive_table(40_000);
    }

    fn names_agree_with_a_naive_table(decls: usize) {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = |n: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n as u64) as usize
        };
        // Some names declared twice or more, some never: more names than declarations.
        let pool: Vec<String> = (0..decls * 6 / 5).map(|i| format!("j{i}")).collect();
        let mut text = String::new();
        let mut declared = Vec::new();
        for _ in 0..decls {
            let name = &pool[next(pool.len())];
            let at = text.len();
            text.push_str(&format!("{name}: x -10 10;\n"));
            declared.push((name.clone(), at));
        }
        text.push_str("begin body (");
        let mut placed = Vec::new();
        for k in 0..decls * 28 / 25 {
            // Mostly in declaration order (the checker's shortcut), the rest anywhere.
            let name = match declared.get(k) {
                Some((name, _)) if next(4) != 0 => name.clone(),
                _ => pool[next(pool.len())].clone(),
            };
            text.push(' ');
            placed.push((name.clone(), text.len()));
            text.push_str(&name);
        }
        text.push_str(" ) end\n");

        let checked = crate::check_skeleton(&text, FileId(0));
        let reported = |code: Code| -> Vec<(u32, u32)> {
            let mut pairs: Vec<(u32, u32)> = checked
                .diagnostics
                .iter()
                .filter(|d| d.code == code && !d.secondary.is_empty())
                .map(|d| (d.primary.span.start, d.secondary[0].span.start))
                .collect();
            pairs.sort_unstable();
            pairs
        };
        let naive = |items: &[(String, usize)]| -> Vec<(u32, u32)> {
            let mut first: HashMap<&str, usize> = HashMap::new();
            let mut pairs = Vec::new();
            for (name, at) in items {
                match first.get(name.as_str()) {
                    Some(&f) => pairs.push((*at as u32, f as u32)),
                    None => {
                        first.insert(name, *at);
                    }
                }
            }
            pairs.sort_unstable();
            pairs
        };
        let duplicates = naive(&declared);
        let twice = naive(&placed);
        assert!(duplicates.len() > PER_CODE && twice.len() > PER_CODE);
        // The first of each code in reading order are kept, the rest summarised.
        for (code, all) in [
            (Code::DuplicateDeclaration, &duplicates),
            (Code::JointPlacedTwice, &twice),
        ] {
            assert_eq!(reported(code), all[..PER_CODE]);
            let more = format!(
                "{} more {} diagnostics",
                all.len() - PER_CODE,
                code.as_str()
            );
            let summaries = checked
                .diagnostics
                .iter()
                .filter(|d| d.message.starts_with(&more));
            assert_eq!(summaries.count(), 1, "{more}");
        }

        let figure = &checked.figure;
        let mut first_joint: HashMap<&str, u32> = HashMap::new();
        for j in 0..figure.len() as u32 {
            first_joint.entry(figure.name(j)).or_insert(j);
        }
        for (name, &j) in &first_joint {
            assert_eq!(figure.joint(name), Some(j), "{name}");
            let declared_at = declared.iter().find(|(n, _)| n == name).map(|d| d.1 as u32);
            assert_eq!(figure.declared_at[j as usize].map(|s| s.start), declared_at);
        }
        assert_eq!(figure.joint(&format!("j{}", pool.len())), None);
        let unplaced = declared
            .iter()
            .filter(|(n, _)| !first_joint.contains_key(n.as_str()))
            .map(|(n, _)| n.as_str())
            .collect::<std::collections::HashSet<_>>();
        assert_eq!(figure.unplaced.len(), unplaced.len());
        for u in &figure.unplaced {
            assert!(unplaced.contains(u.name.as_str()));
            assert_eq!(figure.joint(&u.name), None);
        }
    }
}
