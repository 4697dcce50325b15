; Made from editors/tree-sitter/coords/queries/folds.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

(comment) @fold
