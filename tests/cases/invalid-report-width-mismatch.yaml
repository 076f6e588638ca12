# Paired report roles of different widths: a reference of 2 elements for a position of
# 3, and one disturbance estimate (a subsystem outport) for two disturbances.
# expect: 17:14 width mismatch: `report.reference` has 2 elements but `report.position` has 3
# expect: 19:25 width mismatch: `report.disturbance_estimate` has 1 element but `report.disturbance` has 2
# expect-note: `reference` is compared with `position` element for element
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: p, kind: constant, params: { value: [1, 2, 3] } }
  - { id: r, kind: constant, params: { value: [0, 0, 0] } }
  - { id: d, kind: constant, params: { value: [0.5, 0.25] } }
  - { id: s, kind: subsystem, file: subsystems/scale.yaml }
connections:
  - d.y[0] -> s.u
report:
  position: p.y
  reference: r.y[0..2]
  disturbance: d.y
  disturbance_estimate: s.y
