; Made from editors/tree-sitter/skel/queries/indents.scm by editors/tree-sitter/sync-queries.py for Helix: edit that file, then run the script.

(compound
  "end" @outdent) @indent

(limb) @indent

(declaration) @indent
