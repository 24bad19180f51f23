# No content at all (only these comments).
# expect: :1
# expect-message: empty
