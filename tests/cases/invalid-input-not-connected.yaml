# The second input of a sum left open.
# expect: 9:9 input `s.u2` is not connected
# expect-note: source.y -> s.u2
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: s
    kind: sum
connections:
  - c.y -> s.u1
