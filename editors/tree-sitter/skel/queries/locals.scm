; Definitions and uses of joints in a skeleton (.skel): a declaration defines a joint, and
; every place the description names it uses it. The file is the one scope (every
; highlighter starts with one for the whole file, so none is captured). A highlighter
; that reads locals (tree-sitter's, Helix's) colours a placed joint that is declared (so has
; axes) like its declaration, and a rigid, undeclared one as a plain variable.

(declaration
  name: (joint) @local.definition)

(head) @local.reference

(compound
  (joint) @local.reference)

(limb
  (joint) @local.reference)

(source_file
  (joint) @local.reference)
