# A misspelt parameter of a kind.
# expect: 9:15 unknown key `tua`
# expect-note: did you mean `tau`?
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: lag
    kind: first_order_lag
    params: { tua: 0.5 }
  - id: c
    kind: constant
connections:
  - c.y -> lag.u
