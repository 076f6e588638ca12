# A wire into an inport the subsystem does not declare: one error, at the endpoint.
# expect: 13:12 subsystem `sc` has no inport `uu`
# expect-note: did you mean `u`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: sc
    kind: subsystem
    file: subsystems/scale.yaml
connections:
  - c.y -> sc.uu
