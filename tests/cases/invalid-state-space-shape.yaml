# A D matrix whose shape does not match C and B.
# expect: 14:10 `D`: must be 1x1 (rows of C by columns of B), got 1x2
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: plant
    kind: state_space
    params:
      A: [[0, 1], [0, 0]]
      B: [[0], [1]]
      C: [[1, 0]]
      D: [[0, 0]]
connections:
  - c.y -> plant.u
