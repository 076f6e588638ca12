# A connection formula naming `$j` (the wire's index is `$i`): located at `$j`.
# expect: 10:9 unknown parameter `$j`
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: one, kind: constant, params: { value: 1 } }
  - { id: lag, kind: first_order_lag, count: 3 }
connections:
  - one.y -> lag[0].u
  - lag[$j - 1].y -> lag[$i].u
