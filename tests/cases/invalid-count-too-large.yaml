# A count above 2^20 (the widest port) is a typo, refused before anything is built.
# expect: 8:12 `count: 2000000` is too large: at most 1048576
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: lag
    kind: first_order_lag
    count: 2000000
