//! `skelsim run`: check a movement script against a figure, run it, and write the frames.
//! Also the loading both `run` and `repl` share.

use crate::exit;
use crate::files::{outputs_are_safe, read, roles, AtomicFile, Role, COORDS_EXT};
use skel_diagnostics::{Diagnostic, Severity};
use skel_frames::{CsvFrames, JsonFrames};
use skel_model::Checked;
use skel_report::{Format, SourceMap};
use skel_sim::{FrameSink, Processor, Program, RunOptions, ScriptOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// How frames are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FramesFormat {
    /// `skel-frames` version 1 (docs/movement.md).
    Json,
    Csv,
}

#[derive(Clone, Debug)]
pub struct RunCommand {
    /// A `.skel` file, or the name of a bundled figure (`human`, `dragon`, `hand`).
    pub figure: PathBuf,
    pub coords: Option<PathBuf>,
    /// The script; `-` reads standard input.
    pub script: PathBuf,
    /// The script's text, when a program makes it (`skelsim walk`): then `script` is only
    /// the name diagnostics show, such as `<walk>`, and no file is read.
    pub script_text: Option<String>,
    /// Where the frames go; `-` is standard output; `None` checks (and runs) without
    /// writing anything.
    pub output: Option<PathBuf>,
    pub frames_format: FramesFormat,
    pub fps: f64,
    pub strict: bool,
    pub deny_warnings: bool,
    pub max_frames: u64,
    pub message_format: Format,
    /// Show a progress bar (on a terminal, for long runs).
    pub progress: bool,
}

/// A figure loaded for moving: its checked model (diagnostics included) and the names its
/// files were registered under.
pub struct LoadedFigure {
    pub checked: Checked,
    pub name: String,
}

/// Loads a figure by path or bundled name, with its coordinate file (`--coords`, or the
/// `.coords` beside it). `Err` is a message for problems with the command or the files
/// themselves (exit 2).
pub fn load_figure(
    map: &mut SourceMap,
    figure: &Path,
    coords: Option<&Path>,
) -> Result<LoadedFigure, String> {
    let bundled = crate::BUNDLED
        .iter()
        .find(|(name, _, _)| figure.as_os_str() == *name && !figure.exists());
    if let Some((name, skel, bundled_coords)) = bundled {
        let coords_bytes = match coords {
            Some(c) => Some((
                c.display().to_string(),
                read(c).map_err(|e| format!("cannot read `{}`: {e}", c.display()))?,
            )),
            None => Some((
                format!("<bundled>/{name}.coords"),
                bundled_coords.as_bytes().to_vec(),
            )),
        };
        let skel_name = format!("<bundled>/{name}.skel");
        let checked = crate::check::check_texts(
            map,
            &skel_name,
            skel.as_bytes(),
            coords_bytes
                .as_ref()
                .map(|(n, b)| (n.as_str(), b.as_slice())),
        );
        return Ok(LoadedFigure {
            checked,
            name: skel_name,
        });
    }
    let skel_bytes = read(figure).map_err(|e| {
        let names: Vec<&str> = crate::BUNDLED.iter().map(|b| b.0).collect();
        format!(
            "cannot read `{}`: {e} (a figure is a .skel file or a bundled one: {})",
            figure.display(),
            names.join(", ")
        )
    })?;
    let coords_path = match coords {
        Some(c) => c.to_path_buf(),
        None => figure.with_extension(COORDS_EXT),
    };
    if !coords_path.is_file() {
        return Err(format!(
            "`{}` has no coordinates: `{}` does not exist (name another with --coords)",
            figure.display(),
            coords_path.display()
        ));
    }
    let coords_bytes =
        read(&coords_path).map_err(|e| format!("cannot read `{}`: {e}", coords_path.display()))?;
    let name = figure.display().to_string();
    let checked = crate::check::check_texts(
        map,
        &name,
        &skel_bytes,
        Some((&coords_path.display().to_string(), &coords_bytes)),
    );
    Ok(LoadedFigure { checked, name })
}

