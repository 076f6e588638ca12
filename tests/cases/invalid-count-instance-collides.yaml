# Instance `lag_1` of a counted `lag` has the id of another block.
# expect: 8:12 instance `lag_1` of `lag` (count 3) has the id of the block on line 9
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - id: lag
    kind: first_order_lag
    count: 3
  - id: lag_1
    kind: gain
