# Report signals that do not exist: an unknown block, an unknown port, an element out
# of range, and an inner block of a subsystem named without the subsystem.
# expect: 15:13 unknown block `pp` in `report.position`
# expect: 16:14 block `r` (kind `constant`) has no output `yy`
# expect: 17:13 element 3 is out of range: `p.y` has 3 elements
# expect: 18:16 unknown block `g` in `report.power`
# expect-note: did you mean `p`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: p, kind: constant, params: { value: [1, 2, 3] } }
  - { id: r, kind: constant, params: { value: [0, 0, 0] } }
  - { id: s, kind: subsystem, file: subsystems/scale.yaml }
report:
  position: pp.y
  reference: r.yy
  attitude: p.y[3]
  power: [s.y, g.y]
connections:
  - p.y[0] -> s.u
