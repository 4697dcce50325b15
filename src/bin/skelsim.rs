//! `skelsim`: the skeleton animation system's command line: `check`, `run`, `repl`, `walk`,
//! `render`, `play`, `import` and `export`.

// A program: it prints and exits with a status (the libraries may not; Cargo.toml's lints).
#![allow(clippy::print_stdout, clippy::print_stderr, clippy::exit)]

use clap::{Parser, Subcommand, ValueEnum};
use skel::check::{CheckOptions, TreeKind};
use skel::repl::ReplCommand;
use skel::sim::{FramesFormat, RunCommand};
use skel_report::Format;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "skelsim",
    version,
    about = "Describe, check and animate articulated figures"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check skeletons (.skel) and their coordinate files (.coords), reporting every problem.
    ///
    /// With no paths, checks the bundled figures. A skeleton foo.skel is checked with
    /// foo.coords beside it, if there is one, unless --coords names another.
    /// Exit status: 0 no errors, 1 errors, 2 usage or I/O problems.
    Check {
        /// Skeleton files or folders (searched for .skel files as ripgrep searches: .gitignore
        /// honoured, hidden files, target/ and node_modules/ skipped); `-` reads stdin.
        paths: Vec<PathBuf>,
        /// The coordinate file to check the (single) skeleton against.
        #[arg(long, value_name = "FILE")]
        coords: Option<PathBuf>,
        /// Print the joint tree (`--tree`, `--tree joint`), or the paper's binary
        /// transformation tree with its extra nodes (`--tree binary`).
        #[arg(long, value_name = "KIND", num_args = 0..=1, require_equals = true, default_missing_value = "joint")]
        tree: Option<TreeArg>,
        /// How to print diagnostics.
        #[arg(long, value_name = "FORMAT", default_value = "human")]
        message_format: MessageFormat,
        /// Treat warnings as errors.
        #[arg(long)]
        deny_warnings: bool,
        /// When to colour human output.
        #[arg(long, value_name = "WHEN", default_value = "auto")]
        color: ColorChoice,
    },
    /// Run a movement script (.moves) on a figure and write the frames it makes.
    ///
    /// The script is checked against the figure before anything runs; frame 0 is the initial
    /// pose. The output is replaced only by a run without errors.
    /// Exit status: 0 done, 1 errors in the files or the run, 2 usage or I/O problems.
    Run {
        /// The figure: a .skel file (with the .coords beside it) or a bundled one: human,
        /// dragon, hand.
        figure: PathBuf,
        /// The movement script; `-` reads stdin.
        script: PathBuf,
        /// Where to write the frames; `-` is stdout.
        #[arg(short, long, value_name = "FILE", required_unless_present = "check")]
        output: Option<PathBuf>,
        /// Only check the script against the figure (and run it to find what only running
        /// finds); write nothing.
        #[arg(long)]
        check: bool,
        /// The figure's coordinate file, if not the .coords beside it.
        #[arg(long, value_name = "FILE")]
        coords: Option<PathBuf>,
        /// The frames' format: skel-frames JSON (docs/movement.md) or CSV.
        #[arg(long, value_name = "FORMAT", default_value = "json")]
        format: FramesArg,
        /// Playback rate recorded in the frames, frames per second.
        #[arg(long, default_value_t = skel_frames::DEFAULT_FPS, value_parser = parse_fps)]
        fps: f64,
        /// A request shortened by a constraint is an error, not a warning.
        #[arg(long)]
        strict: bool,
        /// Treat warnings as errors.
        #[arg(long)]
        deny_warnings: bool,
        /// The most frames the script may make.
        #[arg(long, value_name = "N", default_value_t = 100_000)]
        max_frames: u64,
        /// How to print diagnostics (to stderr).
        #[arg(long, value_name = "FORMAT", default_value = "human")]
        message_format: MessageFormat,
        /// When to colour human output.
        #[arg(long, value_name = "WHEN", default_value = "auto")]
        color: ColorChoice,
    },
    /// Draw frames (from `skelsim run`) or a figure's initial pose: SVG, PNG, GIF or APNG.
    ///
    /// The output's extension says its format. One frame by default (--frame N); --trace
    /// overlays the sequence; --animate writes an animated SVG, GIF or APNG; --each writes
    /// every frame into a folder; --sheet tiles frames into one PNG.
    Render {
        /// A frames file (.json) or a figure: a .skel file or a bundled one (human, dragon,
        /// hand), drawn in its initial pose.
        input: PathBuf,
        /// With a figure: its coordinate file, if not the .coords beside it.
        #[arg(long, value_name = "FILE")]
        coords: Option<PathBuf>,
        /// The picture (.svg, .png, .gif, .apng), or a folder with --each.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
        /// Which view, or all four.
        #[arg(long, default_value = "front")]
        view: ViewArg,
        /// The picture's size in pixels; with --sheet, each tile's size (a sheet is at most
        /// 100 megapixels).
        #[arg(long, value_name = "WxH", default_value = "512x512", value_parser = parse_size)]
        size: (u32, u32),
        /// The frame to draw.
        #[arg(long, value_name = "N", default_value_t = 0, conflicts_with_all = ["trace", "animate", "each", "sheet"])]
        frame: usize,
        /// Overlay the frames, older ones fainter (every --every'th).
        #[arg(long, conflicts_with_all = ["animate", "each", "sheet"])]
        trace: bool,
        /// An animation: .svg (animated SVG), .gif or .apng.
        #[arg(long, conflicts_with_all = ["each", "sheet"])]
        animate: bool,
        /// Every frame as its own file in the output folder (--each-format).
        #[arg(long, conflicts_with = "sheet")]
        each: bool,
        /// A contact sheet: every --every'th frame tiled, --columns wide, as a PNG.
        #[arg(long)]
        sheet: bool,
        /// With --trace and --sheet: every how many frames (1 or more).
        #[arg(long, value_name = "N", default_value_t = 1, value_parser = parse_count)]
        every: usize,
        /// With --sheet: how many tiles across (1 or more).
        #[arg(long, value_name = "N", default_value_t = 6, value_parser = parse_count)]
        columns: usize,
        /// With --each: svg or png.
        #[arg(long, value_name = "FORMAT", default_value = "png", value_parser = ["svg", "png"])]
        each_format: String,
        /// Joint names beside the joints.
        #[arg(long)]
        labels: bool,
        /// No ground line or grid.
        #[arg(long)]
        no_ground: bool,
        /// No depth cueing in perspective.
        #[arg(long)]
        no_depth_cue: bool,
        /// The perspective camera's eye, x,y,z (default: in front, to the right, above).
        #[arg(long, value_name = "X,Y,Z", value_parser = parse_point)]
        eye: Option<[f64; 3]>,
        /// What the perspective camera looks at, x,y,z (default: the sequence's centre).
        #[arg(long, value_name = "X,Y,Z", value_parser = parse_point)]
        target: Option<[f64; 3]>,
        /// The perspective camera's vertical field of view, degrees.
        #[arg(long, value_name = "DEGREES", default_value_t = 35.0, value_parser = parse_fov)]
        fov: f64,
        /// Frames per second of animations (default: the frames file's).
        #[arg(long, value_parser = parse_fps)]
        fps: Option<f64>,
    },
    /// Move a figure by hand: type script statements one at a time, plus show, undo, frames,
    /// save, write, joints, help, quit.
    ///
    /// With stdin redirected from a file, the input is checked whole before anything runs,
    /// like a script.
    Repl {
        /// The figure: a .skel file (with the .coords beside it) or a bundled one.
        figure: PathBuf,
        #[arg(long, value_name = "FILE")]
        coords: Option<PathBuf>,
        /// A request shortened by a constraint is an error, not a warning.
        #[arg(long)]
        strict: bool,
        /// Write the frames here when the session ends.
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
        /// Playback rate recorded in written frames.
        #[arg(long, default_value_t = skel_frames::DEFAULT_FPS, value_parser = parse_fps)]
        fps: f64,
        /// When to colour output.
        #[arg(long, value_name = "WHEN", default_value = "auto")]
        color: ColorChoice,
    },
    /// Walk a figure: the walk motor program (docs/walking.md) writes the frames, and
    /// optionally the player page and a trace picture like the paper's Figure 5.
    ///
    /// Exit status: 0 done, 1 errors in the figure or the walk, 2 usage or I/O problems.
    Walk {
        /// The figure: a .skel file or a bundled one (human, dragon).
        #[arg(default_value = "human")]
        figure: PathBuf,
        /// Where to write the frames (skel-frames JSON).
        #[arg(short, long, value_name = "FILE", default_value = "walk.json")]
        output: PathBuf,
        /// The figure's coordinate file, if not the .coords beside it.
        #[arg(long, value_name = "FILE")]
        coords: Option<PathBuf>,
        /// `walk` (two legs) or `tripod` (six); by default the one for the number of legs
        /// found in the figure's structure (see --roles).
        #[arg(long, value_name = "PROGRAM")]
        program: Option<String>,
        /// Print the legs (side, hip, knee, ankle, ball, toe, heel), the pelvis and the arms
        /// found in the figure's tree and coordinates, and exit without walking (1 with the
        /// diagnostic when they are not a figure skelsim can walk).
        #[arg(long)]
        roles: bool,
        /// How many steps.
        #[arg(long, default_value_t = 8)]
        steps: u32,
        /// Step length in the figure's units, above 0 (default: 0.76 × the leg length, or
        /// the longest below it that the ankles' ranges allow).
        #[arg(long, value_parser = parse_positive)]
        stride: Option<f64>,
        /// Steps per minute (default from the stride, Boulic et al. 1990).
        #[arg(long)]
        cadence: Option<f64>,
        /// Speed in the figure's units a second, above 0: sets the stride and the cadence
        /// (Boulic et al. 1990, up to 3 leg lengths a second). Not with --stride or
        /// --cadence.
        #[arg(long, value_parser = parse_positive, conflicts_with_all = ["stride", "cadence"])]
        speed: Option<f64>,
        /// Frames per second.
        #[arg(long, default_value_t = skel_frames::DEFAULT_FPS, value_parser = parse_fps)]
        fps: f64,
        /// Fit the walk into this many frames, the initial pose included (the paper's
        /// sequence has 88); at least 2.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(2..))]
        frames: Option<u32>,
        /// Turn this many degrees each step, + to the left (a gentle curve; at most 10).
        /// Not with --to, which sets the turn itself.
        #[arg(
            long,
            value_name = "DEG",
            allow_hyphen_values = true,
            conflicts_with = "to"
        )]
        turn: Option<f64>,
        /// Walk to this point on the ground along an arc: X to the figure's left and Z ahead
        /// of where it starts (sets the steps, the stride and the turn).
        #[arg(long, num_args = 2, value_names = ["X", "Z"], allow_hyphen_values = true)]
        to: Option<Vec<f64>>,
        /// Also write the player page (skelsim play) here.
        #[arg(long, value_name = "FILE.html")]
        player: Option<PathBuf>,
        /// Also write a side-view trace picture here (.svg or .png).
        #[arg(long, value_name = "FILE")]
        trace: Option<PathBuf>,
        /// A request shortened by a constraint is an error.
        #[arg(long)]
        strict: bool,
        /// The most frames the walk may make (the initial pose included), checked before it
        /// is planned.
        #[arg(long, value_name = "N", default_value_t = 100_000)]
        max_frames: u64,
    },
    /// Make a player for frames (from `skelsim run`): one self-contained HTML page that plays
    /// them in a browser, forward and back, in four views, with trace, orbit and hover.
    ///
    /// Exit status: 0 done, 1 the input is not a frames file, 2 usage or I/O problems.
    /// With --serve it runs until stopped.
    Play {
        /// A skel-frames JSON file (`skelsim run -o FILE.json`); `-` reads stdin.
        input: PathBuf,
        /// Where to write the page; `-` is stdout. Required unless --serve.
        #[arg(short, long, value_name = "FILE", required_unless_present = "serve")]
        output: Option<PathBuf>,
        /// Serve the page on 127.0.0.1 (the URL is printed) until stopped.
        #[arg(long)]
        serve: bool,
        /// The port to serve on; 0 picks a free one.
        #[arg(long, value_name = "N", default_value_t = 0)]
        port: u16,
        /// Open the page (or the served URL) in a browser: `auto` only on a terminal with a
        /// desktop.
        #[arg(long, value_name = "WHEN", default_value = "auto")]
        open_browser: OpenBrowserArg,
    },
    /// Import a motion-capture skeleton: Acclaim .asf (with its .amc motion) or .bvh.
    ///
    /// Writes DIR/NAME.skel, DIR/NAME.coords and, with motion, DIR/NAME.frames.json
    /// (skel-frames v1); NAME is the input's stem. Nothing is written if the sources have
    /// errors. The mapping is docs/interchange.md.
    /// Exit status: 0 written, 1 errors in the sources, 2 usage or I/O problems.
    Import {
        /// The skeleton: an .asf or a .bvh file.
        input: PathBuf,
        /// The .asf's motion (.amc).
        #[arg(long, value_name = "FILE.amc")]
        motion: Option<PathBuf>,
        /// The folder to write into (made if missing).
        #[arg(short, long, value_name = "DIR")]
        output: PathBuf,
        /// The figure's name (by default the input's stem).
        #[arg(long)]
        name: Option<String>,
        /// Multiply every length by this (CMU's ASF units to metres: 0.056444).
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        /// Frames per second recorded for AMC motion (a .bvh has its own).
        #[arg(long, default_value_t = 120.0, value_parser = parse_fps)]
        fps: f64,
        /// How to print diagnostics.
        #[arg(long, value_name = "FORMAT", default_value = "human")]
        message_format: MessageFormat,
        /// When to colour human output.
        #[arg(long, value_name = "WHEN", default_value = "auto")]
        color: ColorChoice,
    },
    /// Export a figure, in its initial pose or moved by frames, as BVH or glTF 2.0.
    ///
    /// BVH: one joint per skel joint, channels in the order of the declared axes. glTF: a node
    /// per joint, a skin and a skinned mesh (a bone per segment), and with --frames an
    /// animation. The format is --to, or the output's extension (docs/interchange.md).
    /// Exit status: 0 done, 1 errors in the figure or frames of another figure, 2 usage or
    /// I/O problems.
    Export {
        /// The figure: a .skel file (with the .coords beside it) or a bundled one: human,
        /// dragon, hand.
        figure: PathBuf,
        /// The figure's coordinate file, if not the .coords beside it.
        #[arg(long, value_name = "FILE")]
        coords: Option<PathBuf>,
        /// Frames of the figure (skel-frames JSON from skelsim run or walk): the animation.
        /// Without them, the initial pose.
        #[arg(long, value_name = "FRAMES.json")]
        frames: Option<PathBuf>,
        /// The format (by default from the output's extension). gltf writes FILE.bin beside
        /// the .gltf.
        #[arg(long, value_name = "FORMAT")]
        to: Option<ExportArg>,
        /// The file to write.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
        /// How to print diagnostics (to stderr).
        #[arg(long, value_name = "FORMAT", default_value = "human")]
        message_format: MessageFormat,
        /// When to colour human output.
        #[arg(long, value_name = "WHEN", default_value = "auto")]
        color: ColorChoice,
    },
    /// Analyse the gait in frames (a walk, a script's run, imported motion capture).
    ///
    /// Gait events per foot, stride, cadence, speed, stance and double support, foot slip,
    /// the skating ratio, ground penetration, joint-limit excursions, segment-length drift,
    /// sagittal angles and, with --norms, the Gait Profile Score (docs/gait-analysis.md).
    /// Exit status: 0 done, 1 frames that cannot be analysed, 2 usage or I/O problems.
    Analyze(skel::analyze::AnalyzeArgs),
}

