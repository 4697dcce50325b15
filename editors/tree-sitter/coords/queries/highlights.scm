; Highlights of coordinate files (.coords), with tree-sitter's standard capture names; the
; editors' copies are made from this file by editors/tree-sitter/sync-queries.py. No node
; gets two captures.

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
