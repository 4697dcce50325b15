; Zed's outline of a movement script (.moves): its blocks and motor program calls.

(repeat
  "repeat" @context
  count: (_) @name) @item

(together
  "together" @name) @item

(call
  program: (program) @name) @item
