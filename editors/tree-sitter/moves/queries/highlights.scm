; Highlights of movement scripts (.moves), with tree-sitter's standard capture names; the
; editors' copies are made from this file by editors/tree-sitter/sync-queries.py. No node
; gets two captures.

(comment) @comment

[
  "bend"
  "pivot"
  "frame"
  "reset"
  "repeat"
  "together"
  "end"
  "about"
  "over"
] @keyword

; A request: the joint it turns, the pivots, the axis, the angle.
(joint) @variable

(axis) @constant.builtin

(request
  (name) @variable)

(number) @number

; A motor program and its parameters.
(program) @function

(call
  (name) @variable.parameter)

";" @punctuation.delimiter
