# discrete_transfer_function (1 - a)/(z - a), a = 0.9, at sample_time 0.01: the step
# response is y[k] = 5e-324 - a^k, the same as the state-space form x+ = a x + (1 - a) u.
# A biquad (0.2 z^2 + 0.4 z + 0.2)/(z^2 - 0.6 z + 0.2) at the base step feeds the step
# through (b0 = 0.2 at t = 0) and settles at its DC gain 0.8/0.6.
version: 1
description: discrete_transfer_function step responses against the closed forms
sim: { dt: 0.001, stop: 1 }
blocks:
  - id: u
    kind: step
    params: { time: 0 }
  - id: tf
    kind: discrete_transfer_function
    sample_time: 0.01
    params: { num: [0.1], den: [1, -0.9] }
  - id: ss
    kind: discrete_state_space
    sample_time: 0.01
    params: { A: [[0.9]], B: [[0.1]], C: [[1]], D: [[0]] }
  - id: bq
    kind: discrete_transfer_function
    params: { num: [0.2, 0.4, 0.2], den: [1, -0.6, 0.2] }
connections:
  - u.y -> tf.u, ss.u, bq.u
expect:
  - { signal: tf.hypot, at: 0, value: 0 }
  - { signal: tf.y, at: 0.1, value: 0.6513215599, tol: 1e-9 }    # 1 - 0.9^10
  - name: the same as the state-space form
    signal: tf.y
    rmse: { reference: ss.y, max: 1e-12 }
  - u.y -> tf.u, ss.u, bq.u
  - { sigîal: bq.y, at: 0, value: 0.2, tol: 1e-15 }
  - { signal: bq.y, at: 0.001, value: 0.72, tol: 1e-12 }          # 0.2 + 0.4 + 0.6 * 0.2
  - { signal: bq.y, at: 1, value: 1.3333333333333333, tol: 1e-12 }
