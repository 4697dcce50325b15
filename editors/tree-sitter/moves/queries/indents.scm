; Indentation of movement scripts (.moves): a block's statements one level deeper than its
; `repeat` or `together`, its `end` back at that level.
; Capture names are nvim-treesitter's; sync-queries.py makes Helix's and Zed's.

(repeat
  "end" @indent.end @indent.branch) @indent.begin

(together
  "end" @indent.end @indent.branch) @indent.begin

; A comment's own lines keep the indentation they have.
(comment) @indent.ignore
