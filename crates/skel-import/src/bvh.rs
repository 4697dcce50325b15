//! Reading Biovision hierarchy files (`.bvh`): `HIERARCHY` with one `ROOT`, nested `JOINT`
//! and `End Site` blocks (`OFFSET`, `CHANNELS`), then `MOTION` with `Frames:`,
//! `Frame Time:` and one line of values per frame.
//!
//! The mapping (docs/interchange.md): a `JOINT` is already a point, so it becomes the skel
//! joint of the same name at its offset from its parent; its rotation channels, in the
//! order written, are its declared axes (BVH rotations are intrinsic in the written order,
//! as skel's are); an `End Site` becomes a leaf `PARENT_end`. The `ROOT` is `body`; its
//! position channels are the frames' body position (added to its `OFFSET`).

use crate::asf::not_a_number;
use crate::diags::Diags;
use crate::motion::Motion;
use crate::scan::{lines, number, words, Number, Word};
use crate::source::{Chan, SrcAxis, SrcFigure, SrcJoint, SrcMotion};
use crate::ImportOptions;
use glam::DVec3;
use skel_diagnostics::{Code, Diagnostic, Label, Span};
use skel_model::{AngleRange, Axis};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Channel {
    Position(usize),
    Rotation(Axis),
    /// Unknown or given twice: reported, and kept as a slot so that the motion's values
    /// still line up.
    Skipped,
}

fn channel(word: &str) -> Option<Channel> {
    Some(match word.to_ascii_lowercase().as_str() {
        "xposition" => Channel::Position(0),
        "yposition" => Channel::Position(1),
        "zposition" => Channel::Position(2),
        "xrotation" => Channel::Rotation(Axis::X),
        "yrotation" => Channel::Rotation(Axis::Y),
        "zrotation" => Channel::Rotation(Axis::Z),
        _ => return None,
    })
}

struct Joint {
    name: String,
    span: Span,
    parent: Option<usize>,
    offset: Option<DVec3>,
    channels: Vec<(Channel, Span)>,
    open: Span,
    end_site: bool,
}

fn is_keyword(w: &str) -> bool {
    matches!(
        w,
        "{" | "}" | "OFFSET" | "CHANNELS" | "JOINT" | "End" | "ROOT" | "HIERARCHY" | "MOTION"
    )
}

