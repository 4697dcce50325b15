//! Collecting motion frame by frame, for both AMC and BVH: a frame starts as a copy of the
//! one before (so a missing value, already reported, keeps its last value), and angles
//! outside a joint's limits are counted per joint and axis, to be reported once each.

use crate::diags::Diags;
use crate::source::{SrcFigure, SrcMotion};
use glam::DVec3;
use skel_diagnostics::{Code, Diagnostic, Label, Span};
use skel_model::AngleRange;
use std::collections::HashMap;

/// How far past a limit an angle may be before it counts as outside, in degrees: the
/// movement processor's tolerance for rounding.
const LIMIT_TOLERANCE: f64 = skel_frames::rotation::UNDECLARED_TOLERANCE;

struct Outside {
    count: usize,
    worst: f64,
    first: Span,
    range: (f64, f64),
}

pub(crate) struct Motion {
    joints: usize,
    rest_body: DVec3,
    /// The most joint-frames kept (frames × joints).
    limit: usize,
    out: SrcMotion,
    /// The links' offsets in the rest pose: a link's value until a channel sets it.
    rest_links: Vec<DVec3>,
    outside: HashMap<(usize, usize), Outside>,
}

impl Motion {
    pub fn new(joints: usize, fps: f64, rest_body: DVec3, limit: usize) -> Motion {
        Motion {
            joints,
            rest_body,
            limit,
            out: SrcMotion {
                fps,
                body: Vec::new(),
                angles: Vec::new(),
                link_joints: Vec::new(),
                links: Vec::new(),
            },
            rest_links: Vec::new(),
            outside: HashMap::new(),
        }
    }

    /// The dependents of the root whose offsets the motion sets, with their rest offsets;
    /// before the first frame.
    pub fn with_links(mut self, links: &[(usize, DVec3)]) -> Motion {
        self.out.link_joints = links.iter().map(|l| l.0).collect();
        self.rest_links = links.iter().map(|l| l.1).collect();
        self
    }

    /// Room for `frames` more frames (within the limit), so that the frames are not copied
    /// as they grow. A count from the file is bounded by the caller by what the text can
    /// hold.
    pub fn reserve_frames(&mut self, frames: usize) {
        let joints = self.joints.max(1);
        let frames = frames.min(self.limit / joints);
        self.out.body.reserve(frames);
        self.out.angles.reserve(frames.saturating_mul(self.joints));
        self.out
            .links
            .reserve(frames.saturating_mul(self.rest_links.len()));
    }

    pub fn frames(&self) -> usize {
        self.out.frames()
    }

    /// Starts a frame; `false` (and nothing started) once the limit is reached.
    pub fn start_frame(&mut self) -> bool {
        if (self.out.frames() + 1).saturating_mul(self.joints.max(1)) > self.limit {
            return false;
        }
        let n = self.joints;
        match self.out.body.last().copied() {
            Some(body) => {
                self.out.body.push(body);
                let from = self.out.angles.len() - n;
                self.out.angles.extend_from_within(from..);
                let from = self.out.links.len() - self.rest_links.len();
                self.out.links.extend_from_within(from..);
            }
            None => {
                self.out.body.push(self.rest_body);
                self.out.angles.resize(n, [0.0; 3]);
                self.out.links.extend_from_slice(&self.rest_links);
            }
        }
        true
    }

    /// Sets an angle of the current frame, in degrees.
    pub fn angle(&mut self, joint: usize, slot: usize, degrees: f64, range: AngleRange, at: Span) {
        let base = self.out.angles.len() - self.joints;
        self.out.angles[base + joint][slot] = degrees;
        if let AngleRange::Limited { min, max } = range {
            // A recorded `9.5e-15` against a bound of 0 is rounding, not motion.
            if degrees < min - LIMIT_TOLERANCE || degrees > max + LIMIT_TOLERANCE {
                let excess = if degrees < min {
                    min - degrees
                } else {
                    degrees - max
                };
                let entry = self.outside.entry((joint, slot)).or_insert(Outside {
                    count: 0,
                    worst: degrees,
                    first: at,
                    range: (min, max),
                });
                entry.count += 1;
                let worst_excess = if entry.worst < min {
                    min - entry.worst
                } else {
                    entry.worst - max
                };
                if excess > worst_excess {
                    entry.worst = degrees;
                }
            }
        }
    }

    /// Sets the body's position along axis `i` in the current frame: the rest position plus
    /// the translation.
    pub fn translation(&mut self, i: usize, value: f64) {
        if let Some(body) = self.out.body.last_mut() {
            body[i] = self.rest_body[i] + value;
        }
    }

    /// Sets the `link`-th link's offset along axis `i` in the current frame.
    pub fn link(&mut self, link: usize, i: usize, value: f64) {
        let base = self.out.links.len() - self.rest_links.len();
        if let Some(offset) = self.out.links.get_mut(base + link) {
            offset[i] = value;
        }
    }

    /// The motion, after one warning per joint and axis that went outside its limits.
    pub fn finish(self, diags: &mut Diags, figure: &SrcFigure) -> SrcMotion {
        let mut outside: Vec<((usize, usize), Outside)> = self.outside.into_iter().collect();
        outside.sort_by_key(|(_, o)| o.first.start);
        for ((joint, slot), o) in outside {
            let j = &figure.joints[joint];
            let axis = j.axes.get(slot).map_or('?', |a| a.axis.letter());
            diags.push(
                Diagnostic::new(
                    Code::MotionOutsideLimits,
                    format!(
                        "`{}` turns about {axis} outside its limits [{}, {}] in {} frame{} (up to {})",
                        j.source_name,
                        crate::source::decimal(o.range.0, 6),
                        crate::source::decimal(o.range.1, 6),
                        o.count,
                        if o.count == 1 { "" } else { "s" },
                        crate::source::decimal(o.worst, 6),
                    ),
                    Label::new(o.first, "first frame outside"),
                )
                .with_help("the frames keep the recorded angles; widen the limits in the skeleton if they are too narrow"),
            );
        }
        self.out
    }
}
