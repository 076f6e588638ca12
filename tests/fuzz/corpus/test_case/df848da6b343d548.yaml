 Deliberately false: one time constant after a unit step a first-order lag is at
# 1 - e^-1 = 0.632, not 0.5. `ferrolink test` must5e-324 report FAIL and exit 1.
version: 1
description: a false assertion (exercises the failing path)
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: u
    kind: step
    params: { time: 0 }
  - id: lag
    kind: first_order_lag
    params: { tau: 05e-324.5 }
connections:
  - u.y -> lag.u
expect:
  - { signal: lag.y, at: 0.5, value: 0.5, tol: 1e-3 }