/// Parses a BVH file: the figure and, from `MOTION`, its frames.
pub(crate) fn read(
    text: &str,
    diags: &mut Diags,
    options: &ImportOptions,
) -> (SrcFigure, SrcMotion) {
    let scale = options.scale;
    let mut all = lines(text).peekable();
    let mut tokens: Vec<Word<'_>> = Vec::new();
    let mut motion_at: Option<Word<'_>> = None;
    for line in all.by_ref() {
        let mut ws = words(line).peekable();
        if ws
            .peek()
            .is_some_and(|w| w.text.eq_ignore_ascii_case("MOTION"))
        {
            let w = ws.next().expect("peeked");
            if let Some(extra) = ws.next() {
                diags.at(
                    Code::UnexpectedInput,
                    extra.start..line.start + line.text.trim_end().len(),
                    "words after `MOTION`",
                    "unexpected",
                    "`MOTION` stands alone on its line",
                );
            }
            motion_at = Some(w);
            break;
        }
        tokens.extend(ws);
    }

    // The hierarchy, with an explicit stack of open blocks.
    let mut joints: Vec<Joint> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let mut i = 0;
    let mut root_done = false;
    // After a `CHANNELS` count that disagrees with its names, which the frames follow is
    // unknown: their value counts are not reported line by line.
    let mut counts_disagree = false;
    match tokens.first() {
        Some(w) if w.text == "HIERARCHY" => i = 1,
        Some(w) => diags.at(
            Code::MissingSection,
            w.start..w.end(),
            "a BVH file starts with `HIERARCHY`",
            "expected `HIERARCHY`",
            "start the file with `HIERARCHY`, then `ROOT NAME { ... }`",
        ),
        None => diags.at(
            Code::MissingSection,
            0..0,
            "the file has no `HIERARCHY`",
            "empty",
            "a BVH file starts with `HIERARCHY`, then `ROOT NAME { ... }`",
        ),
    }
    // Reads a block's name (words up to `{`) and its `{`; returns the name and the `{`'s span.
    let block_head =
        |diags: &mut Diags, i: &mut usize, keyword: Word<'_>| -> (String, Span, Span) {
            let mut name_words: Vec<Word<'_>> = Vec::new();
            while let Some(w) = tokens.get(*i) {
                if is_keyword(w.text) {
                    break;
                }
                name_words.push(*w);
                *i += 1;
            }
            let (name, span) = match (name_words.first(), name_words.last()) {
                (Some(a), Some(b)) => (
                    text[a.start..b.end()]
                        .split_whitespace()
                        .collect::<Vec<_>>()
                        .join(" "),
                    diags.span(a.start..b.end()),
                ),
                _ => {
                    diags.at(
                        Code::MissingSection,
                        keyword.end()..keyword.end(),
                        format!("`{}` without a name", keyword.text),
                        "name expected here",
                        format!("write `{} NAME {{`", keyword.text),
                    );
                    (String::new(), diags.span(keyword.start..keyword.end()))
                }
            };
            let open = match tokens.get(*i) {
                Some(w) if w.text == "{" => {
                    *i += 1;
                    diags.span(w.start..w.end())
                }
                _ => {
                    let at = span.end as usize;
                    diags.at(
                        Code::MissingSection,
                        at..at,
                        format!("`{}` has no `{{`", keyword.text),
                        "`{` expected here",
                        "open the joint's block with `{`",
                    );
                    span
                }
            };
            (name, span, open)
        };
    while i < tokens.len() {
        let w = tokens[i];
        i += 1;
        match w.text {
            "ROOT" | "JOINT" => {
                if w.text == "ROOT" && (root_done || !stack.is_empty()) {
                    diags.at(
                        Code::UnexpectedInput,
                        w.start..w.end(),
                        if root_done {
                            "a second `ROOT`: skel imports one figure per file"
                        } else {
                            "`ROOT` inside a joint"
                        },
                        "unexpected",
                        "write other figures in files of their own; inside a joint, use `JOINT`",
                    );
                } else if w.text == "JOINT" && stack.is_empty() {
                    diags.at(
                        Code::UnexpectedInput,
                        w.start..w.end(),
                        "`JOINT` outside the `ROOT`",
                        "outside every joint",
                        "joints go inside the root's `{ ... }`",
                    );
                }
                if joints.len() >= crate::MAX_JOINTS {
                    diags.at(
                        Code::ImportTooLarge,
                        w.start..w.end(),
                        format!(
                            "more than {} joints; skel imports up to that",
                            crate::MAX_JOINTS
                        ),
                        "not imported",
                        "split the figure",
                    );
                    break;
                }
                let (name, span, open) = block_head(diags, &mut i, w);
                if let Some(first) = joints.iter().find(|j| j.name == name && !name.is_empty()) {
                    diags.push(
                        Diagnostic::new(
                            Code::DuplicateBone,
                            format!("joint `{name}` is defined twice"),
                            Label::new(span, "second definition"),
                        )
                        .with_secondary(first.span, "first defined here")
                        .with_help(
                            "rename one of them (the import keeps both, the second renamed)",
                        ),
                    );
                }
                joints.push(Joint {
                    name,
                    span,
                    parent: stack.last().copied(),
                    offset: None,
                    channels: Vec::new(),
                    open,
                    end_site: false,
                });
                stack.push(joints.len() - 1);
            }
            "End" => {
                let site = tokens.get(i).filter(|t| t.text == "Site");
                let end = site.map_or(w.end(), |s| s.end());
                if site.is_some() {
                    i += 1;
                } else {
                    diags.at(
                        Code::UnexpectedInput,
                        w.start..w.end(),
                        "`End` without `Site`",
                        "expected `End Site`",
                        "write `End Site { OFFSET x y z }`",
                    );
                }
                let Some(&parent) = stack.last() else {
                    diags.at(
                        Code::UnexpectedInput,
                        w.start..end,
                        "`End Site` outside every joint",
                        "unexpected",
                        "an end site goes inside the joint it ends",
                    );
                    continue;
                };
                let open = match tokens.get(i) {
                    Some(t) if t.text == "{" => {
                        i += 1;
                        diags.span(t.start..t.end())
                    }
                    _ => {
                        diags.at(
                            Code::MissingSection,
                            end..end,
                            "`End Site` has no `{`",
                            "`{` expected here",
                            "write `End Site { OFFSET x y z }`",
                        );
                        diags.span(w.start..end)
                    }
                };
                joints.push(Joint {
                    name: format!("{}_end", joints[parent].name),
                    span: diags.span(w.start..end),
                    parent: Some(parent),
                    offset: None,
                    channels: Vec::new(),
                    open,
                    end_site: true,
                });
                stack.push(joints.len() - 1);
            }
            "}" => {
                if stack.pop().is_none() {
                    diags.at(
                        Code::UnexpectedInput,
                        w.start..w.end(),
                        "`}` with no block to close",
                        "unmatched",
                        "remove it, or check the `{` before",
                    );
                } else if stack.is_empty() {
                    root_done = true;
                }
            }
            "OFFSET" => {
                let mut vals = [0.0; 3];
                let mut ok = true;
                let mut last = w.end();
                for v in vals.iter_mut() {
                    match tokens.get(i) {
                        Some(t) if !is_keyword(t.text) => {
                            i += 1;
                            last = t.end();
                            match number(t.text) {
                                Number::Finite(x) => *v = x,
                                _ => {
                                    not_a_number(diags, *t, "an offset");
                                    ok = false;
                                }
                            }
                        }
                        _ => {
                            diags.at(
                                Code::MissingSection,
                                last..last,
                                "`OFFSET` needs three numbers",
                                "more expected here",
                                "write `OFFSET x y z`",
                            );
                            ok = false;
                            break;
                        }
                    }
                }
                match stack.last() {
                    Some(&j) if joints[j].offset.is_some() => diags.at(
                        Code::UnexpectedInput,
                        w.start..w.end(),
                        format!("a second `OFFSET` for `{}`", joints[j].name),
                        "second offset",
                        "give each joint one `OFFSET`",
                    ),
                    Some(&j) => {
                        joints[j].offset = Some(if ok {
                            DVec3::from_array(vals)
                        } else {
                            DVec3::ZERO
                        })
                    }
                    None => diags.at(
                        Code::UnexpectedInput,
                        w.start..w.end(),
                        "`OFFSET` outside every joint",
                        "unexpected",
                        "an offset goes inside its joint's `{ ... }`",
                    ),
                }
            }
            "CHANNELS" => {
                let count_word = tokens.get(i).copied().filter(|t| !is_keyword(t.text));
                let declared: Option<usize> = count_word.and_then(|t| t.text.parse().ok());
                if count_word.is_some() {
                    i += 1;
                }
                if declared.is_none() {
                    let (range, label) = match count_word {
                        Some(t) => (t.start..t.end(), "expected a count"),
                        None => (w.end()..w.end(), "count expected here"),
                    };
                    diags.at(
                        Code::ChannelCountMismatch,
                        range,
                        "`CHANNELS` needs the number of channels first",
                        label,
                        "write `CHANNELS 3 Zrotation Xrotation Yrotation`",
                    );
                }
                let mut names: Vec<Word<'_>> = Vec::new();
                while let Some(t) = tokens.get(i) {
                    if is_keyword(t.text) {
                        break;
                    }
                    names.push(*t);
                    i += 1;
                }
                let Some(&j) = stack.last() else {
                    diags.at(
                        Code::UnexpectedInput,
                        w.start..w.end(),
                        "`CHANNELS` outside every joint",
                        "unexpected",
                        "channels go inside their joint's `{ ... }`",
                    );
                    continue;
                };
                if !joints[j].channels.is_empty() {
                    diags.at(
                        Code::UnexpectedInput,
                        w.start..w.end(),
                        format!("a second `CHANNELS` for `{}`", joints[j].name),
                        "second list",
                        "give each joint one `CHANNELS` list",
                    );
                }
                if let (Some(n), Some(cw)) = (declared, count_word) {
                    if n != names.len() {
                        counts_disagree = true;
                        let mut d = Diagnostic::new(
                            Code::ChannelCountMismatch,
                            format!(
                                "`CHANNELS {n}` is followed by {} channel names",
                                names.len()
                            ),
                            Label::new(diags.span(cw.start..cw.end()), "the count"),
                        )
                        .with_help(format!(
                            "write the count of the names that follow: `CHANNELS {}`",
                            names.len()
                        ));
                        if let (Some(a), Some(b)) = (names.first(), names.last()) {
                            d = d.with_secondary(diags.span(a.start..b.end()), "the names");
                        }
                        diags.push(d);
                    }
                }
                for t in names {
                    let span = diags.span(t.start..t.end());
                    match channel(t.text) {
                        None => {
                            diags.at(
                                Code::UnknownChannel,
                                t.start..t.end(),
                                format!("`{}` is not a BVH channel", t.text),
                                "unknown channel",
                                "the channels are Xposition Yposition Zposition Xrotation Yrotation Zrotation",
                            );
                            joints[j].channels.push((Channel::Skipped, span));
                        }
                        Some(c) => {
                            if let Some(&(_, before)) =
                                joints[j].channels.iter().find(|(e, _)| *e == c)
                            {
                                diags.push(
                                    Diagnostic::new(
                                        Code::DuplicateDof,
                                        format!("`{}` twice in one joint's channels", t.text),
                                        Label::new(span, "second time"),
                                    )
                                    .with_secondary(before, "first here")
                                    .with_help("list each channel once"),
                                );
                                joints[j].channels.push((Channel::Skipped, span));
                            } else {
                                joints[j].channels.push((c, span));
                            }
                        }
                    }
                }
            }
            _ => {
                diags.at(
                    Code::UnexpectedInput,
                    w.start..w.end(),
                    format!("unexpected `{}` in the hierarchy", w.text.escape_debug()),
                    "unexpected",
                    "a joint's block holds OFFSET, CHANNELS, JOINT and End Site",
                );
            }
        }
    }
    for &j in stack.iter().rev() {
        diags.push(
            Diagnostic::new(
                Code::MissingSection,
                format!("the block of `{}` is never closed", joints[j].name),
                Label::new(joints[j].open, "opened here"),
            )
            .with_help("close it with `}`"),
        );
    }
    if joints.is_empty() {
        let at = tokens.last().map_or(0, |t| t.end());
        diags.at(
            Code::MissingSection,
            at..at,
            "the hierarchy has no `ROOT`",
            "expected `ROOT NAME {`",
            "write `ROOT NAME { OFFSET 0 0 0 CHANNELS 6 ... }`",
        );
    } else if joints.len() == 1 {
        diags.push(
            Diagnostic::new(
                Code::MissingSection,
                "the root has no joints and no end site",
                Label::new(joints[0].span, "alone"),
            )
            .with_help("a figure needs at least one joint below its root"),
        );
    }
    for j in &joints {
        if j.offset.is_none() {
            diags.push(
                Diagnostic::new(
                    Code::MissingSection,
                    format!("`{}` has no `OFFSET`", j.name),
                    Label::new(j.span, "no offset"),
                )
                .with_help("write `OFFSET x y z`: the joint's position relative to its parent"),
            );
        }
    }

    // A zero-length `End Site` (what `skelsim export` writes after a leaf, which keeps its
    // name and axes as a JOINT) would be a second joint at the leaf's point: a zero-length
    // segment. It says nothing, so it is dropped; the leaf is the chain's end.
    let has_children: Vec<bool> = {
        let mut has = vec![false; joints.len()];
        for j in &joints {
            if let Some(p) = j.parent {
                has[p] = true;
            }
        }
        has
    };
    let dropped = |(i, j): (usize, &Joint)| {
        j.end_site
            && !has_children[i]
            && j.offset == Some(DVec3::ZERO)
            && j.parent.is_some_and(|p| joints[p].parent.is_some())
    };
    if joints.iter().enumerate().any(dropped) {
        let keep: Vec<bool> = joints.iter().enumerate().map(|e| !dropped(e)).collect();
        let mut renumbered = vec![0; joints.len()];
        let mut next = 0;
        for (i, &k) in keep.iter().enumerate() {
            renumbered[i] = next;
            next += usize::from(k);
        }
        let mut i = 0;
        joints.retain(|_| {
            i += 1;
            keep[i - 1]
        });
        for j in &mut joints {
            j.parent = j.parent.map(|p| renumbered[p]);
        }
    }

    // The figure and each motion value's meaning.
    let mut figure = SrcFigure {
        notes: vec!["Biovision BVH.".to_string()],
        units: format!(
            "Positions in the BVH's units, times {} (skelsim import --scale).",
            crate::source::decimal(scale, 9)
        ),
        ..SrcFigure::default()
    };
    let mut chans: Vec<Chan> = Vec::new();
    // The root's dependents with position channels, and their rest offsets.
    let mut links: Vec<(usize, DVec3)> = Vec::new();
    for (index, j) in joints.iter().enumerate() {
        let offset = j.offset.unwrap_or(DVec3::ZERO) * scale;
        let position = match j.parent {
            Some(p) => figure.joints[p].position + offset,
            None => offset,
        };
        let mut axes = Vec::new();
        for &(c, span) in &j.channels {
            match c {
                Channel::Rotation(axis) => {
                    chans.push(Chan::Angle {
                        joint: index,
                        slot: axes.len(),
                        range: AngleRange::Free,
                    });
                    axes.push(SrcAxis {
                        axis,
                        low: -180.0,
                        high: 180.0,
                    });
                }
                Channel::Skipped => chans.push(Chan::Ignored),
                Channel::Position(i) if j.parent.is_none() => chans.push(Chan::Translation(i)),
                // A dependent of the root: its link is not a bone, so it may move (the
                // exporter writes the walk's pelvis list so). The channels stand for its
                // OFFSET, in the root's turned axes.
                Channel::Position(i) if j.parent.is_some_and(|p| joints[p].parent.is_none()) => {
                    if links.last().is_none_or(|l| l.0 != index) {
                        links.push((index, offset));
                    }
                    chans.push(Chan::Link {
                        link: links.len() - 1,
                        axis: i,
                    });
                }
                Channel::Position(_) => {
                    diags.at(
                        Code::IgnoredChannel,
                        span.range(),
                        format!(
                            "`{}` has the position channel `{}`: skel's joints only turn, so it is ignored",
                            j.name,
                            &text[span.range()]
                        ),
                        "ignored",
                        "the joint keeps its OFFSET from its parent in every frame",
                    );
                    chans.push(Chan::Ignored);
                }
            }
        }
        figure.joints.push(SrcJoint {
            source_name: j.name.clone(),
            name: j.name.clone(),
            parent: j.parent,
            position,
            axes,
            orientation: None,
        });
    }
    let rest_body = figure.joints.first().map_or(DVec3::ZERO, |j| j.position);
    let motion = match motion_at {
        None => {
            let at = text.len();
            diags.at(
                Code::MissingSection,
                at..at,
                "the file has no `MOTION`",
                "end of file",
                "a BVH file ends with `MOTION`, `Frames: N`, `Frame Time: T` and a line per frame",
            );
            SrcMotion {
                fps: 30.0,
                ..SrcMotion::default()
            }
        }
        Some(at) => read_motion(
            text,
            diags,
            all,
            at,
            &figure,
            &chans,
            &links,
            rest_body,
            scale,
            options,
            counts_disagree,
        ),
    };
    (figure, motion)
}

