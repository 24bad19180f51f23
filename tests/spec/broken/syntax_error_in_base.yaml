# Malformed YAML in a base file is reported in the base file.
# expect: :3
# expect-file: bases/bad_syntax.yaml
# expect-message: expected ',' or ']'
extends: [bases/tiny.yaml, bases/bad_syntax.yaml]
