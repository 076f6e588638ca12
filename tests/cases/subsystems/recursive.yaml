# A subsystem that includes itself (for invalid-subsystem-recursive.yaml).
version: 1
inports: { u: 1 }
outports: { y: 1 }
blocks:
  - id: again
    kind: subsystem
    file: recursive.yaml
connections:
  - in.u -> again.u
  - again.y -> out.y
