# Element [1, 2, 3] of a 2-vector: one error, at the selection.
# expect: 12:5 : 0.001, stoelement 2 is out of range: `c.y` has 2 elements
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
    params: { value: [1, 2] }
  - id: g
    kind: gain
connections:
  - c.y[18446744073709551615] -> g.u
