; Uses of joints in a movement script (.moves): the joint a request turns and its pivots.
; They are the figure's joints, defined in its skeleton, another file; a script defines
; nothing, so this only marks the uses (for an editor's "highlight the uses of this name").

(joint) @local.reference
