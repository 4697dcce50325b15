; Made from editors/tree-sitter/coords/queries/highlights.scm by editors/tree-sitter/sync-queries.py for Zed: edit that file, then run the script.

(comment) @comment

(entry
  name: (joint) @function)

(number) @number

"axis" @keyword

; The rotation order of an `axis` clause (`XYZ`).
(orientation
  (name) @constant.builtin)

[
  "("
  ")"
] @punctuation.bracket

[
  ":"
  ";"
] @punctuation.delimiter
