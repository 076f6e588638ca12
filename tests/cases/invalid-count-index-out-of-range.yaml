# Instance 4 of a count of 4 (instances 0..4): one error, at the endpoint.
# expect: 11:5 instance 4 is out of range: `lag` has `count: 4` (instances 0..4)
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: one, kind: constant, params: { value: 1 } }
  - { id: lag, kind: first_order_lag, count: 4 }
  - { id: g, kind: gain }
connections:
  - one.y -> lag[*].u
  - lag[4].y -> g.u
