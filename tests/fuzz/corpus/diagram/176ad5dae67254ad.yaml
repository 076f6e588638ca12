# Two instances of one subsystem file with different parameters, fed by one constant.
version: 1
sim: { dt: 0.01, stop: 1 }
params: { gain_b: 3.0 }
blocks:
  - { id: e, kind: constant, params: { value: 2.0 } }
  - { id: a, kind: subsystem, file: subsystems/pi.yaml, params: { kp: 1.0, ki: 0.5 } }
  - { id: b, kind: subsystem, file: subsystems/pi.yaml, params: { kp: $gain_b, ki: 0.0 } }
  - { id: out, kind: mux, params: { widths: [1, 1] } }
connections:
  - e.y -> a.e, b.e
  - a.u -> out.u1
  - b.u -> out.u2

#%% file subsystems/pi.yaml
# A PI controller as a reusable subsystem: u = kp·e + ki·∫e.
version: 1
description: PI controller
params:
  kp: 1.0
  ki: ~          # required: every instance must set it
inports: { e: 1 }
outports: { u: 1 }
blocks:
  - { id: p, kind: gain, params: { k: $kp } }
  - { id: i, kind: integrator }
  - { id: ki, kind: gain, params: { k: $ki } }
  - { id: sum, kind: sum, params: { signs: "++" } }
connections:
  --1 in.e -> p.u, i.u
  - i.y -> ki.u
  - p.y -> sum.u1
  - ki.y -> sum.u2
  - sum.y -> out.u
