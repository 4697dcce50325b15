; Made from editors/tree-sitter/skel/queries/indents.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

(compound
  "end" @indent.end @indent.branch) @indent.begin

(limb) @indent.begin

(declaration) @indent.begin

; A comment's own lines keep the indentation they have.
(comment) @indent.ignore
