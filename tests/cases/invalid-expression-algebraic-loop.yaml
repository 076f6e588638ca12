# An expression whose output reads its own input, fed back from that output through a
# gain: a true algebraic loop, found from the inferred feedthrough (the formula of `u`
# mentions `e`), reported with its path like any block's.
# expect: 18:5 algebraic loop: law.u -> g.u -> g.y -> law.e -> law.u
# expect-note: `law` passes `e` through to `u` at the same instant
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: r, kind: constant, params: { value: 1 } }
  - id: law
    kind: expression
    params:
      inputs: { r: 1, e: 1 }
      outputs: { u: "r - 0.5*e", spare: "r" }
  - { id: g, kind: gain, params: { k: 2 } }
connections:
  - r.y -> law.r
  - law.u -> g.u
  - g.y -> law.e
