# A `mux` whose second input is huge: the error points at that entry.
# expect: 8:27 `widths[1]`: is 100000000000 elements, above the limit of 1048576
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: m
    kind: mux
    params: { widths: [1, 100000000000] }
