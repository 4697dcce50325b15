//! Reading an Acclaim skeleton (`.asf`): sections `:version`, `:name`, `:units`,
//! `:documentation`, `:root`, `:bonedata` and `:hierarchy`, as the CMU database writes them
//! (and as the Acclaim specification allows: fields in any order, `#` comments anywhere,
//! CRLF or LF).
//!
//! The mapping (docs/interchange.md): a bone `B` becomes the joint `B` at its start point,
//! which is its parent bone's end (the root's position for the root's children); its `dof`
//! become declared axes in reverse order (AMC applies `rx ry rz` about fixed axes, so
//! `R = Rz·Ry·Rx`, which skel's intrinsic order writes `z y x`) with its `limits` as ranges;
//! its `axis` becomes the coordinate line's `axis` clause. A bone without children gets a
//! leaf joint `B_end` at its end.

use crate::diags::Diags;
use crate::scan::{lines, number, strip_hash_comment, words, Number, Word};
use crate::source::{Chan, SrcAxis, SrcFigure, SrcJoint};
use crate::ImportOptions;
use glam::DVec3;
use skel_diagnostics::{Code, Diagnostic, Label, Span};
use skel_model::{AngleRange, Axis};
use std::collections::HashMap;

/// A skeleton read from an ASF file, with what reading its motion needs.
pub(crate) struct Asf {
    pub figure: SrcFigure,
    /// For each source bone name (and `root`): what each value of its AMC line is for.
    pub channels: HashMap<String, Vec<Chan>>,
    /// The order in which bones were defined (`root` first), for reporting missing ones.
    pub names_in_order: Vec<String>,
    /// Whether angles are radians (`:units angle rad`).
    pub radians: bool,
    /// The root's `position`, scaled: the body's position with zero translation.
    pub root_position: DVec3,
    pub scale: f64,
}

/// One degree of freedom of a bone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Dof {
    Rotation(Axis),
    Translation(usize),
    Length,
    /// Unknown or given twice: reported, and kept as a slot so that the limits and the
    /// motion's values still line up.
    Skipped,
}

fn dof(word: &str) -> Option<Dof> {
    Some(match word.to_ascii_lowercase().as_str() {
        "rx" => Dof::Rotation(Axis::X),
        "ry" => Dof::Rotation(Axis::Y),
        "rz" => Dof::Rotation(Axis::Z),
        "tx" => Dof::Translation(0),
        "ty" => Dof::Translation(1),
        "tz" => Dof::Translation(2),
        "l" => Dof::Length,
        _ => return None,
    })
}

#[derive(Clone, Debug, Default)]
struct Bone {
    name: Option<(String, Span)>,
    begin: Span,
    direction: Option<DVec3>,
    length: Option<f64>,
    axis: Option<([f64; 3], String)>,
    dofs: Vec<(Dof, Span)>,
    /// The `limits` keyword, and the bounds read after it (`None` for an unusable bound).
    limits_at: Option<Span>,
    limits: Vec<(Option<f64>, Option<f64>, Span)>,
}

/// A `:hierarchy` line: a parent and its children, each with its span.
type HierarchyLine = (String, Span, Vec<(String, Span)>);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Section {
    Preamble,
    Version,
    Name,
    Units,
    Documentation,
    Root,
    Bonedata,
    Hierarchy,
    Unknown,
}

/// Reading one `( low high )` pair after another across lines.
#[derive(Default)]
struct LimitReader {
    open: Option<usize>,
    values: Vec<Option<f64>>,
}

const ORDER_HELP: &str =
    "write the rotation order as the letters X, Y and Z, each once, e.g. `XYZ`";

fn order_word(diags: &mut Diags, word: Word<'_>) -> Option<String> {
    let upper = word.text.to_ascii_uppercase();
    let mut letters: Vec<char> = upper.chars().collect();
    letters.sort_unstable();
    if letters == ['X', 'Y', 'Z'] {
        Some(upper)
    } else {
        diags.at(
            Code::UnknownChannel,
            word.start..word.end(),
            format!("`{}` is not a rotation order", word.text),
            "expected a rotation order",
            ORDER_HELP,
        );
        None
    }
}

