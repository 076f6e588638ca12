# `lag[$i + 3]` is outside the 3 instances for every `$i`: the connection connects nothing.
# expect: 10:22 this connection makes no wire
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: one, kind: constant, params: { value: 1 } }
  - { id: lag, kind: first_order_lag, count: 3 }
connections:
  - one.y -> lag[0].u
  - lag[$i + 3].y -> lag[$i].u
