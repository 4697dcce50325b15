//! The bundled figures, `(name, skeleton, coordinates)`: embedded so that `skelsim` has
//! something to check and move on a fresh machine, and so that the language server can check
//! a movement script named after one (`human-wave.moves`) with no skeleton beside it. The
//! files are `skeletons/*` at the repository root.

/// Every bundled figure: `(name, skeleton text, coordinate file text)`.
pub const FIGURES: &[(&str, &str, &str)] = &[
    (
        "human",
        include_str!("../../../skeletons/human.skel"),
        include_str!("../../../skeletons/human.coords"),
    ),
    (
        "dragon",
        include_str!("../../../skeletons/dragon.skel"),
        include_str!("../../../skeletons/dragon.coords"),
    ),
    (
        "hand",
        include_str!("../../../skeletons/hand.skel"),
        include_str!("../../../skeletons/hand.coords"),
    ),
];

/// The bundled figure of this name: `(skeleton, coordinates)`.
pub fn find(name: &str) -> Option<(&'static str, &'static str)> {
    FIGURES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, skel, coords)| (skel, coords))
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_bundled_figure_checks_clean() {
        for &(name, skel, coords) in super::FIGURES {
            let mut checked = crate::check_skeleton(skel, skel_diagnostics::FileId(0));
            crate::apply_coords_text(&mut checked, coords, skel_diagnostics::FileId(1));
            assert!(!checked.has_errors(), "{name}: {:?}", checked.diagnostics);
        }
        assert_eq!(super::find("hand").map(|f| f.0), Some(super::FIGURES[2].1));
        assert!(super::find("robot").is_none());
    }
}
