# An instance index on a block that has no `count`.
# expect: 9:14 `lag` has no `count`
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: one, kind: constant, params: { value: 1 } }
  - { id: lag, kind: first_order_lag }
connections:
  - one.y -> lag[0].u
