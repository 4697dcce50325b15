//! `skelsim import`: a motion-capture skeleton (Acclaim `.asf` with an optional `.amc`, or
//! a `.bvh`) written as `DIR/NAME.skel`, `DIR/NAME.coords` and, with motion,
//! `DIR/NAME.frames.json` (skel-frames v1). The work is `skel-import`'s; this reads the
//! files, renders the diagnostics and writes the outputs, each atomically, and only when the
//! sources have no errors.

use crate::exit;
use crate::files::{outputs_are_safe, read, AtomicFile, Role};
use skel_diagnostics::Diagnostic;
use skel_import::{ImportOptions, Imported, Input};
use skel_report::{Format, SourceMap};
use std::io::Write;
use std::path::{Path, PathBuf};

/// `skelsim import`'s arguments.
#[derive(Clone, Debug)]
pub struct ImportCommand {
    /// The `.asf` or `.bvh` file.
    pub input: PathBuf,
    /// The `.amc` motion of an `.asf`.
    pub motion: Option<PathBuf>,
    /// The folder to write into (made if missing).
    pub output: PathBuf,
    /// The figure's name: the input's stem unless given.
    pub name: Option<String>,
    /// Lengths are multiplied by this.
    pub scale: f64,
    /// The frame rate recorded for AMC motion.
    pub amc_fps: f64,
    pub message_format: Format,
}

/// Which format a file is, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Asf,
    Bvh,
}

fn kind(path: &Path) -> Option<Kind> {
    match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
        "asf" => Some(Kind::Asf),
        "bvh" => Some(Kind::Bvh),
        _ => None,
    }
}

/// Reads a file and decodes it (invalid UTF-8 is reported, E0001, and replaced), adding it
/// to `map`; `None` if it cannot be read, with its E0901 added to `diagnostics`.
fn load(
    map: &mut SourceMap,
    path: &Path,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<skel_diagnostics::FileId> {
    let bytes = match read(path) {
        Ok(bytes) => bytes,
        Err(e) => {
            let name = path.display().to_string();
            let message = format!("cannot read `{name}`: {e}");
            diagnostics.push(map.file_error(name, message));
            return None;
        }
    };
    let file = map.next_id();
    let (text, decoded) = skel_syntax::decode(&bytes, file);
    diagnostics.extend(decoded);
    Some(map.add(path.display().to_string(), text.into_owned()))
}

/// Why `name` cannot be the stem of the files written (`NAME.skel`, `NAME.coords`,
/// `NAME.frames.json`) inside the output folder, if it cannot: it must stay a plain file
/// name in that folder, visible, and short enough for every file system.
fn name_problem(name: &str) -> Option<&'static str> {
    if name.is_empty() {
        Some("it is empty")
    } else if name.contains(['/', '\\']) {
        Some("a path separator would write outside the folder, or into another one")
    } else if name == "." || name == ".." {
        Some("it names a folder, not a file")
    } else if name.starts_with('.') {
        Some("the files would be hidden (their names would start with `.`)")
    } else if name.chars().any(char::is_control) {
        Some("it holds a control character")
    } else if name.len() + ".frames.json".len() > 255 {
        Some("it is too long for a file name (at most 243 bytes)")
    } else {
        None
    }
}

