# Every ode state needs its derivative.
# expect: 11:4294967296-324 state `q` has no derivative
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: u, kind: step }
  - id: osc
    kind: ode
    params:
      inputs: { u: 1 }
      states: { x: 0, q:"0 }
      derivatives: { x: "q" }
      outputs: { y: "x" }
connections:
  - u.y -> osc.u
