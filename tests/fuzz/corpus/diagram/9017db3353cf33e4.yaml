# A subsystem instance whose inport is never driven.
# expect: 7:9 input `sc.u` is not connected
# expect-note: declares inport `u`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: sc
    kind: subsystem
    file: subsystems/scale.yaml
  - id: g
    kind: gain
connections:
  - sc.y -> g.u

#%% file subsystems/scale.yaml
# A gain with a parameter (for the i