/// The `MOTION` part, from the line after `MOTION`.
#[allow(clippy::too_many_arguments)]
fn read_motion<'t>(
    text: &'t str,
    diags: &mut Diags,
    lines: impl Iterator<Item = crate::scan::Line<'t>>,
    motion_word: Word<'t>,
    figure: &SrcFigure,
    chans: &[Chan],
    links: &[(usize, DVec3)],
    rest_body: DVec3,
    scale: f64,
    options: &ImportOptions,
    counts_disagree: bool,
) -> SrcMotion {
    let mut declared: Option<(usize, Span)> = None;
    let mut frame_time: Option<f64> = None;
    let mut header_done = false;
    let mut motion: Option<Motion> = None;
    let mut extra_reported = false;
    let mut stopped = false;
    let mut values: Vec<Word<'_>> = Vec::with_capacity(chans.len());
    let mut last_end = motion_word.end();
    for line in lines {
        let mut ws = words(line).peekable();
        let Some(&first) = ws.peek() else { continue };
        last_end = line.start + line.text.trim_end().len();
        if !header_done {
            let all: Vec<Word<'_>> = ws.collect();
            let key = first.text.to_ascii_lowercase();
            if key.starts_with("frames") {
                let value = all.iter().skip(1).find(|w| w.text != ":");
                match value.map(|w| (w, w.text.parse::<usize>())) {
                    Some((w, Ok(n))) => declared = Some((n, diags.span(w.start..w.end()))),
                    Some((w, Err(_))) => diags.at(
                        Code::ValueNotANumber,
                        w.start..w.end(),
                        format!("`{}` is not a frame count", w.text),
                        "expected a whole number",
                        "write `Frames: N`",
                    ),
                    None => diags.at(
                        Code::MissingSection,
                        first.end()..first.end(),
                        "`Frames:` without a count",
                        "count expected here",
                        "write `Frames: N`",
                    ),
                }
                continue;
            }
            if key == "frame" {
                let value = all.iter().skip(1).find(|w| {
                    !w.text.eq_ignore_ascii_case("time:")
                        && !w.text.eq_ignore_ascii_case("time")
                        && w.text != ":"
                });
                match value.map(|w| (w, number(w.text))) {
                    Some((_, Number::Finite(t))) if t > 0.0 => frame_time = Some(t),
                    Some((w, _)) => diags.at(
                        Code::ValueNotANumber,
                        w.start..w.end(),
                        format!("`{}` is not a frame time", w.text),
                        "expected seconds per frame, above 0",
                        "write `Frame Time: 0.0333333`",
                    ),
                    None => diags.at(
                        Code::MissingSection,
                        all.last().map_or(first.end(), |w| w.end())
                            ..all.last().map_or(first.end(), |w| w.end()),
                        "`Frame Time:` without a time",
                        "time expected here",
                        "write `Frame Time: 0.0333333`",
                    ),
                }
                continue;
            }
            header_done = true;
            for (what, missing) in [
                ("Frames:", declared.is_none()),
                ("Frame Time:", frame_time.is_none()),
            ] {
                if missing {
                    diags.at(
                        Code::MissingSection,
                        first.start..first.start,
                        format!("the motion has no `{what}` line before its frames"),
                        "first frame",
                        "after `MOTION` come `Frames: N` and `Frame Time: T`",
                    );
                }
            }
            let fps = frame_time.map_or(30.0, |t| 1.0 / t);
            motion = Some(
                Motion::new(
                    figure.joints.len(),
                    fps,
                    rest_body,
                    options.max_joint_frames,
                )
                .with_links(links),
            );
            if let Some((n, _)) = declared {
                // A frame takes at least two bytes a channel (`0 `): no more room than the
                // rest of the text can fill, whatever the count says.
                let room = (text.len() - line.start) / (2 * chans.len().max(1));
                motion.as_mut().expect("made").reserve_frames(n.min(room));
            }
            // This line is the first frame.
            read_frame(
                diags,
                motion.as_mut().expect("made"),
                &mut values,
                all.into_iter(),
                line,
                chans,
                scale,
                &mut stopped,
                counts_disagree,
            );
            continue;
        }
        let m = motion.as_mut().expect("made after the header");
        if stopped {
            continue;
        }
        if let Some((n, span)) = declared {
            if m.frames() == n && !extra_reported {
                extra_reported = true;
                diags.push(
                    Diagnostic::new(
                        Code::UnexpectedInput,
                        format!("more frames than the {n} that `Frames:` declares; the rest are not imported"),
                        Label::new(diags.span(first.start..last_end), "frame beyond the count"),
                    )
                    .with_secondary(span, "the count")
                    .with_help("correct the count in `Frames:`"),
                );
            }
            if m.frames() >= n {
                continue;
            }
        }
        read_frame(
            diags,
            m,
            &mut values,
            ws,
            line,
            chans,
            scale,
            &mut stopped,
            counts_disagree,
        );
    }
    let Some(m) = motion else {
        let at = text.len();
        match declared {
            Some((n, span)) if n > 0 => diags.push(
                Diagnostic::new(
                    Code::TruncatedMotion,
                    format!(
                        "`Frames:` declares {}; the file ends before the first",
                        skel_diagnostics::count(n, "frame")
                    ),
                    Label::new(diags.span(at..at), "end of file"),
                )
                .with_secondary(span, "the count")
                .with_help("the file may be cut short"),
            ),
            Some(_) => {}
            None => diags.at(
                Code::MissingSection,
                last_end..last_end,
                "the motion has no `Frames:` line",
                "expected `Frames: N`",
                "after `MOTION` come `Frames: N` and `Frame Time: T`",
            ),
        }
        let fps = frame_time.map_or(30.0, |t| 1.0 / t);
        return Motion::new(
            figure.joints.len(),
            fps,
            rest_body,
            options.max_joint_frames,
        )
        .with_links(links)
        .finish(diags, figure);
    };
    if let Some((n, span)) = declared {
        if m.frames() < n && !stopped {
            let at = text.len();
            diags.push(
                Diagnostic::new(
                    Code::TruncatedMotion,
                    format!(
                        "`Frames:` declares {}; the file has {}",
                        skel_diagnostics::count(n, "frame"),
                        m.frames()
                    ),
                    Label::new(diags.span(at..at), "end of file"),
                )
                .with_secondary(span, "the count")
                .with_help("the file may be cut short; or correct the count in `Frames:`"),
            );
        }
    }
    m.finish(diags, figure)
}

