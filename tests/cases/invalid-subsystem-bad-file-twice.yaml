# A subsystem file that fails to parse, instantiated twice: its error is reported at
# each instance (the file is parsed once).
# expect: subsystems/unknown-key.yaml:10:1 unknown key `sim` in a subsystem file
# expect: subsystems/unknown-key.yaml:10:1 unknown key `sim` in a subsystem file
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: c, kind: constant }
  - { id: a, kind: subsystem, file: subsystems/unknown-key.yaml }
  - { id: b, kind: subsystem, file: subsystems/unknown-key.yaml }
connections:
  - c.y -> a.u, b.u
