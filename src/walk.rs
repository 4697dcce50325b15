//! `skelsim walk`: the walk motor program on a figure, its frames, and optionally the player
//! page and a trace picture like the paper's Figure 5 (docs/walking.md).

use crate::files::{outputs_are_safe, roles, Role};
use crate::play::{OpenBrowser, PlayCommand};
use crate::render::{Mode, RenderCommand, Views};
use crate::sim::{FramesFormat, RunCommand};
use skel_report::Format;
use std::io::Write;
use std::path::PathBuf;

#[derive(Clone, Debug)]
pub struct WalkCommand {
    pub figure: PathBuf,
    pub coords: Option<PathBuf>,
    pub output: PathBuf,
    /// `walk` (a biped) or `tripod` (six legs); `None` picks `tripod` when the figure's name
    /// or path has `dragon` in it (the bundled six-legged figure), `walk` for any other.
    pub program: Option<String>,
    pub steps: u32,
    pub stride: Option<f64>,
    pub cadence: Option<f64>,
    pub fps: f64,
    /// Frames in all (stretches the walk's timing to fit), as the paper's 88.
    pub frames: Option<u32>,
    /// Degrees to turn each step, + to the left.
    pub turn: Option<f64>,
    /// A point to walk to: (to the left, ahead) of the start, in the figure's units.
    pub to: Option<(f64, f64)>,
    pub player: Option<PathBuf>,
    pub trace: Option<PathBuf>,
    pub strict: bool,
    /// The most frames, the initial pose included (E0409 before planning if more).
    pub max_frames: u64,
    pub message_format: Format,
}

/// The script line a command asks for.
pub fn script(command: &WalkCommand, program: &str) -> String {
    let mut s = format!("{program} steps {} fps {}", command.steps, command.fps);
    if let Some(v) = command.stride {
        s.push_str(&format!(" stride {v}"));
    }
    if let Some(v) = command.cadence {
        s.push_str(&format!(" cadence {v}"));
    }
    if let Some(v) = command.turn {
        s.push_str(&format!(" turn {v}"));
    }
    if let Some((x, z)) = command.to {
        s.push_str(&format!(" to_x {x} to_z {z}"));
    }
    // `over N` is N frames after the initial pose; `--frames N` counts the initial pose too.
    if let Some(n) = command.frames {
        s.push_str(&format!(" over {}", n.saturating_sub(1).max(1)));
    }
    s.push('\n');
    s
}

pub fn run(command: &WalkCommand, err: &mut dyn Write) -> i32 {
    let inputs = crate::files::figure_files(&command.figure, command.coords.as_deref());
    let mut outputs = vec![Role::new("-o", &command.output)];
    if let Some(player) = &command.player {
        outputs.push(Role::new("--player", player));
    }
    if let Some(trace) = &command.trace {
        outputs.push(Role::new("--trace", trace));
    }
    if !outputs_are_safe(&roles(&inputs), &outputs, err) {
        return crate::exit::USAGE_OR_IO;
    }
    // Every output is checked before the walk runs: a bad one would otherwise fail after
    // the frames were written.
    if let Some(trace) = &command.trace {
        let kind = trace
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if !matches!(kind.as_deref(), Some("svg" | "png")) {
            let _ = writeln!(
                err,
                "error: --trace `{}` must be an .svg or a .png picture; nothing was run",
                trace.display()
            );
            return crate::exit::USAGE_OR_IO;
        }
    }
    let program = command.program.clone().unwrap_or_else(|| {
        let name = command.figure.to_string_lossy();
        if name.contains("dragon") {
            "tripod".to_string()
        } else {
            "walk".to_string()
        }
    });
    let text = script(command, &program);
    let run = RunCommand {
        figure: command.figure.clone(),
        coords: command.coords.clone(),
        script: PathBuf::from(format!("<{program}>")),
        script_text: Some(text),
        output: Some(command.output.clone()),
        frames_format: FramesFormat::Json,
        fps: command.fps,
        strict: command.strict,
        deny_warnings: false,
        max_frames: command.max_frames,
        message_format: command.message_format,
        progress: false,
    };
    let code = crate::sim::run(&run, err);
    if code != 0 {
        return code;
    }
    if let Some(trace) = &command.trace {
        let render = RenderCommand {
            input: command.output.clone(),
            coords: None,
            output: trace.clone(),
            mode: Mode::Trace { every: 4 },
            views: Views::One(skel_render::View::Side),
            width: 1600,
            height: 500,
            style: skel_render::Style::default(),
            fps: None,
            each_format: "svg".to_string(),
            progress: false,
        };
        let code = crate::render::run(&render, err);
        if code != 0 {
            return code;
        }
    }
    if let Some(player) = &command.player {
        let play = PlayCommand {
            input: command.output.clone(),
            output: Some(player.clone()),
            serve: false,
            port: 0,
            open_browser: OpenBrowser::No,
        };
        let mut out = std::io::sink();
        return crate::play::run(&play, &mut out, err);
    }
    0
}
