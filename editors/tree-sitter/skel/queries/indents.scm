; Indentation of skeletons (.skel), exactly as skelfmt lays them out, so that re-indenting a
; formatted file changes nothing: a compound's items one level deeper than the line of its
; `begin`, and its `end` back at that line's level; a limb's links, when it breaks, one level
; deeper than its `(` line, and so is a `)` on a line of its own (skelfmt puts it there only
; after an own-line comment, aligned with the links); a declaration's words, when it breaks,
; one level deeper than its name. Several constructs opened on one line
; (`(l_clavicle l_shoulder l_elbow begin l_wrist`) indent the next line once.
;
; Capture names are nvim-treesitter's (0.9 and later); sync-queries.py makes Helix's
; (@indent, @outdent) and Zed's (@indent, @end) from them.

(compound
  "end" @indent.end @indent.branch) @indent.begin

(limb) @indent.begin

(declaration) @indent.begin

; A comment's own lines keep the indentation they have.
(comment) @indent.ignore
