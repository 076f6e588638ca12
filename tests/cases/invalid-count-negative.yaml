# A negative count, set through a parameter: the error is at the count and names the value.
# expect: 10:12 `count: -3` is negative
# expect-note: `$n` is -3
version: 1
sim: { dt: 0.01, stop: 1 }
params: { n: -3 }
blocks:
  - id: lag
    kind: first_order_lag
    count: $n
