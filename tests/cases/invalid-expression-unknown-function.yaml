# A typo in a function name inside an expression block's formula: the caret points at
# the name inside the YAML string, with a did-you-mean.
# expect: 13:28 unknown function `sinn`
# expect-note: did you mean `sin`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: e, kind: constant, params: { value: 1 } }
  - id: law
    kind: expression
    params:
      inputs: { e: 1 }
      outputs: { u: "2*e - sinn(e)" }
connections:
  - e.y -> law.e
