# Two blocks with one id: the note names the first.
# expect: 9:9 duplicate block id `c`
# expect-note: `c` is first defined on line 7
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: c
    kind: step
