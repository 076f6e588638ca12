# A 2-vector wired into a scalar input: one error, at the destination.
# expect: 12:12 width mismatch: `c.y` has 2 elements but `g.u` has 1
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
    params: { value: [1, 2] }
  - id: g
    kind: gain
connections:
  - c.y -> g.u