/// What `export` writes.
#[derive(Clone, Copy, ValueEnum)]
enum ExportArg {
    Bvh,
    Gltf,
    Glb,
}

/// When `play` opens a browser.
#[derive(Clone, Copy, ValueEnum)]
enum OpenBrowserArg {
    Auto,
    Yes,
    No,
}

/// Which views `render` draws.
#[derive(Clone, Copy, ValueEnum)]
enum ViewArg {
    Front,
    Side,
    Top,
    Perspective,
    /// Front, side, top and perspective in one picture (the paper's Figure 7).
    Four,
}

/// A point `x,y,z`.
fn parse_point(text: &str) -> Result<[f64; 3], String> {
    let parts: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|e| format!("`{p}`: {e}")))
        .collect::<Result<_, _>>()?;
    match parts[..] {
        [x, y, z] if parts.iter().all(|v| v.is_finite()) => Ok([x, y, z]),
        _ => Err("expected three finite numbers, x,y,z".to_string()),
    }
}

/// A frame rate: a positive number of frames per second, at most 1000 (the range a frames
/// file's `fps` is held to, `skel_frames::check_fps`).
fn parse_fps(text: &str) -> Result<f64, String> {
    let expected = || {
        format!(
            "expected frames per second, a number above 0 and at most {}",
            skel_frames::MAX_FPS
        )
    };
    let v = text.trim().parse::<f64>().map_err(|_| expected())?;
    skel_frames::check_fps(v).map_err(|_| expected())?;
    Ok(v)
}

