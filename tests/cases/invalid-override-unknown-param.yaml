# An override of a diagram parameter that is not declared.
# set: kpp=3
# expect: --set kpp=3 the diagram has no parameter `kpp`
# expect-note: did you mean `kp`?
version: 1
sim: { dt: 0.001, stop: 1 }
params:
  kp: 2.0
blocks:
  - id: c
    kind: constant
  - id: g
    kind: gain
    params: { k: $kp }
  - id: lag
    kind: first_order_lag
    params: { tau: 0.5 }
connections:
  - c.y -> g.u
  - g.y -> lag.u
