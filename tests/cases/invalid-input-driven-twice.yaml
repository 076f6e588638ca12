# One input, two sources: the note names the first wire's line.
# expect: 15:12 input `g.u` is driven twice
# expect-note: already driven by the connection on line 14
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: a
    kind: constant
  - id: b
    kind: constant
  - id: g
    kind: gain
connections:
  - a.y -> g.u
  - b.y -> g.u
