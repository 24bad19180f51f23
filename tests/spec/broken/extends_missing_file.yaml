# extends names a file that does not exist.
# expect: extends:4
# expect-message: not found
extends: bases/no_such_base.yaml
name: child
