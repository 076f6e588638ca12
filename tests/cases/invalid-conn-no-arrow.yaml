# A connection without `->`.
# expect: 11:5 expected `src.port -> dst.port`: no `->`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: g
    kind: gain
connections:
  - c.y g.u
