//! Pictures of frames: a figure drawn as its segments and joints, in one view or the four of
//! the paper's Figure 7, one frame or the trace of a whole sequence, with a ground line or
//! grid. A [`Picture`] is a flat list of 2-D primitives in pixels, which the SVG and raster
//! back ends draw the same way.

use crate::camera::{Bounds, Camera, View};
use glam::{DVec2, DVec3};
use skel_frames::Frames;

/// A colour with opacity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rgba {
    pub r: u8,
    pub g: u8,
    pub b: u8,
    /// `0.0..=1.0`.
    pub a: f64,
}

impl Rgba {
    pub const fn rgb(r: u8, g: u8, b: u8) -> Rgba {
        Rgba { r, g, b, a: 1.0 }
    }

    pub fn with_alpha(self, a: f64) -> Rgba {
        Rgba {
            a: a.clamp(0.0, 1.0),
            ..self
        }
    }

    /// `#rrggbb`.
    pub fn hex(&self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

/// Where a text's anchor point is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
}

/// A drawing primitive, in pixels.
#[derive(Clone, Debug, PartialEq)]
pub enum Prim {
    Line {
        a: DVec2,
        b: DVec2,
        width: f64,
        color: Rgba,
    },
    Dot {
        centre: DVec2,
        radius: f64,
        color: Rgba,
    },
    Text {
        at: DVec2,
        text: String,
        size: f64,
        color: Rgba,
        anchor: Anchor,
    },
    /// From here to the next `Clip` (or the end of the list), draw only inside this
    /// rectangle: a cell of a layout that does not fill the picture (the four views) clips
    /// to itself, so no view draws into its neighbours.
    Clip(Cell),
}

/// A rectangle of a picture, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    pub origin: DVec2,
    pub width: f64,
    pub height: f64,
}

/// What to draw: primitives in painting order on a background.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub background: Rgba,
    pub prims: Vec<Prim>,
}

/// How a figure is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Segment width in pixels (at the nearest depth, in perspective).
    pub line_width: f64,
    /// Joint dot radius in pixels; 0 for none.
    pub joint_radius: f64,
    /// Joint names beside the joints.
    pub labels: bool,
    /// In perspective, farther segments thinner and fainter.
    pub depth_cue: bool,
    /// The ground line (orthographic side views) or grid (top and perspective).
    pub ground: bool,
    pub background: Rgba,
    pub bone: Rgba,
    pub joint: Rgba,
    pub ground_color: Rgba,
    pub text: Rgba,
}

impl Default for Style {
    fn default() -> Style {
        Style {
            line_width: 3.0,
            joint_radius: 3.5,
            labels: false,
            depth_cue: true,
            ground: true,
            background: Rgba::rgb(250, 250, 247),
            bone: Rgba::rgb(28, 48, 74),
            joint: Rgba::rgb(214, 96, 38),
            ground_color: Rgba::rgb(150, 150, 140),
            text: Rgba::rgb(60, 60, 60),
        }
    }
}

/// Views in a picture: each a view and its cell (origin, width, height) in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub width: u32,
    pub height: u32,
    pub cells: Vec<(View, DVec2, f64, f64)>,
}

impl Layout {
    /// One view filling the picture.
    pub fn single(view: View, width: u32, height: u32) -> Layout {
        Layout {
            width,
            height,
            cells: vec![(view, DVec2::ZERO, f64::from(width), f64::from(height))],
        }
    }

    /// The clip to draw `cell` in: none for a cell that is the whole picture.
    pub fn clip(&self, cell: &(View, DVec2, f64, f64)) -> Option<Prim> {
        let (_, origin, width, height) = *cell;
        let whole = origin == DVec2::ZERO
            && width >= f64::from(self.width)
            && height >= f64::from(self.height);
        (!whole).then_some(Prim::Clip(Cell {
            origin,
            width,
            height,
        }))
    }

    /// The paper's Figure 7: front and side above, top and perspective below.
    pub fn four(width: u32, height: u32) -> Layout {
        let (w, h) = (f64::from(width) / 2.0, f64::from(height) / 2.0);
        Layout {
            width,
            height,
            cells: vec![
                (View::Front, DVec2::new(0.0, 0.0), w, h),
                (View::Side, DVec2::new(w, 0.0), w, h),
                (View::Top, DVec2::new(0.0, h), w, h),
                (View::DEFAULT_PERSPECTIVE, DVec2::new(w, h), w, h),
            ],
        }
    }
}

