//! Applying a coordinate file to a figure: the paper's "second file" of initial coordinates,
//! kept apart from the topology.

use crate::figure::{Axis, Figure, JointId, NO_PARENT};
use crate::suggest::Suggester;
use skel_diagnostics::{Code, Diagnostic, Diagnostics, FileId, Label, Span};
use skel_syntax::token::{non_finite, BadKind, NonFinite, WordKind};
use skel_syntax::tree::CoordsTree;

/// How many joints without coordinates get a diagnostic each before the rest are summarised.
const MISSING_REPORTED: usize = 50;

/// Reads positions from a parsed coordinate file into `figure`, reporting every problem.
/// `text` is the coordinate file's text.
pub fn apply_coords(
    figure: &mut Figure,
    text: &str,
    tree: &CoordsTree,
    diagnostics: &mut Vec<Diagnostic>,
) {
    // Capped per code (skel_diagnostics::PER_CODE), like the checker's.
    let mut sink = Diagnostics::new();
    apply_coords_into(figure, text, tree, &mut sink);
    diagnostics.extend(sink.finish());
}

/// [`apply_coords`] into a sink.
fn apply_coords_into(
    figure: &mut Figure,
    text: &str,
    tree: &CoordsTree,
    diagnostics: &mut Diagnostics,
) {
    let file = tree.file;
    figure.orientations.clear();
    let slice = |span: Span| &text[span.range()];
    let mut suggester: Option<Suggester<'_>> = None;
    let names = figure.names.clone();
    // Adjacent strays on one line (`l_knee 0.09 0.50 0.0;`, its `:` missing) are one mistake.
    let mut strays = tree.strays.iter().copied().peekable();
    while let Some(first) = strays.next() {
        let mut run = first;
        while let Some(&next) = strays.peek() {
            let entry_between = tree
                .entries
                .get(tree.entries.partition_point(|e| e.span.start < run.end));
            if text[run.end as usize..next.start as usize].contains('\n')
                || entry_between.is_some_and(|e| e.span.start < next.start)
            {
                break;
            }
            run = run.cover(next);
            strays.next();
        }
        diagnostics.push_with(Code::StrayToken, run, || {
            Diagnostic::new(
                Code::StrayToken,
                format!(
                    "unexpected `{}` in a coordinate file",
                    crate::check::snippet(text, run).escape_debug()
                ),
                Label::new(run, "expected a line `NAME: X Y Z;`"),
            )
            .with_help("each line names a joint and gives its position: `l_knee: 0.09 0.50 0.0;`")
        });
    }
    for entry in &tree.entries {
        let name = slice(entry.name);
        let position = values(
            text,
            tree.position_words(entry),
            name,
            entry.span,
            diagnostics,
        );
        let orientation = tree
            .orientation_words(entry)
            .map(|(keyword, words)| clause(text, keyword, words, name, diagnostics));
        let Some(joint) = figure.joint(name) else {
            let suggester = suggester.get_or_insert_with(|| Suggester::new(names.iter()));
            let mut d = Diagnostic::new(
                Code::UnknownCoordinateJoint,
                format!("coordinates for `{name}`, which the skeleton does not place"),
                Label::new(entry.name, "unknown joint"),
            );
            d = match suggester.suggest(name) {
                Some(near) => d.with_help(format!("did you mean `{near}`?")),
                None => d.with_help(
                    "remove this line, or place the joint in the skeleton's description",
                ),
            };
            diagnostics.push(d);
            continue;
        };
        let j = joint as usize;
        if let Some(first) = figure.coords_at[j] {
            diagnostics.push(
                Diagnostic::new(
                    Code::DuplicateCoordinates,
                    format!("coordinates for `{name}` are given twice"),
                    Label::new(entry.name, "given again here"),
                )
                .with_secondary(first, "first given here")
                .with_help("keep one line per joint"),
            );
            continue;
        }
        figure.coords_at[j] = Some(entry.span);
        if let Some(p) = position {
            figure.positions[j] = p;
        }
        if let Some(Some(clause)) = orientation {
            let q = clause.quaternion();
            if q != IDENTITY {
                // Allocated at the first joint with an orientation: a figure without any
                // keeps the array empty (see `Figure::orientations`).
                if figure.orientations.is_empty() {
                    figure.orientations = vec![IDENTITY; figure.len()];
                }
                figure.orientations[j] = q;
            }
        }
    }
    missing(figure, file, text.len(), diagnostics);
    zero_length(figure, diagnostics);
}

