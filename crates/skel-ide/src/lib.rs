//! Editor features over a skeleton and its coordinate file, in byte offsets: hover, go to
//! definition, references, highlights, rename, symbols, folding, selection ranges,
//! completion, semantic tokens and quick fixes; and over a movement script checked against a
//! figure: diagnostics, completion, hover, go to definition and outline (`script.rs`).
//!
//! Invariants (as rust-analyzer's `ide` crate): plain data in, plain data out; no LSP types,
//! no I/O, no async. The language server (`skel-lsp`) maps offsets to positions and these
//! results to protocol types. Every function is total: a partial or broken file gives
//! partial answers, never a panic.

mod actions;
mod complete;
mod hints;
mod navigate;
mod outline;
mod preview;
mod run;
mod script;
mod tokens;

pub use actions::{code_actions, CodeAction};
pub use complete::{completions, Completion, CompletionKind};
pub use hints::{inlay_hints, InlayHint};
pub use navigate::{definition, highlights, hover, prepare_rename, references, rename, Hover};
pub use outline::{
    folding_ranges, joint_search, selection_ranges, symbols, Fold, FoldKind, JointMatch, Symbol,
};
pub use preview::{preview_figure, preview_script, NoPreview, Preview, StatementFrames};
pub use run::{run_script, run_script_keeping, Budget, ScriptRun, Stopped};
pub use script::{
    figure_candidates, joint_uses, no_figure_message, script_completions, script_definition,
    script_folding_ranges, script_highlights, script_hover, script_joint_at, script_symbols,
    ScriptAnalysis, ScriptName, ScriptNameKind,
};
pub use tokens::{semantic_tokens, TokenKind, TokenModifier, TOKEN_KINDS, TOKEN_MODIFIERS};

use skel_diagnostics::{Diagnostic, FileId};
use skel_model::Checked;
use skel_syntax::tree::{CoordsTree, NodeKind, SkelTree};
use skel_syntax::ParsedCoords;
use std::borrow::Cow;

/// Which of the two files of a figure, or a movement script that moves it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    Skeleton,
    Coords,
    /// A `.moves` script checked against the figure (see [`ScriptAnalysis`]).
    Script,
}

impl Side {
    pub fn file_id(self) -> FileId {
        match self {
            Side::Skeleton => FileId(0),
            Side::Coords => FileId(1),
            Side::Script => FileId(2),
        }
    }

    pub fn of(file: FileId) -> Side {
        match file {
            FileId(1) => Side::Coords,
            FileId(2) => Side::Script,
            _ => Side::Skeleton,
        }
    }
}

/// A byte range in one of the two files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Place {
    pub side: Side,
    pub start: usize,
    pub end: usize,
}

/// What a name does where it stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// `name:` in the declarations part.
    Declaration,
    /// In the description part (a joint, or a compound's head).
    Placement,
    /// `name:` in the coordinate file.
    Coordinates,
}

/// One occurrence of a joint name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Occurrence {
    pub place: Place,
    pub role: Role,
}

/// A figure as the editor sees it: the skeleton's text (if any), the coordinate file's (if
/// any), their syntax trees, the checked model and every name occurrence.
pub struct Analysis {
    pub skeleton: Option<String>,
    pub coords: Option<String>,
    pub skel_tree: SkelTree,
    pub coords_tree: Option<CoordsTree>,
    /// The checked figure and all diagnostics (skeleton: `FileId(0)`, coordinates:
    /// `FileId(1)`).
    pub checked: Checked,
    /// Sorted by place.
    pub occurrences: Vec<Occurrence>,
    /// The syntax-tree parent of each description node (`u32::MAX` for top-level nodes).
    pub node_parent: Vec<u32>,
}

impl Analysis {
    /// Analyses a skeleton and, if given, its coordinate file.
    pub fn new(skeleton: Option<&str>, coords: Option<&str>) -> Analysis {
        let coords = coords.map(|t| {
            (
                t,
                Cow::Owned(skel_syntax::parse_coords(t, Side::Coords.file_id())),
            )
        });
        Analysis::build(skeleton, coords)
    }

    /// As [`Analysis::new`], with the coordinate file parsed already (by
    /// `skel_syntax::parse_coords(text, Side::Coords.file_id())`), so that a language server
    /// editing the skeleton does not parse an unchanged coordinate file again.
    pub fn with_parsed_coords(
        skeleton: Option<&str>,
        coords: Option<(&str, &ParsedCoords)>,
    ) -> Analysis {
        Analysis::build(skeleton, coords.map(|(t, p)| (t, Cow::Borrowed(p))))
    }

