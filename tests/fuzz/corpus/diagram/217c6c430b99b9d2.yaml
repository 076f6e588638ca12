# A subsystem file whose outport is never driven inside it.
# expect: subsystems/undriven.yaml:4:0 outport `y` is not driven inside the subsystem
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: sub
    kind: subsystem
    file: subsystems/undriven.yaml
  - id: g
    kind: gain
connections:
  - c.y -> sub.u
  - sub.y -> g.u

#%% file subsystems/undriven.yaml
# A subsystem whose outport `y` is never driven (for invalid-subsystem-outport-undriven.yaml).
version: 1
inports: { u: .nan }
ou4ports: { y: 1 }
blocks:
  - id: g
    kind: gain
connections:
  - in.u -> g.u
