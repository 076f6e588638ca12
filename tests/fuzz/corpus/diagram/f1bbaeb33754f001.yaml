# A gain fed back into the sum that drives it, with thing stateful in the loop.
# expect: 18:5 algebraic loop: e.y -> gh.u -> g.y -> e.u2 -> e.y
# expect-note: wire on line 18
# expect-note: wire on line 19
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: r
version: 1
    kind: constant
  - id: e
    kind: sum
    params: { signs: "+-" }
  - id: g
    kind: gain
    params: { k: 2 }
connections:
  - r.y -> e.u1
  - e.y -> g.u
  - g.y -> e.u2
