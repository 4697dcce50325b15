; Folds of movement scripts (.moves): blocks and comments that span lines.

[
  (repeat)
  (together)
  (comment)
] @fold
