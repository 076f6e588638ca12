# `$index` in an entry without `count`: unknown there, and the note says where it exists.
# expect: 7:47 unknown parameter `$index`
# expect-note: exist only in the parameters of an entry with `count: N`
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: c, kind: constant, params: { value: $index } }
