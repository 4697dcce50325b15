//! Cameras: the orthographic front, side and top views, a perspective view, and framing
//! that fits a whole sequence into a picture.
//!
//! World coordinates are the figure's: y up, the figure facing +z, its left side at +x.
//! Screen coordinates are pixels, x to the right and y down.

use glam::{DVec2, DVec3};

/// Which way a camera looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    /// From in front (+z), looking back: the figure's left side on the picture's right.
    Front,
    /// From the figure's right (−x): it faces right, so it walks to the right.
    Side,
    /// From above, the figure facing up the picture.
    Top,
    /// A perspective view from `eye` toward `target`, with a vertical field of view in
    /// degrees; `None` for both puts the eye in front, to the right and above, at a
    /// distance that fits the sequence.
    Perspective {
        eye: Option<DVec3>,
        target: Option<DVec3>,
        fov: f64,
    },
}

impl View {
    pub const DEFAULT_PERSPECTIVE: View = View::Perspective {
        eye: None,
        target: None,
        fov: 35.0,
    };

    pub fn name(&self) -> &'static str {
        match self {
            View::Front => "front",
            View::Side => "side",
            View::Top => "top",
            View::Perspective { .. } => "perspective",
        }
    }

    /// The view's name and its camera's "right" and "up" directions, for orthographic views.
    fn ortho_axes(&self) -> Option<(DVec3, DVec3)> {
        match self {
            View::Front => Some((DVec3::X, DVec3::Y)),
            View::Side => Some((DVec3::Z, DVec3::Y)),
            View::Top => Some((-DVec3::X, DVec3::Z)),
            View::Perspective { .. } => None,
        }
    }
}

/// A world-space box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: DVec3,
    pub max: DVec3,
}

impl Bounds {
    pub fn of(points: impl IntoIterator<Item = DVec3>) -> Option<Bounds> {
        let mut it = points.into_iter().filter(|p| p.is_finite());
        let first = it.next()?;
        let (min, max) = it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
        Some(Bounds { min, max })
    }

    pub fn centre(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }

    pub fn size(&self) -> DVec3 {
        self.max - self.min
    }

    pub fn corners(&self) -> [DVec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            DVec3::new(a.x, a.y, a.z),
            DVec3::new(b.x, a.y, a.z),
            DVec3::new(a.x, b.y, a.z),
            DVec3::new(b.x, b.y, a.z),
            DVec3::new(a.x, a.y, b.z),
            DVec3::new(b.x, a.y, b.z),
            DVec3::new(a.x, b.y, b.z),
            DVec3::new(b.x, b.y, b.z),
        ]
    }
}

/// A camera fitted to a picture: world points to pixels, with a depth for cueing.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    pub view: View,
    kind: Kind,
    /// Pixels per normalised unit, and the pixel the view's centre lands on.
    scale: f64,
    offset: DVec2,
    /// The depth range of the framed sequence, for depth cueing.
    pub near: f64,
    pub far: f64,
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Ortho {
        right: DVec3,
        up: DVec3,
    },
    /// A pinhole camera at `eye` with an orthonormal basis, `tan_half` the tangent of half
    /// the vertical field of view.
    Perspective {
        eye: DVec3,
        right: DVec3,
        up: DVec3,
        forward: DVec3,
        tan_half: f64,
    },
}

/// The point a perspective camera looks at: its `--target`, else the framed box's centre.
pub fn looked_at(target: Option<DVec3>, bounds: Bounds) -> DVec3 {
    target.unwrap_or(bounds.centre())
}

/// How much of the picture the framed sequence fills, at most.
const FILL: f64 = 0.86;

