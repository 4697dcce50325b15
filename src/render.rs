//! `skelsim render`: pictures of frames (or of a figure's initial pose) as SVG, PNG, GIF or
//! APNG: one frame, the trace of a sequence, an animation, every frame, a contact sheet.

use crate::exit;
use crate::files::{outputs_are_safe, read, roles, write_atomically, Role};
use skel_frames::{read_frames, Frames};
use skel_render::raster;
use skel_render::scene::{view_problem, Layout, Renderer};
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
    /// With a figure: its coordinate file, if not the `.coords` beside it.
    pub coords: Option<PathBuf>,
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

/// Removes the `frame-N.EXT` files in `dir` that this run of `count` frames, numbered with
/// `digits` digits, did not write: those of an earlier, longer run, or numbered with another
/// width. Left there, they would play as the end of this sequence. Only files named exactly
/// as `--each` names its frames are touched. Returns how many were removed.
fn remove_stale_frames(
    dir: &Path,
    ext: &str,
    count: usize,
    digits: usize,
) -> Result<usize, String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(index) = name.to_str().and_then(|n| frame_index(n, ext)) else {
            continue;
        };
        let ours = index.len() == digits && index.parse::<usize>().is_ok_and(|i| i < count);
        if !ours && entry.file_type().is_ok_and(|t| t.is_file()) {
            let path = entry.path();
            std::fs::remove_file(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// The digits of a name `frame-DIGITS.EXT`, if it is one.
fn frame_index<'n>(name: &'n str, ext: &str) -> Option<&'n str> {
    let digits = name
        .strip_prefix("frame-")?
        .strip_suffix(ext)?
        .strip_suffix('.')?;
    (!digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())).then_some(digits)
}

/// Whether an input names a frames file (`.json`, or `-` for standard input) rather than a
/// figure.
fn is_frames_file(input: &Path) -> bool {
    input.extension().is_some_and(|e| e == "json") || input.as_os_str() == "-"
}

