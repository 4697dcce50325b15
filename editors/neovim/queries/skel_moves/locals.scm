; Made from editors/tree-sitter/moves/queries/locals.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

(joint) @local.reference
