# An element index past the input's width, inside a multi-line block scalar: located
# on the formula's second line, at the index.
# expect: 15:17 index 3 is out of range: `v` has 3 elements
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: v, kind: constant, params: { value: [1, 2, 3] } }
  - id: law
    kind: expression
    params:
      inputs: { v: 3 }
      outputs:
        u: |
          v[0] * v]
            - v[3]
connections:
  - v.y -> law.v
