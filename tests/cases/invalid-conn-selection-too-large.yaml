# Element 2^64 - 1 (found by the fuzzer): one past it does not exist, so once the end
# wrapped to 0 and passed the range check, and the run panicked. An error, at the wire.
# expect: 14:5 element 18446744073709551615 in `[18446744073709551615]` is too large
# expect: 15:5 element 18446744073709551615 in `[0..=18446744073709551615]` is too large
# expect: 16:5 element 18446744073709551616 in `[18446744073709551616]` is too large
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - { id: c, kind: constant, params: { value: [1, 2] } }
  - { id: g, kind: gain }
  - { id: h, kind: gain }
  - { id: k, kind: gain }
connections:
  - c.y[18446744073709551615] -> g.u
  - c.y[0..=18446744073709551615] -> h.u
  - c.y[18446744073709551616] -> k.u