/// The height of the ground: the lowest joint of the first frame (the figure stands on it).
pub fn ground_height(frames: &Frames) -> f64 {
    frames
        .frames
        .first()
        .map(|f| {
            f.positions
                .iter()
                .map(|p| p[1])
                .filter(|y| y.is_finite())
                .fold(f64::INFINITY, f64::min)
        })
        .filter(|y| y.is_finite())
        .unwrap_or(0.0)
}

/// The box that frames a whole sequence: every joint of every frame, and the ground.
pub fn sequence_bounds(frames: &Frames) -> Bounds {
    let points = frames
        .frames
        .iter()
        .flat_map(|f| f.positions.iter().map(|&p| DVec3::from(p)));
    let mut bounds = Bounds::of(points).unwrap_or(Bounds {
        min: DVec3::ZERO,
        max: DVec3::ONE,
    });
    bounds.min.y = bounds.min.y.min(ground_height(frames));
    // A flat figure (all in one plane) still gets a box to fit.
    let pad = (bounds.size().max_element() * 0.02).max(1e-3);
    bounds.min -= DVec3::splat(pad);
    bounds.max += DVec3::splat(pad);
    bounds
}

/// Why `view` of `frames` cannot be drawn, if it cannot: a perspective eye at the very point
/// it looks at (given, or by default the sequence's centre) has no direction to look in, and
/// would draw a blank picture.
pub fn view_problem(view: View, frames: &Frames) -> Option<String> {
    let View::Perspective {
        eye: Some(eye),
        target,
        ..
    } = view
    else {
        return None;
    };
    let bounds = sequence_bounds(frames);
    // A millionth of the framed box: nearer than that, the direction is rounding noise.
    let near = bounds.size().length() * 1e-6;
    ((crate::camera::looked_at(target, bounds) - eye).length() <= near).then(|| {
        let point = |p: DVec3| {
            [p.x, p.y, p.z]
                .map(|v| skel_diagnostics::decimal(v, 4))
                .join(",")
        };
        match target {
            Some(_) => format!(
                "--eye and --target are the same point ({}): the camera has no direction to look in",
                point(eye)
            ),
            None => format!(
                "--eye {} is the point the camera looks at (the sequence's centre, as no --target \
                 is given): the camera has no direction to look in",
                point(eye)
            ),
        }
    })
}

/// The cameras of a layout, fitted to a sequence: the same framing for every frame, so a
/// played sequence does not jump about.
pub fn cameras(layout: &Layout, frames: &Frames) -> Vec<Camera> {
    let bounds = sequence_bounds(frames);
    layout
        .cells
        .iter()
        .map(|&(view, origin, w, h)| Camera::fit(view, bounds, origin, w, h))
        .collect()
}

/// The segments of a figure: joint to parent, except a parent that is the top node (`body`
/// is a reference point, not a bone).
pub fn segments(frames: &Frames) -> Vec<(usize, usize)> {
    frames
        .joints
        .iter()
        .enumerate()
        .filter_map(|(j, joint)| {
            let p = joint.parent? as usize;
            frames.joints[p].parent.map(|_| (p, j))
        })
        .collect()
}

/// Draws one sequence in one layout and style. The framing (one fit for the whole
/// sequence), the segments and the ground are worked out once, so each frame costs only
/// its own figure.
pub struct Renderer<'a> {
    frames: &'a Frames,
    layout: Layout,
    style: Style,
    cams: Vec<Camera>,
    segs: Vec<(usize, usize)>,
    /// The background, the ground and the cells' names and borders.
    shared: Picture,
}

