"""Independent learners: every role of a game learns with its own algorithm, in the same games."""
