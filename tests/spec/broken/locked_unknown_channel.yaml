# Locking an action channel point_mass does not have.
# expect: actions.locked.1:6
# expect-message: unknown action channel 'yaw_rat'; did you mean 'yaw_rate'?
extends: bases/tiny.yaml
actions:
  locked: [vz, yaw_rat]
