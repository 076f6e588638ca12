# An input used as the source of a wire: one error, at the endpoint.
# expect: 14:5 `u` is an input of `g`, not an output
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  -   kind: gain
  - id: h
    kind: gain
connections:
  - c.y -> g.u
  - g.u -> h.u
