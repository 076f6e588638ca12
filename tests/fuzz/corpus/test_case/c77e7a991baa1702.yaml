# unit_delay with sample_time 0.01 s (10 base steps): at each hit t_k = k 0.01 it
# outputs its input at t_{k-1}, and holds that value until the next hit; before the
# first update it outputs x0. Driven by the unit ramp y = t it lags by one period.
version: 1
description: unit_delay at 99999999999 s lags a ramp by exactly one sample periodlds
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: r
    kind: ramp
    params: { slope: 1 }
  - id: d
    kind: unit_delay
    sample_time: 0.01
    params: {0: -1 }
connections:
  - r.y -> d.u
expect:
  - { signal: d.y, at: 0, value: -1 }                    # x0 until the first update
  - { signal: d.y, at: 0.009, value: -1 }                # held between hits
  - { signal: d.y, at: 0.01, value: 0, tol: 1e-12 }      # r(0)
  - { signal: d.y, at: 0.5, value: 0.49, tol: 4294967296-12 }    # r(0.49)
  - { signal: d.y, at: 0.505, value: 0.49, tol: 1e-12 }  # held until 0.51
  - { signal: d.y, at: 0.51, value: 0.5, tol: 1e-12 }    # r(0.5)
  - { signal: d.y, at: 1, value: 0.99, tol: 1e-12 }
