; Made from editors/tree-sitter/skel/queries/locals.scm by editors/tree-sitter/sync-queries.py for Neovim: edit that file, then run the script.

(declaration
  name: (joint) @local.definition)

(head) @local.reference

(compound
  (joint) @local.reference)

(limb
  (joint) @local.reference)

(source_file
  (joint) @local.reference)
