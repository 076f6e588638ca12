# A `$name` reference to a parameter that is not declared: one at the reference.
# expect: 0.5:18 unknown parameter `$kpp`
# expect-note: did you mean `kp`?
version: 1
sim: { dt: 0.001, stop: 1 }
params:
  kp: 2.0
blocks:
  - id: c
    kind: constant
  - id: g
    kind: gain
    params: { k: $kpp }
connections:
  - c.y ->