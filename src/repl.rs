//! `skelsim repl`: move a figure by hand, one command at a time (the paper's interactive
//! interface), with the script language plus commands to look, undo and save.
//!
//! On a terminal it prompts and keeps a line history (rustyline). With standard input
//! redirected from a file it behaves like a script, as the paper's "input may be redirected
//! to disk": the whole input is checked before anything runs, and an error anywhere stops it
//! with every problem reported and nothing done.

use crate::exit;
use crate::files::{check_outputs, outputs_are_safe, roles, AtomicFile, Role};
use crate::sim::load_figure;
use skel_diagnostics::{Code, Diagnostic, FileId};
use skel_frames::JsonFrames;
use skel_model::{AngleRange, Figure};
use skel_report::{Format, SourceMap};
use skel_sim::{FrameSink, Op, Pose, Processor, Program, RunOptions, ScriptOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug)]
pub struct ReplCommand {
    pub figure: PathBuf,
    pub coords: Option<PathBuf>,
    pub strict: bool,
    /// Frames written here when the session ends.
    pub output: Option<PathBuf>,
    pub fps: f64,
    pub color: bool,
}

/// The commands the prompt adds to the script language.
const COMMANDS: &[(&str, &str)] = &[
    ("show JOINT", "a joint's position, axes, angles and limits"),
    ("undo", "take back the last statement"),
    (
        "frames",
        "list the frames so far and the statements that made them",
    ),
    ("save FILE.moves", "save the statements so far as a script"),
    (
        "write FILE.json",
        "write the frames so far (skel-frames JSON)",
    ),
    ("joints", "list the figure's joints and their axes"),
    ("help", "this list"),
    ("quit", "end the session (also end of input)"),
];

/// One statement that ran: its text and the frames it made.
struct Entry {
    text: String,
    /// The pose before it, for undo.
    before: Pose,
    /// Index of its first frame.
    first_frame: usize,
}

struct Session<'a> {
    sim: Processor,
    frames: Vec<Pose>,
    history: Vec<Entry>,
    strict: bool,
    fps: f64,
    /// The prompt's replies (frames made, `show`, `frames`…).
    out: &'a mut dyn Write,
    /// Diagnostics, as in every command (docs/diagnostics.md, "Which stream").
    err: &'a mut dyn Write,
    format: Format,
    /// The figure's files, which `save` and `write` must not overwrite.
    inputs: Vec<(&'static str, PathBuf)>,
}

/// Runs the prompt; returns the exit code.
pub fn run(command: &ReplCommand, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let inputs = crate::files::figure_files(&command.figure, command.coords.as_deref());
    if let Some(output) = &command.output {
        if !outputs_are_safe(&roles(&inputs), &[Role::new("-o", output)], err) {
            return exit::USAGE_OR_IO;
        }
    }
    let mut map = SourceMap::new();
    let loaded = match load_figure(&mut map, &command.figure, command.coords.as_deref()) {
        Ok(l) => l,
        Err(message) => {
            let _ = writeln!(err, "error: {message}");
            return exit::USAGE_OR_IO;
        }
    };
    let format = Format::Human {
        color: command.color,
    };
    if loaded.checked.has_errors() {
        let _ = err
            .write_all(skel_report::render(&loaded.checked.diagnostics, &map, format).as_bytes());
        return exit::PROBLEMS;
    }
    let sim = match Processor::new(loaded.checked.figure.clone()) {
        Ok(s) => s,
        Err(e) => {
            let _ = writeln!(err, "error: the figure cannot move: {e:?}");
            return exit::PROBLEMS;
        }
    };
    let frames = vec![sim.pose().clone()];
    let mut session = Session {
        sim,
        frames,
        history: Vec::new(),
        strict: command.strict,
        fps: command.fps,
        out,
        err,
        format,
        inputs,
    };
    use std::io::IsTerminal;
    let code = if std::io::stdin().is_terminal() {
        session.interactive(&mut map, &loaded.name)
    } else {
        let mut input = Vec::new();
        if let Err(e) = std::io::Read::read_to_end(&mut std::io::stdin(), &mut input) {
            let _ = writeln!(session.err, "error[E0901]: cannot read standard input: {e}");
            return exit::USAGE_OR_IO;
        }
        session.script(&mut map, &input)
    };
    match &command.output {
        Some(path) if code == exit::OK => {
            if let Err(e) = session.write_frames(path) {
                let _ = writeln!(
                    session.err,
                    "error[E0901]: cannot write `{}`: {e}",
                    path.display()
                );
                return exit::USAGE_OR_IO;
            }
        }
        // Frames of a session that did not do what it was told would look like its result.
        Some(path) => {
            let _ = writeln!(
                session.err,
                "error: a request was refused, so `{}` was not written",
                path.display()
            );
        }
        None => {}
    }
    code
}