/// A count of at least 1 (`--every`, `--columns`): 0 would mean nothing.
fn parse_count(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err("expected a whole number, 1 or more".to_string()),
    }
}

/// A length above 0 (`--stride`: 0 would silently mean the default).
fn parse_positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err("expected a number above 0".to_string()),
    }
}

/// A perspective camera's field of view: 1 to 170 degrees.
fn parse_fov(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if (1.0..=170.0).contains(&v) => Ok(v),
        _ => Err("expected degrees, from 1 to 170".to_string()),
    }
}

/// A size `WIDTHxHEIGHT`.
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or("expected WIDTHxHEIGHT, e.g. 512x512")?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|e| format!("width: {e}"))?,
        h.trim().parse().map_err(|e| format!("height: {e}"))?,
    );
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err("width and height are 16 to 8192 pixels".to_string());
    }
    Ok((w, h))
}

#[derive(Clone, Copy, ValueEnum)]
enum FramesArg {
    Json,
    Csv,
}

#[derive(Clone, Copy, ValueEnum)]
enum TreeArg {
    Joint,
    Binary,
}

// The variants' docs are clap's help text, where `[code]` is literal, not a link.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Clone, Copy, ValueEnum)]
enum MessageFormat {
    /// Rich, rustc-style reports with source snippets.
    Human,
    /// One line per diagnostic: file:line:col: severity[code]: message.
    Short,
    /// One JSON document (see docs/diagnostics.md).
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum ColorChoice {
    Auto,
    Always,
    Never,
}

/// `--tree` takes an optional value, which may be written `--tree binary` as well as
/// `--tree=binary`; anything else after a bare `--tree` is a path.
fn normalise_tree_flag(args: impl Iterator<Item = std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    let mut out: Vec<std::ffi::OsString> = Vec::new();
    let mut args = args.peekable();
    while let Some(arg) = args.next() {
        if arg == "--tree" {
            match args.peek().and_then(|a| a.to_str()) {
                Some(kind @ ("joint" | "binary")) => {
                    out.push(format!("--tree={kind}").into());
                    args.next();
                }
                _ => out.push("--tree=joint".into()),
            }
        } else {
            out.push(arg);
        }
    }
    out
}

fn colour(choice: ColorChoice, terminal: bool) -> bool {
    match choice {
        ColorChoice::Always => true,
        ColorChoice::Never => false,
        ColorChoice::Auto => terminal && std::env::var_os("NO_COLOR").is_none(),
    }
}

fn message_format(format: MessageFormat, color: bool) -> Format {
    match format {
        MessageFormat::Human => Format::Human { color },
        MessageFormat::Short => Format::Short,
        MessageFormat::Json => Format::Json,
    }
}

/// The format of diagnostics written to stderr: colour there when `--color` and the
/// terminal allow it.
fn stderr_format(format: MessageFormat, color: ColorChoice) -> Format {
    message_format(format, colour(color, std::io::stderr().is_terminal()))
}

fn main() {
    let cli: Cli = skel::parse_args(normalise_tree_flag(std::env::args_os()));
    let code = match cli.command {
        Command::Run {
            figure,
            script,
            output,
            check,
            coords,
            format,
            fps,
            strict,
            deny_warnings,
            max_frames,
            message_format: messages,
            color,
        } => {
            let command = RunCommand {
                figure,
                coords,
                script,
                script_text: None,
                output: if check { None } else { output },
                frames_format: match format {
                    FramesArg::Json => FramesFormat::Json,
                    FramesArg::Csv => FramesFormat::Csv,
                },
                fps,
                strict,
                deny_warnings,
                max_frames,
                message_format: stderr_format(messages, color),
                progress: std::io::stderr().is_terminal(),
            };
            skel::sim::run(&command, &mut std::io::stderr().lock())
        }
        Command::Render {
            input,
            coords,
            output,
            view,
            size,
            frame,
            trace,
            animate,
            each,
            sheet,
            every,
            columns,
            each_format,
            labels,
            no_ground,
            no_depth_cue,
            eye,
            target,
            fov,
            fps,
        } => {
            use skel::render::{Mode, RenderCommand, Views};
            let perspective = skel_render::View::Perspective {
                eye: eye.map(glam::DVec3::from),
                target: target.map(glam::DVec3::from),
                fov,
            };
            let command = RenderCommand {
                input,
                coords,
                output,
                mode: if trace {
                    Mode::Trace { every }
                } else if animate {
                    Mode::Animate
                } else if each {
                    Mode::Each
                } else if sheet {
                    Mode::Sheet { every, columns }
                } else {
                    Mode::Frame(frame)
                },
                views: match view {
                    ViewArg::Front => Views::One(skel_render::View::Front),
                    ViewArg::Side => Views::One(skel_render::View::Side),
                    ViewArg::Top => Views::One(skel_render::View::Top),
                    ViewArg::Perspective => Views::One(perspective),
                    ViewArg::Four => Views::Four,
                },
                width: size.0,
                height: size.1,
                style: skel_render::Style {
                    labels,
                    ground: !no_ground,
                    depth_cue: !no_depth_cue,
                    ..skel_render::Style::default()
                },
                fps,
                each_format,
                progress: std::io::stderr().is_terminal(),
            };
            skel::render::run(&command, &mut std::io::stderr().lock())
        }
        Command::Repl {
            figure,
            coords,
            strict,
            output,
            fps,
            color,
        } => {
            let command = ReplCommand {
                figure,
                coords,
                strict,
                output,
                fps,
                // Its diagnostics go to standard error, as every command's.
                color: colour(color, std::io::stderr().is_terminal()),
            };
            skel::repl::run(
                &command,
                &mut std::io::stdout().lock(),
                &mut std::io::stderr().lock(),
            )
        }
        Command::Check {
            paths,
            coords,
            tree,
            message_format,
            deny_warnings,
            color,
        } => {
            // Its diagnostics go to standard error, as every command's.
            let color = colour(color, std::io::stderr().is_terminal());
            let options = CheckOptions {
                paths,
                coords,
                format: self::message_format(message_format, color),
                deny_warnings,
                tree: tree.map(|t| match t {
                    TreeArg::Joint => TreeKind::Joint,
                    TreeArg::Binary => TreeKind::Binary,
                }),
            };
            let stdout = std::io::stdout();
            let stderr = std::io::stderr();
            skel::check::run(&options, &mut stdout.lock(), &mut stderr.lock())
        }
        Command::Walk {
            figure,
            output,
            coords,
            program,
            roles,
            steps,
            stride,
            cadence,
            speed,
            fps,
            frames,
            turn,
            to,
            player,
            trace,
            strict,
            max_frames,
        } => {
            let command = skel::walk::WalkCommand {
                figure,
                coords,
                output,
                program,
                roles,
                steps,
                stride,
                cadence,
                speed,
                fps,
                frames,
                turn,
                to: to.map(|v| (v[0], v[1])),
                player,
                trace,
                strict,
                max_frames,
                message_format: message_format(
                    MessageFormat::Human,
                    colour(ColorChoice::Auto, std::io::stderr().is_terminal()),
                ),
            };
            skel::walk::run(
                &command,
                &mut std::io::stdout().lock(),
                &mut std::io::stderr().lock(),
            )
        }
        Command::Import {
            input,
            motion,
            output,
            name,
            scale,
            fps,
            message_format: messages,
            color,
        } => {
            let command = skel::import::ImportCommand {
                input,
                motion,
                output,
                name,
                scale,
                amc_fps: fps,
                message_format: stderr_format(messages, color),
            };
            skel::import::run(&command, &mut std::io::stderr().lock())
        }
        Command::Export {
            figure,
            coords,
            frames,
            to,
            output,
            message_format: messages,
            color,
        } => {
            use skel::export::{ExportCommand, ExportFormat};
            let command = ExportCommand {
                figure,
                coords,
                frames,
                format: to.map(|t| match t {
                    ExportArg::Bvh => ExportFormat::Bvh,
                    ExportArg::Gltf => ExportFormat::Gltf,
                    ExportArg::Glb => ExportFormat::Glb,
                }),
                output,
                message_format: stderr_format(messages, color),
            };
            skel::export::run(&command, &mut std::io::stderr().lock())
        }
        Command::Play {
            input,
            output,
            serve,
            port,
            open_browser,
        } => {
            let command = skel::play::PlayCommand {
                input,
                output,
                serve,
                port,
                open_browser: match open_browser {
                    OpenBrowserArg::Auto => skel::play::OpenBrowser::Auto,
                    OpenBrowserArg::Yes => skel::play::OpenBrowser::Yes,
                    OpenBrowserArg::No => skel::play::OpenBrowser::No,
                },
            };
            skel::play::run(
                &command,
                &mut std::io::stdout().lock(),
                &mut std::io::stderr().lock(),
            )
        }
        Command::Analyze(args) => skel::analyze::run(
            &args,
            &mut std::io::stdout().lock(),
            &mut std::io::stderr().lock(),
        ),
    };
    std::process::exit(code);
}
