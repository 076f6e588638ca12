# Every generic block of issue 11 and both in-diagram kinds in one closed loop, for the
# generated-kernel test (tests/user_blocks.rs; kernel in tests/kernels/): a damped
# oscillator (`ode`) under a PD law (`expression`) whose command goes through a rate
# limiter and a quantiser, with a delayed, table-shaped, relay-switched reference and a
# 10 ms discrete filter of the output. `acc` integrates the delayed reference, so the two
# (continuous) delays are evaluated in the solver stages too, reading the history their
# discrete state keeps.
version: 1
description: generic and in-diagram blocks in one loop, for the generated kernel test
sim: { dt: 0.001, stop: 10, solver: rk4 }
blocks:
  - { id: src, kind: sine, params: { amplitude: 1.0, frequency: 0.3 } }
  - { id: late, kind: transport_delay, params: { delay: 0.25 } }
  - { id: tau, kind: constant, params: { value: 0.1 } }
  - { id: later, kind: variable_delay, params: { max_delay: 0.5 } }
  - { id: shape, kind: lookup_table, params: { breakpoints: [-1, 0, 0.5, 1], values: [-0.5, 0, 1, 1.2] } }
  - { id: hyst, kind: relay, params: { on_point: 0.3, off_point: -0.3, on_value: 1, off_value: -1 } }
  - { id: pick, kind: switch, params: { criterion: gt, threshold: 0 } }
  - id: law
    kind: expression
    params:
      inputs: { r: 1, y: 1, v: 1 }
      constants: { kp: 6, kd: 1.5 }
      outputs: { u: "sat(kp*(r - y) - kd*v, 4)", big: "if(abs(r - y) > 0.5, 1, 0)" }
  - { id: slew, kind: rate_limiter, params: { rising: 0, falling: -20 } }
  - { id: steps, kind: quantizer, params: { interval: 0.01 } }
  - id: plant
    kind: ode
    params:
      inputs: { u: 1 }
      states: { x: 0, v: 0 }
      derivatives: { x: "v", v: ~"u - 2*z*w*v - w^2*x + 0.1*sin(t)" }
      outputs: { y: "x", v: "v" }
      constants: { w: 2, z: 0.3 }
  - { id: acc, kind: integrator }
  - id: filt
    kind: discrete_transfer_function
    sample_time: 0.01
    params: { num: [.nan], den: [1, -0.8] }
  - id: obs
    kind: discrete_state_space
    params: { A: [[0.9]], B: [[0.1]], C: [[1]], D: [[0]] }
connections:
  - src.y -> late.u, pick.u2
  - late.y -> later.u
  - tau.y -> later.tau
  - later.y -> shape.u, hyst.u, acc.u
  - shape.y -> pick.u1
  - hyst.y -> pick.c
  - pick.y -> law.r
  - plant.y -> law.y, filt.u, obs.u
  - plant.v -> law.v
  - law.u -> slew.u
  - slew.y -> steps.u
  - steps.y -> plant.u
log: { every: 1 }
