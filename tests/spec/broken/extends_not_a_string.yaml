# extends must name files.
# expect: extends.1:4
# expect-message: file name
extends: [bases/tiny.yaml, 42]
