; Made from editors/tree-sitter/moves/queries/folds.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

[
  (repeat)
  (together)
  (comment)
] @fold
