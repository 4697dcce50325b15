; Made from editors/tree-sitter/skel/queries/indents.scm by editors/tree-sitter/sync-queries.py for Zed: edit that file, then run the script.

(compound
  "end" @end) @indent

(limb) @indent

(declaration) @indent
