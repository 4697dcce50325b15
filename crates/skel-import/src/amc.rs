//! Reading Acclaim motion (`.amc`) against its skeleton: header keywords (`:FULLY-SPECIFIED`,
//! `:DEGREES`, `:RADIANS`), then frames, each a frame number on a line of its own followed
//! by one line per bone: its name and one value per channel of its `dof` (the root's
//! `order`).

use crate::asf::{not_a_number, Asf};
use crate::diags::Diags;
use crate::motion::Motion;
use crate::scan::{lines, number, strip_hash_comment, words, Number, Word};
use crate::source::{Chan, SrcMotion};
use skel_diagnostics::{Code, Diagnostic, Label, Span};
use std::collections::HashMap;

/// Reads the motion. `fps` is the rate to record (AMC files do not say; CMU's are 120).
pub(crate) fn read(text: &str, diags: &mut Diags, asf: &Asf, fps: f64, limit: usize) -> SrcMotion {
    let joints = asf.figure.joints.len();
    let mut motion = Motion::new(joints, fps, asf.root_position, limit);
    // Per bone: its index in `names_in_order` and channels.
    let index: HashMap<&str, (usize, &[Chan])> = asf
        .names_in_order
        .iter()
        .enumerate()
        .filter_map(|(i, n)| asf.channels.get(n).map(|c| (n.as_str(), (i, c.as_slice()))))
        .collect();
    // Bones that must appear in every frame: those with channels.
    let expected: Vec<bool> = asf
        .names_in_order
        .iter()
        .map(|n| asf.channels.get(n).is_some_and(|c| !c.is_empty()))
        .collect();
    let mut radians = asf.radians;
    let mut in_header = true;
    let mut frame: Option<(u64, Span)> = None;
    let mut seen: Vec<Option<Span>> = vec![None; asf.names_in_order.len()];
    let mut unknown: Vec<(String, Span, usize)> = Vec::new();
    let mut unknown_index: HashMap<String, usize> = HashMap::new();
    // Bones come in the same order every frame: the bone that followed each one (slot 0: the
    // first of a frame, slot i + 1: after bone i) last time is tried before the hash look-up.
    let chans_of: Vec<Option<&[Chan]>> = asf
        .names_in_order
        .iter()
        .map(|n| asf.channels.get(n).map(Vec::as_slice))
        .collect();
    let mut after: Vec<Option<usize>> = vec![None; asf.names_in_order.len() + 1];
    let mut previous = 0;
    let mut values: Vec<Word<'_>> = Vec::with_capacity(8);
    let mut stopped = false;

    let finish_frame = |diags: &mut Diags,
                        frame: &Option<(u64, Span)>,
                        seen: &mut Vec<Option<Span>>| {
        if let Some((number, span)) = frame {
            let missing: Vec<&str> = asf
                .names_in_order
                .iter()
                .zip(seen.iter())
                .zip(&expected)
                .filter(|((_, s), &e)| e && s.is_none())
                .map(|((n, _), _)| n.as_str())
                .collect();
            if !missing.is_empty() {
                let shown: Vec<String> = missing.iter().take(5).map(|n| format!("`{n}`")).collect();
                let more = if missing.len() > 5 {
                    format!(" and {} more", missing.len() - 5)
                } else {
                    String::new()
                };
                diags.push(
                    Diagnostic::new(
                        Code::TruncatedMotion,
                        format!(
                            "frame {number} has no line for {}{more}",
                            shown.join(", ")
                        ),
                        Label::new(*span, "this frame"),
                    )
                    .with_help("every bone with a `dof` needs a line in every frame; the file may be cut short")
                    .with_note("the missing values are taken from the frame before"),
                );
            }
        }
        seen.iter_mut().for_each(|s| *s = None);
    };

    for raw in lines(text) {
        let line = strip_hash_comment(raw);
        let mut ws = words(line);
        let Some(first) = ws.next() else { continue };
        if first.text.starts_with(':') {
            if !in_header {
                diags.at(
                    Code::UnexpectedInput,
                    first.start..first.end(),
                    format!("`{}` after the first frame", first.text),
                    "header keyword among frames",
                    "header keywords come before the first frame number",
                );
                continue;
            }
            match first.text.to_ascii_uppercase().as_str() {
                ":FULLY-SPECIFIED" => {}
                ":DEGREES" => radians = false,
                ":RADIANS" => radians = true,
                _ => diags.at(
                    Code::UnknownSection,
                    first.start..first.end(),
                    format!(
                        "skel does not know the AMC keyword `{}`; it is ignored",
                        first.text
                    ),
                    "unknown keyword",
                    "the AMC keywords are :FULLY-SPECIFIED, :DEGREES and :RADIANS",
                ),
            }
            continue;
        }
        if stopped {
            continue;
        }
        let is_frame_number = first.text.bytes().all(|b| b.is_ascii_digit());
        if is_frame_number {
            let rest: Vec<Word<'_>> = ws.collect();
            if let Some(extra) = rest.first() {
                diags.at(
                    Code::UnexpectedInput,
                    extra.start..rest[rest.len() - 1].end(),
                    "words after a frame number",
                    "unexpected",
                    "a frame number stands alone on its line",
                );
            }
            in_header = false;
            finish_frame(diags, &frame, &mut seen);
            let span = diags.span(first.start..first.end());
            let n: u64 = first.text.parse().unwrap_or(u64::MAX);
            if let Some((before, before_span)) = frame {
                if n != before.saturating_add(1) {
                    diags.push(
                        Diagnostic::new(
                            Code::FrameOutOfOrder,
                            format!("frame {n} follows frame {before}"),
                            Label::new(span, format!("expected {}", before.saturating_add(1))),
                        )
                        .with_secondary(before_span, "the frame before")
                        .with_help("number frames one after another; the frames are imported in file order"),
                    );
                }
            }
            if motion.frames() == 1 {
                // The first frame's length tells how many more the rest of the text holds,
                // about: room for them, so that the frames are not copied as they grow.
                let first_frame = frame.map_or(first.start, |(_, s)| s.start as usize);
                let per_frame = first.start.saturating_sub(first_frame).max(1);
                motion.reserve_frames((text.len() - first.start) / per_frame + 1);
            }
            frame = Some((n, span));
            previous = 0;
            if !motion.start_frame() {
                diags.at(
                    Code::ImportTooLarge,
                    first.start..first.end(),
                    format!(
                        "more than {} joint-frames of motion; skel imports up to that",
                        limit
                    ),
                    "the rest is not imported",
                    "split the motion into shorter files",
                );
                stopped = true;
                frame = None;
            }
            continue;
        }
        if frame.is_none() {
            diags.at(
                Code::UnexpectedInput,
                first.start..line.start + line.text.trim_end().len(),
                if in_header {
                    "a bone's values before the first frame number"
                } else {
                    "motion after the import stopped"
                },
                "no frame",
                "start each frame with its number on a line of its own",
            );
            continue;
        }
        let span = diags.span(first.start..first.end());
        let predicted = after[previous].filter(|&i| asf.names_in_order[i] == first.text);
        let found = match predicted {
            Some(i) => chans_of[i].map(|c| (i, c)),
            None => index.get(first.text).copied(),
        };
        let Some((bone, chans)) = found else {
            match unknown_index.get(first.text) {
                Some(&i) => unknown[i].2 += 1,
                None => {
                    unknown_index.insert(first.text.to_string(), unknown.len());
                    unknown.push((first.text.to_string(), span, 1));
                }
            }
            continue;
        };
        if let Some(before) = seen[bone] {
            diags.push(
                Diagnostic::new(
                    Code::DuplicateBone,
                    format!(
                        "`{}` twice in frame {}",
                        first.text,
                        frame.map_or(0, |f| f.0)
                    ),
                    Label::new(span, "second line"),
                )
                .with_secondary(before, "first here")
                .with_help("give each bone one line per frame"),
            );
            continue;
        }
        after[previous] = Some(bone);
        previous = bone + 1;
        seen[bone] = Some(span);
        values.clear();
        values.extend(ws);
        if values.len() != chans.len() {
            let (range, label) = if values.len() > chans.len() {
                (
                    values[chans.len()].start..values[values.len() - 1].end(),
                    "extra values",
                )
            } else {
                let at = values.last().map_or(first.end(), |w| w.end());
                (at..at, "more values expected here")
            };
            diags.at(
                Code::WrongValueCount,
                range,
                format!(
                    "`{}` has {} value{} for {} {}",
                    first.text,
                    values.len(),
                    if values.len() == 1 { "" } else { "s" },
                    chans.len(),
                    match (bone, chans.len()) {
                        (0, _) => "channels of the root's `order`",
                        (_, 1) => "degree of freedom",
                        _ => "degrees of freedom",
                    }
                ),
                label,
                "write one value per degree of freedom, in the order of the ASF's `dof`",
            );
        }
        for (w, chan) in values.iter().zip(chans) {
            let v = match number(w.text) {
                Number::Finite(v) => v,
                _ => {
                    not_a_number(diags, *w, "an angle or a position");
                    continue;
                }
            };
            let span = diags.span(w.start..w.end());
            match *chan {
                Chan::Angle { joint, slot, range } => {
                    let deg = if radians { v.to_degrees() } else { v };
                    motion.angle(joint, slot, deg, range, span);
                }
                Chan::Translation(i) => motion.translation(i, v * asf.scale),
                // An ASF bone never stands apart from its parent: no links in Acclaim files.
                Chan::Link { .. } => {}
                Chan::Ignored => {}
            }
        }
    }
    finish_frame(diags, &frame, &mut seen);
    for (name, span, count) in unknown {
        let mut d = Diagnostic::new(
            Code::UnknownBone,
            format!(
                "the motion names `{name}`, which the skeleton does not define{}",
                if count > 1 {
                    format!(" ({count} lines)")
                } else {
                    String::new()
                }
            ),
            Label::new(span, "unknown bone"),
        );
        d = match crate::nearest(&name, asf.names_in_order.iter()) {
            Some(near) => d.with_help(format!("did you mean `{near}`?")),
            None => d.with_help("check that the motion belongs to this skeleton"),
        };
        diags.push(d);
    }
    if motion.frames() == 0 && !stopped {
        let at = text.len();
        diags.at(
            Code::TruncatedMotion,
            at..at,
            "the motion has no frames",
            "end of file",
            "an AMC file has frames: a frame number, then a line per bone",
        );
    }
    motion.finish(diags, &asf.figure)
}
