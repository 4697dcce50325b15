//! The stable diagnostic codes. A code never changes meaning once released; retired codes
//! are not reused. `E` codes are errors and `W` codes warnings by default. The hundreds say
//! where a problem is found: 0xx lexing and parsing, 1xx declarations, 2xx the description,
//! 3xx coordinate files, 4xx movement scripts, 5xx moving a figure (found while a script
//! runs), 6xx importing motion-capture files (ASF/AMC, BVH), 9xx the files themselves.

use crate::Severity;

macro_rules! codes {
    ($($variant:ident = $code:literal, $slug:literal, $severity:ident, $summary:literal;)*) => {
        /// A stable diagnostic code.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Code {
            $(#[doc = $summary] $variant,)*
        }

        impl Code {
            /// Every code, in numeric order.
            pub const ALL: &'static [Code] = &[$(Code::$variant,)*];

            /// The code as users see it, e.g. `E0204`.
            pub fn as_str(self) -> &'static str {
                match self { $(Code::$variant => $code,)* }
            }

            /// A kebab-case name, e.g. `joint-placed-twice`, for JSON output and docs.
            pub fn slug(self) -> &'static str {
                match self { $(Code::$variant => $slug,)* }
            }

            /// One sentence saying what the code means.
            pub fn summary(self) -> &'static str {
                match self { $(Code::$variant => $summary,)* }
            }

            pub fn default_severity(self) -> Severity {
                match self { $(Code::$variant => Severity::$severity,)* }
            }

            /// Looks a code up by its `E0204` form or its slug.
            pub fn parse(text: &str) -> Option<Code> {
                Code::ALL.iter().copied().find(|c| c.as_str().eq_ignore_ascii_case(text) || c.slug() == text)
            }
        }
    };
}