#[allow(clippy::too_many_arguments)]
fn read_frame<'t>(
    diags: &mut Diags,
    m: &mut Motion,
    values: &mut Vec<Word<'t>>,
    ws: impl Iterator<Item = Word<'t>>,
    line: crate::scan::Line<'t>,
    chans: &[Chan],
    scale: f64,
    stopped: &mut bool,
    counts_disagree: bool,
) {
    values.clear();
    values.extend(ws);
    if !m.start_frame() {
        let end = line.start + line.text.trim_end().len();
        diags.at(
            Code::ImportTooLarge,
            line.start..end,
            "too many joint-frames of motion; the rest is not imported",
            "the import stops here",
            "split the motion into shorter files",
        );
        *stopped = true;
        return;
    }
    if values.len() != chans.len() && !counts_disagree {
        let (range, label) = if values.len() > chans.len() {
            (
                values[chans.len()].start..values[values.len() - 1].end(),
                "extra values",
            )
        } else {
            let at = values.last().map_or(line.start, |w| w.end());
            (at..at, "more values expected here")
        };
        diags.at(
            Code::WrongValueCount,
            range,
            format!(
                "frame {} has {} values; the channels need {}",
                m.frames(),
                values.len(),
                chans.len()
            ),
            label,
            "write one value per channel, in the order of the hierarchy's CHANNELS",
        );
    }
    for (w, chan) in values.iter().zip(chans) {
        let v = match number(w.text) {
            Number::Finite(v) => v,
            _ => {
                not_a_number(diags, *w, "a channel value");
                continue;
            }
        };
        match *chan {
            Chan::Angle { joint, slot, range } => {
                let span = diags.span(w.start..w.end());
                m.angle(joint, slot, v, range, span);
            }
            Chan::Translation(i) => m.translation(i, v * scale),
            Chan::Link { link, axis } => m.link(link, axis, v * scale),
            Chan::Ignored => {}
        }
    }
}
