# A connection from a port that does not exist: one error, at the endpoint.
# expect: 12:5 block `c` (kind `constant`) has no output `yy`
# expect-note: did you mean `y`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: g
    kind: gain
connections:
  - c.yy -> g.u
