; Made from editors/tree-sitter/moves/queries/indents.scm by editors/tree-sitter/sync-queries.py for Helix: edit that file, then run the script.

(repeat
  "end" @outdent) @indent

(together
  "end" @outdent) @indent