impl Camera {
    /// A camera for `view` that fits `bounds` (the whole sequence, and the ground) into a
    /// `width` × `height` pixel rectangle at `origin`, keeping proportions.
    pub fn fit(view: View, bounds: Bounds, origin: DVec2, width: f64, height: f64) -> Camera {
        let kind = match view.ortho_axes() {
            Some((right, up)) => Kind::Ortho { right, up },
            None => {
                let View::Perspective { eye, target, fov } = view else {
                    unreachable!("only perspective has no orthographic axes")
                };
                let target = looked_at(target, bounds);
                let radius = (bounds.size().length() * 0.5).max(1e-6);
                let distance = radius / (fov.to_radians() * 0.5).tan() * 1.15;
                let eye = eye.unwrap_or_else(|| {
                    target + DVec3::new(-0.55, 0.35, 1.0).normalize() * distance
                });
                let forward = (target - eye).try_normalize().unwrap_or(-DVec3::Z);
                // Looking straight up or down: any horizontal "right" will do.
                let right = forward.cross(DVec3::Y).try_normalize().unwrap_or(DVec3::X);
                Kind::Perspective {
                    eye,
                    right,
                    up: right.cross(forward),
                    forward,
                    tan_half: (fov.clamp(1.0, 170.0).to_radians() * 0.5).tan(),
                }
            }
        };
        let mut camera = Camera {
            view,
            kind,
            scale: 1.0,
            offset: DVec2::ZERO,
            near: 0.0,
            far: 1.0,
        };
        // Fit the projected box (or, in perspective, its corners) into the rectangle.
        let projected: Vec<(DVec2, f64)> = bounds
            .corners()
            .iter()
            .map(|&c| camera.normalised(c))
            .collect();
        let (lo, hi) = projected.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), (p, _)| (lo.min(*p), hi.max(*p)),
        );
        let extent = (hi - lo).max(DVec2::splat(1e-9));
        camera.scale = (width * FILL / extent.x).min(height * FILL / extent.y);
        let centre = (lo + hi) * 0.5;
        camera.offset = origin + DVec2::new(width, height) * 0.5
            - DVec2::new(centre.x, -centre.y) * camera.scale;
        camera.near = projected.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        camera.far = projected
            .iter()
            .map(|p| p.1)
            .fold(f64::NEG_INFINITY, f64::max);
        camera
    }

    /// A point in normalised view coordinates (x right, y up) and its depth (distance along
    /// the view direction).
    fn normalised(&self, p: DVec3) -> (DVec2, f64) {
        match self.kind {
            Kind::Ortho { right, up } => {
                let forward = up.cross(right);
                (DVec2::new(p.dot(right), p.dot(up)), -p.dot(forward))
            }
            Kind::Perspective {
                eye,
                right,
                up,
                forward,
                tan_half,
            } => {
                let d = p - eye;
                let z = d.dot(forward).max(1e-9);
                (
                    DVec2::new(
                        // Square pixels: x and y share one scale, which the fit chooses for
                        // the cell's shape, so the aspect ratio must not divide x again.
                        d.dot(right) / (z * tan_half),
                        d.dot(up) / (z * tan_half),
                    ),
                    d.length(),
                )
            }
        }
    }

    /// The pixel a world point lands on, and its depth.
    pub fn project(&self, p: DVec3) -> (DVec2, f64) {
        let (n, depth) = self.normalised(p);
        (
            DVec2::new(
                self.offset.x + n.x * self.scale,
                self.offset.y - n.y * self.scale,
            ),
            depth,
        )
    }

    /// Whether a point is in front of a perspective camera (always, for orthographic ones).
    pub fn in_front(&self, p: DVec3) -> bool {
        match self.kind {
            Kind::Ortho { .. } => true,
            Kind::Perspective { eye, forward, .. } => (p - eye).dot(forward) > 1e-9,
        }
    }

    /// Depth cue in `0..=1`: 1 nearest, 0 farthest, of the framed sequence.
    pub fn nearness(&self, depth: f64) -> f64 {
        if self.far - self.near < 1e-12 {
            1.0
        } else {
            (1.0 - (depth - self.near) / (self.far - self.near)).clamp(0.0, 1.0)
        }
    }

    pub fn is_perspective(&self) -> bool {
        matches!(self.kind, Kind::Perspective { .. })
    }

    /// Pixels per world unit at the view's centre (orthographic views: everywhere).
    pub fn pixels_per_unit(&self) -> f64 {
        self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Bounds {
        Bounds {
            min: DVec3::new(-0.5, 0.0, -0.5),
            max: DVec3::new(0.5, 2.0, 0.5),
        }
    }

    #[test]
    fn front_view_puts_the_figures_left_on_the_right_and_up_up() {
        let cam = Camera::fit(View::Front, unit_box(), DVec2::ZERO, 100.0, 100.0);
        let (left, _) = cam.project(DVec3::new(0.5, 1.0, 0.0));
        let (right, _) = cam.project(DVec3::new(-0.5, 1.0, 0.0));
        let (head, _) = cam.project(DVec3::new(0.0, 2.0, 0.0));
        let (feet, _) = cam.project(DVec3::new(0.0, 0.0, 0.0));
        assert!(left.x > right.x);
        assert!(head.y < feet.y);
        // Fitted: the box's 2-unit height fills 86 of the 100 pixels, centred.
        assert!((feet.y - head.y - 86.0).abs() < 1e-9);
        assert!(((head.y + feet.y) / 2.0 - 50.0).abs() < 1e-9);
    }

    #[test]
    fn side_view_shows_the_figure_facing_right_and_top_view_facing_up() {
        let side = Camera::fit(View::Side, unit_box(), DVec2::ZERO, 100.0, 100.0);
        let (front, _) = side.project(DVec3::new(0.0, 1.0, 0.5));
        let (back, _) = side.project(DVec3::new(0.0, 1.0, -0.5));
        assert!(front.x > back.x);
        let top = Camera::fit(View::Top, unit_box(), DVec2::ZERO, 100.0, 100.0);
        let (ahead, _) = top.project(DVec3::new(0.0, 1.0, 0.5));
        let (behind, _) = top.project(DVec3::new(0.0, 1.0, -0.5));
        assert!(ahead.y < behind.y);
    }

    #[test]
    fn perspective_fits_the_box_and_cues_depth() {
        let cam = Camera::fit(
            View::DEFAULT_PERSPECTIVE,
            unit_box(),
            DVec2::ZERO,
            200.0,
            100.0,
        );
        for c in unit_box().corners() {
            let (p, depth) = cam.project(c);
            assert!(
                p.x >= 0.0 && p.x <= 200.0 && p.y >= 0.0 && p.y <= 100.0,
                "{p}"
            );
            assert!((0.0..=1.0).contains(&cam.nearness(depth)));
        }
        // The default eye is in front: a point at +z is nearer than one at -z.
        let (_, near) = cam.project(DVec3::new(0.0, 1.0, 0.5));
        let (_, far) = cam.project(DVec3::new(0.0, 1.0, -0.5));
        assert!(cam.nearness(near) > cam.nearness(far));
    }

    #[test]
    fn perspective_keeps_proportions_in_a_wide_cell() {
        // A unit square facing the camera head-on is as wide as it is high on screen, in a
        // square picture and in a wide one.
        let square = Bounds {
            min: DVec3::new(-0.5, -0.5, 0.0),
            max: DVec3::new(0.5, 0.5, 0.0),
        };
        for (w, h) in [(100.0, 100.0), (300.0, 100.0)] {
            let view = View::Perspective {
                eye: Some(DVec3::new(0.0, 0.0, 5.0)),
                target: Some(DVec3::ZERO),
                fov: 30.0,
            };
            let cam = Camera::fit(view, square, DVec2::ZERO, w, h);
            let (a, _) = cam.project(DVec3::new(-0.5, -0.5, 0.0));
            let (b, _) = cam.project(DVec3::new(0.5, 0.5, 0.0));
            let (dx, dy) = ((b.x - a.x).abs(), (b.y - a.y).abs());
            assert!((dx - dy).abs() < 1e-9, "{w}x{h}: {dx} wide, {dy} high");
        }
    }
}
