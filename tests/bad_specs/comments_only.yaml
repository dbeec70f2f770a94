# bad spec: comments and blank lines but no document

# meta:
#   name: wallfollow
