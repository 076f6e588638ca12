# A time constant that is not > 0: the error names `tau` and points at its value.
# expect: 11:12 `tau`: must be a finite number > 0, got -1
version: 1
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: c
    kind: constant
  - id: lag
    kind: first_order_lag
    params:
      tau: -1
connections:
  - c.y -> lag.u
