# A base with an unclosed flow sequence (used by syntax_error_in_base.yaml).
scenario:
  world: {x: [-10, 10, y: [-10, 10]}