/// Loads a figure ([`load_figure`]) for a command that only reads it (render, analyze):
/// its name and checked figure, or the exit code and message (2 for the files, 1 with the
/// figure's errors in short form).
pub fn load_valid_figure(
    figure: &Path,
    coords: Option<&Path>,
) -> Result<(String, skel_model::Figure), (i32, String)> {
    let mut map = SourceMap::new();
    let loaded =
        load_figure(&mut map, figure, coords).map_err(|m| (crate::exit::USAGE_OR_IO, m))?;
    if loaded.checked.has_errors() {
        let text = skel_report::render(
            &loaded.checked.diagnostics,
            &map,
            skel_report::Format::Short,
        );
        return Err((
            crate::exit::PROBLEMS,
            format!("`{}` has errors:\n{}", loaded.name, text.trim_end()),
        ));
    }
    Ok((loaded.name, loaded.checked.figure))
}

/// Decodes, registers and checks a script against a figure.
pub fn check_script_bytes(
    map: &mut SourceMap,
    name: &str,
    bytes: &[u8],
    figure: &skel_model::Figure,
    options: ScriptOptions,
) -> (Program, Vec<Diagnostic>) {
    let file = map.next_id();
    let (text, mut decode_diagnostics) = skel_syntax::decode(bytes, file);
    map.add(name, text.as_ref());
    let (program, mut diagnostics) = skel_sim::check_moves(&text, file, figure, options);
    diagnostics.append(&mut decode_diagnostics);
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    (program, diagnostics)
}

/// Runs `skelsim run`; returns the exit code. Diagnostics and messages go to `err` (the
/// frames may be going to standard output).
pub fn run(command: &RunCommand, err: &mut dyn Write) -> i32 {
    if let Some(output) = &command.output {
        let mut inputs = crate::files::figure_files(&command.figure, command.coords.as_deref());
        if command.script_text.is_none() {
            inputs.push(("the script", command.script.clone()));
        }
        let outputs = [Role::new("-o", output)];
        if !outputs_are_safe(&roles(&inputs), &outputs, err) {
            return exit::USAGE_OR_IO;
        }
    }
    let mut map = SourceMap::new();
    // Under `--message-format json` the document is the only thing written.
    let plain_text = !matches!(command.message_format, Format::Json);
    let loaded = match load_figure(&mut map, &command.figure, command.coords.as_deref()) {
        Ok(l) => l,
        Err(message) => {
            let mut file_error = [map.file_error(command.figure.display().to_string(), message)];
            report(command, &map, &mut file_error, err);
            return exit::USAGE_OR_IO;
        }
    };
    let mut diagnostics = loaded.checked.diagnostics.clone();
    if loaded.checked.has_errors() {
        report(command, &map, &mut diagnostics, err);
        if plain_text {
            let _ = writeln!(err, "error: `{}` has errors: nothing was run", loaded.name);
        }
        return exit::PROBLEMS;
    }
    let script_bytes = match command
        .script_text
        .as_ref()
        .map(|t| Ok(t.as_bytes().to_vec()))
        .unwrap_or_else(|| read(&command.script))
    {
        Ok(b) => b,
        Err(e) => {
            let name = command.script.display().to_string();
            diagnostics.push(map.file_error(&name, format!("cannot read `{name}`: {e}")));
            report(command, &map, &mut diagnostics, err);
            return exit::USAGE_OR_IO;
        }
    };
    let script_name = if command.script.as_os_str() == "-" {
        "<stdin>".to_string()
    } else {
        command.script.display().to_string()
    };
    let figure = &loaded.checked.figure;
    let (program, script_diagnostics) = check_script_bytes(
        &mut map,
        &script_name,
        &script_bytes,
        figure,
        ScriptOptions {
            max_frames: command.max_frames,
        },
    );
    diagnostics.extend(script_diagnostics);
    if diagnostics.iter().any(Diagnostic::is_error) {
        report(command, &map, &mut diagnostics, err);
        if plain_text {
            let _ = writeln!(err, "error: the script has errors: nothing was run");
        }
        return exit::PROBLEMS;
    }
    let mut sim = match Processor::new(figure.clone()) {
        Ok(s) => s,
        Err(refusal) => {
            let _ = writeln!(err, "error: the figure cannot move: {refusal:?}");
            return exit::PROBLEMS;
        }
    };
    let result = match &command.output {
        None => write_frames(command, &program, &mut sim, std::io::sink()).map(|(d, _)| d),
        Some(path) if path.as_os_str() == "-" => {
            let stdout = std::io::stdout();
            let lock = std::io::BufWriter::new(stdout.lock());
            write_frames(command, &program, &mut sim, lock).map(|(d, _)| d)
        }
        Some(path) => AtomicFile::create(path).and_then(|file| {
            let (d, writer) =
                write_frames(command, &program, &mut sim, std::io::BufWriter::new(file))?;
            let file = writer.into_inner().map_err(|e| e.into_error())?;
            // Only a clean run replaces the output.
            let clean =
                !d.iter().any(Diagnostic::is_error) && (!command.deny_warnings || d.is_empty());
            if clean {
                file.commit()?;
            }
            Ok(d)
        }),
    };
    let runtime = match result {
        Ok(d) => d,
        Err(e) => {
            let target = command.output.as_deref().unwrap_or(Path::new("-"));
            let name = target.display().to_string();
            diagnostics.push(map.file_error(&name, format!("cannot write `{name}`: {e}")));
            report(command, &map, &mut diagnostics, err);
            return exit::USAGE_OR_IO;
        }
    };
    diagnostics.extend(runtime);
    let failed = report(command, &map, &mut diagnostics, err);
    let human = matches!(command.message_format, Format::Human { .. });
    match &command.output {
        _ if matches!(command.message_format, Format::Json) => {}
        Some(path) if failed && path.as_os_str() != "-" => {
            let _ = writeln!(
                err,
                "error: the run had errors: {} was not written",
                path.display()
            );
        }
        Some(path) if human && path.as_os_str() != "-" => {
            let _ = writeln!(
                err,
                "wrote {} of `{}` to {}",
                skel_diagnostics::count(program.frames, "frame"),
                loaded.name,
                path.display()
            );
        }
        None if human && !failed => {
            let _ = writeln!(
                err,
                "`{script_name}` checks and runs clean on `{}`: {}",
                loaded.name,
                skel_diagnostics::count(program.frames, "frame")
            );
        }
        _ => {}
    }
    if failed {
        return exit::PROBLEMS;
    }
    exit::OK
}

