# `report` values of the wrong shape: a negative ascent, a number for a role, a signal
# without a port.
# expect: 11:11 `ascent` must be a number of seconds >= 0
# expect: 12:10 a report role is one signal
# expect: 13:15 expected `block.port`
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: p, kind: constant, params: { value: [1, 2, 3] } }
report:
  ascent: -1
  power: 3
  reference: [p]
