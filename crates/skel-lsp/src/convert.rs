//! From skel's data (byte offsets, the one diagnostics model) to LSP types.

use crate::line_index::Encoding;
use crate::state::{uri_of, Key, Source};
use skel_diagnostics::{Diagnostic, Severity};
use skel_ide::{Analysis, Place, Side, Symbol, TokenKind};
use tower_lsp_server::ls_types as lsp;

/// Both sides' sources of a figure, for mapping places in either, and a script's when the
/// places come from one. A figure with no key (a bundled one) has no files to point into.
pub struct Sources<'a> {
    pub key: Option<&'a Key>,
    pub skel: Option<&'a Source>,
    pub coords: Option<&'a Source>,
    pub script: Option<(&'a lsp::Uri, &'a Source)>,
    pub encoding: Encoding,
}

impl Sources<'_> {
    pub fn source(&self, side: Side) -> Option<&Source> {
        match side {
            Side::Skeleton => self.skel,
            Side::Coords => self.coords,
            Side::Script => self.script.map(|s| s.1),
        }
    }

    pub fn range(&self, place: Place) -> lsp::Range {
        match self.source(place.side) {
            Some(s) => s
                .index
                .range(&s.text, place.start, place.end, self.encoding),
            None => lsp::Range::default(),
        }
    }

    pub fn position(&self, side: Side, offset: usize) -> lsp::Position {
        match self.source(side) {
            Some(s) => s.index.position(&s.text, offset, self.encoding),
            None => lsp::Position::default(),
        }
    }

    pub fn location(&self, place: Place) -> Option<lsp::Location> {
        let uri = match place.side {
            Side::Script => self.script?.0.clone(),
            // A bundled figure's files (no key) have no location.
            side => uri_of(self.key?, side)?,
        };
        Some(lsp::Location::new(uri, self.range(place)))
    }

    pub fn offset(&self, side: Side, position: lsp::Position) -> usize {
        match self.source(side) {
            Some(s) => s.index.offset(&s.text, position, self.encoding),
            None => 0,
        }
    }
}

/// The diagnostics of one side, as LSP diagnostics: the same codes and messages as
/// `skelsim check`, with the help line appended and secondary labels as related information.
pub fn diagnostics(analysis: &Analysis, sources: &Sources<'_>, side: Side) -> Vec<lsp::Diagnostic> {
    to_lsp(analysis.diagnostics(side), sources)
}

/// Diagnostics as LSP diagnostics (see [`diagnostics`]), for a figure's side or a script.
pub fn to_lsp<'d>(
    diagnostics: impl Iterator<Item = &'d Diagnostic>,
    sources: &Sources<'_>,
) -> Vec<lsp::Diagnostic> {
    diagnostics
        .map(|d| {
            let place = |s: skel_diagnostics::Span| Place {
                side: Side::of(s.file),
                start: s.start as usize,
                end: s.end as usize,
            };
            let mut message = d.message.clone();
            if let Some(help) = &d.help {
                message.push_str("\nhelp: ");
                message.push_str(help);
            }
            for note in &d.notes {
                message.push_str("\nnote: ");
                message.push_str(note);
            }
            let related: Vec<lsp::DiagnosticRelatedInformation> = d
                .secondary
                .iter()
                .filter_map(|l| {
                    Some(lsp::DiagnosticRelatedInformation {
                        location: sources.location(place(l.span))?,
                        message: l.message.clone(),
                    })
                })
                .collect();
            lsp::Diagnostic {
                range: sources.range(place(d.primary.span)),
                severity: Some(match d.severity {
                    Severity::Error => lsp::DiagnosticSeverity::ERROR,
                    Severity::Warning => lsp::DiagnosticSeverity::WARNING,
                }),
                code: Some(lsp::NumberOrString::String(d.code.as_str().to_string())),
                source: Some("skel".to_string()),
                message,
                related_information: (!related.is_empty()).then_some(related),
                ..Default::default()
            }
        })
        .collect()
}

/// How deep the outline nests before deeper joints are listed under their ancestor at this
/// depth: editors do not need 100 000 levels, and nested JSON that deep would not serialise.
pub const MAX_SYMBOL_DEPTH: usize = 64;

