; Made from editors/tree-sitter/skel/queries/folds.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

[
  (compound)
  (limb)
  (comment)
] @fold