/// Validates `X Y Z`: exactly three finite numbers.
fn values(
    text: &str,
    words: &[skel_syntax::tree::Word],
    name: &str,
    line: Span,
    diagnostics: &mut Diagnostics,
) -> Option<[f64; 3]> {
    let mut out = [0.0; 3];
    let mut ok = true;
    // `AXIS 0 0 20 XYZ`: a mis-written clause, reported once below rather than word by word
    // (only looked for where the count is wrong: a correct line costs nothing more).
    let capitalised = (words.len() != 3)
        .then(|| {
            words
                .iter()
                .position(|w| text[w.span.range()].eq_ignore_ascii_case(AXIS_KEYWORD))
        })
        .flatten();
    for (k, word) in words[..capitalised.unwrap_or(words.len())]
        .iter()
        .enumerate()
    {
        let t = &text[word.span.range()];
        match number(t, word.kind) {
            Ok(v) => {
                if k < 3 {
                    out[k] = v;
                }
            }
            Err(why) => {
                ok = false;
                let what = why.what();
                let why = match why {
                    NotFinite::NaN => "NaN is not a position".to_string(),
                    NotFinite::Infinite => "an infinite coordinate is not a position".to_string(),
                    why => why.to_string(t),
                };
                diagnostics.push(
                    Diagnostic::new(
                        Code::NonFiniteCoordinate,
                        format!("coordinate `{}` of `{name}` {what}", t.escape_debug()),
                        Label::new(word.span, why),
                    )
                    .with_help("coordinates are finite decimals such as `0.09` or `-1.5`"),
                );
            }
        }
    }
    if words.len() != 3 {
        ok = false;
        let (span, label) = if words.len() > 3 {
            (words[3].span.cover(words[words.len() - 1].span), "extra")
        } else {
            (line, "expected three values: X Y Z")
        };
        // The keyword is lower case, so this is not an orientation.
        let help = match capitalised.map(|k| &text[words[k].span.range()]) {
            Some(written) => format!(
                "to give the joint's initial orientation, write the keyword `{AXIS_KEYWORD}` in lower case, not `{written}`"
            ),
            None => format!("write `{name}: X Y Z;`"),
        };
        diagnostics.push(
            Diagnostic::new(
                Code::WrongCoordinateCount,
                format!(
                    "`{name}` has {} coordinate{}; a position has three",
                    words.len(),
                    if words.len() == 1 { "" } else { "s" }
                ),
                Label::new(span, label),
            )
            .with_help(help),
        );
    }
    ok.then_some(out)
}

/// Why a word is not a finite number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum NotFinite {
    TooLarge,
    NotANumber,
    NaN,
    Infinite,
    Exponent,
    Other,
}

impl NotFinite {
    /// What the word is, for the message: `1e5` is a finite number, only written in a way
    /// skel does not read.
    fn what(self) -> &'static str {
        match self {
            NotFinite::Exponent => "is written with an exponent",
            NotFinite::TooLarge | NotFinite::NaN | NotFinite::Infinite => "is not a finite number",
            NotFinite::NotANumber | NotFinite::Other => "is not a number",
        }
    }

    fn to_string(self, text: &str) -> String {
        match self {
            NotFinite::TooLarge => "too large: not a finite number".to_string(),
            NotFinite::NotANumber => "not a number".to_string(),
            NotFinite::NaN => "NaN is not a number here".to_string(),
            NotFinite::Infinite => "an infinite value is not allowed here".to_string(),
            NotFinite::Exponent => format!(
                "exponents are not supported: write `{}`",
                text.parse::<f64>().unwrap_or_default()
            ),
            NotFinite::Other => "expected a number, e.g. `0.5` or `-12`".to_string(),
        }
    }
}

