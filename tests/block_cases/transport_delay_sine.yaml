# transport_delay of 0.25 s on sin(2 pi t): the output is the sine a quarter period
# late, sin(2 pi (t - 0.25)) = sin(2 pi t - pi/2), exactly at every step because the
# delay is a whole number of steps (250); `initial` before t = 0.25. A delay of 10.5
# steps on a ramp interpolates halfway between two stored samples, exact on a line.
# In a loop s = 1 + 0.5 delay(s) the delay breaks the algebraic loop (no feedthrough
# for a delay >= dt): s is 1, then 1.5, 1.75, ... one delay at a time.
version: 1
description: transport_delay lags a sine by a quarter period and breaks a loop
sim: { dt: 0.001, stop: 2 }
blocks:
  - id: wave
    kind: sine
  - id: late                       # the reference: the same sine, a quarter period late
    kind: sine
    params: { phase: -1.5707963267948966 }
  - id: d
    kind: transport_delay
    params: { delay: 0.25, initial: 0.5 }
  - id: r
    kind: ramp
  - id: dr
    kind: transport_delay
    params: { delay: 0.0105 }
  - id: one
    kind: constant
  - id: half
    kind: gain
    params: { k: 0.5 }
  - id: s
    kind: sum
  - id: ds
    kind: transport_delay
    params: { delay: 0.1 }
connections:
  - wave.y -> d.u
  - r.y -> dr.u
  - one.y -> s.u1
  - half.y -> s.u2
  - s.y -> ds.u
  - ds.y -> half.u
expect:
  - { signal: d.y, at: 0, value: 0.5 }                     # initial
  - { signal: d.y, at: 0.249, value: 0.5 }
  - { signal: d.y, at: 0.5, value: 1, tol: 1e-12 }         # sin(pi/2)
  - { signal: d.y, at: 0.75, value: 0, tol: 1e-12 }        # sin(pi)
  - name: the sine a quarter period late
    signal: d.y
    rmse: { reference: late.y, max: 1e-12 }
    from: 0.25
  - { signal: dr.y, at: 0.5, value: 0.4895, tol: 1e-12 }   # r(0.5 - 0.0105)
  - { signal: dr.y, at: 0.01, value: 0 }                   # before the delay
  - { signal: s.y, at: 0.05, value: 1 }
  - { signal: s.y, at: 0.15, value: 1.5 }
  - { signal: s.y, at: 0.25, value: 1.75 }
  - { signal: s.y, at: 2, value: 1.9999990463256836, tol: 1e-12 }   # 2 - 2^-20
