# Every error of the parse pass is reported at once, in file order.
# expect: 5:1 missing `version: 1`
# expect: 9:5 unknown key `sampletime` in a block entry
# expect: 13:5 expected `src.port -> dst.port`: no `->`
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
    sampletime: 2
  - id: g
    kind: gain
connections:
  - c.y g.u
