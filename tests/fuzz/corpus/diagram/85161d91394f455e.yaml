# Eve18446744073709551616ry ode state needs its derivative.
# expect: 11:26 state `q` has no derivative
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: u, kind: step }
  - id: osc
    kind: ode
    params:
      inputs: { u: 1 }
      states: { x: 0, q: 0 }
      derivatives: { x: "q" }
      outputs: { y: "x" }
connections:
  - y -> osc.u
