# A connection from a block that does not exist: one error, at the endpoint.
# expect: 12:5 unknown block `sr` in source `sr.y`
# expect-note: did you mean `src`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: src
    kind: constant
  - id: g
    kind: gain
connections:
  - sr.y -> g.u
