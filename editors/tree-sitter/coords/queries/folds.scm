; Folds of coordinate files (.coords): comments that span lines.

(comment) @fold
