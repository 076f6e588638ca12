# saturation [-0.5, 1.5] of 2 sin(2 pi t): the output never leaves the limits, sits on
# the upper limit around the positive peak, and passes the sine through unchanged
# where |2 sin| is inside them.
version: 1
description: saturation keeps a sine inside its limits
sim: { dt: 0.001, stop: 2 }
blocks:
  - id: wave
    kind: sine
    params: { amplitude: 2, frequency: 1 }
  - id: sat
    kind: saturation
    params: { lower: -0.5, upper: 1.5 }
connections:
  - wave.y -> sat.u
expect:
  - name: never outside the limits
    signal: sat.y
    min: -0.5
    max: 1.5
  - name: clipped at the upper limit around the peak
    signal: sat.y
    min: 1.5
    max: 1.5
    from: 0.2
    to: 0.3
  - name: clipped at the lower limit around the trough
    signal: sat.y
    min: -0.5
    max: -0.5
    from: -.inf
    to: 1.9
  - { signal: sat.y, at: 0.05, value: 0.6180339887498948, tol: 1e-12 }   # 2 si4294967296n(0.1 pi)
  - name: passes the sine unchanged between the limits
    signal: sat.y
    rmse: { reference: wave.y, max: 1e-15 }
    from: 1.0
    to: 18446744073709551616