impl<'a> Renderer<'a> {
    pub fn new(frames: &'a Frames, layout: &Layout, style: &Style) -> Renderer<'a> {
        let cams = cameras(layout, frames);
        let bounds = sequence_bounds(frames);
        let ground = ground_height(frames);
        let mut shared = blank(layout, style);
        for (cell, cam) in layout.cells.iter().zip(&cams) {
            shared.prims.extend(layout.clip(cell));
            decorate(&mut shared, cell, cam, bounds, ground, layout, style);
        }
        Renderer {
            frames,
            layout: layout.clone(),
            style: style.clone(),
            cams,
            segs: segments(frames),
            shared,
        }
    }

    pub fn frames(&self) -> usize {
        self.frames.frames.len()
    }

    /// Frame `index`, in every view of the layout.
    pub fn frame(&self, index: usize) -> Picture {
        let mut picture = self.shared.clone();
        self.pose_into(&mut picture.prims, index);
        picture
    }

    /// Only frame `index`'s figure, without what every frame shares ([`Renderer::shared`]).
    pub fn figure_only(&self, index: usize) -> Vec<Prim> {
        let mut prims = Vec::new();
        self.pose_into(&mut prims, index);
        prims
    }

    /// What every frame shares: the background, the ground, the cells' names.
    pub fn shared(&self) -> &Picture {
        &self.shared
    }

    fn pose_into(&self, prims: &mut Vec<Prim>, index: usize) {
        for (cell, cam) in self.layout.cells.iter().zip(&self.cams) {
            prims.extend(self.layout.clip(cell));
            draw_pose(
                prims,
                cam,
                self.frames,
                &self.segs,
                index,
                &self.style,
                1.0,
                self.style.labels,
            );
        }
    }

    /// Every `every`-th frame overlaid, older frames fainter (the paper's trace mode, its
    /// Figure 5). The last frame is always drawn, at full strength.
    pub fn trace(&self, every: usize) -> Picture {
        let mut picture = self.shared.clone();
        let n = self.frames();
        let mut shown: Vec<usize> = (0..n).step_by(every.max(1)).collect();
        if n > 0 && shown.last() != Some(&(n - 1)) {
            shown.push(n - 1);
        }
        let style = &self.style;
        let faint = Style {
            line_width: (style.line_width * 0.6).max(0.5),
            joint_radius: style.joint_radius * 0.5,
            ..style.clone()
        };
        for (cell, cam) in self.layout.cells.iter().zip(&self.cams) {
            picture.prims.extend(self.layout.clip(cell));
            for (k, &f) in shown.iter().enumerate() {
                let age = if shown.len() > 1 {
                    k as f64 / (shown.len() - 1) as f64
                } else {
                    1.0
                };
                let last = k + 1 == shown.len();
                draw_pose(
                    &mut picture.prims,
                    cam,
                    self.frames,
                    &self.segs,
                    f,
                    if last { style } else { &faint },
                    0.12 + 0.88 * age,
                    last && style.labels,
                );
            }
        }
        picture
    }

    pub fn layout(&self) -> &Layout {
        &self.layout
    }
}

/// One frame of a sequence, in every view of the layout (for many frames, make a
/// [`Renderer`] once).
pub fn render_frame(frames: &Frames, index: usize, layout: &Layout, style: &Style) -> Picture {
    Renderer::new(frames, layout, style).frame(index)
}

/// The trace of a sequence: see [`Renderer::trace`].
pub fn render_trace(frames: &Frames, every: usize, layout: &Layout, style: &Style) -> Picture {
    Renderer::new(frames, layout, style).trace(every)
}

fn blank(layout: &Layout, style: &Style) -> Picture {
    Picture {
        width: layout.width,
        height: layout.height,
        background: style.background,
        prims: Vec::new(),
    }
}

/// A round step of about a tenth of `extent`: 1, 2 or 5 times a power of ten.
pub fn nice_step(extent: f64) -> f64 {
    let raw = (extent / 10.0).max(1e-9);
    let power = 10f64.powf(raw.log10().floor());
    let m = raw / power;
    power
        * if m < 1.5 {
            1.0
        } else if m < 3.5 {
            2.0
        } else if m < 7.5 {
            5.0
        } else {
            10.0
        }
}

/// The ground and, in a four-view layout, the cell's name and border.
fn decorate(
    picture: &mut Picture,
    cell: &(View, DVec2, f64, f64),
    cam: &Camera,
    bounds: Bounds,
    ground: f64,
    layout: &Layout,
    style: &Style,
) {
    let (view, origin, w, h) = *cell;
    if style.ground {
        let extent = bounds.size().x.max(bounds.size().z);
        let step = nice_step(extent * 1.5);
        let grid_lines = |lo: f64, hi: f64| {
            let first = (lo / step).floor() as i64 - 1;
            let last = (hi / step).ceil() as i64 + 1;
            (first..=last.min(first + 400)).map(move |i| i as f64 * step)
        };
        let (x0, x1) = (bounds.min.x - extent * 0.25, bounds.max.x + extent * 0.25);
        let (z0, z1) = (bounds.min.z - extent * 0.25, bounds.max.z + extent * 0.25);
        let color = style.ground_color;
        let mut line = |a: DVec3, b: DVec3, width: f64, color: Rgba| {
            if cam.in_front(a) && cam.in_front(b) {
                let (pa, _) = cam.project(a);
                let (pb, _) = cam.project(b);
                picture.prims.push(Prim::Line {
                    a: pa,
                    b: pb,
                    width,
                    color,
                });
            }
        };
        match view {
            View::Front | View::Side => {
                // The ground line across the cell, with a tick per step of progression.
                let c = bounds.centre();
                let (p, _) = cam.project(DVec3::new(c.x, ground, c.z));
                picture.prims.push(Prim::Line {
                    a: DVec2::new(origin.x, p.y),
                    b: DVec2::new(origin.x + w, p.y),
                    width: 1.2,
                    color,
                });
                let ticks: Vec<DVec3> = if view == View::Front {
                    grid_lines(x0, x1)
                        .map(|x| DVec3::new(x, ground, c.z))
                        .collect()
                } else {
                    grid_lines(z0, z1)
                        .map(|z| DVec3::new(c.x, ground, z))
                        .collect()
                };
                for t in ticks {
                    let (q, _) = cam.project(t);
                    if q.x >= origin.x && q.x <= origin.x + w {
                        picture.prims.push(Prim::Line {
                            a: DVec2::new(q.x, p.y),
                            b: DVec2::new(q.x, p.y + 5.0),
                            width: 1.0,
                            color,
                        });
                    }
                }
            }
            View::Top | View::Perspective { .. } => {
                let faint = color.with_alpha(0.45);
                for x in grid_lines(x0, x1) {
                    line(
                        DVec3::new(x, ground, z0),
                        DVec3::new(x, ground, z1),
                        0.8,
                        faint,
                    );
                }
                for z in grid_lines(z0, z1) {
                    line(
                        DVec3::new(x0, ground, z),
                        DVec3::new(x1, ground, z),
                        0.8,
                        faint,
                    );
                }
            }
        }
    }
    if layout.cells.len() > 1 {
        picture.prims.push(Prim::Text {
            at: origin + DVec2::new(10.0, 20.0),
            text: view.name().to_string(),
            size: 14.0,
            color: style.text,
            anchor: Anchor::Start,
        });
        let border = style.ground_color.with_alpha(0.6);
        let corners = [
            origin,
            origin + DVec2::new(w, 0.0),
            origin + DVec2::new(w, h),
            origin + DVec2::new(0.0, h),
        ];
        for i in 0..4 {
            picture.prims.push(Prim::Line {
                a: corners[i],
                b: corners[(i + 1) % 4],
                width: 1.0,
                color: border,
            });
        }
    }
}

/// One pose: segments far to near (so near ones paint over), then joints, then labels.
#[allow(clippy::too_many_arguments)]
fn draw_pose(
    prims: &mut Vec<Prim>,
    cam: &Camera,
    frames: &Frames,
    segs: &[(usize, usize)],
    index: usize,
    style: &Style,
    opacity: f64,
    labels: bool,
) {
    let Some(frame) = frames.frames.get(index) else {
        return;
    };
    let projected: Vec<(DVec2, f64, bool)> = frame
        .positions
        .iter()
        .map(|&p| {
            let p = DVec3::from(p);
            let (q, depth) = cam.project(p);
            (q, depth, cam.in_front(p) && q.is_finite())
        })
        .collect();
    let cue = |depth: f64| {
        if style.depth_cue && cam.is_perspective() {
            0.35 + 0.65 * cam.nearness(depth)
        } else {
            1.0
        }
    };
    let mut order: Vec<(f64, usize, usize)> = segs
        .iter()
        .filter(|&&(a, b)| projected[a].2 && projected[b].2)
        .map(|&(a, b)| ((projected[a].1 + projected[b].1) * 0.5, a, b))
        .collect();
    order.sort_by(|x, y| y.0.total_cmp(&x.0));
    for (depth, a, b) in order {
        let c = cue(depth);
        prims.push(Prim::Line {
            a: projected[a].0,
            b: projected[b].0,
            width: style.line_width * c,
            color: style.bone.with_alpha(opacity * c),
        });
    }
    if style.joint_radius > 0.0 {
        for (j, &(q, depth, ok)) in projected.iter().enumerate() {
            // The top node is a reference point: no dot.
            if ok && frames.joints[j].parent.is_some() {
                let c = cue(depth);
                prims.push(Prim::Dot {
                    centre: q,
                    radius: style.joint_radius * c,
                    color: style.joint.with_alpha(opacity * c),
                });
            }
        }
    }
    if labels {
        for (j, &(q, _, ok)) in projected.iter().enumerate() {
            if ok {
                prims.push(Prim::Text {
                    at: q + DVec2::new(style.joint_radius + 3.0, -3.0),
                    text: frames.joints[j].name.clone(),
                    size: 10.0,
                    color: style.text.with_alpha(opacity),
                    anchor: Anchor::Start,
                });
            }
        }
    }
}

/// A sequence split for animation: what every frame shares (background, ground, cell
/// names) and each frame's own figure.
pub fn render_parts(frames: &Frames, layout: &Layout, style: &Style) -> (Picture, Vec<Vec<Prim>>) {
    let renderer = Renderer::new(frames, layout, style);
    let per_frame = (0..renderer.frames())
        .map(|f| renderer.figure_only(f))
        .collect();
    (renderer.shared().clone(), per_frame)
}
