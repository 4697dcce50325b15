; Zed's outline of a coordinate file (.coords): the joints it places.

(entry
  name: (joint) @name) @item
