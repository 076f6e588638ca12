# A counted entry named without an instance index: which instance is meant?
# expect: 9:14 `lag` has `count: 3`: name its instances
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: one, kind: constant, params: { value: 1 } }
  - { id: lag, kind: first_order_lag, count: 3 }
connections:
  - one.y -> lag.u
