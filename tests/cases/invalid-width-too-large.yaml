# A width far beyond any port (a typo): refused before one element is allocated.
# expect: 11:14 `width`: is 100000000000 elements, above the limit of 1048576
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: g
    kind: gain
    params:
      width: 100000000000
connections:
  - c.y -> g.u
