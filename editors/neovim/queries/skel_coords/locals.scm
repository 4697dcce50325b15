; Made from editors/tree-sitter/coords/queries/locals.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

(entry
  name: (joint) @local.definition)
