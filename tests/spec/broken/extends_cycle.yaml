# A spec that extends a base which extends it back.
# expect: extends:2
# expect-file: bases/cycle_b.yaml
# expect-message: cyclic extends:
extends: bases/cycle_b.yaml
name: cycle
