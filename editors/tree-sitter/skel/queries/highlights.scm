; Highlights of skeletons (.skel), with tree-sitter's standard capture names; the editors'
; copies (editors/neovim, editors/helix, editors/zed) are made from this file by
; editors/tree-sitter/sync-queries.py. No node gets two captures, so the order of the
; patterns does not matter (editors disagree on which of two wins).

(comment) @comment

[
  "begin"
  "end"
] @keyword

; A declaration: the joint it declares, its axes and its bounds.
(declaration
  name: (joint) @function)

((axis) @constant.builtin
  (#match? @constant.builtin "^[xyz]$"))

(number) @number

; The description: compound joints and the joints placed under them.
(head) @type

(compound
  (joint) @variable)

(limb
  (joint) @variable)

(source_file
  (joint) @variable)

[
  "("
  ")"
] @punctuation.bracket

[
  ":"
  ";"
] @punctuation.delimiter
