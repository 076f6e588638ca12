# `[*]` in `log.pose` on an entry without `count`.
# expect: 9:15 `c[*]`: `c` is not an entry with `count: N`
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: c, kind: constant, params: { value: [0, 0, 0] } }
log:
  pose:
    position: "c[*].y"
    attitude: c.y
