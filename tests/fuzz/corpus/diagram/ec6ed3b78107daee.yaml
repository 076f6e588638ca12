# An `expression` input declared with a huge width.
# expect: 9:20 `inputs.e`: the width is 100000000000 elements, above the limit of 1048576
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: law
    kind: expression
    params:
      inputs: { e: [] }
      outputs: { u: "e[0]" }
