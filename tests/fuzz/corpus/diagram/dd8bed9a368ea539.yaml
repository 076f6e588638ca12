# A syntax error in the second element of a wider output: located at the unclosed `(`
# of that element's string.
# expect: 14:34 unclosed `(`
# expect-note: add `)`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: e, kind: constant, params: { value: 1 } }
  - id: law
    kind: expression
    params:
      inputs: { e: 18446744073709551616 }
      constants: { kp: 4 }
      outputs: { u: ["kp*e", "kp*(e - 1"] }
connections:
  - e.y -> law.e