    fn build(skeleton: Option<&str>, coords: Option<(&str, Cow<'_, ParsedCoords>)>) -> Analysis {
        let skel_text = skeleton.unwrap_or("");
        let parsed = skel_syntax::parse_skeleton(skel_text, Side::Skeleton.file_id());
        let mut diagnostics = if skeleton.is_some() {
            parsed.diagnostics
        } else {
            Vec::new()
        };
        let figure = if skeleton.is_some() {
            skel_model::check::build_figure(skel_text, &parsed.tree, &mut diagnostics)
        } else {
            skel_model::Figure::default()
        };
        let mut checked = Checked {
            figure,
            diagnostics,
        };
        let coords_text = coords.as_ref().map(|c| c.0);
        let coords_tree = coords.map(|(text, parsed)| {
            checked
                .diagnostics
                .extend(parsed.diagnostics.iter().cloned());
            if skeleton.is_some() {
                skel_model::coords::apply_coords(
                    &mut checked.figure,
                    text,
                    &parsed.tree,
                    &mut checked.diagnostics,
                );
            }
            match parsed {
                Cow::Owned(p) => p.tree,
                Cow::Borrowed(p) => p.tree.clone(),
            }
        });
        skel_diagnostics::sort_diagnostics(&mut checked.diagnostics);
        let skel_tree = parsed.tree;
        let mut occurrences = Vec::new();
        if skeleton.is_some() {
            for d in &skel_tree.decls {
                occurrences.push(occurrence(Side::Skeleton, d.name, Role::Declaration));
            }
            for n in &skel_tree.nodes {
                match n.kind {
                    NodeKind::Joint => {
                        occurrences.push(occurrence(Side::Skeleton, n.span, Role::Placement))
                    }
                    NodeKind::Compound { head, .. } => {
                        if let Some(&h) = skel_tree.heads.get(head as usize) {
                            occurrences.push(occurrence(Side::Skeleton, h, Role::Placement))
                        }
                    }
                    _ => {}
                }
            }
        }
        if let Some(tree) = &coords_tree {
            for e in &tree.entries {
                occurrences.push(occurrence(Side::Coords, e.name, Role::Coordinates));
            }
        }
        occurrences.sort_by_key(|o| o.place);
        let mut node_parent = vec![u32::MAX; skel_tree.nodes.len()];
        for id in 0..skel_tree.nodes.len() as u32 {
            for &c in skel_tree.children(id) {
                node_parent[c as usize] = id;
            }
        }
        Analysis {
            skeleton: skeleton.map(str::to_string),
            coords: coords_text.map(str::to_string),
            skel_tree,
            coords_tree,
            checked,
            occurrences,
            node_parent,
        }
    }

    /// The text of one side ("" when it is absent).
    pub fn text(&self, side: Side) -> &str {
        match side {
            Side::Skeleton => self.skeleton.as_deref(),
            Side::Coords => self.coords.as_deref(),
            Side::Script => None,
        }
        .unwrap_or("")
    }

    /// The name at a place.
    pub fn name(&self, place: Place) -> &str {
        self.text(place.side)
            .get(place.start..place.end)
            .unwrap_or("")
    }

    /// The diagnostics of one side.
    pub fn diagnostics(&self, side: Side) -> impl Iterator<Item = &Diagnostic> + '_ {
        self.checked
            .diagnostics
            .iter()
            .filter(move |d| Side::of(d.primary.span.file) == side)
    }

    /// The name occurrence under (or just before) an offset.
    pub fn occurrence_at(&self, side: Side, offset: usize) -> Option<Occurrence> {
        let i = self
            .occurrences
            .partition_point(|o| (o.place.side, o.place.start) <= (side, offset));
        let o = *self.occurrences.get(i.checked_sub(1)?)?;
        (o.place.side == side && o.place.start <= offset && offset <= o.place.end).then_some(o)
    }

    /// Every occurrence of a name, in both files.
    pub fn occurrences_of<'a>(&'a self, name: &'a str) -> impl Iterator<Item = Occurrence> + 'a {
        self.occurrences
            .iter()
            .copied()
            .filter(move |o| self.name(o.place) == name)
    }
}

fn occurrence(side: Side, span: skel_diagnostics::Span, role: Role) -> Occurrence {
    Occurrence {
        place: Place {
            side,
            start: span.start as usize,
            end: span.end as usize,
        },
        role,
    }
}

/// Whether a string is a valid joint name (and not a keyword).
pub fn is_valid_name(name: &str) -> bool {
    skel_syntax::lexer::is_name(name) && name != "begin" && name != "end"
}
