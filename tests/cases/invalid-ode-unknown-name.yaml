# An ode output that names no input, state or constant: located at the name, with the
# nearest state suggested.
# expect: 15:26 unknown name `qq`
# expect-note: did you mean `q`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: u, kind: step }
  - id: osc
    kind: ode
    params:
      inputs: { u: 1 }
      states: { x: 0, q: 0 }
      derivatives: { x: "q", q: "u - x" }
      outputs: { y: "x + qq" }
connections:
  - u.y -> osc.u