/// Reads `n` numbers from `ws`; reports a missing or non-numeric one. `None` if any is bad.
fn numbers<const N: usize>(
    diags: &mut Diags,
    keyword: Word<'_>,
    ws: &[Word<'_>],
    what: &str,
) -> Option<[f64; N]> {
    let mut out = [0.0; N];
    let mut ok = true;
    for (i, slot) in out.iter_mut().enumerate() {
        match ws.get(i) {
            None => {
                let at = ws.last().map_or(keyword.end(), |w| w.end());
                diags.at(
                    Code::MissingSection,
                    at..at,
                    format!(
                        "`{}` needs {N} numbers ({what}); it has {}",
                        keyword.text,
                        ws.len()
                    ),
                    "more expected here",
                    format!("write {what} after `{}`", keyword.text),
                );
                return None;
            }
            Some(w) => match number(w.text) {
                Number::Finite(v) => *slot = v,
                _ => {
                    not_a_number(diags, *w, what);
                    ok = false;
                }
            },
        }
    }
    if ws.len() > N {
        let extra = ws[N];
        diags.at(
            Code::UnexpectedInput,
            extra.start..ws.last().map_or(extra.end(), |w| w.end()),
            format!("`{}` takes {N} numbers; this is one too many", keyword.text),
            "unexpected",
            format!("remove it, or check the line: `{}` is {what}", keyword.text),
        );
    }
    ok.then_some(out)
}

pub(crate) fn not_a_number(diags: &mut Diags, w: Word<'_>, what: &str) {
    diags.at(
        Code::ValueNotANumber,
        w.start..w.end(),
        format!("`{}` is not a finite number", w.text.escape_debug()),
        format!("expected {what}"),
        "write a decimal number such as `-12.5` or `7.6e-16`",
    );
}

/// Parses an ASF file. Every problem is reported to `diags`; the skeleton is built from what
/// could be read.
pub(crate) fn read(text: &str, diags: &mut Diags, options: &ImportOptions) -> Asf {
    let scale = options.scale;
    let mut section = Section::Preamble;
    let mut seen_sections: HashMap<&'static str, Span> = HashMap::new();
    let mut notes: Vec<String> = Vec::new();
    let mut documentation: Vec<String> = Vec::new();
    let mut version: Option<String> = None;
    let mut asf_name: Option<String> = None;
    let mut units: Vec<String> = Vec::new();
    let mut radians = false;
    let mut root_order: Vec<(Dof, Span)> = Vec::new();
    let mut root_order_seen = false;
    let mut root_axis: Option<String> = None;
    let mut root_position = DVec3::ZERO;
    let mut root_orientation = [0.0; 3];
    let mut root_span: Option<Span> = None;
    let mut bones: Vec<Bone> = Vec::new();
    let mut current: Option<Bone> = None;
    let mut limit_reader: Option<LimitReader> = None;
    // Hierarchy lines: the parent and its children, each with its span, in order.
    let mut hierarchy: Vec<HierarchyLine> = Vec::new();
    let mut in_hierarchy_block = false;
    let mut hierarchy_closed = false;

    for raw in lines(text) {
        // `:documentation` keeps its lines as they are, `#` included.
        let line = if section == Section::Documentation && !raw.text.trim_start().starts_with(':') {
            raw
        } else {
            strip_hash_comment(raw)
        };
        let ws: Vec<Word<'_>> = words(line).collect();
        let Some(&first) = ws.first() else { continue };

        // Limit pairs continue on the lines after `limits`.
        if let Some(reader) = limit_reader.as_mut() {
            if first.text == "(" || reader.open.is_some() {
                if let Some(bone) = current.as_mut() {
                    read_limits(diags, reader, bone, &ws);
                }
                continue;
            }
            finish_limits(diags, limit_reader.take(), current.as_mut());
        }

        if first.text.starts_with(':') {
            let keyword = first.text.to_ascii_lowercase();
            let (next, name): (Section, &'static str) = match keyword.as_str() {
                ":version" => (Section::Version, ":version"),
                ":name" => (Section::Name, ":name"),
                ":units" => (Section::Units, ":units"),
                ":documentation" => (Section::Documentation, ":documentation"),
                ":root" => (Section::Root, ":root"),
                ":bonedata" => (Section::Bonedata, ":bonedata"),
                ":hierarchy" => (Section::Hierarchy, ":hierarchy"),
                _ => {
                    diags.at(
                        Code::UnknownSection,
                        first.start..first.end(),
                        format!("skel does not know the ASF section `{}`; it is ignored", first.text),
                        "unknown section",
                        "the sections skel reads are :version, :name, :units, :documentation, :root, :bonedata and :hierarchy",
                    );
                    section = Section::Unknown;
                    continue;
                }
            };
            let span = diags.span(first.start..first.end());
            if let Some(&before) = seen_sections.get(name) {
                diags.push(
                    Diagnostic::new(
                        Code::UnexpectedInput,
                        format!("a second `{name}` section"),
                        Label::new(span, "second section"),
                    )
                    .with_secondary(before, "first here")
                    .with_help("an ASF file has each section once; merge them"),
                );
            } else {
                seen_sections.insert(name, span);
            }
            if section == Section::Bonedata {
                if let Some(bone) = current.take() {
                    diags.at(
                        Code::MissingSection,
                        bone.begin.range(),
                        "this bone's `begin` has no `end`".to_string(),
                        "opened here",
                        "close every bone with `end`",
                    );
                    bones.push(bone);
                }
            }
            section = next;
            let rest = &ws[1..];
            match next {
                Section::Version => {
                    version = rest.first().map(|w| w.text.to_string());
                }
                Section::Name => {
                    asf_name = Some(rest.iter().map(|w| w.text).collect::<Vec<_>>().join(" "));
                }
                Section::Documentation if !rest.is_empty() => {
                    let from = rest[0].start - line.start;
                    documentation.push(line.text[from..].trim().to_string());
                }
                Section::Root => root_span = Some(span),
                _ => {}
            }
            continue;
        }

        match section {
            Section::Preamble => {
                diags.at(
                    Code::UnexpectedInput,
                    first.start..ws.last().map_or(first.end(), |w| w.end()),
                    "text before the first section of an ASF file",
                    "not a comment or a section",
                    "an ASF file starts with `:version` (comments, `#` to the end of the line, may come before it)",
                );
            }
            Section::Version | Section::Name => {
                diags.at(
                    Code::UnexpectedInput,
                    first.start..ws.last().map_or(first.end(), |w| w.end()),
                    "unexpected line after a one-line section",
                    "unexpected",
                    "`:version` and `:name` take their value on the same line",
                );
            }
            Section::Documentation => {
                documentation.push(line.text.trim().to_string());
            }
            Section::Unknown => {}
            Section::Units => {
                let key = first.text.to_ascii_lowercase();
                match (key.as_str(), ws.get(1)) {
                    ("angle", Some(v)) => match v.text.to_ascii_lowercase().as_str() {
                        "deg" | "degree" | "degrees" => {}
                        "rad" | "radian" | "radians" => radians = true,
                        _ => diags.at(
                            Code::UnexpectedInput,
                            v.start..v.end(),
                            format!("`{}` is not an angle unit", v.text),
                            "expected `deg` or `rad`",
                            "write `angle deg` or `angle rad`",
                        ),
                    },
                    ("mass" | "length", Some(v)) => {
                        if !matches!(number(v.text), Number::Finite(_)) {
                            not_a_number(diags, *v, "a number");
                        }
                    }
                    ("angle" | "mass" | "length", None) => diags.at(
                        Code::MissingSection,
                        first.end()..first.end(),
                        format!("`{}` has no value", first.text),
                        "value expected here",
                        "write the unit's value after its name, e.g. `length 0.45`",
                    ),
                    _ => diags.at(
                        Code::UnknownSection,
                        first.start..first.end(),
                        format!(
                            "skel does not know the unit `{}`; it is ignored",
                            first.text
                        ),
                        "unknown unit",
                        "the units are mass, length and angle",
                    ),
                }
                units.push(ws.iter().map(|w| w.text).collect::<Vec<_>>().join(" "));
            }
            Section::Root => {
                let key = first.text.to_ascii_lowercase();
                let rest = &ws[1..];
                match key.as_str() {
                    "order" => {
                        root_order_seen = true;
                        for w in rest {
                            let d = match w.text.to_ascii_lowercase().as_str() {
                                "tx" => Some(Dof::Translation(0)),
                                "ty" => Some(Dof::Translation(1)),
                                "tz" => Some(Dof::Translation(2)),
                                "rx" => Some(Dof::Rotation(Axis::X)),
                                "ry" => Some(Dof::Rotation(Axis::Y)),
                                "rz" => Some(Dof::Rotation(Axis::Z)),
                                _ => None,
                            };
                            let span = diags.span(w.start..w.end());
                            match d {
                                None => {
                                    diags.at(
                                        Code::UnknownChannel,
                                        w.start..w.end(),
                                        format!("`{}` is not a root channel", w.text),
                                        "unknown channel",
                                        "the root's channels are TX TY TZ RX RY RZ",
                                    );
                                    root_order.push((Dof::Skipped, span));
                                }
                                Some(d) => push_once(
                                    diags,
                                    &mut root_order,
                                    (d, span),
                                    format!("`{}` twice in the root's order", w.text),
                                    "list each channel once",
                                ),
                            }
                        }
                    }
                    "axis" => {
                        if let Some(w) = rest.first() {
                            root_axis = order_word(diags, *w);
                        }
                    }
                    "position" => {
                        if let Some(v) = numbers::<3>(diags, first, rest, "x y z") {
                            root_position = DVec3::from_array(v);
                        }
                    }
                    "orientation" => {
                        if let Some(v) = numbers::<3>(diags, first, rest, "three angles") {
                            root_orientation = v;
                        }
                    }
                    _ => diags.at(
                        Code::UnknownSection,
                        first.start..first.end(),
                        format!(
                            "skel does not know the root field `{}`; it is ignored",
                            first.text
                        ),
                        "unknown field",
                        "the root's fields are order, axis, position and orientation",
                    ),
                }
            }
            Section::Bonedata => {
                let key = first.text.to_ascii_lowercase();
                let rest = &ws[1..];
                if key == "begin" {
                    if let Some(bone) = current.take() {
                        diags.at(
                            Code::MissingSection,
                            bone.begin.range(),
                            "this bone's `begin` has no `end`",
                            "opened here",
                            "close every bone with `end` before the next `begin`",
                        );
                        bones.push(bone);
                    }
                    current = Some(Bone {
                        begin: diags.span(first.start..first.end()),
                        ..Bone::default()
                    });
                    continue;
                }
                if key == "end" {
                    match current.take() {
                        Some(bone) => bones.push(bone),
                        None => diags.at(
                            Code::UnexpectedInput,
                            first.start..first.end(),
                            "`end` without a `begin`",
                            "nothing to close",
                            "remove it, or add the `begin` of its bone",
                        ),
                    }
                    continue;
                }
                let Some(bone) = current.as_mut() else {
                    diags.at(
                        Code::UnexpectedInput,
                        first.start..ws.last().map_or(first.end(), |w| w.end()),
                        format!("`{}` outside a bone's `begin` ... `end`", first.text),
                        "outside every bone",
                        "bone fields go between `begin` and `end`",
                    );
                    continue;
                };
                match key.as_str() {
                    "id" | "bodymass" | "cofmass" => {}
                    "name" => match rest.first() {
                        Some(w) => {
                            bone.name = Some((w.text.to_string(), diags.span(w.start..w.end())));
                            if rest.len() > 1 {
                                diags.at(
                                    Code::UnexpectedInput,
                                    rest[1].start..rest[rest.len() - 1].end(),
                                    "a bone's name is one word",
                                    "unexpected",
                                    "remove the extra words, or join them with `_`",
                                );
                            }
                        }
                        None => diags.at(
                            Code::MissingSection,
                            first.end()..first.end(),
                            "`name` without a name",
                            "name expected here",
                            "write the bone's name after `name`",
                        ),
                    },
                    "direction" => {
                        if let Some(v) = numbers::<3>(diags, first, rest, "x y z") {
                            let d = DVec3::from_array(v);
                            if d.length() == 0.0 {
                                diags.at(
                                    Code::UnexpectedInput,
                                    first.start..rest[2].end(),
                                    "a bone's direction cannot be 0 0 0",
                                    "no direction",
                                    "write the unit vector from the bone's start to its end",
                                );
                            } else {
                                bone.direction = Some(d.normalize());
                            }
                        }
                    }
                    "length" => {
                        if let Some([v]) = numbers::<1>(diags, first, rest, "the bone's length") {
                            if v < 0.0 {
                                diags.at(
                                    Code::UnexpectedInput,
                                    rest[0].start..rest[0].end(),
                                    "a bone's length cannot be negative",
                                    "negative",
                                    "write the length as a positive number",
                                );
                            } else {
                                bone.length = Some(v);
                            }
                        }
                    }
                    "axis" => {
                        let angles =
                            numbers::<3>(diags, first, &rest[..rest.len().min(3)], "three angles");
                        let order = match rest.get(3) {
                            Some(w) => order_word(diags, *w),
                            None => {
                                if rest.len() == 3 {
                                    let at = rest[2].end();
                                    diags.at(
                                        Code::MissingSection,
                                        at..at,
                                        "`axis` has no rotation order",
                                        "order expected here",
                                        ORDER_HELP,
                                    );
                                }
                                None
                            }
                        };
                        if rest.len() > 4 {
                            diags.at(
                                Code::UnexpectedInput,
                                rest[4].start..rest[rest.len() - 1].end(),
                                "`axis` takes three angles and an order",
                                "unexpected",
                                "remove the extra words",
                            );
                        }
                        if let (Some(mut a), Some(order)) = (angles, order) {
                            if radians {
                                a = a.map(f64::to_degrees);
                            }
                            bone.axis = Some((a, order));
                        }
                    }
                    "dof" => {
                        for w in rest {
                            let span = diags.span(w.start..w.end());
                            match dof(w.text) {
                                None => {
                                    diags.at(
                                        Code::UnknownChannel,
                                        w.start..w.end(),
                                        format!("`{}` is not a degree of freedom", w.text),
                                        "unknown dof",
                                        "the degrees of freedom are rx, ry, rz, tx, ty, tz and l",
                                    );
                                    bone.dofs.push((Dof::Skipped, span));
                                }
                                Some(d) => push_once(
                                    diags,
                                    &mut bone.dofs,
                                    (d, span),
                                    format!("`{}` twice in one bone's `dof`", w.text),
                                    "list each degree of freedom once",
                                ),
                            }
                        }
                    }
                    "limits" => {
                        if bone.limits_at.is_some() {
                            diags.at(
                                Code::UnexpectedInput,
                                first.start..first.end(),
                                "a second `limits` in one bone",
                                "second",
                                "give each bone one `limits`, a pair per dof",
                            );
                        }
                        bone.limits_at = Some(diags.span(first.start..first.end()));
                        let mut reader = LimitReader::default();
                        read_limits(diags, &mut reader, bone, rest);
                        limit_reader = Some(reader);
                    }
                    _ => diags.at(
                        Code::UnknownSection,
                        first.start..first.end(),
                        format!(
                            "skel does not know the bone field `{}`; it is ignored",
                            first.text
                        ),
                        "unknown field",
                        "a bone's fields are id, name, direction, length, axis, dof and limits",
                    ),
                }
            }
            Section::Hierarchy => {
                let key = first.text.to_ascii_lowercase();
                if key == "begin" && !in_hierarchy_block && !hierarchy_closed {
                    in_hierarchy_block = true;
                    continue;
                }
                if key == "end" && in_hierarchy_block {
                    in_hierarchy_block = false;
                    hierarchy_closed = true;
                    continue;
                }
                if !in_hierarchy_block {
                    diags.at(
                        Code::UnexpectedInput,
                        first.start..ws.last().map_or(first.end(), |w| w.end()),
                        "a hierarchy line outside `begin` ... `end`",
                        "unexpected",
                        "write the hierarchy between `begin` and `end`",
                    );
                    continue;
                }
                if ws.len() < 2 {
                    diags.at(
                        Code::UnexpectedInput,
                        first.start..first.end(),
                        format!("`{}` alone on a hierarchy line", first.text),
                        "no children",
                        "a hierarchy line is a parent followed by its children",
                    );
                    continue;
                }
                hierarchy.push((
                    first.text.to_string(),
                    diags.span(first.start..first.end()),
                    ws[1..]
                        .iter()
                        .map(|w| (w.text.to_string(), diags.span(w.start..w.end())))
                        .collect(),
                ));
            }
        }
    }
    if limit_reader.is_some() {
        finish_limits(diags, limit_reader.take(), current.as_mut());
    }
    if let Some(bone) = current.take() {
        diags.at(
            Code::MissingSection,
            bone.begin.range(),
            "this bone's `begin` has no `end`",
            "opened here",
            "close every bone with `end`",
        );
        bones.push(bone);
    }
    if in_hierarchy_block {
        let at = text.len();
        diags.at(
            Code::MissingSection,
            at..at,
            "the `:hierarchy` has no `end`",
            "end of file",
            "close the hierarchy with `end`",
        );
    }
    let end = text.len();
    for (name, what) in [
        (":root", "the root's channel order and position"),
        (":bonedata", "the bones"),
        (":hierarchy", "how the bones connect"),
    ] {
        if !seen_sections.contains_key(name) {
            diags.at(
                Code::MissingSection,
                end..end,
                format!("the ASF file has no `{name}` section"),
                "end of file",
                format!("add `{name}`: it gives {what}"),
            );
        }
    }
    if seen_sections.contains_key(":root") && !root_order_seen {
        let span = root_span.unwrap_or_default();
        diags.at(
            Code::MissingSection,
            span.range(),
            "the root has no `order`",
            "no channel order",
            "add e.g. `order TX TY TZ RX RY RZ`: the order of the root's values in the motion",
        );
    }

    // Bones: finish each and index them by name.
    let mut by_name: HashMap<String, usize> = HashMap::new();
    let mut usable: Vec<bool> = Vec::with_capacity(bones.len());
    for (i, bone) in bones.iter().enumerate() {
        let mut ok = true;
        let Some((name, span)) = &bone.name else {
            diags.at(
                Code::MissingSection,
                bone.begin.range(),
                "a bone without a `name`",
                "this bone",
                "add `name NAME` to the bone",
            );
            usable.push(false);
            continue;
        };
        for (field, missing) in [
            ("direction", bone.direction.is_none()),
            ("length", bone.length.is_none()),
        ] {
            if missing {
                diags.at(
                    Code::MissingSection,
                    span.range(),
                    format!("bone `{name}` has no usable `{field}`"),
                    "this bone",
                    format!("add `{field}` to the bone"),
                );
                ok = false;
            }
        }
        if name.eq_ignore_ascii_case("root") {
            diags.push(
                Diagnostic::new(
                    Code::DuplicateBone,
                    "a bone named `root`: that is the root's name",
                    Label::new(*span, "clashes with the root"),
                )
                .with_help("rename the bone"),
            );
            ok = false;
        } else if let Some(&first) = by_name.get(name) {
            let before = bones[first].name.as_ref().map(|n| n.1).unwrap_or_default();
            diags.push(
                Diagnostic::new(
                    Code::DuplicateBone,
                    format!("bone `{name}` is defined twice"),
                    Label::new(*span, "second definition"),
                )
                .with_secondary(before, "first defined here")
                .with_help("rename one of them, or remove the second"),
            );
            ok = false;
        } else {
            by_name.insert(name.clone(), i);
        }
        usable.push(ok);
    }
    if bones.len() > crate::MAX_JOINTS {
        diags.at(
            Code::ImportTooLarge,
            0..0,
            format!(
                "{} bones; skel imports up to {}",
                bones.len(),
                crate::MAX_JOINTS
            ),
            "this file",
            "split the skeleton",
        );
        bones.truncate(crate::MAX_JOINTS);
    }

    // Hierarchy: one parent per bone; `None` is the root.
    let mut parent: Vec<Option<Option<usize>>> = vec![None; bones.len()];
    let mut parent_span: Vec<Span> = vec![Span::default(); bones.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); bones.len()];
    let mut root_children: Vec<usize> = Vec::new();
    let lookup = |diags: &mut Diags, name: &str, span: Span| -> Option<usize> {
        match by_name.get(name) {
            Some(&i) if usable[i] => Some(i),
            Some(_) => None,
            None => {
                diags.push(
                    Diagnostic::new(
                        Code::UnknownBone,
                        format!("the hierarchy names `{name}`, which `:bonedata` does not define"),
                        Label::new(span, "unknown bone"),
                    )
                    .with_help(match crate::nearest(name, by_name.keys()) {
                        Some(near) => format!("did you mean `{near}`?"),
                        None => "define the bone in `:bonedata`, or remove it here".to_string(),
                    }),
                );
                None
            }
        }
    };
    for (p, pspan, kids) in &hierarchy {
        let from = if p.eq_ignore_ascii_case("root") {
            Some(None)
        } else {
            lookup(diags, p, *pspan).map(Some)
        };
        for (k, kspan) in kids {
            if k.eq_ignore_ascii_case("root") {
                diags.push(
                    Diagnostic::new(
                        Code::HierarchyCycle,
                        "the root as a child: it is the top of the hierarchy",
                        Label::new(*kspan, "root here"),
                    )
                    .with_help("remove it from this line"),
                );
                continue;
            }
            let Some(kid) = lookup(diags, k, *kspan) else {
                continue;
            };
            let Some(from) = from else { continue };
            if from == Some(kid) {
                diags.push(
                    Diagnostic::new(
                        Code::HierarchyCycle,
                        format!("`{k}` is its own parent"),
                        Label::new(*kspan, "child of itself"),
                    )
                    .with_help("remove it from this line"),
                );
                continue;
            }
            if parent[kid].is_some() {
                diags.push(
                    Diagnostic::new(
                        Code::HierarchyCycle,
                        format!("`{k}` is given a second parent"),
                        Label::new(*kspan, "second parent"),
                    )
                    .with_secondary(parent_span[kid], "first attached here")
                    .with_help("a bone has one parent: remove one of the two"),
                );
                continue;
            }
            parent[kid] = Some(from);
            parent_span[kid] = *kspan;
            match from {
                None => root_children.push(kid),
                Some(p) => children[p].push(kid),
            }
        }
    }

    // Joints in pre-order, with an explicit stack (no recursion on the depth).
    let root_position = root_position * scale;
    let mut joints = vec![SrcJoint {
        source_name: "root".to_string(),
        name: "body".to_string(),
        parent: None,
        position: root_position,
        axes: Vec::new(),
        orientation: None,
    }];
    let mut joint_of_bone: Vec<Option<usize>> = vec![None; bones.len()];
    let mut stack: Vec<(usize, usize, DVec3)> = root_children
        .iter()
        .rev()
        .map(|&b| (b, 0, root_position))
        .collect();
    while let Some((b, parent_joint, start)) = stack.pop() {
        let bone = &bones[b];
        let name = bone.name.clone().unwrap_or_default().0;
        let end =
            start + bone.direction.unwrap_or(DVec3::ZERO) * bone.length.unwrap_or(0.0) * scale;
        let j = joints.len();
        joint_of_bone[b] = Some(j);
        joints.push(SrcJoint {
            source_name: name.clone(),
            name: name.clone(),
            parent: Some(parent_joint),
            position: start,
            axes: Vec::new(),
            orientation: bone.axis.clone(),
        });
        if children[b].is_empty() {
            joints.push(SrcJoint {
                source_name: format!("{name}_end"),
                name: format!("{name}_end"),
                parent: Some(j),
                position: end,
                axes: Vec::new(),
                orientation: None,
            });
        } else {
            stack.extend(children[b].iter().rev().map(|&c| (c, j, end)));
        }
    }
    let has_hierarchy = seen_sections.contains_key(":hierarchy");
    for (b, bone) in bones.iter().enumerate() {
        if joint_of_bone[b].is_some() || !usable[b] || !has_hierarchy {
            continue;
        }
        let Some((name, span)) = &bone.name else {
            continue;
        };
        if parent[b].is_some() {
            diags.push(
                Diagnostic::new(
                    Code::HierarchyCycle,
                    format!("`{name}` is its own ancestor: the hierarchy loops"),
                    Label::new(parent_span[b], "part of a loop"),
                )
                .with_help("the hierarchy must be a tree under `root`: break the loop"),
            );
        } else {
            diags.push(
                Diagnostic::new(
                    Code::BoneNotInHierarchy,
                    format!("bone `{name}` is never attached in `:hierarchy`; it is not imported"),
                    Label::new(*span, "not in the hierarchy"),
                )
                .with_help(format!(
                    "attach it: add `{name}` after its parent's name in `:hierarchy`"
                )),
            );
        }
    }
    if joints.len() == 1 && has_hierarchy {
        let span = seen_sections.get(":hierarchy").copied().unwrap_or_default();
        diags.at(
            Code::MissingSection,
            span.range(),
            "no bone is attached to the root",
            "empty hierarchy",
            "list the root's children in `:hierarchy`: `root lhipjoint rhipjoint lowerback`",
        );
    }

    // Axes and channels. Rotations are declared in reverse order of the dofs.
    let mut channels: HashMap<String, Vec<Chan>> = HashMap::new();
    let mut names_in_order = vec!["root".to_string()];
    let root_rotations: Vec<Axis> = root_order
        .iter()
        .filter_map(|(d, _)| match d {
            Dof::Rotation(a) => Some(*a),
            _ => None,
        })
        .collect();
    joints[0].axes = root_rotations
        .iter()
        .rev()
        .map(|&axis| SrcAxis {
            axis,
            low: -180.0,
            high: 180.0,
        })
        .collect();
    let n = root_rotations.len();
    let mut k = 0;
    channels.insert(
        "root".to_string(),
        root_order
            .iter()
            .map(|(d, _)| match d {
                Dof::Rotation(_) => {
                    k += 1;
                    Chan::Angle {
                        joint: 0,
                        slot: n - k,
                        range: AngleRange::Free,
                    }
                }
                Dof::Translation(i) => Chan::Translation(*i),
                Dof::Length | Dof::Skipped => Chan::Ignored,
            })
            .collect(),
    );
    if root_orientation != [0.0; 3] {
        let order = root_axis.unwrap_or_else(|| "XYZ".to_string());
        let a = if radians {
            root_orientation.map(f64::to_degrees)
        } else {
            root_orientation
        };
        joints[0].orientation = Some((a, order));
    }
    for (b, bone) in bones.iter().enumerate() {
        let Some(j) = joint_of_bone[b] else { continue };
        let name = bone.name.as_ref().map(|n| n.0.clone()).unwrap_or_default();
        let limits_ok = bone.limits_at.is_none() || bone.limits.len() == bone.dofs.len();
        if !limits_ok {
            let span = bone.limits_at.unwrap_or_default();
            diags.push(
                Diagnostic::new(
                    Code::ChannelCountMismatch,
                    format!(
                        "bone `{name}` has {} degrees of freedom but {} limits",
                        bone.dofs.len(),
                        bone.limits.len()
                    ),
                    Label::new(span, "limits here"),
                )
                .with_help("give one `(low high)` pair per dof, in the order of `dof`"),
            );
        }
        let rotations = bone
            .dofs
            .iter()
            .filter(|(d, _)| matches!(d, Dof::Rotation(_)))
            .count();
        let mut k = 0;
        let mut chans = Vec::with_capacity(bone.dofs.len());
        let mut axes = vec![
            SrcAxis {
                axis: Axis::X,
                low: -180.0,
                high: 180.0
            };
            rotations
        ];
        for (i, (d, span)) in bone.dofs.iter().enumerate() {
            match d {
                Dof::Rotation(axis) => {
                    k += 1;
                    let slot = rotations - k;
                    let (low, high) = match bone.limits.get(i) {
                        Some(&(Some(lo), Some(hi), _)) if limits_ok => (lo, hi),
                        _ => (-180.0, 180.0),
                    };
                    let (low, high) = if radians {
                        (low.to_degrees(), high.to_degrees())
                    } else {
                        (low, high)
                    };
                    axes[slot] = SrcAxis {
                        axis: *axis,
                        low,
                        high,
                    };
                    chans.push(Chan::Angle {
                        joint: j,
                        slot,
                        range: AngleRange::from_bounds(low, high),
                    });
                }
                Dof::Skipped => chans.push(Chan::Ignored),
                Dof::Translation(_) | Dof::Length => {
                    diags.at(
                        Code::IgnoredChannel,
                        span.range(),
                        format!(
                            "bone `{name}` has the translation dof `{}`: skel's joints only turn, so it is ignored",
                            &text[span.range()]
                        ),
                        "ignored",
                        "remove the dof, or accept that this bone's motion keeps its length",
                    );
                    chans.push(Chan::Ignored);
                }
            }
        }
        joints[j].axes = axes;
        names_in_order.push(name.clone());
        channels.insert(name, chans);
    }

    // The .skel's header comment.
    notes.push(match (&version, &asf_name) {
        (Some(v), Some(n)) => format!("Acclaim ASF {v}, named `{n}`."),
        (Some(v), None) => format!("Acclaim ASF {v}."),
        (None, Some(n)) => format!("Acclaim ASF, named `{n}`."),
        (None, None) => "Acclaim ASF.".to_string(),
    });
    if !units.is_empty() {
        notes.push(format!("Units: {}.", units.join(", ")));
    }
    if !documentation.is_empty() {
        notes.push("Documentation:".to_string());
        notes.extend(
            documentation
                .into_iter()
                .filter(|l| !l.is_empty())
                .map(|l| format!("  {l}")),
        );
    }
    let units_line = format!(
        "Positions in the ASF's length units{}, times {} (skelsim import --scale).",
        units
            .iter()
            .find(|u| u.to_ascii_lowercase().starts_with("length"))
            .map(|u| format!(" (`{u}`)"))
            .unwrap_or_default(),
        crate::source::decimal(scale, 9)
    );
    Asf {
        figure: SrcFigure {
            joints,
            notes,
            units: units_line,
        },
        channels,
        names_in_order,
        radians,
        root_position,
        scale,
    }
}

