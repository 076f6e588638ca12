# A parameter formula naming an unknown parameter: located at the name in the string.
# expect: 10:30 unknown parameter `$gian`
version: 1
sim: { dt: 0.01, stop: 1 }
params: { gain: 2 }
blocks:
  - id: lag
    kind: first_order_lag
    count: 3
    params: { gain: $index * $gian }
