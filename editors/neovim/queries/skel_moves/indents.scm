; Made from editors/tree-sitter/moves/queries/indents.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

(repeat
  "end" @indent.end @indent.branch) @indent.begin

(together
  "end" @indent.end @indent.branch) @indent.begin

; A comment's own lines keep the indentation they have.
(comment) @indent.ignore