/// Reads limit words into `reader`: `(`, two bounds, `)`, again and again.
fn read_limits(diags: &mut Diags, reader: &mut LimitReader, bone: &mut Bone, ws: &[Word<'_>]) {
    for w in ws {
        match (w.text, reader.open) {
            ("(", None) => {
                reader.open = Some(w.start);
                reader.values.clear();
            }
            (")", Some(open)) => {
                let span = diags.span(open..w.end());
                if reader.values.len() != 2 {
                    diags.at(
                        Code::ChannelCountMismatch,
                        open..w.end(),
                        format!(
                            "a limit needs two bounds; this one has {}",
                            reader.values.len()
                        ),
                        "this limit",
                        "write each limit as `(low high)`",
                    );
                    bone.limits.push((None, None, span));
                } else {
                    bone.limits.push((reader.values[0], reader.values[1], span));
                }
                reader.open = None;
            }
            (_, None) => {
                diags.at(
                    Code::UnexpectedInput,
                    w.start..w.end(),
                    format!("`{}` outside a limit's parentheses", w.text),
                    "expected `(`",
                    "write each limit as `(low high)`",
                );
            }
            ("(", Some(_)) => {
                diags.at(
                    Code::UnexpectedInput,
                    w.start..w.end(),
                    "`(` inside a limit",
                    "expected a bound or `)`",
                    "close the limit before: `(low high)`",
                );
            }
            (_, Some(_)) => {
                let value = match number(w.text) {
                    Number::Finite(v) => Some(v),
                    Number::Infinite(v) => {
                        diags.at(
                            Code::InfiniteLimit,
                            w.start..w.end(),
                            format!(
                                "an infinite limit (`{}`): the axis is imported unconstrained",
                                w.text
                            ),
                            "no limit",
                            "write finite bounds in degrees to constrain the axis",
                        );
                        Some(v.signum() * 180.0)
                    }
                    Number::Not => {
                        not_a_number(diags, *w, "a bound in degrees");
                        None
                    }
                };
                reader.values.push(value);
            }
        }
    }
}

/// Ends a `limits` list: an open `(` at this point is never closed.
fn finish_limits(diags: &mut Diags, reader: Option<LimitReader>, _bone: Option<&mut Bone>) {
    if let Some(LimitReader {
        open: Some(open), ..
    }) = reader
    {
        diags.at(
            Code::UnexpectedInput,
            open..open + 1,
            "a limit's `(` is never closed",
            "opened here",
            "write each limit as `(low high)`",
        );
    }
}

/// Appends a channel or degree of freedom to a root's order or a bone's `dof`; one already
/// there is E0609 (`DuplicateDof`) and is kept as a skipped slot, so that the motion's values
/// still line up.
fn push_once(
    diags: &mut Diags,
    list: &mut Vec<(Dof, Span)>,
    (dof, span): (Dof, Span),
    message: String,
    help: &str,
) {
    match list.iter().find(|(e, _)| *e == dof) {
        Some(&(_, before)) => {
            diags.push(
                Diagnostic::new(Code::DuplicateDof, message, Label::new(span, "second time"))
                    .with_secondary(before, "first here")
                    .with_help(help),
            );
            list.push((Dof::Skipped, span));
        }
        None => list.push((dof, span)),
    }
}
