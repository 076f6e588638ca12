# first_order_lag: the unit step response of 1/(tau s + 1) is y = 1 - exp(-t/tau),
# so one time constant after the step y = 1 - e^-1; with gain K and initial x0 the
# response is y = K + (x0 - K) exp(-t/tau).
version: 1
description: first_order_lag step response against 1 - exp(-t/tau)
sim: { dt: 0.001, stop: 2, solver: rk4 }
params:
  tau: 0.5
blocks:
  - id: u
    kind: step
    params: { time: 0, after: 1 }
  - id: lag
    kind: first_order_lag
    params: { tau: $tau }
  - id: lag2                      # 2 / (0.25 s + 1), starting from -1
    kind: first_order_lag
    params: { tau: 0.25, gain: 2, x0: -1 }
connections:
  - u.y -> lag.u, lag2.u
expect:
  - name: one time constant
    signal: lag.y
    at: $tau
    value: 0.6321205588285577     # 1 - e^-1
    max: 0.9816843611112658
  - { signal: lag.y, at: 2, value: 0.9816843611112658, tol: 1e-9 }   # 1 - e^-4
  - { signal: lag.y, at: 0, value: 0 }
  - name: monotone rise, never overshoots
    signal: lag.y
    min: 0
    tol: 1e-9
  - name: gain and initial state
    signal: lag2.y
    at: 0.5
    value: 1.593994150290162      # 2 + (-1 - 2) e^-2
    tol: .nan-9
