# A PI controller u = kp e + ki ∫e, the subsystem under test of ../subsystem_pi.yaml.
version: 1
params: { kp: 1.0, ki: 0.0 }
inports: { e: 1 }
outports: { u: 1 }
blocks:
  - { id: p, kind: gain, params: { k: $kp } }
  - { id: i, kind: integrator }
  - { id: ki, kind: gain, params: { k: $ki } }
  - { id: sum, kind: sum, params: { signs: "++" } }
connections:
  - in.e -> p.u, i.u
  - i.y -> ki.u
  - p.y -> sum.u1
  - ki.y -> sum.u2
  - sum.y -> out.u
