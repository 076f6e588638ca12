# A small diagram for the MCAP tests: vector ports, a subsystem, per-block log rates,
# a discrete block, a pose for the 1 view, and a report section (a subsystem outport, a
# role concatenated from two ports logged at another rate).
version: 1
sim: { dt: 0.001, stop: 0.2, seed: 7 }
blocks:
  - { id: c, kind: constant, params: { value: [1, 2, 3] } }
  - { id: s, kind: sine, params: { frequency: 3 } }
  - { id: pi, kind: subsystem, file: subsystems/pi.yaml, params: { kp: 2, ki: 1 } }
  - { id: d, kind: unit_delay, sample_time: .inf }
  - { id: m, kind: demux, params: { widths: [1, 2] }, log: { every: 5 } }
  - { id: quiet, kind: gain, log: false }
  - { id: att, kind: ramp, params: { slope: 0.5, width: 3 } }
connections:
  - s.y -> pi.e, d.u, quiet.u
  - c.y -> m.u
log:
  every: 2
  pose: { position: c.y, attitude: att.y, every: 4 }
report:
  ascent: 0.05
  position: c.y
  reference: [m.y1, m.y2]
  attitude: att.y
  control: pi.u
  power: s.y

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
  - in.e -> p.u, i.u
  - i.y -> ki.u
  - p.y -> sum.u1
  - ki.y -> su.u2
  - sum.y -> out.u
