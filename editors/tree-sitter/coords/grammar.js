/**
 * @file The coordinate language (.coords) of skel: the initial position, and optionally the
 * initial orientation, of every placed joint.
 * @license MIT OR Apache-2.0
 *
 * This grammar accepts exactly the language of grammar/coords.lalrpop. Like it, it reads a
 * line's values as any words (the checker validates three finite numbers, then
 * `axis AX AY AZ ORDER`), and any token outside a line is a `stray` for the checker to
 * report; an ERROR or MISSING node marks only what LALRPOP rejects too: a line not ended by
 * `;` before something that cannot be a value, or an unterminated comment.
 *
 *     l_knee: 0.09 0.50 0.0;
 *     lfemur: 0.1 0.9 0.0 axis 0 0 20 XYZ;
 *
 * The keyword `axis` is lower case and starts the clause only after a line's first values,
 * where the scanner returns it as a keyword; anywhere else (a joint named `axis`, a second
 * `axis` in the clause) it is a name, as in skel.
 */

module.exports = grammar({
  name: 'skel_coords',

  externals: $ => [
    $._name,
    $._label,
    $.number,
    $.invalid,
    'begin',
    'end',
    'axis',
    $.comment,
    // Never valid anywhere: a comment that runs to the end of the file (skel's E0004).
    $._unterminated_comment,
  ],

  extras: $ => [
    $.comment,
    /[\t\n\v\f\r \u0085\u00a0\u1680\u2000-\u200a\u2028\u2029\u202f\u205f\u3000]/,
  ],

  rules: {
    source_file: $ => repeat(choice($.entry, $.stray)),

    // `NAME : X Y Z [axis AX AY AZ ORDER] ;`
    entry: $ => seq(
      field('name', alias($._label, $.joint)),
      ':',
      repeat($._value),
      optional($.orientation),
      ';',
    ),

    // `axis AX AY AZ ORDER`: the joint's initial local axes.
    orientation: $ => seq('axis', repeat($._value)),

    _value: $ => choice($.name, $.number, $.invalid),

    name: $ => $._name,

    // Tokens that belong to no line; the checker reports each.
    stray: $ => choice($.name, $.number, $.invalid, 'begin', 'end', '(', ')', ':', ';'),
  },
});
