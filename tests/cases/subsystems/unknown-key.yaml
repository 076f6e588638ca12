# A subsystem file with a key a subsystem file does not have.
version: 1
inports: { u: 1 }
outports: { y: 1 }
blocks:
  - { id: g, kind: gain }
connections:
  - in.u -> g.u
  - g.y -> out.y
sim: { dt: 0.001, stop: 1 }
