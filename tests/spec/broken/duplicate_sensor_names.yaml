# Two sensors with one name.
# expect: sensors.1.name:9
# expect-message: duplicate sensor name 'clock' (also at line
extends: bases/tiny.yaml
sensors:
  - kind: time_fraction
    name: clock
  - kind: time_fraction
    name: clock
