; Made from editors/tree-sitter/coords/queries/indents.scm by editors/tree-sitter/sync-queries.py for Helix: edit that file, then run the script.

(entry) @indent
