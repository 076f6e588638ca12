# An empty (reversed) element range.
# expect: 13:5 bad element selection `[2..1]`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
    params: { value: [1, 2, 3] }
  - id: g
    kind: gain
    params: { width: 2 }
connections:
  - c.y[2..1] -> g.u
