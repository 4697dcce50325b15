//! Pictures as anti-aliased raster images (tiny-skia): PNG frames, animated GIF and APNG,
//! and contact sheets. Frames of a sequence render in parallel, one thread per core.

use crate::scene::{Anchor, Cell, Picture, Prim, Rgba};
use tiny_skia::{FillRule, LineCap, Mask, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

fn paint(color: Rgba) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(
        color.r,
        color.g,
        color.b,
        (color.a.clamp(0.0, 1.0) * 255.0).round() as u8,
    );
    paint.anti_alias = true;
    paint
}

/// Draws a picture into a new pixmap of its size. A picture of zero size gets one pixel.
pub fn rasterize(picture: &Picture) -> Pixmap {
    let mut pixmap =
        Pixmap::new(picture.width.max(1), picture.height.max(1)).expect("a non-zero size");
    let bg = picture.background;
    pixmap.fill(tiny_skia::Color::from_rgba8(
        bg.r,
        bg.g,
        bg.b,
        (bg.a * 255.0).round() as u8,
    ));
    let mut clips = Clips::default();
    let mut clip: Option<usize> = None;
    for prim in &picture.prims {
        let mask = clip.map(|i| &clips.masks[i].1);
        match prim {
            Prim::Line { a, b, width, color } => {
                let mut path = PathBuilder::new();
                path.move_to(a.x as f32, a.y as f32);
                path.line_to(b.x as f32, b.y as f32);
                if let Some(path) = path.finish() {
                    let stroke = Stroke {
                        width: (*width as f32).max(0.1),
                        line_cap: LineCap::Round,
                        ..Stroke::default()
                    };
                    pixmap.stroke_path(&path, &paint(*color), &stroke, Transform::identity(), mask);
                }
            }
            Prim::Dot {
                centre,
                radius,
                color,
            } => {
                if let Some(path) = PathBuilder::from_circle(
                    centre.x as f32,
                    centre.y as f32,
                    (*radius as f32).max(0.1),
                ) {
                    pixmap.fill_path(
                        &path,
                        &paint(*color),
                        FillRule::Winding,
                        Transform::identity(),
                        mask,
                    );
                }
            }
            Prim::Text {
                at,
                text,
                size,
                color,
                anchor,
            } => draw_text(&mut pixmap, at.x, at.y, text, *size, *color, *anchor, mask),
            Prim::Clip(cell) => clip = clips.index(*cell, pixmap.width(), pixmap.height()),
        }
    }
    pixmap
}

/// The masks of a picture's clips, each made once: a picture has a few (four views).
#[derive(Default)]
struct Clips {
    masks: Vec<(Cell, Mask)>,
}

impl Clips {
    /// The index of `cell`'s mask, made if new; `None` (no clip) if it cannot be made.
    fn index(&mut self, cell: Cell, width: u32, height: u32) -> Option<usize> {
        if let Some(i) = self.masks.iter().position(|(c, _)| *c == cell) {
            return Some(i);
        }
        let mut mask = Mask::new(width, height)?;
        let rect = Rect::from_xywh(
            cell.origin.x as f32,
            cell.origin.y as f32,
            cell.width as f32,
            cell.height as f32,
        )?;
        // Not anti-aliased: a pixel is in the cell or not, so neighbours never share one.
        mask.fill_path(
            &PathBuilder::from_rect(rect),
            FillRule::Winding,
            false,
            Transform::identity(),
        );
        self.masks.push((cell, mask));
        Some(self.masks.len() - 1)
    }
}

