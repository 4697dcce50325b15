/**
 * @file The skeleton language (.skel) of skel, Zeltzer's 1982 skeleton description language.
 * @license MIT OR Apache-2.0
 *
 * This grammar accepts exactly the language of grammar/skeleton.lalrpop, the formal grammar
 * that skel's toolchain parses with. Like it, it is a little wider than the language, so
 * that the checker can give each mistake its own diagnostic: stray numbers, `:`, `;`, `)`
 * and `end`, declarations inside the description and joints or limbs outside it parse (as
 * `stray` nodes and misplaced items), and an ERROR or MISSING node marks only what the
 * LALRPOP grammar rejects too (an unclosed limb or compound, a declaration without `;`, a
 * `begin` without a name, an unterminated comment). crates/skel-tree-sitter tests that the
 * two agree on every file in the repository.
 *
 * Words, labels (`NAME :`), comments and bad characters come from the external scanner
 * (src/scanner.c), which follows skel's lexer rule for rule.
 */

module.exports = grammar({
  name: 'skel',

  externals: $ => [
    $._name,
    $._label,
    $.number,
    $.invalid,
    'begin',
    'end',
    $.comment,
    // Never valid anywhere: the scanner returns it for a comment that runs to the end of
    // the file, which skel reports as an error (E0004), so the tree gets an ERROR there too.
    $._unterminated_comment,
  ],

  extras: $ => [
    $.comment,
    // Rust's char::is_whitespace; the scanner skips the same before every token.
    /[\t\n\v\f\r \u0085\u00a0\u1680\u2000-\u200a\u2028\u2029\u202f\u205f\u3000]/,
  ],

  rules: {
    source_file: $ => repeat($._top_item),

    // Anything that may stand at the top level. Only declarations and one `begin body`
    // compound make a valid skeleton; the rest is the checker's to report.
    _top_item: $ => choice(
      $.declaration,
      $.compound,
      $.limb,
      $._joint,
      alias($._stray_at_top, $.stray),
    ),

    // `NAME : WORD* ;`, e.g. `l_elbow: x -150 0 y -80 80;`. The words are any names, numbers
    // and malformed words; the checker reads them as AXIS LOW HIGH triples.
    declaration: $ => seq(
      field('name', alias($._label, $.joint)),
      ':',
      repeat(choice(alias($._name, $.axis), $.number, $.invalid)),
      ';',
    ),

    // `begin HEAD ITEM* end`: every item is attached to HEAD.
    compound: $ => seq(
      'begin',
      field('head', alias($._name, $.head)),
      repeat($._item),
      'end',
    ),

    _item: $ => choice(
      $._joint,
      $.limb,
      $.compound,
      $.declaration,
      alias($._stray_in_compound, $.stray),
    ),

    // `( LINK* )`: each link is attached to the one before it. A limb directly inside a
    // limb is not a link, so `( a ( b ) )` is a syntax error, as in skel.
    limb: $ => seq(
      '(',
      repeat(choice($._joint, $.compound, alias($._stray_in_limb, $.stray))),
      ')',
    ),

    _joint: $ => alias($._name, $.joint),

    _stray_in_limb: $ => choice($.number, ':', ';', $.invalid),
    _stray_in_compound: $ => choice($.number, ':', ';', $.invalid, ')'),
    _stray_at_top: $ => choice($.number, ':', ';', $.invalid, ')', 'end'),
  },
});
