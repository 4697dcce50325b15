; Pairs Zed matches and highlights in skeletons (.skel).

(limb
  "(" @open
  ")" @close)

(compound
  "begin" @open
  "end" @close)