/// Text in the 8×8 public-domain bitmap font (`font8x8`), scaled to `size` pixels: no font
/// files to find at run time, the same on every machine.
#[allow(clippy::too_many_arguments)]
fn draw_text(
    pixmap: &mut Pixmap,
    x: f64,
    baseline: f64,
    text: &str,
    size: f64,
    color: Rgba,
    anchor: Anchor,
    mask: Option<&Mask>,
) {
    use font8x8::UnicodeFonts;
    let cell = (size / 8.0).max(0.5);
    let advance = cell * 8.0;
    let width = advance * text.chars().count() as f64;
    let mut left = match anchor {
        Anchor::Start => x,
        Anchor::Middle => x - width / 2.0,
    };
    let top = baseline - cell * 7.0;
    let paint = paint(color);
    let mut path = PathBuilder::new();
    for ch in text.chars() {
        let glyph = font8x8::BASIC_FONTS.get(ch).unwrap_or([0; 8]);
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) != 0 {
                    if let Some(rect) = Rect::from_xywh(
                        (left + col as f64 * cell) as f32,
                        (top + row as f64 * cell) as f32,
                        cell as f32,
                        cell as f32,
                    ) {
                        path.push_rect(rect);
                    }
                }
            }
        }
        left += advance;
    }
    if let Some(path) = path.finish() {
        pixmap.fill_path(
            &path,
            &paint,
            FillRule::Winding,
            Transform::identity(),
            mask,
        );
    }
}

/// A picture as PNG bytes.
pub fn png(picture: &Picture) -> Vec<u8> {
    rasterize(picture)
        .encode_png()
        .expect("encoding a pixmap in memory cannot fail")
}

/// Straight (not premultiplied) RGBA bytes of a pixmap.
pub fn rgba(pixmap: &Pixmap) -> Vec<u8> {
    let mut out = Vec::with_capacity(pixmap.data().len());
    for p in pixmap.pixels() {
        let c = p.demultiply();
        out.extend_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
    }
    out
}

/// Computes `make(0..count)` on every core, in order. `progress` hears the number of items
/// finished so far while the workers run, and is called only on the calling thread, never
/// from a worker: a progress bar it draws may write to a terminal whose lock the caller
/// holds (a worker blocked on that lock, while the caller waits for the worker, would hang
/// for ever).
pub fn par_map<T, F>(count: usize, make: F, progress: &mut dyn FnMut(usize)) -> Vec<T>
where
    T: Send,
    F: Fn(usize) -> T + Sync,
{
    use std::sync::atomic::{AtomicUsize, Ordering};
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(count.max(1));
    let done = AtomicUsize::new(0);
    let mut out: Vec<Option<T>> = (0..count).map(|_| None).collect();
    std::thread::scope(|scope| {
        let caller = std::thread::current();
        // Item i goes to thread i % threads: equal shares without a queue.
        let shares: Vec<_> = (0..threads)
            .map(|t| {
                let (make, done, caller) = (&make, &done, caller.clone());
                scope.spawn(move || {
                    let share: Vec<_> = (t..count)
                        .step_by(threads)
                        .map(|i| {
                            let item = make(i);
                            done.fetch_add(1, Ordering::Relaxed);
                            caller.unpark();
                            (i, item)
                        })
                        .collect();
                    caller.unpark();
                    share
                })
            })
            .collect();
        let mut reported = 0;
        loop {
            let finished = shares.iter().all(|s| s.is_finished());
            let n = done.load(Ordering::Relaxed);
            if n != reported {
                progress(n);
                reported = n;
            }
            if finished {
                break;
            }
            std::thread::park_timeout(std::time::Duration::from_millis(50));
        }
        for share in shares {
            for (i, item) in share.join().expect("a render thread panicked") {
                out[i] = Some(item);
            }
        }
    });
    out.into_iter()
        .map(|p| p.expect("every item made"))
        .collect()
}

/// Renders pictures on every core, in order.
pub fn rasterize_all<F>(count: usize, make: F, progress: &mut dyn FnMut(usize)) -> Vec<Pixmap>
where
    F: Fn(usize) -> Picture + Sync,
{
    par_map(count, |i| rasterize(&make(i)), progress)
}

