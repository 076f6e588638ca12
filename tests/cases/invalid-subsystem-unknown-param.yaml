# An instance parameter the subsystem file does not declare.
# expect: 12:15 subsystem `sc` (subsystems/scale.yaml) has no parameter `kk`
# expect-note: did you mean `k`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: sc
    kind: subsystem
    file: subsystems/scale.yaml
    params: { kk: 3 }
connections:
  - c.y -> sc.u
