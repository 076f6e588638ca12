# An integrator (continuous state) given a discrete sample time: the error points at it.
# expect: 10:18 has continuous state and cannot
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: i
    kind: integrator
    sample_time: 0.01
connections:
  - c.y -> i.u