/// An animated GIF, looping, at `fps` (GIF delays are in hundredths of a second).
pub fn gif(frames: &[Pixmap], fps: f64) -> Result<Vec<u8>, String> {
    let first = frames.first().ok_or("no frames")?;
    let (w, h) = (first.width(), first.height());
    if w > u32::from(u16::MAX) || h > u32::from(u16::MAX) {
        return Err(format!(
            "{w}×{h} is too large for a GIF (at most 65535 each way)"
        ));
    }
    let mut out = Vec::new();
    {
        let mut encoder =
            ::gif::Encoder::new(&mut out, w as u16, h as u16, &[]).map_err(|e| e.to_string())?;
        encoder
            .set_repeat(::gif::Repeat::Infinite)
            .map_err(|e| e.to_string())?;
        let delay = (100.0 / fps).round().clamp(1.0, 65535.0) as u16;
        for pixmap in frames {
            let mut bytes = rgba(pixmap);
            // Speed 10: a good palette quickly (1 is best, 30 fastest).
            let mut frame = ::gif::Frame::from_rgba_speed(w as u16, h as u16, &mut bytes, 10);
            frame.delay = delay;
            encoder.write_frame(&frame).map_err(|e| e.to_string())?;
        }
    }
    Ok(out)
}

/// An animated PNG (APNG), looping, at `fps`: full colour, unlike GIF.
pub fn apng(frames: &[Pixmap], fps: f64) -> Result<Vec<u8>, String> {
    let first = frames.first().ok_or("no frames")?;
    let mut out = Vec::new();
    {
        let mut encoder = ::png::Encoder::new(&mut out, first.width(), first.height());
        encoder.set_color(::png::ColorType::Rgba);
        encoder.set_depth(::png::BitDepth::Eight);
        encoder
            .set_animated(frames.len() as u32, 0)
            .map_err(|e| e.to_string())?;
        // The delay as a fraction: 1000/ (fps*1000) seconds.
        let den = (fps * 1000.0).round().clamp(1.0, 65535.0) as u16;
        encoder
            .set_frame_delay(1000.min(den), den)
            .map_err(|e| e.to_string())?;
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        for pixmap in frames {
            writer
                .write_image_data(&rgba(pixmap))
                .map_err(|e| e.to_string())?;
        }
        writer.finish().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// The height of a contact sheet's caption above each tile, in pixels.
pub const SHEET_CAPTION: u32 = 16;

/// Tiles pictures into a grid `columns` wide (fewer, if there are fewer tiles), each cell
/// captioned with its frame number.
pub fn contact_sheet(tiles: &[(usize, Pixmap)], columns: usize, background: Rgba) -> Pixmap {
    let columns = columns.clamp(1, tiles.len().max(1));
    let (tw, th) = tiles
        .first()
        .map_or((1, 1), |(_, p)| (p.width(), p.height()));
    let caption = SHEET_CAPTION;
    let rows = tiles.len().div_ceil(columns).max(1);
    let mut sheet =
        Pixmap::new(tw * columns as u32, (th + caption) * rows as u32).expect("a non-zero size");
    sheet.fill(tiny_skia::Color::from_rgba8(
        background.r,
        background.g,
        background.b,
        255,
    ));
    for (k, (frame, tile)) in tiles.iter().enumerate() {
        let (col, row) = ((k % columns) as u32, (k / columns) as u32);
        let (x, y) = (col * tw, row * (th + caption));
        sheet.draw_pixmap(
            x as i32,
            (y + caption) as i32,
            tile.as_ref(),
            &tiny_skia::PixmapPaint::default(),
            Transform::identity(),
            None,
        );
        draw_text(
            &mut sheet,
            f64::from(x) + 4.0,
            f64::from(y) + 12.0,
            &format!("frame {frame}"),
            10.0,
            Rgba::rgb(60, 60, 60),
            Anchor::Start,
            None,
        );
    }
    sheet
}
