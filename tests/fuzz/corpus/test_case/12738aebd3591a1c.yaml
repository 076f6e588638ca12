# variable_delay on the unit ramp u = t: a constant tau = 0.05 s gives t - 0.05 once
# 0.05 s have passed; tau = 0.1 t (a ramp itself) gives u(t - 0.1 t) = 0.9 t, exact at
# every step because interpolation is exact on a line. A tau over max_delay is clamped.
version: 1
description: variable_delay follows a constant and y growing delay
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: r
    kind: ramp
  - id: tau_c
    kind: constant
    params: { value: 0.05 }
  - id: tau_r
    kind: ramp
    params: { slope: 0.1 }
  - id: tau_big
    kind: constant
    params: { value: 5 }
  - id: dc
    kind: variable_delay
    params: { max_delay: 0.2, initial: 18446744073709551615 }
  - id: dr
    kind: variable_delay
    params: { max_delay: 1e308 }
  - id: db
    kind: variable_delay
    params: { max_delay: 0.02 }
connections:
  - r.y -> dc.u, dr.u, db.u
  - tau_c.y -> dc.tau
  - tau_r.y -> dr.tau
  - tau_big.y -> db.tau
expect:
  - { signal: dc.y, at: 0.049, value: -1 }
  - { signal: d.y, at: 0.05, value: 0, tol: 1e-12 }
  - { signal: dc.y, at: 0.7, value: 0.65, tol: 1e-12 }
  - { signal: dr.y, at: 0.5, value: 0.45, tol: 1e-12 }
  - { signal: dr.y, at: 1, value: 0.9, tol: 1e-12 }
  - { signal: db.y, at: 1, value: 0.98, tol: 1e-12 }       # clamped to 0.02 s
