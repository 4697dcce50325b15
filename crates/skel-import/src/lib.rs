//! Import of motion-capture figures and motion: Acclaim ASF/AMC (the CMU database) and
//! Biovision BVH, as a skel figure (`.skel` and `.coords` texts, canonical and checked) and
//! its motion as skel-frames.
//!
//! Invariants:
//! - Text in, data out: no I/O (the command line reads and writes the files). Sources are
//!   decoded by the caller with `skel_syntax::decode`, as every other skel input.
//! - Importing never fails and never panics: every problem in a source is a
//!   [`Diagnostic`] with a span in that source (codes E06xx/W06xx, docs/diagnostics.md), and
//!   every problem in one run. An import with errors still returns what could be read.
//! - Nothing recurses on the depth of a hierarchy; work and memory are bounded
//!   ([`ImportOptions::max_joint_frames`], [`MAX_JOINTS`]).
//! - Motion becomes poses through the movement processor's forward kinematics
//!   ([`skel_sim::Processor::pose_from_angles`]): the importer only reads angles.
//!
//! The mapping between the formats and skel is docs/interchange.md.
//!
//! ```
//! use skel_diagnostics::FileId;
//! use skel_import::{import_bvh, ImportOptions, Input};
//! let bvh = "HIERARCHY\nROOT hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n JOINT knee\n {\n  OFFSET 0 -0.5 0\n  CHANNELS 1 Xrotation\n  End Site\n  {\n   OFFSET 0 -0.5 0\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n0 1 0 0 0 0 90\n";
//! let imported = import_bvh(Input::new(bvh, FileId(0)), "walk", &ImportOptions::default());
//! assert!(imported.diagnostics.is_empty());
//! assert!(imported.skel_text.contains("knee: x -180 180;"));
//! let frames = imported.frames.unwrap();
//! // The hips at the root's position channels, the knee half a unit below them, bent 90°
//! // about x: the foot is level with the knee, half a unit along -z.
//! let foot = frames.frames[0].positions[2];
//! assert!((foot[1] - 0.5).abs() < 1e-12 && (foot[2] + 0.5).abs() < 1e-12);
//! ```

mod amc;
mod asf;
mod bvh;
mod diags;
mod motion;
mod scan;
mod source;
mod write;

use diags::Diags;
use skel_diagnostics::{Code, Diagnostic, FileId, Label, Span};
use skel_frames::Frames;
use skel_model::Figure;
use skel_sim::Processor;
pub use source::SrcMotion;

/// The most joints (bones) a figure may have.
pub const MAX_JOINTS: usize = 100_000;

/// A source text and the id its diagnostics carry.
#[derive(Clone, Copy, Debug)]
pub struct Input<'t> {
    pub text: &'t str,
    pub file: FileId,
}

impl<'t> Input<'t> {
    pub fn new(text: &'t str, file: FileId) -> Input<'t> {
        Input { text, file }
    }
}

/// How to import.
#[derive(Clone, Debug)]
pub struct ImportOptions {
    /// Every length (positions, offsets, translations) is multiplied by this. 1 keeps the
    /// source's units; for the CMU database's ASF files (`length 0.45`: a unit is 1/0.45
    /// inch) `0.0254 / 0.45` gives metres.
    pub scale: f64,
    /// Frames per second recorded for AMC motion, which does not say (CMU's is 120). BVH
    /// motion has its own `Frame Time`.
    pub amc_fps: f64,
    /// The most frames × joints of motion imported; more is an error (E0616) and the rest
    /// is dropped. The default, 20 million, is about 1.6 GB of frames.
    pub max_joint_frames: usize,
    /// The ids given to the written `.skel` and `.coords` texts, for diagnostics about them
    /// (there should be none: they are a bug in the importer if they appear).
    pub skel_file: FileId,
    pub coords_file: FileId,
}

impl Default for ImportOptions {
    fn default() -> ImportOptions {
        ImportOptions {
            scale: 1.0,
            amc_fps: 120.0,
            max_joint_frames: 20_000_000,
            skel_file: FileId(u32::MAX - 1),
            coords_file: FileId(u32::MAX),
        }
    }
}

/// The result of an import.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The figure's name (the source file's stem): `NAME.skel`, `NAME.coords`.
    pub name: String,
    /// The `.skel` text, canonical (skelfmt's layout).
    pub skel_text: String,
    /// The `.coords` text, canonical.
    pub coords_text: String,
    /// The checked figure of those two texts.
    pub figure: Figure,
    /// The motion, one pose per frame, when there was motion.
    pub frames: Option<Frames>,
    /// Every problem, in the sources (and, if the importer has a bug, in the written texts),
    /// in reading order.
    pub diagnostics: Vec<Diagnostic>,
}

