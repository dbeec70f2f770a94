# bad spec: the document is null
~
