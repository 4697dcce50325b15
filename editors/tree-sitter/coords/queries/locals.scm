; Definitions in a coordinate file (.coords): each line places one joint. The joints it
; places are the skeleton's, in another file, so there is nothing to refer to here.

(entry
  name: (joint) @local.definition)