/// Prints diagnostics; `true` if any is an error (every one is, with `--deny-warnings`).
fn report(
    command: &RunCommand,
    map: &SourceMap,
    diagnostics: &mut [Diagnostic],
    err: &mut dyn Write,
) -> bool {
    if command.deny_warnings {
        for d in diagnostics.iter_mut() {
            d.severity = Severity::Error;
        }
    }
    let _ = err.write_all(skel_report::render(diagnostics, map, command.message_format).as_bytes());
    diagnostics.iter().any(Diagnostic::is_error)
}

/// Runs the program into a writer in the chosen format; the diagnostics of the run and the
/// writer back.
fn write_frames<W: Write>(
    command: &RunCommand,
    program: &Program,
    sim: &mut Processor,
    out: W,
) -> std::io::Result<(Vec<Diagnostic>, W)> {
    let figure = sim.figure().clone();
    let options = RunOptions {
        strict: command.strict,
        initial_frame: true,
    };
    let bar = crate::progress::Progress::new(
        command.progress && program.frames >= 2_000,
        program.frames,
        "running",
    );
    let mut progress = |done: u64, _total: u64| {
        if done % 256 == 0 {
            bar.set(done);
        }
    };
    let result = match command.frames_format {
        FramesFormat::Json => {
            let mut sink = JsonFrames::new(out, &figure, command.fps)?;
            let d = skel_sim::run_program(program, sim, options, &mut sink, &mut progress)?;
            (d, sink.finish()?)
        }
        FramesFormat::Csv => {
            let mut sink = CsvFrames::new(out, &figure)?;
            let d = skel_sim::run_program(
                program,
                sim,
                options,
                &mut sink as &mut dyn FrameSink,
                &mut progress,
            )?;
            (d, sink.finish()?)
        }
    };
    bar.finish();
    Ok(result)
}
