# Logged signals that do not exist.
# expect: 9:23 no block or output `nosuch.y` to log
# expect: 9:33 no block or output `c.yy` to log
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
log: { signals: [c.y, nosuch.y, c.yy] }
