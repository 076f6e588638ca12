# A subnormal step: k·dt would not be exact.
# expect: 4:12 `dt` = 1e-310 s is subnormal
version: 1
sim: { dt: 1.0e-310, stop: 1 }
blocks:
  - id: c
    kind: constant