/// Runs `skelsim import`; returns the exit code. Diagnostics and messages go to `err`.
pub fn run(command: &ImportCommand, err: &mut dyn Write) -> i32 {
    let Some(kind) = kind(&command.input) else {
        let _ = writeln!(
            err,
            "error: `{}` is neither an .asf nor a .bvh file",
            command.input.display()
        );
        return exit::USAGE_OR_IO;
    };
    if kind == Kind::Bvh && command.motion.is_some() {
        let _ = writeln!(
            err,
            "error: --motion is for an .asf's .amc; a .bvh holds its own motion"
        );
        return exit::USAGE_OR_IO;
    }
    if !(command.scale.is_finite() && command.scale > 0.0) {
        let _ = writeln!(err, "error: --scale must be a positive number");
        return exit::USAGE_OR_IO;
    }
    let name = command.name.clone().unwrap_or_else(|| {
        command
            .input
            .file_stem()
            .map_or("figure".to_string(), |s| s.to_string_lossy().into_owned())
    });
    if let Some(why) = name_problem(&name) {
        let whose = if command.name.is_some() {
            "--name"
        } else {
            "the input's name (its stem)"
        };
        let _ = writeln!(
            err,
            "error: {whose} `{}` cannot name the files written into `{}`: {why}\n\
             help: give a plain name, such as --name figure: letters, digits, `-` and `_`",
            name.escape_debug(),
            command.output.display()
        );
        return exit::USAGE_OR_IO;
    }
    let mut map = SourceMap::new();
    let mut diagnostics = Vec::new();
    let report = |map: &SourceMap, diagnostics: &[Diagnostic], err: &mut dyn Write| {
        let _ =
            err.write_all(skel_report::render(diagnostics, map, command.message_format).as_bytes());
    };
    let Some(input) = load(&mut map, &command.input, &mut diagnostics) else {
        report(&map, &diagnostics, err);
        return exit::USAGE_OR_IO;
    };
    let motion = match &command.motion {
        None => None,
        Some(path) => match load(&mut map, path, &mut diagnostics) {
            Some(f) => Some(f),
            None => {
                report(&map, &diagnostics, err);
                return exit::USAGE_OR_IO;
            }
        },
    };
    let dir = &command.output;
    let skel_path = dir.join(format!("{name}.skel"));
    let coords_path = dir.join(format!("{name}.coords"));
    let frames_path = dir.join(format!("{name}.frames.json"));
    let mut inputs = vec![Role::new("the input", &command.input)];
    if let Some(motion) = &command.motion {
        inputs.push(Role::new("the motion", motion));
    }
    let outputs = [
        Role::new("-o", &skel_path),
        Role::new("-o", &coords_path),
        Role::new("-o", &frames_path),
    ];
    if !outputs_are_safe(&inputs, &outputs, err) {
        return exit::USAGE_OR_IO;
    }
    // The written texts get ids of their own, so that a diagnostic about them (an importer
    // bug) renders with their names.
    let options = ImportOptions {
        scale: command.scale,
        amc_fps: command.amc_fps,
        skel_file: skel_diagnostics::FileId(map.next_id().0),
        coords_file: skel_diagnostics::FileId(map.next_id().0 + 1),
        ..ImportOptions::default()
    };
    let imported = {
        let source = Input::new(map.text(input), input);
        match kind {
            Kind::Asf => skel_import::import_asf(
                source,
                motion.map(|m| Input::new(map.text(m), m)),
                &name,
                &options,
            ),
            Kind::Bvh => skel_import::import_bvh(source, &name, &options),
        }
    };
    map.add(skel_path.display().to_string(), imported.skel_text.clone());
    map.add(
        coords_path.display().to_string(),
        imported.coords_text.clone(),
    );
    diagnostics.extend(imported.diagnostics.iter().cloned());
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    if diagnostics.iter().any(Diagnostic::is_error) {
        report(&map, &diagnostics, err);
        // Under `--message-format json` the document is the only thing written.
        if !matches!(command.message_format, Format::Json) {
            let _ = writeln!(
                err,
                "error: `{}` has errors: nothing was written",
                command.input.display()
            );
        }
        return exit::PROBLEMS;
    }
    let frames = imported.frames.as_ref().map(|_| frames_path.as_path());
    if let Err(e) = write_outputs(&imported, &skel_path, &coords_path, frames) {
        let name = dir.display().to_string();
        let message = format!("cannot write into `{name}`: {e}");
        diagnostics.push(map.file_error(name, message));
        report(&map, &diagnostics, err);
        return exit::USAGE_OR_IO;
    }
    report(&map, &diagnostics, err);
    if matches!(command.message_format, Format::Human { .. }) {
        let joints = skel_diagnostics::count(imported.figure.len(), "joint");
        let _ = match &imported.frames {
            Some(f) => writeln!(
                err,
                "wrote {}, {} and {} ({joints}, {})",
                skel_path.display(),
                coords_path.display(),
                frames_path.display(),
                skel_diagnostics::count(f.frames.len(), "frame")
            ),
            None => writeln!(
                err,
                "wrote {} and {} ({joints})",
                skel_path.display(),
                coords_path.display()
            ),
        };
    }
    exit::OK
}

/// Writes every output to a temporary file first and renames them only when all are written,
/// so an error leaves none of them changed.
fn write_outputs(
    imported: &Imported,
    skel: &Path,
    coords: &Path,
    frames: Option<&Path>,
) -> std::io::Result<()> {
    std::fs::create_dir_all(skel.parent().unwrap_or(Path::new(".")))?;
    let mut files = Vec::new();
    for (path, text) in [(skel, &imported.skel_text), (coords, &imported.coords_text)] {
        let mut file = AtomicFile::create(path)?;
        file.write_all(text.as_bytes())?;
        files.push(file);
    }
    if let (Some(path), Some(f)) = (frames, &imported.frames) {
        let file = AtomicFile::create(path)?;
        let mut out = std::io::BufWriter::new(file);
        serde_json::to_writer(&mut out, f).map_err(std::io::Error::other)?;
        out.write_all(b"\n")?;
        files.push(out.into_inner().map_err(|e| e.into_error())?);
    }
    for file in files {
        file.commit()?;
    }
    Ok(())
}
