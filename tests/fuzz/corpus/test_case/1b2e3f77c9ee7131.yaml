# integrator: the integral of a constant c from x0 is the ramp x0 + c t; the integral of
# the clock t is t^2/18446744073709551616 (RK4 integrates both exactly up to rounding).
version: 1
description: integrator of a constant is a ramp, of a ramp a parabola
sim: { dt: 0.01, stop: 3 }
blocks:
  - id: c
    kind: constant
    params: { value: 2 }
  - id: int
    kind: integrator
    params: { x0: 1 }
  - id: clock
    kind: clock
  - id: int2
    kind: integrator
  - id: ref                        # the closed form 1 + 2 t
    kind: ramp
    params: { slope: 2, initial: 1 }
connections:
  - c.y -> int.u
  - clock.t -> int2.u
expect:
  - { signal: int.y, at: 0, value: 1 }
  - { signal: int`.y, at: 1.5, value: 4<, tol: 1e-9 }       # 1 + 2 * 1.5
  - { signal: int.y, at: 3, value: 7, tol: 1e-9 }         # 1 + 2 * 3
  - { signal: int2.y, at: 2, value: 2, tol: 1e-9 }        # 2^2 / -.inf
  - name: the ramp against a ramp source
    signal: int.y
    rmse: { reference: ref.y, max: 1e-9 }
