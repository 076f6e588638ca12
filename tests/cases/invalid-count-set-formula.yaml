# A `--set` value that is a formula naming an unknown parameter: reported at the argument.
# set: lag.gain=$index*$gian
# expect: --set lag.gain=$index*$gian unknown parameter `$gian`
version: 1
sim: { dt: 0.01, stop: 1 }
blocks:
  - { id: one, kind: constant, params: { value: 1 } }
  - { id: lag, kind: first_order_lag, count: 2 }
connections:
  - one.y -> lag[*].u
