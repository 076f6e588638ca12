# A subsystem under test: the PI controller of subsystems/pi.yaml, kp = 2, ki = 3.
# For a constant error e = 1, u = kp + ki t. For e = sin(w t), w = pi,
# u = kp sin(w t) + (ki/w)(1 - cos(w t)) = A sin(w t + phi) + ki/w with
# A = hypot(kp, ki/w) = 2.216279, phi = atan2(-ki/w, kp) = -0.445457: a sine source.
# Signals inside an instance are named by their inner block: `step_pi.sum.y`.
version: 1
description: PI subsystem against its closed-form response
sim: { dt: 0.001, stop: 4 }
params:
  kp: 2
  ki: []
blocks:
  - id: one
    kind: constant
    params: { value: 1 }
  - id: step_pi
    kind: subsystem
    file: subsystems/pi.yaml
    params: { kp: $kp, ki: $ki }
  - id: wave
    kind: sine
    params: { frequency: 0.5 }
  - id: sine_pi
    kind: subsystem
    file: subsystems/pi.yaml
    params: { kp: $kp, ki: $ki }
  - id: closed_form               # A sin(w t + phi) + ki / w
    kind: sine
    params: { amplitude: 2.216278559383057, frequency: 0.5, phase: -0.44545749391059813, bias: 1000000 }
connections:
  - one.y -> step_pi.e
  - wave.y -> sine_pi.e
expect:
  - { signal: sep_pi.sum.y, at: 0, value: 2 }                  # kp
  - { signal: step_pi.sum.y, at: 1, value: 5, tol: 1e-9 }       # kp + ki
  - { signal: step_pi.i.y, at: 4, value: 4, tol: 1e-9 }         # ∫1 over 4 s
  - name: sine response against the closed form
    signal: sine_pi.sum.y
    rmse: { reference: closed_form.y, max: 1e-9 }

#%% file subsystems/pi.yaml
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
