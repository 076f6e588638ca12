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
connections:
  - in.u -> g.u
  - g.y -> out.y