impl Imported {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Motion as read from its source, before the movement processor: what `bvh_anim`'s parse
/// gives, and the part of an import that reads text.
#[derive(Clone, Debug)]
pub struct Parsed {
    /// The joints, in the skeleton's pre-order.
    pub joints: usize,
    /// Per frame the body's position and per joint its angles (degrees, in declaration order,
    /// unused slots 0): `frames × joints` entries in `motion.angles`.
    pub motion: SrcMotion,
    /// Every problem in the sources, in reading order.
    pub diagnostics: Vec<Diagnostic>,
}

/// Reads an Acclaim skeleton and its motion into angles, without writing, checking or posing
/// the figure (the parse-only stage of [`import_asf`]).
pub fn parse_asf_amc(asf: Input<'_>, amc: Input<'_>, options: &ImportOptions) -> Parsed {
    let (read, motion, mut diagnostics) = read_asf_amc(asf, Some(amc), options);
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    Parsed {
        joints: read.figure.joints.len(),
        motion: motion.unwrap_or_default(),
        diagnostics,
    }
}

/// Reads a BVH file's hierarchy and motion into angles, without writing, checking or posing
/// the figure (the parse-only stage of [`import_bvh`]).
pub fn parse_bvh(bvh: Input<'_>, options: &ImportOptions) -> Parsed {
    let mut diags = Diags::new(bvh.file);
    let (figure, motion) = bvh::read(bvh.text, &mut diags, options);
    let mut diagnostics = diags.finish();
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    Parsed {
        joints: figure.joints.len(),
        motion,
        diagnostics,
    }
}

/// The ASF and, if given, the AMC read, with their diagnostics (ASF's first).
fn read_asf_amc(
    asf: Input<'_>,
    amc: Option<Input<'_>>,
    options: &ImportOptions,
) -> (asf::Asf, Option<SrcMotion>, Vec<Diagnostic>) {
    let mut asf_diags = Diags::new(asf.file);
    let read = asf::read(asf.text, &mut asf_diags, options);
    let mut diagnostics = asf_diags.finish();
    let motion = amc.map(|amc| {
        let mut amc_diags = Diags::new(amc.file);
        let motion = amc::read(
            amc.text,
            &mut amc_diags,
            &read,
            options.amc_fps,
            options.max_joint_frames,
        );
        diagnostics.extend(amc_diags.finish());
        motion
    });
    (read, motion, diagnostics)
}

/// Imports an Acclaim skeleton and, if given, its motion. `name` names the figure (the
/// `.asf`'s stem) in the written files' comments.
pub fn import_asf(
    asf: Input<'_>,
    amc: Option<Input<'_>>,
    name: &str,
    options: &ImportOptions,
) -> Imported {
    let (mut read, motion, diagnostics) = read_asf_amc(asf, amc, options);
    let renamed = source::assign_names(&mut read.figure.joints);
    finish(
        &read.figure,
        motion.as_ref(),
        &renamed,
        &format!("{name}.asf"),
        name,
        diagnostics,
        options,
    )
}

/// Imports a BVH file: figure and motion.
pub fn import_bvh(bvh: Input<'_>, name: &str, options: &ImportOptions) -> Imported {
    let mut diags = Diags::new(bvh.file);
    let (mut figure, motion) = bvh::read(bvh.text, &mut diags, options);
    let renamed = source::assign_names(&mut figure.joints);
    let diagnostics = diags.finish();
    finish(
        &figure,
        Some(&motion),
        &renamed,
        &format!("{name}.bvh"),
        name,
        diagnostics,
        options,
    )
}

/// Writes, formats and checks the texts, and turns the motion into frames.
fn finish(
    figure: &source::SrcFigure,
    motion: Option<&source::SrcMotion>,
    renamed: &[(String, String)],
    source_name: &str,
    name: &str,
    mut diagnostics: Vec<Diagnostic>,
    options: &ImportOptions,
) -> Imported {
    let source_errors = diagnostics.iter().any(Diagnostic::is_error);
    let raw_skel = write::skeleton(figure, source_name, renamed);
    let raw_coords = write::coords(figure, source_name);
    let fmt = skel_fmt::FormatOptions::default();
    let mut internal = Vec::new();
    let skel_text = skel_fmt::format_skeleton(&raw_skel, &fmt).unwrap_or_else(|e| {
        internal.push(format!("the written skeleton could not be formatted: {e}"));
        raw_skel
    });
    let coords_text = skel_fmt::format_coords(&raw_coords, &fmt).unwrap_or_else(|e| {
        internal.push(format!(
            "the written coordinates could not be formatted: {e}"
        ));
        raw_coords
    });
    let mut checked = skel_model::check_skeleton(&skel_text, options.skel_file);
    skel_model::apply_coords_text(&mut checked, &coords_text, options.coords_file);
    // A source with errors may give a figure that does not check (no bones at all): its own
    // diagnostics say why. A clean source must give clean files.
    if !source_errors {
        diagnostics.append(&mut checked.diagnostics);
        for why in internal {
            diagnostics.push(skel_fmt::internal_error_diagnostic(&why));
        }
        if checked.figure.len() != figure.joints.len()
            || figure
                .joints
                .iter()
                .enumerate()
                .any(|(j, s)| checked.figure.name(j as u32) != s.name)
        {
            diagnostics.push(Diagnostic::new(
                Code::UnexpectedInput,
                "internal error: the written skeleton's joints are not the source's, in order",
                Label::new(Span::new(options.skel_file, 0..0), "written skeleton"),
            ));
        }
    }
    let frames = motion.and_then(|motion| {
        if source_errors && checked.has_errors() {
            return None;
        }
        let processor = Processor::new(checked.figure.clone()).ok()?;
        let n = checked.figure.len();
        let mut frames = Frames::new(&checked.figure, motion.fps);
        frames.frames.reserve(motion.frames());
        let mut pose = skel_sim::Pose::default();
        let mut report = skel_sim::FkReport::default();
        let k = motion.link_joints.len();
        let mut links: Vec<(u32, glam::DVec3)> = motion
            .link_joints
            .iter()
            .map(|&j| (j as u32, glam::DVec3::ZERO))
            .collect();
        for (f, &body) in motion.body.iter().enumerate() {
            let angles = motion.angles.get(f * n..(f + 1) * n).unwrap_or(&[]);
            if let Some(offsets) = motion.links.get(f * k..(f + 1) * k) {
                for (link, &offset) in links.iter_mut().zip(offsets) {
                    link.1 = offset;
                }
            }
            processor.pose_from_angles_and_links_into(body, &links, angles, &mut pose, &mut report);
            frames.push_pose(&pose);
        }
        Some(frames)
    });
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    Imported {
        name: name.to_string(),
        skel_text,
        coords_text,
        figure: checked.figure,
        frames,
        diagnostics,
    }
}

/// The nearest of `names` to `name`, if near enough to suggest (skel-model's "did you
/// mean", with its comparison budget).
pub(crate) fn nearest<'a>(name: &str, names: impl Iterator<Item = &'a String>) -> Option<String> {
    let mut suggester = skel_model::suggest::Suggester::new(names.map(String::as_str));
    suggester.suggest(name).map(str::to_string)
}
