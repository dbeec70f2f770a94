# bad spec: the document is a single number
42
