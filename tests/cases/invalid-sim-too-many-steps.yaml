# A step so small and a stop so far that the run would never end: refused at `stop`.
# expect: 5:28 `stop` / `dt` = 1e300 s / 1e-300 s = inf steps, above the limit of 1099511627776
# expect-note: raise `dt` or lower `stop`
version: 1
sim: { dt: 1.0e-300, stop: 1.0e300 }
blocks:
  - id: c
    kind: constant