/// The outline as nested document symbols, built without recursion.
#[allow(deprecated)] // `DocumentSymbol::deprecated` must still be set.
pub fn document_symbols(symbols: &[Symbol], sources: &Sources<'_>) -> Vec<lsp::DocumentSymbol> {
    let n = symbols.len();
    // Attach each symbol to its parent, or to its ancestor at the maximum depth.
    let mut depth = vec![0usize; n];
    let mut attach: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        if let Some(p) = symbols[i].parent {
            depth[i] = depth[p] + 1;
            attach[i] = Some(if depth[i] > MAX_SYMBOL_DEPTH {
                attach[p].unwrap_or(p)
            } else {
                p
            });
            if depth[i] > MAX_SYMBOL_DEPTH {
                depth[i] = MAX_SYMBOL_DEPTH;
            }
        }
    }
    let mut built: Vec<Option<lsp::DocumentSymbol>> = symbols
        .iter()
        .map(|s| {
            Some(lsp::DocumentSymbol {
                name: s.name.clone(),
                detail: Some(s.detail.clone()),
                kind: if s.is_joint {
                    lsp::SymbolKind::OBJECT
                } else if s.parent.is_none() && !s.is_joint && s.name == "declarations" {
                    lsp::SymbolKind::NAMESPACE
                } else {
                    lsp::SymbolKind::VARIABLE
                },
                tags: None,
                deprecated: None,
                range: sources.range(s.range),
                selection_range: sources.range(s.selection),
                children: None,
            })
        })
        .collect();
    let mut roots = Vec::new();
    // Children have larger indices than their parents: build from the end.
    let mut children: Vec<Vec<lsp::DocumentSymbol>> = vec![Vec::new(); n];
    for i in (0..n).rev() {
        let mut sym = built[i].take().expect("each symbol is built once");
        let mut kids = std::mem::take(&mut children[i]);
        if !kids.is_empty() {
            kids.reverse();
            sym.children = Some(kids);
        }
        match attach[i] {
            Some(p) => children[p].push(sym),
            None => roots.push(sym),
        }
    }
    roots.reverse();
    roots
}

/// The token legend, in `skel_ide::TOKEN_KINDS` and `TOKEN_MODIFIERS` order.
pub fn legend() -> lsp::SemanticTokensLegend {
    lsp::SemanticTokensLegend {
        token_types: skel_ide::TOKEN_KINDS
            .iter()
            .map(|k| match k {
                TokenKind::Keyword => lsp::SemanticTokenType::KEYWORD,
                TokenKind::Comment => lsp::SemanticTokenType::COMMENT,
                TokenKind::Number => lsp::SemanticTokenType::NUMBER,
                TokenKind::Axis => lsp::SemanticTokenType::ENUM_MEMBER,
                TokenKind::Joint => lsp::SemanticTokenType::VARIABLE,
            })
            .collect(),
        token_modifiers: vec![
            lsp::SemanticTokenModifier::DECLARATION,
            lsp::SemanticTokenModifier::READONLY,
        ],
    }
}

/// Encodes tokens as LSP's relative quintuples, splitting multi-line tokens (comments) into
/// one token per line, each without its line ending (a CRLF comment line's token stops
/// before the CR).
pub fn semantic_tokens(
    tokens: &[(usize, usize, TokenKind, u32)],
    source: &Source,
    encoding: Encoding,
) -> Vec<lsp::SemanticToken> {
    let text = &source.text;
    let index = &source.index;
    let mut out = Vec::with_capacity(tokens.len());
    let (mut prev_line, mut prev_col) = (0u32, 0u32);
    for &(start, end, kind, modifiers) in tokens {
        let kind_index = skel_ide::TOKEN_KINDS
            .iter()
            .position(|k| *k == kind)
            .unwrap_or(0) as u32;
        for line in index.line_of(start)..=index.line_of(end) {
            let content = index.line_content(text, line);
            let (s, e) = (start.max(content.start), end.min(content.end));
            if e <= s {
                continue;
            }
            let a = index.position(text, s, encoding);
            let b = index.position(text, e, encoding);
            let delta_line = a.line - prev_line;
            let delta_start = if delta_line == 0 {
                a.character - prev_col
            } else {
                a.character
            };
            out.push(lsp::SemanticToken {
                delta_line,
                delta_start,
                length: b.character - a.character,
                token_type: kind_index,
                token_modifiers_bitset: modifiers,
            });
            prev_line = a.line;
            prev_col = a.character;
        }
    }
    out
}

/// The most levels of a selection-range chain sent: each level is a nested JSON object.
pub const MAX_SELECTION_DEPTH: usize = 100;

/// Nested selection ranges from innermost-first places.
pub fn selection_range(places: &[Place], sources: &Sources<'_>) -> lsp::SelectionRange {
    // Keep the innermost levels and the whole file.
    let mut chosen: Vec<Place> = places.iter().copied().take(MAX_SELECTION_DEPTH).collect();
    if places.len() > MAX_SELECTION_DEPTH {
        if let Some(last) = places.last() {
            chosen.push(*last);
        }
    }
    let mut current: Option<Box<lsp::SelectionRange>> = None;
    for place in chosen.iter().rev() {
        current = Some(Box::new(lsp::SelectionRange {
            range: sources.range(*place),
            parent: current,
        }));
    }
    current.map(|b| *b).unwrap_or(lsp::SelectionRange {
        range: lsp::Range::default(),
        parent: None,
    })
}
