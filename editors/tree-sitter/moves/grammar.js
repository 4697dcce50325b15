/**
 * @file The movement script language (.moves) of skel: requests to the movement processor,
 * one statement a line.
 * @license MIT OR Apache-2.0
 *
 * This grammar accepts exactly the language of grammar/moves.lalrpop, read through skel's
 * token adapter (crates/skel-syntax/src/moves.rs): a line feed outside a comment, or a `;`,
 * ends a statement, and empty lines are nothing. Like the LALRPOP grammar it is wider than
 * the language: a request's words are any names, its numbers any words (`3x` parses, and the
 * checker says it is not a number), a motor program's parameters any names and numbers.
 * An ERROR or MISSING node marks only what LALRPOP rejects too.
 *
 *     bend l_elbow x -30 over 10
 *     pivot body about l_ankle r_ankle x 10
 *     repeat 4
 *       bend l_elbow x -30 over 5
 *     end
 *     kneebend depth 40 over 20
 *
 * The keywords are reserved words: the scanner returns `bend` as the keyword wherever it
 * stands, so a joint named `bend` cannot be moved (as in skel).
 */

const KEYWORDS = ['bend', 'pivot', 'about', 'over', 'repeat', 'together', 'frame', 'reset', 'end'];

module.exports = grammar({
  name: 'skel_moves',

  externals: $ => [
    $._name,
    $.number,
    $.invalid,
    ...KEYWORDS,
    $.comment,
    // Never valid anywhere: a comment that runs to the end of the file (skel's E0004), and
    // `begin`, a word of skeletons that means nothing in a script.
    $._unterminated_comment,
    $._stray,
  ],

  // White space but the line feed, which ends a statement.
  extras: $ => [
    $.comment,
    /[\t\v\f\r \u0085\u00a0\u1680\u2000-\u200a\u2028\u2029\u202f\u205f\u3000]/,
  ],

  rules: {
    // The last statement needs no line end.
    script: $ => seq(repeat($._line), optional($._statement)),

    _line: $ => choice(seq($._statement, $._line_end), $._line_end),

    _line_end: $ => choice('\n', ';'),

    _statement: $ => choice(
      $.request,
      $.frame,
      $.reset,
      $.repeat,
      $.together,
      $.call,
    ),

    // `bend JOINT AXIS ANGLE [over N]` and `pivot JOINT about PIVOT... AXIS ANGLE [over N]`
    // (`bend ... about` is `pivot`). The name just before the angle is the axis.
    request: $ => seq(
      field('verb', choice('bend', 'pivot')),
      field('joint', alias($._name, $.joint)),
      optional(seq(
        repeat($.name),
        choice(field('axis', alias($._name, $.axis)), $.about),
      )),
      field('angle', $._value),
      optional($.over),
    ),

    // `about PIVOT... AXIS`
    about: $ => seq(
      'about',
      repeat(alias($._name, $.joint)),
      field('axis', alias($._name, $.axis)),
    ),

    // `over N`: spread over N frames.
    over: $ => seq('over', field('frames', $._value)),

    // `frame [N]`: hold the pose for N frames.
    frame: $ => seq('frame', optional(field('count', $._value))),

    // `reset`: back to the initial pose.
    reset: _ => 'reset',

    // `repeat N` ... `end`
    repeat: $ => seq(
      'repeat',
      field('count', $._value),
      $._line_end,
      repeat($._line),
      'end',
    ),

    // `together [over N]` ... `end`: the requests inside at once.
    together: $ => seq(
      'together',
      optional($.over),
      $._line_end,
      repeat($._line),
      'end',
    ),

    // `PROGRAM [PARAM VALUE...]... [over N]`: a motor program.
    call: $ => seq(
      field('program', alias($._name, $.program)),
      repeat(choice($.name, $._value)),
      optional($.over),
    ),

    name: $ => $._name,

    _value: $ => choice($.number, $.invalid),
  },
});
