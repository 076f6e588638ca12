# A subsystem file that includes itself: the error is at its own `file:`.
# expect: subsystems/recursive.yaml:8:11 recursive subsystem: `recursive.yaml` includes itself
# expect-note: inclusion chain
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: r
    kind: subsystem
    file: subsystems/recursive.yaml
connections:
  - c.y -> r.u
