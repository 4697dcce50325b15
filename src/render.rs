//! `skelsim render`: pictures of frames (or of a figure's initial pose) as SVG, PNG, GIF or
//! APNG: one frame, the trace of a sequence, an animation, every frame, a contact sheet.

use crate::exit;
use crate::files::{read, write_atomically};
use skel_frames::{read_frames, Frames};
use skel_render::raster;
use skel_render::scene::{Layout, Renderer};
use skel_render::{Style, View};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What to draw.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    /// One frame.
    Frame(usize),
    /// Every `n`-th frame overlaid.
    Trace { every: usize },
    /// The sequence as an animation (animated SVG, GIF or APNG).
    Animate,
    /// One file per frame, in a folder.
    Each,
    /// Every `n`-th frame tiled, `columns` wide.
    Sheet { every: usize, columns: usize },
}

/// Which views.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Views {
    One(View),
    Four,
}

#[derive(Clone, Debug)]
pub struct RenderCommand {
    /// A frames file, or a figure (a .skel file or a bundled name) for its initial pose.
    pub input: PathBuf,
    pub output: PathBuf,
    pub mode: Mode,
    pub views: Views,
    pub width: u32,
    pub height: u32,
    pub style: Style,
    /// Frames per second of animations; `None` takes the frames file's.
    pub fps: Option<f64>,
    /// For `Each`: `svg` or `png`.
    pub each_format: String,
    pub progress: bool,
}

/// Reads the input: a frames file, or a figure's initial pose as one frame.
pub fn load_frames(input: &Path) -> Result<Frames, (i32, String)> {
    let is_json = input.extension().is_some_and(|e| e == "json");
    if is_json || (input.as_os_str() == "-") {
        return read_frames_file(input);
    }
    figure_frames(input)
}

/// Reads a frames file (`-`: standard input); `Err` is an exit code and a message that
/// names the file (and, for bad JSON, the line and column).
pub fn read_frames_file(input: &Path) -> Result<Frames, (i32, String)> {
    let bytes = read(input).map_err(|e| {
        (
            exit::USAGE_OR_IO,
            format!("cannot read `{}`: {e}", input.display()),
        )
    })?;
    let text = String::from_utf8(bytes).map_err(|_| {
        (
            exit::PROBLEMS,
            format!("`{}` is not UTF-8 text", input.display()),
        )
    })?;
    let frames = read_frames(&text).map_err(|e| {
        (
            exit::PROBLEMS,
            format!("`{}` is not a valid frames file: {e}", input.display()),
        )
    })?;
    if frames.frames.is_empty() {
        return Err((
            exit::PROBLEMS,
            format!("`{}` has no frames", input.display()),
        ));
    }
    Ok(frames)
}

/// A figure's initial pose as one frame.
fn figure_frames(input: &Path) -> Result<Frames, (i32, String)> {
    let (_, figure) = crate::sim::load_valid_figure(input, None)?;
    let sim = skel_sim::Processor::new(figure.clone())
        .map_err(|e| (exit::PROBLEMS, format!("the figure cannot be drawn: {e:?}")))?;
    let mut frames = Frames::new(&figure, 30.0);
    frames.push_pose(sim.pose());
    Ok(frames)
}

fn output_kind(path: &Path) -> Option<&'static str> {
    match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
        "svg" => Some("svg"),
        "png" => Some("png"),
        "gif" => Some("gif"),
        "apng" => Some("apng"),
        _ => None,
    }
}

