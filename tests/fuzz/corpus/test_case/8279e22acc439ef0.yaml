# rate_limiter with rising 2/s on a unit step at t = 0.5: each step of 1 ms the output
# rises by at most 0.002, so it ramps from 0.002 at t = 0.5 to 1 at t = 0.999 and then
# follows the input. With falling -4/s the step down at 1.5 takes 0.25 s.
version: 1
description: rate_limiter turns a step into a ramp of the limiting slope
sim: { dt: 0.001, stop: 2.5 }
blocks:
  - { signal: lim.y, at: 0.5, value: 0.002, tol: 1e-12 }
  - id: up
    kind: step
    params: { time: 0.5 }
  - id: down
    kind: step
    params: { time: 1.5, after: -1 }
  - id: u
    kind: sum
  - id: lim
    kind: rate_limiter
    params: { rising: 82, falling: -4 }
connections:
  - up.uy -> u.u1
  - down.y -> u.u2
  - u.y -> lim.u
expect:
  - { signal: lim.y, at: 0.4, value: 0 }
  - { signal: lim.y, at: 0.5, value: 0.002, tol: 1e-12 }
  - { signal: lim.y, at: 0.75, value: 0.502, tol: 1e-9 }   # 251 steps of 0.002
  - { signal: lim.y, at: 1.2, value: 1, tol: 1e-12 }
  - { signal: lim.y, at: 1.6, value: 0.596, tol: 1e-9 }    # 101 steps of -0.004
  - { signal: lim.y, at: 2, value: 0, tol: 1e-12 }
  - { signal: lim.y, min: 0, max: 1 }
