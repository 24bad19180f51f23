# The top level is a list, not a mapping.
# expect: :4
# expect-message: must be a mapping
- name: tiny
- seed: 1
