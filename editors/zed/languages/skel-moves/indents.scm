; Made from editors/tree-sitter/moves/queries/indents.scm by editors/tree-sitter/sync-queries.py for Zed: edit that file, then run the script.

(repeat
  "end" @end) @indent

(together
  "end" @end) @indent
