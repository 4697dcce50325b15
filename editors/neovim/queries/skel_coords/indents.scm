; Made from editors/tree-sitter/coords/queries/indents.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

(entry) @indent.begin

; A comment's own lines keep the indentation they have.
(comment) @indent.ignore
