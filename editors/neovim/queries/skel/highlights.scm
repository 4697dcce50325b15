; Made from editors/tree-sitter/skel/queries/highlights.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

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
