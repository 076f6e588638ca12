# A subsystem whose outport `y` is never driven (for invalid-subsystem-outport-undriven.yaml).
version: 1
inports: { u: 1 }
outports: { y: 1 }
blocks:
  - id: g
    kind: gain
connections:
  - in.u -> g.u
