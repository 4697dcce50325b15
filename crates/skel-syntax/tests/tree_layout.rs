//! The compact description nodes: their size, and the parts of compounds and limbs that
//! are derived from a node's span or kept beside the nodes.

use skel_diagnostics::FileId;
use skel_syntax::tree::{CompoundParts, LimbParts, Node, NodeId, NodeKind, SkelTree};

/// The parts of every compound and limb of `tree`, as text, in node order.
fn parts(text: &str, tree: &SkelTree) -> Vec<String> {
    let at = |s: skel_diagnostics::Span| format!("{:?}@{}", &text[s.range()], s.start);
    let opt = |s: Option<skel_diagnostics::Span>| s.map_or("-".to_string(), at);
    (0..tree.nodes.len() as NodeId)
        .filter_map(|id| match (tree.compound(id), tree.limb(id)) {
            (Some(CompoundParts { begin, head, end }), None) => {
                Some(format!("compound {} {} {}", at(begin), opt(head), opt(end)))
            }
            (None, Some(LimbParts { open, close })) => {
                Some(format!("limb {} {}", at(open), opt(close)))
            }
            (None, None) => None,
            (Some(_), Some(_)) => panic!("node {id} is both a compound and a limb"),
        })
        .collect()
}

#[test]
fn a_node_stays_small() {
    // A big figure has more than one node per joint: at 28 bytes instead of 64 a
    // million-joint parse touches about 50 MB less memory.
    assert!(
        std::mem::size_of::<Node>() <= 28,
        "{}",
        std::mem::size_of::<Node>()
    );
    assert!(std::mem::size_of::<NodeKind>() <= 8);
}

#[test]
fn compound_and_limb_parts_of_a_well_formed_description() {
    let text = "begin body\n  (hip /* c */ knee)\n  begin  neck (head) end\nend\n";
    let parsed = skel_syntax::parse_skeleton(text, FileId(0));
    assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    assert_eq!(
        parts(text, &parsed.tree),
        [
            r#"limb "("@13 ")"@30"#,
            r#"limb "("@46 ")"@51"#,
            r#"compound "begin"@34 "neck"@41 "end"@53"#,
            r#"compound "begin"@0 "body"@6 "end"@57"#,
        ]
    );
}

#[test]
fn parts_of_unclosed_and_headless_constructs() {
    // A limb never closed, a compound whose head is missing, a compound never closed.
    let text = "begin body\n  (a b\n  begin ( c ) end\n  begin x (y)\n";
    let parsed = skel_syntax::parse_skeleton(text, FileId(0));
    assert!(!parsed.diagnostics.is_empty());
    let got = parts(text, &parsed.tree);
    assert!(
        got.iter().any(|p| p.starts_with(r#"limb "("@13 -"#)),
        "{got:?}"
    );
    assert!(
        got.iter()
            .any(|p| p.starts_with(r#"compound "begin"@20 - "end"@32"#)),
        "{got:?}"
    );
    assert!(
        got.iter()
            .any(|p| p.starts_with(r#"compound "begin"@0 "body"@6 -"#)),
        "{got:?}"
    );
}

#[test]
fn only_compounds_and_limbs_have_parts() {
    let text = "knee: x 0 150;\nbegin body knee end";
    let tree = skel_syntax::parse_skeleton(text, FileId(0)).tree;
    for id in 0..tree.nodes.len() as NodeId {
        let kind = tree.node(id).kind;
        assert_eq!(
            tree.compound(id).is_some(),
            matches!(kind, NodeKind::Compound { .. })
        );
        assert_eq!(
            tree.limb(id).is_some(),
            matches!(kind, NodeKind::Limb { .. })
        );
    }
}