/// A line that is a command of the prompt rather than a statement: its words.
fn prompt_command(line: &str) -> Option<Vec<&str>> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let first = *words.first()?;
    COMMANDS
        .iter()
        .any(|(usage, _)| usage.split(' ').next() == Some(first))
        .then_some(words)
}

impl Session<'_> {
    fn interactive(&mut self, map: &mut SourceMap, figure_name: &str) -> i32 {
        let mut editor = match rustyline::DefaultEditor::new() {
            Ok(e) => e,
            Err(e) => {
                let _ = writeln!(self.err, "error: cannot start the line editor: {e}");
                return exit::USAGE_OR_IO;
            }
        };
        let _ = writeln!(
            self.out,
            "skelsim repl: `{figure_name}`, {} joints. Type `help` for commands, `quit` to leave.",
            self.sim.figure().len()
        );
        let mut pending = String::new();
        let mut line_no = 0;
        loop {
            let prompt = if pending.is_empty() {
                "skel> "
            } else {
                "...> "
            };
            let line = match editor.readline(prompt) {
                Ok(l) => l,
                Err(rustyline::error::ReadlineError::Interrupted) => {
                    pending.clear();
                    continue;
                }
                Err(_) => break,
            };
            let _ = editor.add_history_entry(line.as_str());
            line_no += 1;
            if pending.is_empty() {
                if let Some(words) = prompt_command(&line) {
                    if !self.command(&words) {
                        break;
                    }
                    continue;
                }
            }
            pending.push_str(&line);
            pending.push('\n');
            // A block goes on until its `end`.
            let parsed = skel_syntax::parse_moves(&pending, FileId(0));
            if parsed
                .diagnostics
                .iter()
                .any(|d| d.code == Code::UnclosedBlock)
            {
                continue;
            }
            let text = std::mem::take(&mut pending);
            // Each input is a file of its own in the session's map, beside the figure's
            // files, so that a diagnostic can point into both.
            let file = map.next_id();
            let name = format!("<input {line_no}>");
            let (program, diagnostics) = crate::sim::check_script_bytes(
                map,
                &name,
                text.as_bytes(),
                self.sim.figure(),
                ScriptOptions::default(),
            );
            if !diagnostics.is_empty() {
                let _ = self
                    .err
                    .write_all(skel_report::render(&diagnostics, map, self.format).as_bytes());
            }
            if diagnostics.iter().any(Diagnostic::is_error) {
                continue;
            }
            let tree = skel_syntax::parse_moves(&text, file).tree;
            for (op, &id) in program.ops.iter().zip(&tree.top) {
                let span = tree.stmt(id).span;
                self.statement(op, &text[span.range()], map);
            }
        }
        exit::OK
    }

    /// Standard input from a file: check everything, then run it in order.
    fn script(&mut self, map: &mut SourceMap, input: &[u8]) -> i32 {
        let file = map.next_id();
        let (text, mut diagnostics) = skel_syntax::decode(input, file);
        map.add("<stdin>", text.as_ref());
        // The prompt's own commands are blanked out (keeping offsets) for the script
        // checker, and run in their place.
        let mut script = String::with_capacity(text.len());
        let mut commands: Vec<(usize, String)> = Vec::new();
        let mut offset = 0;
        for line in text.split_inclusive('\n') {
            if prompt_command(line).is_some() && !in_block(&script) {
                commands.push((offset, line.trim().to_string()));
                script.extend(line.chars().map(|c| if c == '\n' { '\n' } else { ' ' }));
            } else {
                script.push_str(line);
            }
            offset += line.len();
        }
        let (program, mut found) =
            skel_sim::check_moves(&script, file, self.sim.figure(), ScriptOptions::default());
        diagnostics.append(&mut found);
        for (at, line) in &commands {
            let words: Vec<&str> = line.split_whitespace().collect();
            if let Some((code, problem)) = self.command_problem(&words) {
                diagnostics.push(Diagnostic::new(
                    code,
                    problem,
                    skel_diagnostics::Label::new(
                        skel_diagnostics::Span::new(file, *at..*at + line.len()),
                        "this command",
                    ),
                ));
            }
        }
        skel_diagnostics::sort_diagnostics(&mut diagnostics);
        if !diagnostics.is_empty() {
            let _ = self
                .err
                .write_all(skel_report::render(&diagnostics, map, self.format).as_bytes());
        }
        if diagnostics.iter().any(Diagnostic::is_error) {
            let _ = writeln!(self.err, "error: the input has errors: nothing was run");
            return exit::PROBLEMS;
        }
        let tree = skel_syntax::parse_moves(&script, file).tree;
        let mut next_command = 0;
        let mut failed = false;
        for (op, &id) in program.ops.iter().zip(&tree.top) {
            let span = tree.stmt(id).span;
            while next_command < commands.len() && commands[next_command].0 < span.start as usize {
                let words: Vec<String> = commands[next_command]
                    .1
                    .split_whitespace()
                    .map(String::from)
                    .collect();
                let words: Vec<&str> = words.iter().map(String::as_str).collect();
                if !self.command(&words) {
                    return exit::OK;
                }
                next_command += 1;
            }
            failed |= self.statement(op, &script[span.range()], map);
        }
        for (_, line) in &commands[next_command..] {
            let words: Vec<&str> = line.split_whitespace().collect();
            if !self.command(&words) {
                break;
            }
        }
        if failed {
            exit::PROBLEMS
        } else {
            exit::OK
        }
    }

    /// Runs one checked statement; `true` if it had errors. A statement with errors (a limit
    /// under `--strict`) is taken back whole: the pose and frames are as before it, and it is
    /// not in the history, so `save` writes a script that replays to the session's frames.
    fn statement(&mut self, op: &Op, text: &str, map: &SourceMap) -> bool {
        let before = self.sim.pose().clone();
        let first_frame = self.frames.len();
        let program = Program {
            ops: vec![op.clone()],
            frames: skel_sim::script::frames_of(std::slice::from_ref(op)),
        };
        let options = RunOptions {
            strict: self.strict,
            initial_frame: false,
        };
        let diagnostics = skel_sim::run_program(
            &program,
            &mut self.sim,
            options,
            &mut self.frames,
            &mut |_, _| {},
        )
        .expect("frames in memory cannot fail");
        if !diagnostics.is_empty() {
            let _ = self
                .err
                .write_all(skel_report::render(&diagnostics, map, self.format).as_bytes());
        }
        let first_line = text.lines().next().unwrap_or("").trim();
        if diagnostics.iter().any(Diagnostic::is_error) {
            self.sim.restore(&before);
            self.frames.truncate(first_frame);
            let _ = writeln!(self.out, "refused, nothing done: {first_line}");
            return true;
        }
        let made = self.frames.len() - first_frame;
        let _ = writeln!(
            self.out,
            "{}{}: {}",
            if made > 1 {
                format!("frames {first_frame}–")
            } else {
                "frame ".to_string()
            },
            self.frames.len() - 1,
            first_line
        );
        self.history.push(Entry {
            text: text.to_string(),
            before,
            first_frame,
        });
        false
    }

    /// What is wrong with a prompt command, if anything (for checking ahead).
    fn command_problem(&self, words: &[&str]) -> Option<(Code, String)> {
        let usage = |message: String| Some((Code::MalformedRequest, message));
        match words {
            ["show", joint] => {
                let figure = self.sim.figure();
                figure.joint(joint).is_none().then(|| {
                    let suggestion = skel_model::suggest::Suggester::new(figure.names.iter())
                        .suggest(joint)
                        .map(|s| format!(" (did you mean `{s}`?)"))
                        .unwrap_or_default();
                    (
                        Code::UnknownJoint,
                        format!("the figure has no joint `{joint}`{suggestion}"),
                    )
                })
            }
            ["show", ..] => usage("`show` takes one joint".into()),
            ["save" | "write", _] => None,
            ["save" | "write", ..] => usage(format!("`{}` takes one file name", words[0])),
            [_] => None,
            _ => usage(format!("`{}` takes nothing after it", words[0])),
        }
    }

    /// Runs a prompt command; `false` to end the session.
    fn command(&mut self, words: &[&str]) -> bool {
        if let Some((_, problem)) = self.command_problem(words) {
            let _ = writeln!(self.out, "error: {problem}");
            return true;
        }
        match words[0] {
            "quit" => return false,
            "help" => {
                let _ = writeln!(self.out, "Statements (as in .moves scripts):\n  bend JOINT AXIS ANGLE [over N]\n  pivot JOINT about PIVOT... AXIS ANGLE [over N]\n  together [over N] ... end   repeat N ... end\n  frame [N]   reset   kneebend depth D [lean L] [over N]\nCommands:");
                for (usage, what) in COMMANDS {
                    let _ = writeln!(self.out, "  {usage:<16} {what}");
                }
            }
            "show" => {
                let text = show(
                    &self.sim,
                    self.sim.figure().joint(words[1]).expect("checked"),
                );
                let _ = self.out.write_all(text.as_bytes());
            }
            "joints" => {
                let figure = self.sim.figure();
                for j in 0..figure.len() as u32 {
                    let axes: Vec<String> = figure.axes[j as usize]
                        .iter()
                        .map(|d| d.axis.to_string())
                        .collect();
                    let _ = writeln!(
                        self.out,
                        "{}{} {}",
                        "  ".repeat(figure.depth[j as usize] as usize),
                        figure.name(j),
                        if axes.is_empty() {
                            "(rigid)".to_string()
                        } else {
                            axes.join(" ")
                        }
                    );
                }
            }
            "undo" => match self.history.pop() {
                Some(entry) => {
                    self.sim.restore(&entry.before);
                    self.frames.truncate(entry.first_frame);
                    let _ = writeln!(
                        self.out,
                        "undid: {}",
                        entry.text.lines().next().unwrap_or("").trim()
                    );
                }
                None => {
                    let _ = writeln!(self.out, "nothing to undo");
                }
            },
            "frames" => {
                let _ = writeln!(self.out, "frame 0: the initial pose");
                for (i, entry) in self.history.iter().enumerate() {
                    let end = self
                        .history
                        .get(i + 1)
                        .map_or(self.frames.len(), |e| e.first_frame);
                    let range = if end - entry.first_frame > 1 {
                        format!("frames {}–{}", entry.first_frame, end - 1)
                    } else {
                        format!("frame {}", entry.first_frame)
                    };
                    let _ = writeln!(
                        self.out,
                        "{range}: {}",
                        entry.text.lines().next().unwrap_or("").trim()
                    );
                }
            }
            "save" => {
                let mut text = String::from("/* saved by skelsim repl */\n");
                for entry in &self.history {
                    text.push_str(entry.text.trim_end());
                    text.push('\n');
                }
                let result = self.safe_output(words[1]).and_then(|()| {
                    crate::files::write_atomically(Path::new(words[1]), text.as_bytes())
                });
                let _ = match result {
                    Ok(()) => writeln!(
                        self.out,
                        "saved {} to {}",
                        skel_diagnostics::count(self.history.len(), "statement"),
                        words[1]
                    ),
                    Err(e) => writeln!(self.out, "error: cannot write `{}`: {e}", words[1]),
                };
            }
            "write" => {
                let written = self
                    .safe_output(words[1])
                    .and_then(|()| self.write_frames(Path::new(words[1])));
                let _ = match written {
                    Ok(()) => writeln!(
                        self.out,
                        "wrote {} to {}",
                        skel_diagnostics::count(self.frames.len(), "frame"),
                        words[1]
                    ),
                    Err(e) => writeln!(self.out, "error: cannot write `{}`: {e}", words[1]),
                };
            }
            _ => unreachable!("prompt_command knows only these"),
        }
        true
    }

    /// `Err` if writing `path` would overwrite one of the figure's files.
    fn safe_output(&self, path: &str) -> std::io::Result<()> {
        let output = [Role::new("the file to write", Path::new(path))];
        check_outputs(&roles(&self.inputs), &output).map_err(std::io::Error::other)
    }

    fn write_frames(&self, path: &Path) -> std::io::Result<()> {
        let file = AtomicFile::create(path)?;
        let mut sink = JsonFrames::new(std::io::BufWriter::new(file), self.sim.figure(), self.fps)?;
        for pose in &self.frames {
            sink.frame(pose)?;
        }
        let file = sink.finish()?.into_inner().map_err(|e| e.into_error())?;
        file.commit()
    }
}