/// A word's value when it is a finite number, or why it is not.
fn number(text: &str, kind: WordKind) -> Result<f64, NotFinite> {
    if kind == WordKind::Number {
        return match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(NotFinite::TooLarge),
        };
    }
    Err(match (kind, non_finite(text)) {
        (WordKind::Bad(BadKind::Char), _) => NotFinite::NotANumber,
        (_, Some(NonFinite::NaN)) => NotFinite::NaN,
        (_, Some(NonFinite::Infinite)) => NotFinite::Infinite,
        _ if text.parse::<f64>().is_ok_and(f64::is_finite) => NotFinite::Exponent,
        _ => NotFinite::Other,
    })
}

/// The identity rotation as a quaternion `[x, y, z, w]`.
pub const IDENTITY: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

/// A joint's initial orientation as a coordinate line's `axis` clause gives it: angles in
/// degrees about the global x, y and z axes, and the order in which those rotations apply,
/// each about the *fixed* global axes, as an Acclaim ASF file's `axis` line means it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orientation {
    /// The angles about x, y and z, in that order whatever `order` is, in degrees.
    pub degrees: [f64; 3],
    /// The axis turned about first, second and third.
    pub order: [Axis; 3],
}

impl Orientation {
    /// The rotation taking the joint's local axes to global ones: for the order `XYZ`,
    /// `Rz(AZ) · Ry(AY) · Rx(AX)` (x applied first), as a unit quaternion `[x, y, z, w]`.
    /// Its columns, as a matrix, are the joint's local x, y and z axes.
    ///
    /// ```
    /// use skel_model::coords::Orientation;
    /// use skel_model::Axis;
    /// let q = Orientation { degrees: [0.0, 0.0, 90.0], order: [Axis::X, Axis::Y, Axis::Z] }
    ///     .quaternion();
    /// let h = std::f64::consts::FRAC_1_SQRT_2;
    /// assert!((q[2] - h).abs() < 1e-15 && (q[3] - h).abs() < 1e-15);
    /// ```
    pub fn quaternion(&self) -> [f64; 4] {
        let mut q = IDENTITY;
        for axis in self.order {
            // Each later rotation about a fixed axis multiplies from the left.
            q = multiply(about(axis, self.degrees[axis.index()]), q);
        }
        q
    }
}

/// The rotation by `degrees` about a coordinate axis, as `[x, y, z, w]`.
fn about(axis: Axis, degrees: f64) -> [f64; 4] {
    let (s, c) = (degrees.to_radians() * 0.5).sin_cos();
    let mut q = [0.0, 0.0, 0.0, c];
    q[axis.index()] = s;
    q
}

