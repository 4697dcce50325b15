; Pairs Zed matches and highlights in movement scripts (.moves).

(repeat
  "repeat" @open
  "end" @close)

(together
  "together" @open
  "end" @close)
