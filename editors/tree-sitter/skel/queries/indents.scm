; Indentation of skeletons (.skel), as skelfmt lays them out: a compound's items one level
; deeper than the line of its `begin`, its `end` back at that line's level; a limb's links,
; when it breaks, one level deeper than its `(` line. Several constructs opened on one line
; (`(l_clavicle l_shoulder l_elbow begin l_wrist`) indent the next line once.
;
; Capture names are nvim-treesitter's (0.9 and later); sync-queries.py makes Helix's
; (@indent, @outdent) and Zed's (@indent, @end) from them.

(compound
  "end" @indent.end @indent.branch) @indent.begin

(limb
  ")" @indent.end @indent.branch) @indent.begin

; A comment's own lines keep the indentation they have.
(comment) @indent.ignore