/// Whether the script so far ends inside a block (so a line in it is not a prompt command).
fn in_block(script: &str) -> bool {
    skel_syntax::parse_moves(script, FileId(0))
        .diagnostics
        .iter()
        .any(|d| d.code == Code::UnclosedBlock)
}

/// A joint's state, as `show` prints it.
pub fn show(sim: &Processor, joint: u32) -> String {
    let figure: &Figure = sim.figure();
    let p = sim.position(joint);
    let mut out = format!(
        "{}: at ({:.4}, {:.4}, {:.4})",
        figure.name(joint),
        p.x,
        p.y,
        p.z
    );
    match figure.parent(joint) {
        Some(parent) => out.push_str(&format!(", below {}", figure.name(parent))),
        None => out.push_str(", the top node"),
    }
    out.push('\n');
    let axes = sim.axes(joint);
    for (name, a) in ["x", "y", "z"].iter().zip(axes) {
        out.push_str(&format!(
            "  local {name} axis: ({:.4}, {:.4}, {:.4})\n",
            a.x, a.y, a.z
        ));
    }
    let decls: Vec<_> = figure.axes[joint as usize].iter().collect();
    if decls.is_empty() {
        out.push_str("  rigid: declares no axes\n");
    }
    for (decl, angle) in decls.iter().zip(sim.angles(joint)) {
        let range = match decl.range {
            AngleRange::Limited { min, max } => format!("limits {min} to {max}"),
            AngleRange::Free => "free".to_string(),
        };
        out.push_str(&format!(
            "  angle {}: {:.4}°  ({range})\n",
            decl.axis, angle
        ));
    }
    out
}