/// The Hamilton product `a · b` of quaternions `[x, y, z, w]`: `b` applied first.
fn multiply(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

/// The keyword of the clause, as the builder recognises it.
const AXIS_KEYWORD: &str = skel_syntax::builder::AXIS_KEYWORD;

/// A rotation order word: a permutation of the letters x, y and z, in either case (`XYZ`,
/// `zxy`), or why it is not one.
fn rotation_order(word: &str) -> Result<[Axis; 3], String> {
    let mut order = [Axis::X; 3];
    let letters: Vec<char> = word.chars().collect();
    for (k, c) in letters.iter().enumerate() {
        let axis = match c.to_ascii_lowercase() {
            'x' => Axis::X,
            'y' => Axis::Y,
            'z' => Axis::Z,
            _ => return Err(format!("`{}` is not an axis letter", c.escape_debug())),
        };
        if letters[..k].iter().any(|d| d.eq_ignore_ascii_case(c)) {
            return Err(format!("`{}` appears twice", c.to_ascii_lowercase()));
        }
        if k < 3 {
            order[k] = axis;
        }
    }
    if letters.len() != 3 {
        return Err(format!(
            "{} letter{}: an order names all three axes",
            letters.len(),
            if letters.len() == 1 { "" } else { "s" }
        ));
    }
    Ok(order)
}

/// Validates the words of an `axis` clause, `AX AY AZ ORDER`, reporting every problem.
fn clause(
    text: &str,
    keyword: &skel_syntax::tree::Word,
    words: &[skel_syntax::tree::Word],
    name: &str,
    diagnostics: &mut Diagnostics,
) -> Option<Orientation> {
    const EXAMPLE: &str = "`axis 0 0 20 XYZ`";
    // The order is the first name (not `nan` or `inf`, which are bad angles); the angles are
    // the words before it.
    let order_at = words.iter().position(|w| {
        w.kind == WordKind::Name
            && !matches!(
                number(&text[w.span.range()], w.kind),
                Err(NotFinite::NaN | NotFinite::Infinite)
            )
    });
    let angles = &words[..order_at.unwrap_or(words.len())];
    let mut ok = true;
    let mut degrees = [0.0; 3];
    for (k, word) in angles.iter().enumerate() {
        let t = &text[word.span.range()];
        match number(t, word.kind) {
            Ok(v) => {
                if k < 3 {
                    degrees[k] = v;
                }
            }
            Err(why) => {
                ok = false;
                diagnostics.push(
                    Diagnostic::new(
                        Code::NonFiniteOrientationAngle,
                        format!(
                            "angle `{}` of the orientation of `{name}` is not a finite number",
                            t.escape_debug()
                        ),
                        Label::new(word.span, why.to_string(t)),
                    )
                    .with_help("orientation angles are finite decimals in degrees, such as `20` or `-12.5`"),
                );
            }
        }
    }
    if angles.len() != 3 {
        ok = false;
        let (span, label) = match angles.len() {
            0 => (keyword.span, "expected three angles after this: AX AY AZ"),
            1 | 2 => (
                keyword.span.cover(angles[angles.len() - 1].span),
                "expected three angles: AX AY AZ",
            ),
            _ => (angles[3].span.cover(angles[angles.len() - 1].span), "extra"),
        };
        diagnostics.push(
            Diagnostic::new(
                Code::OrientationAngleCount,
                format!(
                    "the orientation of `{name}` has {} angle{}; it needs three, about x, y and z",
                    angles.len(),
                    if angles.len() == 1 { "" } else { "s" }
                ),
                Label::new(span, label),
            )
            .with_help(format!(
                "write `{AXIS_KEYWORD}` then the angles about x, y and z in degrees, then the order, e.g. {EXAMPLE}"
            )),
        );
    }
    let Some(order_at) = order_at else {
        // An empty clause has had its diagnostic: one is enough.
        if !words.is_empty() {
            let last = words.last().map_or(keyword.span, |w| w.span);
            diagnostics.push(
                Diagnostic::new(
                    Code::BadRotationOrder,
                    format!("the orientation of `{name}` has no rotation order"),
                    Label::new(last.after(), "expected the order here, e.g. `XYZ`"),
                )
                .with_help(format!(
                    "end the clause with the order in which the rotations apply, e.g. {EXAMPLE}"
                )),
            );
        }
        return None;
    };
    let order_word = words[order_at];
    let written = &text[order_word.span.range()];
    let rest = &words[order_at + 1..];
    // `X Y Z`: the order split into words.
    let joined: String = std::iter::once(written)
        .chain(rest.iter().map(|w| &text[w.span.range()]))
        .collect();
    let split_order = !rest.is_empty() && rotation_order(&joined).is_ok();
    let order = match rotation_order(written) {
        Ok(order) => Some(order),
        Err(why) => {
            let help = if split_order {
                format!("write the order as one word: `{joined}`")
            } else {
                "the order is the letters x, y and z, each once, in the order the rotations apply (either case): `XYZ` turns about x first".to_string()
            };
            diagnostics.push(
                Diagnostic::new(
                    Code::BadRotationOrder,
                    format!(
                        "`{}` is not a rotation order (in the orientation of `{name}`)",
                        written.escape_debug()
                    ),
                    Label::new(order_word.span, why),
                )
                .with_help(help),
            );
            None
        }
    };
    if let (Some(first), Some(last)) = (rest.first(), rest.last()) {
        ok = false;
        // `X Y Z` was reported once, as a split order.
        if !split_order {
            diagnostics.push(
                Diagnostic::new(
                    Code::ExtraAfterRotationOrder,
                    format!(
                        "unexpected `{}` after the rotation order of `{name}`",
                        text[first.span.start as usize..last.span.end as usize].escape_debug()
                    ),
                    Label::new(first.span.cover(last.span), "nothing may follow the order"),
                )
                .with_secondary(order_word.span, "the order")
                .with_help(format!(
                    "the clause ends with its order: {EXAMPLE}; remove what follows or end the line with `;`"
                )),
            );
        }
    }
    let order = order?;
    ok.then_some(Orientation { degrees, order })
}

fn missing(figure: &Figure, file: FileId, len: usize, diagnostics: &mut Diagnostics) {
    let eof = Span::new(file, len..len);
    // A joint placed twice (E0204) has one line of coordinates, which the first placement
    // takes: the repeat is not missing any.
    let missing: Vec<JointId> = (0..figure.len() as JointId)
        .filter(|&j| figure.coords_at[j as usize].is_none())
        .filter(|&j| figure.joint(figure.name(j)) == Some(j))
        .collect();
    for &j in missing.iter().take(MISSING_REPORTED) {
        let name = figure.name(j);
        diagnostics.push(
            Diagnostic::new(
                Code::MissingCoordinates,
                format!("no coordinates for `{name}`"),
                Label::new(eof, format!("expected a line `{name}: X Y Z;`")),
            )
            .with_secondary(
                figure.placed_at[j as usize],
                format!("`{name}` is placed here"),
            )
            .with_help(format!("add `{name}: X Y Z;` to the coordinate file")),
        );
    }
    if missing.len() > MISSING_REPORTED {
        let rest = &missing[MISSING_REPORTED..];
        let sample: Vec<&str> = rest.iter().take(5).map(|&j| figure.name(j)).collect();
        diagnostics.push(
            Diagnostic::new(
                Code::MissingCoordinates,
                format!("{} more joints have no coordinates", rest.len()),
                Label::new(eof, "expected their lines"),
            )
            .with_note(format!("among them: {}", sample.join(", ")))
            .with_help("every joint placed in the skeleton needs a line `NAME: X Y Z;`"),
        );
    }
}

/// Warns where a joint sits exactly on its parent. The edge from the top node is not a bone
/// (`body` is the figure's reference frame), so it is exempt.
fn zero_length(figure: &Figure, diagnostics: &mut Diagnostics) {
    for j in 0..figure.len() {
        let p = figure.parent[j];
        if p == NO_PARENT || figure.parent[p as usize] == NO_PARENT {
            continue;
        }
        let (Some(at), Some(parent_at)) = (figure.coords_at[j], figure.coords_at[p as usize])
        else {
            continue;
        };
        if figure.positions[j] == figure.positions[p as usize]
            && figure.positions[j].iter().all(|v| v.is_finite())
        {
            let (name, parent) = (figure.name(j as u32), figure.name(p));
            diagnostics.push(
                Diagnostic::new(
                    Code::ZeroLengthSegment,
                    format!("`{name}` is at the same point as `{parent}`, to which it is attached"),
                    Label::new(at, "zero-length segment"),
                )
                .with_secondary(parent_at, format!("`{parent}` is here"))
                .with_note("a segment of length zero has no direction: rotations about its joint move nothing")
                .with_help(format!("move `{name}` away from `{parent}`")),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `q · v · q⁻¹` for a unit quaternion `[x, y, z, w]`.
    fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
        let p = multiply(
            multiply(q, [v[0], v[1], v[2], 0.0]),
            [-q[0], -q[1], -q[2], q[3]],
        );
        [p[0], p[1], p[2]]
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12)
    }

    #[test]
    fn xyz_turns_about_fixed_x_first_then_y_then_z() {
        // Rz(90) · Ry(90) · Rx(90) applied to x: Rx keeps x, Ry(90) takes x to -z, Rz keeps
        // -z. Applied to y: Rx(90) takes y to z, Ry(90) takes z to x, Rz(90) takes x to y.
        let xyz = Orientation {
            degrees: [90.0, 90.0, 90.0],
            order: [Axis::X, Axis::Y, Axis::Z],
        }
        .quaternion();
        assert!(close(rotate(xyz, [1.0, 0.0, 0.0]), [0.0, 0.0, -1.0]));
        assert!(close(rotate(xyz, [0.0, 1.0, 0.0]), [0.0, 1.0, 0.0]));
        // ZYX: Rx(90) · Ry(90) · Rz(90), z first. x → y (Rz) → y (Ry) → z (Rx).
        let zyx = Orientation {
            degrees: [90.0, 90.0, 90.0],
            order: [Axis::Z, Axis::Y, Axis::X],
        }
        .quaternion();
        assert!(close(rotate(zyx, [1.0, 0.0, 0.0]), [0.0, 0.0, 1.0]));
    }

    #[test]
    fn the_angles_are_about_x_y_z_whatever_the_order() {
        // One non-zero angle: the order does not matter.
        for order in ["XYZ", "zxy", "YzX"] {
            let order = rotation_order(order).unwrap();
            let q = Orientation {
                degrees: [0.0, 0.0, 20.0],
                order,
            }
            .quaternion();
            let (s, c) = 20f64.to_radians().sin_cos();
            assert!(close(rotate(q, [1.0, 0.0, 0.0]), [c, s, 0.0]));
        }
    }

    #[test]
    fn rotation_orders() {
        assert_eq!(rotation_order("Zxy"), Ok([Axis::Z, Axis::X, Axis::Y]));
        assert!(rotation_order("XXZ").unwrap_err().contains("twice"));
        assert!(rotation_order("XY").unwrap_err().contains("2 letters"));
        assert!(rotation_order("XYW").unwrap_err().contains("`W`"));
        assert!(rotation_order("XYZX").is_err());
    }

    fn figure(coords: &str) -> crate::Checked {
        let mut checked =
            crate::check_skeleton("knee: x 0 150;\nbegin body (hip knee ankle) end", FileId(0));
        crate::apply_coords_text(&mut checked, coords, FileId(1));
        checked
    }

    #[test]
    fn a_clause_sets_the_joints_orientation_and_only_its() {
        let checked =
            figure("body: 0 1 0;\nhip: 0 1 0;\nknee: 0 0.5 0 axis 0 0 90 XYZ;\nankle: 0 0 0;");
        assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
        let f = &checked.figure;
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let knee = f.orientation(f.joint("knee").unwrap());
        assert!((knee[2] - h).abs() < 1e-15 && (knee[3] - h).abs() < 1e-15);
        assert_eq!(f.orientation(f.joint("hip").unwrap()), IDENTITY);
        assert_eq!(f.orientations.len(), f.len());
    }

    #[test]
    fn without_clauses_no_orientations_are_stored() {
        let checked =
            figure("body: 0 1 0;\nhip: 0 1 0 axis 0 0 0 xyz;\nknee: 0 0.5 0;\nankle: 0 0 0;");
        assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
        assert!(!checked.figure.has_orientations());
        assert_eq!(checked.figure.orientation(1), IDENTITY);
    }

    #[test]
    fn a_joint_placed_twice_needs_one_line_of_coordinates() {
        let mut checked = crate::check_skeleton("begin body (head jaw) (neck jaw) end", FileId(0));
        crate::apply_coords_text(
            &mut checked,
            "body: 0 0 0;\nhead: 0 1 0;\njaw: 0 2 0;\nneck: 1 1 0;",
            FileId(1),
        );
        let codes: Vec<Code> = checked.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, [Code::JointPlacedTwice]);
    }

    #[test]
    fn a_malformed_clause_leaves_the_identity_and_the_position() {
        let checked =
            figure("body: 0 1 0;\nhip: 0 1 0;\nknee: 0 0.5 0 axis 0 0 90 XXY;\nankle: 0 0 0;");
        let codes: Vec<Code> = checked.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, [Code::BadRotationOrder]);
        let f = &checked.figure;
        let knee = f.joint("knee").unwrap();
        assert_eq!(f.orientation(knee), IDENTITY);
        assert_eq!(f.positions[knee as usize], [0.0, 0.5, 0.0]);
    }
}
