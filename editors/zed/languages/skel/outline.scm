; Zed's outline of a skeleton (.skel): its declarations and compounds.

(declaration
  name: (joint) @name) @item

(compound
  "begin" @context
  head: (head) @name) @item