/// Runs `skelsim render`; returns the exit code.
pub fn run(command: &RenderCommand, err: &mut dyn Write) -> i32 {
    let frames = match load_frames(&command.input) {
        Ok(f) => f,
        Err((code, message)) => {
            let _ = writeln!(err, "error: {message}");
            return code;
        }
    };
    let layout = match command.views {
        Views::One(view) => Layout::single(view, command.width, command.height),
        Views::Four => Layout::four(command.width, command.height),
    };
    let fps = command.fps.unwrap_or(frames.fps).max(0.01);
    let title = format!("skel: {}", command.input.display());
    let style = &command.style;
    let renderer = Renderer::new(&frames, &layout, style);
    let count = frames.frames.len();
    let bar = (command.progress && count >= 50 && command.mode != Mode::Frame(0)).then(|| {
        let bar = indicatif::ProgressBar::new(count as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} rendering [{bar:40}] {pos}/{len} frames ({per_sec}, {eta} left)",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        bar
    });
    let tick = |n: usize| {
        if let Some(bar) = &bar {
            bar.set_position(n as u64);
        }
    };
    let result: Result<String, String> = (|| {
        if command.mode == Mode::Each {
            std::fs::create_dir_all(&command.output).map_err(|e| e.to_string())?;
            let ext = command.each_format.as_str();
            let digits = count.to_string().len().max(4);
            let written = raster::par_map(
                count,
                |i| -> Result<(), String> {
                    let picture = renderer.frame(i);
                    let path = command.output.join(format!("frame-{i:0digits$}.{ext}"));
                    let bytes = match ext {
                        "svg" => skel_render::svg::to_svg(&picture, &title).into_bytes(),
                        _ => raster::png(&picture),
                    };
                    write_atomically(&path, &bytes, None)
                        .map_err(|e| format!("{}: {e}", path.display()))
                },
                &tick,
            );
            written.into_iter().collect::<Result<Vec<()>, String>>()?;
            return Ok(format!(
                "wrote {count} {ext} frames to {}",
                command.output.display()
            ));
        }
        let kind = output_kind(&command.output).ok_or_else(|| {
            format!(
                "`{}`: the output's extension says its format: .svg, .png, .gif or .apng",
                command.output.display()
            )
        })?;
        let bytes: Vec<u8> = match (&command.mode, kind) {
            (Mode::Frame(i), "svg" | "png") => {
                if *i >= count {
                    return Err(format!(
                        "frame {i} does not exist: the sequence has frames 0 to {}",
                        count - 1
                    ));
                }
                let picture = renderer.frame(*i);
                if kind == "svg" {
                    skel_render::svg::to_svg(&picture, &title).into_bytes()
                } else {
                    raster::png(&picture)
                }
            }
            (Mode::Trace { every }, "svg" | "png") => {
                let picture = renderer.trace(*every);
                if kind == "svg" {
                    skel_render::svg::to_svg(&picture, &title).into_bytes()
                } else {
                    raster::png(&picture)
                }
            }
            (Mode::Animate, "svg") => {
                let per_frame: Vec<_> = (0..count).map(|i| renderer.figure_only(i)).collect();
                skel_render::svg::to_animated_svg(renderer.shared(), &per_frame, fps, &title)
                    .into_bytes()
            }
            (Mode::Animate, "gif" | "apng") => {
                let pixmaps = raster::rasterize_all(count, |i| renderer.frame(i), &tick);
                if kind == "gif" {
                    raster::gif(&pixmaps, fps)?
                } else {
                    raster::apng(&pixmaps, fps)?
                }
            }
            (Mode::Sheet { every, columns }, "png") => {
                let shown: Vec<usize> = (0..count).step_by((*every).max(1)).collect();
                let pixmaps =
                    raster::rasterize_all(shown.len(), |k| renderer.frame(shown[k]), &tick);
                let tiles: Vec<(usize, _)> = shown.into_iter().zip(pixmaps).collect();
                raster::contact_sheet(&tiles, *columns, style.background)
                    .encode_png()
                    .map_err(|e| e.to_string())?
            }
            (mode, kind) => {
                return Err(format!(
                    "{} cannot be written as .{kind}: {}",
                    match mode {
                        Mode::Frame(_) => "a single frame",
                        Mode::Trace { .. } => "a trace",
                        Mode::Animate => "an animation",
                        Mode::Sheet { .. } => "a contact sheet",
                        Mode::Each => "frames",
                    },
                    match mode {
                        Mode::Animate => "use .svg (animated SVG), .gif or .apng",
                        Mode::Sheet { .. } => "use .png",
                        _ => "use .svg or .png (or --animate for .gif and .apng)",
                    }
                ))
            }
        };
        write_atomically(&command.output, &bytes, None)
            .map_err(|e| format!("cannot write `{}`: {e}", command.output.display()))?;
        Ok(format!("wrote {}", command.output.display()))
    })();
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    match result {
        Ok(message) => {
            let _ = writeln!(err, "{message}");
            exit::OK
        }
        Err(message) => {
            let _ = writeln!(err, "error: {message}");
            exit::USAGE_OR_IO
        }
    }
}
