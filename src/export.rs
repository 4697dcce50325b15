//! `skelsim export`: a figure, in its initial pose or moved by frames, as BVH, glTF (`.gltf`
//! with a `.bin` beside it) or GLB, through `skel-export` (docs/interchange.md).

use crate::exit;
use crate::files::{outputs_are_safe, roles, write_atomically, Role};
use skel_export::{ExportError, Motion};
use skel_report::{Format, SourceMap};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The file format written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    Bvh,
    /// glTF JSON, with the buffer in a `.bin` file beside it.
    Gltf,
    /// Binary glTF: one file.
    Glb,
}

impl ExportFormat {
    /// The format an output file's extension names, if it names one.
    pub fn of_path(path: &Path) -> Option<ExportFormat> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "bvh" => Some(ExportFormat::Bvh),
            "gltf" => Some(ExportFormat::Gltf),
            "glb" => Some(ExportFormat::Glb),
            _ => None,
        }
    }
}

#[derive(Clone, Debug)]
pub struct ExportCommand {
    /// A `.skel` file, or the name of a bundled figure (`human`, `dragon`, `hand`).
    pub figure: PathBuf,
    pub coords: Option<PathBuf>,
    /// A `skel-frames` JSON file of the figure; `None` exports the initial pose.
    pub frames: Option<PathBuf>,
    /// `None`: from the output's extension.
    pub format: Option<ExportFormat>,
    pub output: PathBuf,
    pub message_format: Format,
}

/// Runs `skelsim export`; returns the exit code: 1 for a figure with errors or frames that are
/// not of it, 2 for usage and I/O problems.
pub fn run(command: &ExportCommand, err: &mut dyn Write) -> i32 {
    let Some(format) = command
        .format
        .or_else(|| ExportFormat::of_path(&command.output))
    else {
        let _ = writeln!(
            err,
            "error: say which format to write with --to bvh|gltf|glb (`{}` does not end in \
             .bvh, .gltf or .glb)",
            command.output.display()
        );
        return exit::USAGE_OR_IO;
    };
    if command.output.as_os_str() == "-" {
        let _ = writeln!(err, "error: export writes a file: name it with -o FILE");
        return exit::USAGE_OR_IO;
    }
    let mut inputs = crate::files::figure_files(&command.figure, command.coords.as_deref());
    if let Some(frames) = &command.frames {
        inputs.push(("the frames", frames.clone()));
    }
    let bin = command.output.with_extension("bin");
    let mut outputs = vec![Role::new("-o", &command.output)];
    if format == ExportFormat::Gltf {
        outputs.push(Role::new("the glTF's buffer", &bin));
    }
    if !outputs_are_safe(&roles(&inputs), &outputs, err) {
        return exit::USAGE_OR_IO;
    }
    let mut map = SourceMap::new();
    let loaded = match crate::sim::load_figure(&mut map, &command.figure, command.coords.as_deref())
    {
        Ok(l) => l,
        Err(message) => {
            let _ = writeln!(err, "error: {message}");
            return exit::USAGE_OR_IO;
        }
    };
    let _ = err.write_all(
        skel_report::render(&loaded.checked.diagnostics, &map, command.message_format).as_bytes(),
    );
    if loaded.checked.has_errors() {
        let _ = writeln!(
            err,
            "error: `{}` has errors: nothing was exported",
            loaded.name
        );
        return exit::PROBLEMS;
    }
    let frames = match &command.frames {
        None => None,
        Some(path) if path.as_os_str() != "-" && path.extension().is_none_or(|e| e != "json") => {
            let _ = writeln!(
                err,
                "error: --frames takes a skel-frames JSON file (`skelsim run -o FILE.json`), \
                 not `{}`",
                path.display()
            );
            return exit::USAGE_OR_IO;
        }
        Some(path) => match crate::render::load_frames(path, None) {
            Ok(f) => Some(f),
            Err((code, message)) => {
                let _ = writeln!(err, "error: {message}");
                return code;
            }
        },
    };
    let figure = &loaded.checked.figure;
    let motion = match Motion::new(figure, frames.as_ref()) {
        Ok(m) => m,
        Err(e) => {
            let what = match &command.frames {
                Some(path) => format!("`{}`", path.display()),
                None => "the initial pose".to_string(),
            };
            let _ = writeln!(err, "error: cannot export {what} of `{}`: {e}", loaded.name);
            if matches!(e, ExportError::NotThisFigure(_)) {
                let _ = writeln!(
                    err,
                    "help: these frames were made from another figure: export them with the \
                     figure they were made from (or make frames of this one with skelsim run)"
                );
            }
            return exit::PROBLEMS;
        }
    };
    let written = match format {
        ExportFormat::Bvh => {
            write_atomically(&command.output, skel_export::bvh::write(&motion).as_bytes())
        }
        ExportFormat::Glb => match skel_export::gltf::write_glb(&motion) {
            Ok(bytes) => write_atomically(&command.output, &bytes),
            Err(e) => return cannot_export(err, &loaded.name, &e),
        },
        ExportFormat::Gltf => {
            let bin_name = bin
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "buffer.bin".to_string());
            match skel_export::gltf::write_gltf(&motion, &bin_name) {
                // The buffer first: a .gltf is never left naming a .bin that is not there.
                Ok(files) => write_atomically(&bin, &files.bin)
                    .and_then(|()| write_atomically(&command.output, files.json.as_bytes())),
                Err(e) => return cannot_export(err, &loaded.name, &e),
            }
        }
    };
    if let Err(e) = written {
        let _ = writeln!(
            err,
            "error[E0901]: cannot write `{}`: {e}",
            command.output.display()
        );
        return exit::USAGE_OR_IO;
    }
    if matches!(command.message_format, Format::Human { .. }) {
        let what = if motion.is_animated() {
            skel_diagnostics::count(motion.len(), "frame")
        } else {
            "the initial pose".to_string()
        };
        let _ = writeln!(
            err,
            "wrote {what} of `{}` ({}) to {}",
            loaded.name,
            skel_diagnostics::count(figure.len(), "joint"),
            command.output.display()
        );
    }
    exit::OK
}

fn cannot_export(err: &mut dyn Write, name: &str, e: &ExportError) -> i32 {
    let _ = writeln!(err, "error: cannot export `{name}`: {e}");
    exit::PROBLEMS
}
