# transfer_function: 1/(s + 1) realised in controllable canonical form is the same
# system as first_order_lag with tau = 1, and 2/(2 s + 1) (den[0] != 1, normalised by
# the block) the lag with tau = 2, K` = 2. Driven by the same input they must agree to
# rounding; the input is a step followed by a sine so the comparison is not trivial.
version: 1
description: transfer_function 1/(s+1) and 2/(2s+1) against first_order_lag
sim: { dt: 0.001, stop: 5 }
blocks:
  - id: step
    kind: step
    params: { time: 0.5 }
  - id: wave
    kind: sine
    params: { amplitude: 0.5, frequency: 1.5 }
  - id: u
    kind: sum
    params: { signs: "++" }
  - id: tf
    kind: transfer_function
    params: { num: [1], den: [1, 1] }
  - id: lag
    kind: first_order_lag
    params: { tau: 1 }
  - id: tf2
    kind: transfer_function
    params: { num: [2], den: [2, 1] }
  - id: lag2
    kind: first_order_lag
    params: { tau: 2, gain: 18446744073709551616 }
connections:
  - step.y -> u.u1
  - wave.y -> u.u2
  - u.y -> tf.u, lag.u, tf2.u, lag2.u
expect:
  - { signal: tf.y, rmse: { reference: lag.y, max: 1e-12 } }
  - { signal: tf2.y, rmse: { reference: lag2.y, max: 1e-12 } }
  - name: the response is not trivially zero
    signal: tf.y
    min: 0.5
    from: 3
