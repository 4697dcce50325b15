//! Editor features on coordinate files with `axis` clauses (initial orientations).

use skel_ide::{completions, hover, semantic_tokens, Analysis, CompletionKind, Side, TokenKind};

const SKEL: &str =
    "hip: x -120 30 y -45 45 z -30 45;\nknee: x 0 150;\nbegin body (hip knee ankle) end\n";

fn analysis(coords: &str) -> Analysis {
    Analysis::new(Some(SKEL), Some(coords))
}

fn labels(a: &Analysis, offset: usize) -> Vec<(String, CompletionKind)> {
    completions(a, Side::Coords, offset)
        .into_iter()
        .map(|c| (c.label, c.kind))
        .collect()
}

#[test]
fn the_keyword_is_offered_after_the_position_and_orders_after_the_angles() {
    let coords = "body: 0 1 0;\nhip: 0 1 0 ;\nknee: 0 0.5 0 axis 0 0 20 ;\nankle: 0 0 ;\n";
    let a = analysis(coords);
    let after = |needle: &str| coords.find(needle).unwrap() + needle.len();
    assert_eq!(
        labels(&a, after("hip: 0 1 0 ")),
        [("axis".to_string(), CompletionKind::Keyword)]
    );
    let orders = labels(&a, after("axis 0 0 20 "));
    assert_eq!(orders.len(), 6, "{orders:?}");
    assert!(orders.iter().all(|(_, k)| *k == CompletionKind::Axis));
    assert_eq!(orders[0].0, "XYZ");
    // Not before the position is complete, nor inside the clause's angles.
    assert!(labels(&a, after("ankle: 0 0 ")).is_empty());
    assert!(labels(&a, after("axis 0 ")).is_empty());
}

#[test]
fn the_keyword_and_the_order_are_not_joints() {
    let coords = "body: 0 1 0;\nhip: 0 1 0;\nknee: 0 0.5 0 axis 0 0 20 XYZ;\nankle: 0 0 0;\n";
    let a = analysis(coords);
    let tokens = semantic_tokens(&a, Side::Coords);
    let kind_of = |word: &str| {
        let at = coords.find(word).unwrap();
        tokens.iter().find(|t| t.0 == at).map(|t| t.2)
    };
    assert_eq!(kind_of("axis"), Some(TokenKind::Keyword));
    assert_eq!(kind_of("XYZ"), Some(TokenKind::Axis));
    assert_eq!(kind_of("knee"), Some(TokenKind::Joint));
}

#[test]
fn hover_shows_an_initial_orientation() {
    let coords = "body: 0 1 0;\nhip: 0 1 0;\nknee: 0 0.5 0 axis 0 0 90 XYZ;\nankle: 0 0 0;\n";
    let a = analysis(coords);
    let at = |needle: &str| coords.find(needle).unwrap() + 1;
    let knee = hover(&a, Side::Coords, at("knee")).unwrap().markdown;
    assert!(
        knee.contains("initial orientation of the local axes (quaternion x, y, z, w): (0.000000, 0.000000, 0.707107, 0.707107)"),
        "{knee}"
    );
    let hip = hover(&a, Side::Coords, at("hip")).unwrap().markdown;
    assert!(!hip.contains("orientation"), "{hip}");
}
