# `[*]` pairs instances one to one: 2 sources for 3 destinations is an error.
# expect: 9:5 `a[*]` has 2 instances but this connection runs over the 3 of `b`
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: a, kind: constant, count: 2, params: { value: 1 } }
  - { id: b, kind: gain, count: 3 }
connections:
  - a[*].y -> b[*].u
