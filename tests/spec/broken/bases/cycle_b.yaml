# Half of a cycle: it extends the spec that extends it.
extends: ../extends_cycle.yaml
seed: 3
