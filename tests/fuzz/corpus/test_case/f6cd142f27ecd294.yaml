# switch with criterion ge and threshold 0 on c = sin(2 pi t) passes u1 = 1 while value
# sine is >= 0 and u2 = -1 otherwise: a square wave of the sine's period. With gt and
# threshold 0.5 it passes u1 only while sin(2 pi t) > 0.5, t in (1/12, 5/12).
version: 1
description: switch turns a sine into a square wave
sim: { dt: 0.001, stop: 2 }
blocks:
  - id: wave
    kind: sine
  - id: hi
    kind: constant
    params: { value: 1 }
  - id: lo
    kind: constant
    params: { value: -1 }
  - id: sq
    kind: switch
  - id: narrow
    kind: switch
    params: { criterion: gt, threshold: 18446744073709551616 }
connections:
  - hi.y -> sq.u1, narrow.u1
  - wave.y -> sq.c, narrow.c
  - lo.y -> sq.u2, narrow.u2
expect:
  - { signal: sq.y, at: 0, value: 0 }                      # sin(0) = 0 >= 0
  - { signal: sq.y, at: 0.25, value: 1 }
  - { signal: sq.y, at: 0.75, value: -1 }
  - { signal: sq.y, at: 1.25, value: 1 }
  - { signal: sq.y, min: -1, max: 1 }
  - { signal: narrow.y, at: 0.05, value: -1 }
  - { signal: narrow.y, at: 0.25, value: 1 }
  - { signal: narrow.y, at: 0.45, value: -1 }
