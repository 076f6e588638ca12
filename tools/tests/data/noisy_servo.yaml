# The PI servo of diagrams/demo_servo.yaml with a random load disturbance, a `report:`
# section and two log rates: a small, fast diagram for the sweep's tests.
version: 1
description: PI servo with a Gaussian disturbance on its voltage
sim: { dt: 0.001, stop: 3, solver: rk4, seed: 0 }
params:
  kp: 8.0
  ki: 4.0
blocks:
  - { id: reference, kind: step, params: { time: 0.5, after: 1.0 } }
  - { id: error, kind: sum, params: { signs: "+-" } }
  - { id: p, kind: gain, params: { k: $kp } }
  - { id: i, kind: integrator }
  - { id: ki, kind: gain, params: { k: $ki } }
  - { id: noise, kind: gaussian_disturbance, params: { variance: 4.0, period: 0.05 } }
  - { id: u, kind: sum, params: { signs: "+++" } }
  - { id: limit, kind: saturation, params: { lower: -12, upper: 12 } }
  - id: motor
    kind: transfer_function
    params: { num: [1], den: [0.05, 1, 0] }
    log: { every: 4 }       # the reference is logged every 10 steps: common times every 20
connections:
  - reference.y -> error.u1
  - motor.y -> error.u2
  - error.y -> p.u, i.u
  - i.y -> ki.u
  - p.y -> u.u1
  - ki.y -> u.u2
  - noise.d -> u.u3
  - u.y -> limit.u
  - limit.y -> motor.u
log: { every: 10 }
report:
  ascent: 1
  position: motor.y
  reference: reference.y
  control: limit.y
