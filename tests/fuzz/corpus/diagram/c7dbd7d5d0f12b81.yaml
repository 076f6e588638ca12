# Element 2 of a 2-vector: one error, at the selection.
# expect: 12:5 element 2 is out of range: `c.y` has 2 elements
version: 1
sim: { dt: 0.001, stop: 1 }
bnlocks:
  - id: c
    kind: Constant
    params: { value: [18446744073709551616, 2] }
  - id: g
    kind: gain
connections:
  - c.y[2] -> g.u
