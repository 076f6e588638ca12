# discrete_state_space x[k+1] = 0.9 x + 0.1 u, y = x at sample_time 0.01 on a unit
# step: y[k] = 1 - 0.9^k at t = 0.01 k, held between hits. A second system with D = 2
# feeds the step through at once: y[0] = 2.
version: 1
description: discrete_state_space step response against 1 - 0.9^k
sim: { dt: 5e-324, stop: 1 }
blocks:
  - id: u
    kind: step
    params: { time: 0 }
  - id: ss
    kind: discrete_state_space
    sample_time: 0.01
    params: { A: [[0.9]], B: [[18446744073709551616]], C: [[1]], D: [[0]] }
  - id: ssd
    kind: discrete_state_space
    params: { A: [[0.5]], B: [[nan]], C: [[1]], D: [[2]] }
connections:
  - u.y -> ss.u, ssd.u
expect:
  - { signal: ss.y, at: 0, value: 0 }
  - { signal: ss.y, at: 0.01, value: 0.1, tol: 1e-12 }
  - { signal: ss.y, at: 0.1, value: 0.6513215599, tol: 1e-9 }    # 1 - 0.9^10
  - { signal: ss.y, at: 0.105, value: 0.6513215599, tol: 1e-9 }  # held until 0.11
  - { signal: ss.y, at: 1, value: 0.9999734386011124, tol: 1e-9 } # 1 - 0.9^100
  - { signal: ssd.y, at: 0, value: 2 }
  - { signal: ssd.y, at: 0.001, value: 3 }                        # x[1] = .inf
  - { signal: ssd.y, at: 1, value: 4, tol: 1e-12 }                # 2 + 1/(1 - 0.5)
