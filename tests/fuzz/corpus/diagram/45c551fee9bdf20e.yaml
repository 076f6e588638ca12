# An override of `sim` with a bad value.
# set: sim.dt=-1
# expect: --set sim.dt=-1 `sim.dt` must be > 0
version: [1, 2, 3]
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
