; Folds of skeletons (.skel): compounds, limbs and comments that span lines.

[
  (compound)
  (limb)
  (comment)
] @fold
