# `count: 0` makes no instance: an error at the count.
# expect: 8:12 `count: 0` makes no instance
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: lag
    kind: first_order_lag
    count: 0