/// Reads the input: a frames file, or a figure's initial pose as one frame (with its
/// coordinates from `coords`, if given, else beside it).
pub fn load_frames(input: &Path, coords: Option<&Path>) -> Result<Frames, (i32, String)> {
    if is_frames_file(input) {
        if coords.is_some() {
            return Err((
                exit::USAGE_OR_IO,
                format!(
                    "--coords is for a figure, but `{}` is a frames file: its frames hold the \
                     positions",
                    input.display()
                ),
            ));
        }
        return read_frames_file(input);
    }
    figure_frames(input, coords)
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
fn figure_frames(input: &Path, coords: Option<&Path>) -> Result<Frames, (i32, String)> {
    let (_, figure) = crate::sim::load_valid_figure(input, coords)?;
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

/// The most pixels a contact sheet may have: 100 megapixels, 400 MB as RGBA, held twice
/// while the sheet is put together (its tiles, and the sheet).
pub const MAX_SHEET_PIXELS: u64 = 100_000_000;

/// The size in pixels of a contact sheet of `count` frames (every `every`-th drawn), its
/// tiles `width`×`height`, `columns` across (fewer if there are fewer tiles), each with its
/// caption.
pub fn sheet_size(
    count: usize,
    every: usize,
    columns: usize,
    width: u32,
    height: u32,
) -> (u64, u64) {
    let tiles = count.div_ceil(every.max(1)).max(1) as u64;
    let columns = (columns.max(1) as u64).min(tiles);
    let rows = tiles.div_ceil(columns);
    let caption = u64::from(raster::SHEET_CAPTION);
    (
        columns * u64::from(width),
        rows * (u64::from(height) + caption),
    )
}

/// `Err` (a message saying what would fit) if the sheet would be more than
/// [`MAX_SHEET_PIXELS`]: `--size` is each tile's size, so a long sequence needs `--every`.
fn sheet_fits(
    count: usize,
    every: usize,
    columns: usize,
    width: u32,
    height: u32,
) -> Result<(), String> {
    let pixels = |every: usize| {
        let (w, h) = sheet_size(count, every, columns, width, height);
        w * h
    };
    if pixels(every) <= MAX_SHEET_PIXELS {
        return Ok(());
    }
    let (w, h) = sheet_size(count, every, columns, width, height);
    let tiles = count.div_ceil(every.max(1));
    let fitting = (every.max(1)..=count).find(|&e| pixels(e) <= MAX_SHEET_PIXELS);
    let fewer = match fitting {
        Some(e) => format!("draw fewer tiles (--every {e}) or "),
        None => String::new(),
    };
    Err(format!(
        "a contact sheet of {tiles} tiles of {width}x{height} pixels (--size is each tile's \
         size) would be {w}x{h}, {:.1} megapixels, more than the {} megapixels a sheet may \
         have: {fewer}draw smaller tiles (--size)",
        (w * h) as f64 / 1e6,
        MAX_SHEET_PIXELS / 1_000_000
    ))
}

/// Runs `skelsim render`; returns the exit code.
pub fn run(command: &RenderCommand, err: &mut dyn Write) -> i32 {
    let mut inputs = vec![("the input", command.input.clone())];
    if command.input.extension().is_some_and(|e| e != "json") {
        inputs = crate::files::figure_files(&command.input, command.coords.as_deref());
    }
    if command.mode != Mode::Each
        && !outputs_are_safe(&roles(&inputs), &[Role::new("-o", &command.output)], err)
    {
        return exit::USAGE_OR_IO;
    }
    let frames = match load_frames(&command.input, command.coords.as_deref()) {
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
    let views = layout.cells.iter().map(|cell| cell.0);
    if let Some(problem) = views.filter_map(|v| view_problem(v, &frames)).next() {
        let _ = writeln!(
            err,
            "error: {problem}\nhelp: put the eye away from what it looks at, e.g. --eye 2,1.5,4, or give --target"
        );
        return exit::USAGE_OR_IO;
    }
    let fps = command.fps.unwrap_or(frames.fps).max(0.01);
    let title = format!("skel: {}", command.input.display());
    let style = &command.style;
    let renderer = Renderer::new(&frames, &layout, style);
    let count = frames.frames.len();
    // Only what draws many pictures shows a bar, counting the pictures drawn.
    let pictures = match command.mode {
        Mode::Frame(_) | Mode::Trace { .. } => 0,
        Mode::Sheet { every, .. } => count.div_ceil(every.max(1)),
        Mode::Animate | Mode::Each => count,
    };
    let progress = crate::progress::Progress::new(
        command.progress && pictures >= 50,
        pictures as u64,
        "rendering",
    );
    let mut tick = |n: usize| progress.set(n as u64);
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
                    write_atomically(&path, &bytes).map_err(|e| format!("{}: {e}", path.display()))
                },
                &mut tick,
            );
            written.into_iter().collect::<Result<Vec<()>, String>>()?;
            let stale = remove_stale_frames(&command.output, ext, count, digits)?;
            let removed = if stale > 0 {
                format!(
                    "; removed {} left from an earlier run",
                    skel_diagnostics::count(stale, &format!("{ext} frame"))
                )
            } else {
                String::new()
            };
            return Ok(format!(
                "wrote {} to {}{removed}",
                skel_diagnostics::count(count, &format!("{ext} frame")),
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
                let pixmaps = raster::rasterize_all(count, |i| renderer.frame(i), &mut tick);
                if kind == "gif" {
                    raster::gif(&pixmaps, fps)?
                } else {
                    raster::apng(&pixmaps, fps)?
                }
            }
            (Mode::Sheet { every, columns }, "png") => {
                sheet_fits(count, *every, *columns, command.width, command.height)?;
                let shown: Vec<usize> = (0..count).step_by((*every).max(1)).collect();
                let pixmaps =
                    raster::rasterize_all(shown.len(), |k| renderer.frame(shown[k]), &mut tick);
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
        write_atomically(&command.output, &bytes)
            .map_err(|e| format!("cannot write `{}`: {e}", command.output.display()))?;
        Ok(format!("wrote {}", command.output.display()))
    })();
    progress.finish();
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
