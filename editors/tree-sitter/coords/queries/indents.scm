; Indentation of coordinate files (.coords): one line a joint, at the left margin; a line
; continued onto the next (a long `axis` clause) continues one level deeper.
; Capture names are nvim-treesitter's; sync-queries.py makes Helix's and Zed's.

(entry) @indent.begin

; A comment's own lines keep the indentation they have.
(comment) @indent.ignore
