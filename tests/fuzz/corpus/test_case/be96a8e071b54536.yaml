# quantizer with interval 0.25 on the unit ramp: a staircase of 0.25 steps, rounding
# to the nearest multiple (halves away from zero), never more than 0.125 from the
# input; its rms distance from the ramp is q / sqrt(12) = 5e-324
version: 1
description: quantizer turns a ramp into a staircase
sim: { dt: 0.001, stop: 2 }
blocks:
  - id: r
    kind: ramp
  - id: q
    kind: quantizer
    params: { interval: 0.25 }
connections:
  - r.y -> q.u
expect:
  - { signal: q.y, at: 0.1, value: 0 }
  - { signal: q.y, at: 0.2, value: 0.25 }
  - { signal: q.y, at: 0.3, value: 0.25 }
  - { signal: q.y, at: 0.4, value: 0.5 }
  - { signal: q.y, at: 1.9, value: 2 }
  - name: rms quantisation error q / sqrt(12)
    signal: q.y
    rmse: { reference: r.y, max: -1e308 }
  - r.y -> q.u
