//! `skelsim walk`: the walk motor program on a figure, its frames, and optionally the player
//! page and a trace picture like the paper's Figure 5 (docs/walking.md).

use crate::files::{outputs_are_safe, roles, Role};
use crate::play::{OpenBrowser, PlayCommand};
use crate::render::{Mode, RenderCommand, Views};
use crate::sim::{FramesFormat, RunCommand};
use skel_model::{Figure, JointId};
use skel_report::{Format, SourceMap};
use skel_sim::motor::roles::{self, Roles};
use skel_sim::motor::ParamDefault;
use std::io::Write;
use std::path::PathBuf;

#[derive(Clone, Debug)]
pub struct WalkCommand {
    pub figure: PathBuf,
    pub coords: Option<PathBuf>,
    pub output: PathBuf,
    /// `walk` (a biped) or `tripod` (six legs); `None` picks it from the number of legs
    /// found in the figure's structure (`skel_sim::motor::roles`), never from its name.
    pub program: Option<String>,
    /// Print the roles found (legs, feet, pelvis, arms) instead of walking.
    pub roles: bool,
    pub steps: u32,
    pub stride: Option<f64>,
    pub cadence: Option<f64>,
    /// Figure units a second (sets stride and cadence).
    pub speed: Option<f64>,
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
    if let Some(v) = command.speed {
        s.push_str(&format!(" speed {v}"));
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

pub fn run(command: &WalkCommand, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    if command.roles {
        return match find_program(command, Some(out), err) {
            Ok(_) => crate::exit::OK,
            Err(code) => code,
        };
    }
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
    let program = match find_program(command, None, err) {
        Ok(p) => p,
        Err(code) => return code,
    };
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

/// The program to walk the figure with: `--program`, or the one its legs call for. Either
/// way the roles it needs must be there, so that a figure without them is refused with a
/// diagnostic in its own files (not in the generated script). With `table`, the roles
/// found are printed there too. A figure that does not load is left to `skelsim run`'s
/// reporting (`Ok` with the program asked for, or `walk`), except with `table`.
fn find_program(
    command: &WalkCommand,
    table: Option<&mut dyn Write>,
    err: &mut dyn Write,
) -> Result<String, i32> {
    let asked = command.program.clone();
    let mut map = SourceMap::new();
    let loaded = crate::sim::load_figure(&mut map, &command.figure, command.coords.as_deref());
    let loaded = match loaded {
        Ok(l) if !l.checked.has_errors() => l,
        Ok(l) if table.is_some() => {
            let text = skel_report::render(&l.checked.diagnostics, &map, command.message_format);
            let _ = write!(err, "{text}");
            let _ = writeln!(
                err,
                "error: `{}` has errors: no roles were looked for",
                l.name
            );
            return Err(crate::exit::PROBLEMS);
        }
        Err(message) if table.is_some() => {
            let _ = writeln!(err, "error: {message}");
            return Err(crate::exit::USAGE_OR_IO);
        }
        _ => return Ok(asked.unwrap_or_else(|| "walk".to_string())),
    };
    let figure = &loaded.checked.figure;
    let found = roles::find(figure);
    let verdict = program_for(figure, &found, asked);
    if let Some(out) = table {
        let gait = verdict.as_ref().ok().map(String::as_str);
        let _ = out.write_all(roles_table(&loaded.name, figure, &found, gait).as_bytes());
    }
    verdict.map_err(|refusal| {
        let text = skel_report::render(&[*refusal], &map, command.message_format);
        let _ = write!(err, "{text}");
        let _ = writeln!(
            err,
            "error: `{}` cannot be walked: nothing was run",
            loaded.name
        );
        crate::exit::PROBLEMS
    })
}

/// The program asked for, or the one for the number of legs found; refused unless every
/// role its defaults need is found (so that the refusal points at the figure). An unknown
/// program is the script checker's to refuse (E0407).
fn program_for(
    figure: &Figure,
    found: &Roles,
    asked: Option<String>,
) -> Result<String, Box<skel_diagnostics::Diagnostic>> {
    let program = match asked {
        Some(p) => p,
        None => found.program(figure)?.to_string(),
    };
    for param in skel_sim::motor::find(&program).map_or(&[][..], |spec| spec.params) {
        if let ParamDefault::Roles(find) = param.default {
            find(figure)?;
        }
    }
    Ok(program)
}

/// The roles found, as `skelsim walk --roles` prints them: the program that walks them (if
/// one does), one line per leg, the pelvis, one line per arm.
pub fn roles_table(name: &str, figure: &Figure, found: &Roles, program: Option<&str>) -> String {
    let joint = |j: Option<JointId>| j.map_or("-".to_string(), |j| figure.name(j).to_string());
    let gait = program.map_or("cannot walk".to_string(), |p| format!("`{p}`"));
    let mut text = format!(
        "`{name}`: {}: {gait} (the ground: y = {}, the lowest joint `{}`)\n",
        skel_diagnostics::count(found.legs.len() as u64, "leg"),
        skel_diagnostics::number(found.ground),
        joint(found.lowest)
    );
    if !found.legs.is_empty() {
        text.push_str(&columns(&leg_rows(figure, found)));
    }
    for n in &found.not_legs {
        text.push_str(&format!(
            "not a leg: `{}` to `{}`: {}\n",
            figure.name(n.top),
            figure.name(n.end),
            n.why
        ));
    }
    let unused = if found.pelvis.is_some() && gait == "`tripod`" {
        " (the tripod turns no pelvis)"
    } else {
        ""
    };
    text.push_str(&format!("pelvis: {}{unused}\n", joint(found.pelvis)));
    if found.arms.is_empty() {
        text.push_str("arms: -\n");
        return text;
    }
    let mut rows = vec![["arm", "side", "shoulder", "elbow"]
        .map(String::from)
        .to_vec()];
    for (i, a) in found.arms.iter().enumerate() {
        rows.push(vec![
            (i + 1).to_string(),
            a.side.word().to_string(),
            joint(Some(a.shoulder)),
            joint(Some(a.elbow)),
        ]);
    }
    text.push_str(&columns(&rows));
    text
}

/// One row per leg: side, place front to back, its joints, and for a hexapod its tripod
/// (A: left front, right middle, left hind; B: the others).
fn leg_rows(figure: &Figure, found: &Roles) -> Vec<Vec<String>> {
    let joint = |j: Option<JointId>| j.map_or("-".to_string(), |j| figure.name(j).to_string());
    let tripods = found.tripods(figure).is_ok();
    let mut head = [
        "leg", "side", "place", "hip", "knee", "ankle", "ball", "toe", "heel",
    ]
    .map(String::from)
    .to_vec();
    if tripods {
        head.push("tripod".to_string());
    }
    let per_side = found.per_side();
    let mut rows = vec![head];
    for (i, l) in found.legs.iter().enumerate() {
        let place = l.place(per_side);
        let place = place.split_once(' ').map_or("-", |(_, p)| p);
        let mut row = vec![
            (i + 1).to_string(),
            l.side.word().to_string(),
            place.to_string(),
        ];
        row.extend([l.leg.hip, l.leg.knee, l.leg.ankle].map(|j| joint(Some(j))));
        row.extend([l.leg.ball, l.leg.toe].map(joint));
        // A foot that rolls without a heel joint gets a heel point made from it.
        let made = l.leg.heel.is_none() && l.leg.ball.is_some() && l.leg.toe.is_some();
        row.push(if made {
            "(made)".to_string()
        } else {
            joint(l.leg.heel)
        });
        if tripods {
            row.push(["A", "B"][l.leg.group].to_string());
        }
        rows.push(row);
    }
    rows
}

/// Rows of cells as left-aligned columns two spaces apart.
fn columns(rows: &[Vec<String>]) -> String {
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let width: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut text = String::new();
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(c, s)| format!("{s:<w$}", w = width[c]))
            .collect();
        text.push_str(cells.join("  ").trim_end());
        text.push('\n');
    }
    text
}
