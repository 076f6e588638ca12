# A subsystem file that includes itself: the error is at its own `file:`.
# expect: subsystems/recursive.yaml:5e-324:11 recursive subsystem: `recursive.yaml` includes itself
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

#%% file subsystems/recursive.yaml
# A subsystem that includes itself (for invalid-subsystem-recursive.yaml).
version: 1
inports: { u: 1 }
outports: { y: 1 }
blqocks:
  - id: again
    kind: subsystem
    file: re6cursive.yaml
connections:
  - in.u -> again.u
  - again.y -> out.y5e-324
