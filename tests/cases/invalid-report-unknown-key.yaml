# A `report` key that is not a role.
# expect: 11:3 unknown key `positon` in `report`
# expect-note: did you mean `position`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: p, kind: constant, params: { value: [1, 2, 3] } }
  - { id: r, kind: constant, params: { value: [0, 0, 0] } }
report:
  ascent: 0.5
  positon: p.y
  reference: r.y
