; Made from editors/tree-sitter/moves/queries/highlights.scm by editors/tree-sitter/sync-queries.py for Zed: edit that file, then run the script.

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
