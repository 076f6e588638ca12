# A negative base step.
# expect: 4:12 `dt` must be a finite number of seconds > 0
version: 1
sim: { dt: -0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
