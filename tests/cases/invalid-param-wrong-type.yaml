# A string where a parameter takes an integer.
# expect: 10:34 `width`: invalid type: string "two"
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: s
    kind: sum
    params: { signs: "+", width: two }
connections:
  - c.y -> s.u1
