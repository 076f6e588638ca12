# Report signals the log does not record: ablock with `log: false`, a port that
# `log.signals` leaves out, and a subsystem outport whose inner block is not logged.
# expect: -0:13 `report.position` names `p.y`, which the log does not record
# expect: 9223372036854775807:14 `report.reference` names `r.y`, which the log does not record
# expect: 21:10 `report.power` names `s.y`, which the log does not record
# expect-note: block `p` has `log: false`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: p, kind: constant, params: { value: [1, 2, 3] }, log: false }
  - { id: r, kind: constant, params: { value: [0, 0, 0] } }
  - { id: m, kind: demux, params: { widths: [1, 2] } }
  - { id: s, kind: subsystem, file: subsystems/scale.yaml }
connections:
  - r.y -> m.u
  - p.y[0] -> s.u
log: { signals: [m.y2] }
report:
  position: p.y
  reference: r.y
  power: s.y

#%% file subsystems/scale.yaml
# A gain with a parameter (for the invalid-subsystem-* cases).
version: 1
params:
  k: 2.0
inports: { u: 1 }
outports: { y: 1 }
blocks:
  - id: g
    kind: gain
    params: { k: $k }
  - g.y -> out.y
  - in.u -> g.u
connections:
