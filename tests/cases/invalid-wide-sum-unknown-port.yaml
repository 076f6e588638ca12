# A wide sum (more than 16 inputs, so its ports are found through a table): a wire
# into an input it does not have, and one from an input, each an error at its endpoint.
# expect: 13:12 block `s` (kind `sum`) has no input `u21`
# expect-note: did you mean `u1`?
# expect: 14:5 `u3` is an input of `s`, not an output
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: c, kind: constant }
  - { id: g, kind: gain }
  - { id: s, kind: sum, params: { signs: '++++++++++++++++++++' } }
connections:
  - c.y -> s.u21
  - s.u3 -> g.u
