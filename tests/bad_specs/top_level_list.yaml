# bad spec: the document is a list
- meta
- sensing