codes! {
    InvalidUtf8 = "E0001", "invalid-utf8", Error, "The file is not valid UTF-8.";
    InvalidCharacter = "E0002", "invalid-character", Error, "A character that cannot start any token.";
    MalformedWord = "E0003", "malformed-word", Error, "A word that is neither a name nor a number, such as `1.2.3` or `4x`.";
    UnterminatedComment = "E0004", "unterminated-comment", Error, "A `/*` comment that is never closed by `*/`.";
    NestedCommentOpener = "W0005", "nested-comment-opener", Warning, "A `/*` inside a comment: comments do not nest, so the first `*/` ends the comment.";
    UnexpectedToken = "E0010", "unexpected-token", Error, "A token where the grammar allows none of its kind.";
    UnclosedLimb = "E0011", "unclosed-limb", Error, "A limb `(` that is not closed by `)`.";
    UnclosedCompound = "E0012", "unclosed-compound", Error, "A `begin` that is never closed by `end`.";
    UnmatchedEnd = "E0013", "unmatched-end", Error, "An `end` with no `begin` to close.";
    UnmatchedParen = "E0014", "unmatched-paren", Error, "A `)` with no limb to close.";
    MissingSemicolon = "E0015", "missing-semicolon", Error, "A declaration or coordinate line not ended by `;`.";
    MissingCompoundHead = "E0016", "missing-compound-head", Error, "A `begin` not followed by the name of the compound joint.";
    MisplacedDeclaration = "E0017", "misplaced-declaration", Error, "A declaration inside or after the description part.";
    StrayToken = "E0018", "stray-token", Error, "A number, `:` or `;` in the description part, where only joint names, limbs and compounds belong.";
    UnknownAxis = "E0101", "unknown-axis", Error, "An axis letter other than `x`, `y` or `z`.";
    DuplicateAxis = "E0102", "duplicate-axis", Error, "An axis declared twice for one joint.";
    MissingBound = "E0103", "missing-bound", Error, "An axis with fewer than two constraint bounds.";
    ExtraBound = "E0104", "extra-bound", Error, "A number after an axis's two bounds.";
    NotANumber = "E0105", "not-a-number", Error, "A bound that is not a number.";
    BoundBeyond360 = "W0106", "bound-beyond-360", Warning, "A bound beyond ±360 degrees.";
    InitialPoseOutsideRange = "W0107", "initial-pose-outside-range", Warning, "The initial pose (angle 0) lies outside an axis's constraint range.";
    DuplicateDeclaration = "E0108", "duplicate-declaration", Error, "A joint declared twice.";
    MissingDescription = "E0201", "missing-description", Error, "A skeleton with no description part (`begin body ... end`).";
    TopNodeNotBody = "E0202", "top-node-not-body", Error, "The top compound is not named `body`.";
    SecondDescription = "E0203", "second-description", Error, "A second top-level description after `begin body ... end`.";
    JointPlacedTwice = "E0204", "joint-placed-twice", Error, "A joint placed twice in the description.";
    DeclaredNotPlaced = "W0205", "declared-not-placed", Warning, "A declared joint that the description never places.";
    EmptyLimb = "E0206", "empty-limb", Error, "A limb `( )` with no links.";
    EmptyCompound = "E0207", "empty-compound", Error, "A compound with no dependents.";
    LimbOutsideCompound = "E0208", "limb-outside-compound", Error, "A limb at the top level, outside every compound.";
    JointOutsideCompound = "E0209", "joint-outside-compound", Error, "A joint name at the top level, outside every compound.";
    UnknownCoordinateJoint = "E0301", "unknown-coordinate-joint", Error, "Coordinates for a joint the skeleton does not place.";
    MissingCoordinates = "E0302", "missing-coordinates", Error, "A placed joint with no coordinates.";
    DuplicateCoordinates = "E0303", "duplicate-coordinates", Error, "Coordinates given twice for one joint.";
    NonFiniteCoordinate = "E0304", "non-finite-coordinate", Error, "A coordinate that is not a finite number (NaN, infinite or not a number at all).";
    WrongCoordinateCount = "E0305", "wrong-coordinate-count", Error, "A coordinate line without exactly three values.";
    ZeroLengthSegment = "W0306", "zero-length-segment", Warning, "Two connected joints at the same point.";
    OrientationAngleCount = "E0307", "orientation-angle-count", Error, "An `axis` clause of a coordinate line without exactly three angles before its rotation order.";
    NonFiniteOrientationAngle = "E0308", "non-finite-orientation-angle", Error, "An angle of an `axis` clause that is not a finite number.";
    BadRotationOrder = "E0309", "bad-rotation-order", Error, "An `axis` clause whose rotation order is missing or is not the letters x, y and z, each once.";
    ExtraAfterRotationOrder = "E0310", "extra-after-rotation-order", Error, "Words after the rotation order of an `axis` clause.";
    UnclosedBlock = "E0401", "unclosed-block", Error, "A `repeat` or `together` block in a movement script that is never closed by `end`.";
    UnknownJoint = "E0402", "unknown-joint", Error, "A movement script names a joint the figure does not have.";
    UndeclaredAxis = "E0403", "undeclared-axis", Error, "A request turns a joint about an axis it does not declare (a rigid joint declares none).";
    PivotNotDistal = "E0404", "pivot-not-distal", Error, "A pivot joint that is not below the turning joint in the figure's tree.";
    MalformedRequest = "E0405", "malformed-request", Error, "A request whose words are not `JOINT AXIS ANGLE` (bend) or `JOINT about PIVOT... AXIS ANGLE` (pivot).";
    InvalidNumber = "E0406", "invalid-number", Error, "An angle that is not a finite number, or a count that is not a whole number in range.";
    UnknownProgram = "E0407", "unknown-program", Error, "A statement that is neither a request nor a known motor program.";
    InvalidParameter = "E0408", "invalid-parameter", Error, "A motor program's parameter that it does not take, that is missing, or whose value is of the wrong kind.";
    TooManyFrames = "E0409", "too-many-frames", Error, "A script that would produce more frames than the limit.";
    NestedTooDeeply = "E0410", "nested-too-deeply", Error, "Blocks in a movement script nested more than 64 deep.";
    NotAllowedTogether = "E0411", "not-allowed-together", Error, "A statement inside a `together` block that is not a bend or a pivot.";
    NoFigureForScript = "W0412", "no-figure-for-script", Warning, "The language server found no figure for a movement script (no `NAME.skel` beside `NAME-anything.moves`, no bundled `NAME`): only its syntax is checked.";
    RolesNotFound = "E0413", "roles-not-found", Error, "A motor program cannot find the legs it needs from the figure's tree and coordinates (two for `walk`, six for `tripod`; docs/walking.md), and the call names none.";
    RequestShortened = "W0501", "request-shortened", Warning, "A request shortened to the largest angle that keeps every joint within its constraints.";
    PivotsOffAxis = "E0502", "pivots-off-axis", Error, "Pivot joints that do not all lie on the axis of rotation.";
    PivotDetaches = "E0503", "pivot-detaches", Error, "A local pivot that would pull a joint away from its parent, stretching a segment.";
    MissingSection = "E0601", "missing-section", Error, "An imported file lacks a section or field it needs (ASF `:bonedata`, a bone's `length`, BVH `MOTION`, ...).";
    UnexpectedInput = "E0602", "unexpected-input", Error, "Text in an imported file that its format does not allow where it stands.";
    ValueNotANumber = "E0603", "value-not-a-number", Error, "A value in an imported file that is not a finite number (a word, NaN, or infinite where a limit is not expected).";
    InfiniteLimit = "W0604", "infinite-limit", Warning, "An ASF limit of `inf`: the axis is imported unconstrained.";
    DuplicateBone = "E0605", "duplicate-bone", Error, "A bone or joint defined twice in an imported file, or given twice in one motion frame.";
    UnknownBone = "E0606", "unknown-bone", Error, "An imported hierarchy or motion names a bone the skeleton does not define.";
    HierarchyCycle = "E0607", "hierarchy-cycle", Error, "An ASF `:hierarchy` that gives a bone a second parent or makes it its own ancestor.";
    BoneNotInHierarchy = "W0608", "bone-not-in-hierarchy", Warning, "A bone of `:bonedata` that the `:hierarchy` never attaches: it is not imported.";
    DuplicateDof = "E0609", "duplicate-dof", Error, "A degree of freedom (ASF `dof`, BVH channel) listed twice for one bone.";
    UnknownChannel = "E0610", "unknown-channel", Error, "An ASF `dof` or `order`, or a BVH channel, that is not one of the format's names.";
    ChannelCountMismatch = "E0611", "channel-count-mismatch", Error, "A BVH `CHANNELS` count that disagrees with the names after it, or ASF `limits` that disagree with `dof`.";
    WrongValueCount = "E0612", "wrong-value-count", Error, "A motion line with more or fewer values than its bone's channels.";
    TruncatedMotion = "E0613", "truncated-motion", Error, "Motion that ends early: fewer frames than the file declares, or a frame missing a bone.";
    FrameOutOfOrder = "E0614", "frame-out-of-order", Error, "An AMC frame number that does not follow the one before it.";
    MotionOutsideLimits = "W0615", "motion-outside-limits", Warning, "Imported motion turns a joint outside its limits (one warning per joint and axis).";
    ImportTooLarge = "E0616", "import-too-large", Error, "An imported file with more frames or bones than skel imports.";
    IgnoredChannel = "W0617", "ignored-channel", Warning, "A translation channel on a joint below the root's dependents (ASF `tx`/`l` on any bone, BVH position deeper than a child of the root): skel's joints only turn, so it is ignored.";
    UnknownSection = "W0618", "unknown-section", Warning, "An ASF section or bone field, or an AMC header, that skel does not know: ignored.";
    UnreadableFile = "E0901", "unreadable-file", Error, "A file that cannot be read.";
    FileTooLarge = "E0902", "file-too-large", Error, "A file larger than 4 GiB.";
    NothingToCheck = "W0903", "nothing-to-check", Warning, "A folder given to `skelsim check` that holds no skeleton (`.skel` file): most likely the wrong folder.";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_prefixed_by_severity() {
        let mut seen = std::collections::HashSet::new();
        for code in Code::ALL {
            assert!(seen.insert(code.as_str()), "{} twice", code.as_str());
            assert!(seen.insert(code.slug()), "{} twice", code.slug());
            let prefix = match code.default_severity() {
                Severity::Error => 'E',
                Severity::Warning => 'W',
            };
            assert!(code.as_str().starts_with(prefix), "{}", code.as_str());
            assert_eq!(Code::parse(code.as_str()), Some(*code));
            assert_eq!(Code::parse(code.slug()), Some(*code));
        }
    }
}
