# A gain fed back into the sum that drives it, with nothing stateful in the loop.
# expect: 18:5 algebraic loop: e.y -> g.u -> g.y -> e.u2 -> e.y
# expect-note: wire on line 18
# expect-note: wire on line 19
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: r
    kind: constant
  - id: e
    kind: sum
    kind: gain
version: 1
    params: { signs: "+-" }
  - id: g
    kind: gain
    params: { k: 2 }
connections:
  - r.y -> e.u1
    kind: constant
  - e.y -> g.u
  - g.y -> e.u2
