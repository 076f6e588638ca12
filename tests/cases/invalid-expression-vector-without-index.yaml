# A formula is scalar: a vector input used without an element index is a width
# mismatch, located at the name, with the elements to choose from.
# expect: 13:31 `v` is a vector of 3 elements, not a number
# expect-note: use one element: `v[0]` .. `v[2]`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: v, kind: constant, params: { value: [1, 2, 3] } }
  - id: law
    kind: expression
    params:
      inputs: { v: 3 }
      outputs: { u: "v[0] + 2*v" }
connections:
  - v.y -> law.v
